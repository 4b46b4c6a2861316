// surface shader 'expressions'

fn sh_expressions__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_expressions__p_tint(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_expressions(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_expressions__p_Kd(params);
    var p_tint: vec3<f32> = sh_expressions__p_tint(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 1547034252u, 2u, vec3<f32>(p_tint));
    var l_a: f32 = 1.0;
    var l_b: f32 = 2.0;
    var l_c: f32 = 3.0;
    var l_r: f32 = ((l_a + (l_b * l_c)) - ((l_a / l_b) / l_c));
    l_r = ((l_a - l_b) - l_c);
    l_r = ((-l_a) * l_b);
    l_r = select(0.0, 1.0, ((!(l_a != 0.0) & (l_b != 0.0)) | (l_c != 0.0)));
    l_r = select(l_b, l_a, ((l_a < l_b) == (l_b >= l_c)));
    l_r = select(select(l_c, l_b, (l_b < l_c)), l_a, (l_a > l_b));
    var l_v: vec3<f32> = vec3<f32>(1.0, 2.0, 3.0);
    var l_w: vec3<f32> = cross(l_v, (vec3<f32>(0.0, 1.0, 0.0) * 2.0));
    var l_d: f32 = (dot(l_v, l_w) * 3.0);
    l_d = (dot((*ctx).N, (*ctx).I) * 2.0);
    var l_p: vec3<f32> = rsl_xform_point(rsl_space_matrix(ctx, 0x37a3e893u /* "world" */), vec3<f32>(0.0, 0.0, 0.0));
    var l_h: vec3<f32> = rsl_color_to_rgb(1u, vec3<f32>(0.5, 1.0, 1.0));
    var l_m: mat4x4<f32> = (rsl_space_matrix(ctx, 0x37a3e893u /* "world" */) * mat4x4<f32>(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0));
    var l_ident: mat4x4<f32> = rsl_mat_scalar(1.0);
    var l_f: f32 = (-l_a);
    l_a = (l_a + 1.0);
    l_b = (l_b - 2.0);
    l_c = (l_c * 3.0);
    l_d = (l_d / 4.0);
    l_b = l_c;
    l_a = l_b;
    l_r = ((l_a + l_b) * (l_c - l_d));
    l_r = (((150.0 + 0.25) + 3.0) + 0.001);
    (*ctx).Ci = (((((((p_tint * p_Kd) * ((*ctx).Cs + 0.1)) * l_r) * l_f) * rsl_mcomp(l_m, 0.0, 0.0)) * rsl_mcomp(l_ident, 1.0, 1.0)) + l_h);
    (*ctx).P = ((*ctx).P + l_p);
}

// surface shader 'suffixes'

fn sh_suffixes__p_a(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_suffixes__p_b(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_suffixes(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_a: f32 = sh_suffixes__p_a(params);
    var p_b: f32 = sh_suffixes__p_b(params);
    rsl_message_out(ctx, 5u, 3826002220u, 1u, vec3<f32>(p_a));
    rsl_message_out(ctx, 5u, 3876335077u, 1u, vec3<f32>(p_b));
    (*ctx).Ci = vec3<f32>(((((p_a * 1.0) + (p_b * 0.25)) + 0.1) + (16.0 * 0.0)));
}

// surface shader 'relations'

fn sh_relations__p_bias(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_relations__p_opacity(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_relations(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_bias: f32 = sh_relations__p_bias(params);
    var p_opacity: f32 = sh_relations__p_opacity(params);
    rsl_message_out(ctx, 5u, 3125182148u, 1u, vec3<f32>(p_bias));
    rsl_message_out(ctx, 5u, 3334659430u, 1u, vec3<f32>(p_opacity));
    var l_gate: f32 = (p_opacity * rsl_bool_f((p_bias != (-1.0))));
    var l_up: f32 = rsl_bool_f(((*ctx).s > 0.5));
    (*ctx).Ci = vec3<f32>((l_gate + l_up));
}
