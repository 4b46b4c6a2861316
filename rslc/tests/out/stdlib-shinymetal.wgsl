// surface shader 'shinymetal'

fn sh_shinymetal__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_shinymetal__p_Ks(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_shinymetal__p_Kr(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_shinymetal__p_roughness(params: u32) -> f32 {
    return rsl_param_f32(params + 3u);
}

fn sh_shinymetal__p_texturename(params: u32) -> u32 {
    return rsl_params[params + 4u];
}

fn sh_shinymetal(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Ka: f32 = sh_shinymetal__p_Ka(params);
    var p_Ks: f32 = sh_shinymetal__p_Ks(params);
    var p_Kr: f32 = sh_shinymetal__p_Kr(params);
    var p_roughness: f32 = sh_shinymetal__p_roughness(params);
    var p_texturename: u32 = sh_shinymetal__p_texturename(params);
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    rsl_message_out(ctx, 5u, 1441724923u, 1u, vec3<f32>(p_Ks));
    rsl_message_out(ctx, 5u, 1424947304u, 1u, vec3<f32>(p_Kr));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
    rsl_message_out(ctx, 5u, 3004290287u, 4u, vec3<f32>(bitcast<f32>(p_texturename), 0.0, 0.0));
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    var l_V: vec3<f32> = (-normalize((*ctx).I));
    var l_D: vec3<f32> = reflect((*ctx).I, l_Nf);
    l_D = rsl_xform_vector(rsl_space_to_space(ctx, 0u, 0x37a3e893u /* "world" */), l_D);
    (*ctx).Oi = (*ctx).Os;
    let t = (p_texturename != 0x811c9dc5u /* "" */);
    var m = (*ctx).is_active & t;
    if rsl_wg_any(ctx, m) {
        var opts_1 = rsl_tex_opts();
        (*ctx).Ci = select((*ctx).Ci, (((*ctx).Os * (*ctx).Cs) * (((p_Ka * rsl_ambient(ctx)) + (p_Ks * rsl_specular(ctx, l_Nf, l_V, p_roughness))) + (p_Kr * rsl_environment(ctx, p_texturename, 0u, rsl_dir_quad(ctx, l_D), opts_1).xyz))), m);
    }
    var m_1 = (*ctx).is_active & !t;
    if m_1 {
        (*ctx).Ci = select((*ctx).Ci, (((*ctx).Os * (*ctx).Cs) * ((p_Ka * rsl_ambient(ctx)) + (p_Ks * rsl_specular(ctx, l_Nf, l_V, p_roughness)))), m_1);
    }
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
}
