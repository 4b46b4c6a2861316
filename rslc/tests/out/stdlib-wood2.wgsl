// surface shader 'wood2'

fn sh_wood2__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_wood2__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_wood2__p_Ks(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_wood2__p_roughness(params: u32) -> f32 {
    return rsl_param_f32(params + 3u);
}

fn sh_wood2__p_txtscale(params: u32) -> f32 {
    return rsl_param_f32(params + 4u);
}

fn sh_wood2__p_ringscale(params: u32) -> f32 {
    return rsl_param_f32(params + 5u);
}

fn sh_wood2__p_grainscale(params: u32) -> f32 {
    return rsl_param_f32(params + 6u);
}

fn sh_wood2__p_wobble(params: u32) -> f32 {
    return rsl_param_f32(params + 7u);
}

fn sh_wood2__p_lightwood(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 8u);
}

fn sh_wood2__p_darkwood(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 11u);
}

fn sh_wood2__p_specularcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 14u);
}

fn sh_wood2(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Ka: f32 = sh_wood2__p_Ka(params);
    var p_Kd: f32 = sh_wood2__p_Kd(params);
    var p_Ks: f32 = sh_wood2__p_Ks(params);
    var p_roughness: f32 = sh_wood2__p_roughness(params);
    var p_txtscale: f32 = sh_wood2__p_txtscale(params);
    var p_ringscale: f32 = sh_wood2__p_ringscale(params);
    var p_grainscale: f32 = sh_wood2__p_grainscale(params);
    var p_wobble: f32 = sh_wood2__p_wobble(params);
    var p_lightwood: vec3<f32> = sh_wood2__p_lightwood(params);
    var p_darkwood: vec3<f32> = sh_wood2__p_darkwood(params);
    var p_specularcolor: vec3<f32> = sh_wood2__p_specularcolor(params);
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 1441724923u, 1u, vec3<f32>(p_Ks));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
    rsl_message_out(ctx, 5u, 3366015407u, 1u, vec3<f32>(p_txtscale));
    rsl_message_out(ctx, 5u, 1874191459u, 1u, vec3<f32>(p_ringscale));
    rsl_message_out(ctx, 5u, 1929370406u, 1u, vec3<f32>(p_grainscale));
    rsl_message_out(ctx, 5u, 3431648720u, 1u, vec3<f32>(p_wobble));
    rsl_message_out(ctx, 5u, 3757983854u, 2u, vec3<f32>(p_lightwood));
    rsl_message_out(ctx, 5u, 164687080u, 2u, vec3<f32>(p_darkwood));
    rsl_message_out(ctx, 5u, 31763191u, 2u, vec3<f32>(p_specularcolor));
    var l_PP: vec3<f32> = (rsl_xform_point(rsl_space_to_space(ctx, 0u, 0x355d5568u /* "shader" */), (*ctx).P) * p_txtscale);
    l_PP = (l_PP + (p_wobble * (rsl_noise_v(vec4<f32>(l_PP, 0.0), vec4<f32>(0.0), 3u) - 0.5)));
    var l_r: f32 = (p_ringscale * sqrt((((l_PP).x * (l_PP).x) + ((l_PP).y * (l_PP).y))));
    l_r = (l_r + (0.5 * rsl_noise_f(vec4<f32>(l_r, 0.0, 0.0, 0.0), vec4<f32>(0.0), 1u)));
    var l_ring: f32 = rsl_mod(l_r, 1.0);
    l_ring = (rsl_smoothstep(0.0, 0.8, l_ring) - rsl_smoothstep(0.83, 1.0, l_ring));
    var l_grain: f32 = rsl_noise_f(vec4<f32>((vec3<f32>((l_PP).x, (l_PP).y, ((l_PP).z * 0.05)) * p_grainscale), 0.0), vec4<f32>(0.0), 3u);
    var l_Ct: vec3<f32> = (mix(p_lightwood, p_darkwood, l_ring) * (0.85 + (0.3 * l_grain)));
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    var l_V: vec3<f32> = (-normalize((*ctx).I));
    (*ctx).Oi = (*ctx).Os;
    (*ctx).Ci = ((*ctx).Os * ((l_Ct * ((p_Ka * rsl_ambient(ctx)) + (p_Kd * rsl_diffuse(ctx, l_Nf)))) + ((p_specularcolor * p_Ks) * rsl_specular(ctx, l_Nf, l_V, p_roughness))));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
    rsl_message_out(ctx, 5u, 3757983854u, 2u, vec3<f32>(p_lightwood));
    rsl_message_out(ctx, 5u, 164687080u, 2u, vec3<f32>(p_darkwood));
}
