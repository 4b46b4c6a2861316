// surface shader 'texturedplastic'

fn sh_texturedplastic__p_Ks(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_texturedplastic__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_texturedplastic__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_texturedplastic__p_roughness(params: u32) -> f32 {
    return rsl_param_f32(params + 3u);
}

fn sh_texturedplastic__p_specularcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 4u);
}

fn sh_texturedplastic__p_texturename(params: u32) -> u32 {
    return rsl_params[params + 7u];
}

fn sh_texturedplastic__p_sscale(params: u32) -> f32 {
    return rsl_param_f32(params + 8u);
}

fn sh_texturedplastic__p_tscale(params: u32) -> f32 {
    return rsl_param_f32(params + 9u);
}

fn sh_texturedplastic__p_soffset(params: u32) -> f32 {
    return rsl_param_f32(params + 10u);
}

fn sh_texturedplastic__p_toffset(params: u32) -> f32 {
    return rsl_param_f32(params + 11u);
}

fn sh_texturedplastic__p_blur(params: u32) -> f32 {
    return rsl_param_f32(params + 12u);
}

fn sh_texturedplastic(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Ks: f32 = sh_texturedplastic__p_Ks(params);
    var p_Kd: f32 = sh_texturedplastic__p_Kd(params);
    var p_Ka: f32 = sh_texturedplastic__p_Ka(params);
    var p_roughness: f32 = sh_texturedplastic__p_roughness(params);
    var p_specularcolor: vec3<f32> = sh_texturedplastic__p_specularcolor(params);
    var p_texturename: u32 = sh_texturedplastic__p_texturename(params);
    var p_sscale: f32 = sh_texturedplastic__p_sscale(params);
    var p_tscale: f32 = sh_texturedplastic__p_tscale(params);
    var p_soffset: f32 = sh_texturedplastic__p_soffset(params);
    var p_toffset: f32 = sh_texturedplastic__p_toffset(params);
    var p_blur: f32 = sh_texturedplastic__p_blur(params);
    rsl_message_out(ctx, 5u, 1441724923u, 1u, vec3<f32>(p_Ks));
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
    rsl_message_out(ctx, 5u, 31763191u, 2u, vec3<f32>(p_specularcolor));
    rsl_message_out(ctx, 5u, 3004290287u, 4u, vec3<f32>(bitcast<f32>(p_texturename), 0.0, 0.0));
    rsl_message_out(ctx, 5u, 280052408u, 1u, vec3<f32>(p_sscale));
    rsl_message_out(ctx, 5u, 1150254331u, 1u, vec3<f32>(p_tscale));
    rsl_message_out(ctx, 5u, 3982205573u, 1u, vec3<f32>(p_soffset));
    rsl_message_out(ctx, 5u, 1339409104u, 1u, vec3<f32>(p_toffset));
    rsl_message_out(ctx, 5u, 1811665304u, 1u, vec3<f32>(p_blur));
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    var l_V: vec3<f32> = (-normalize((*ctx).I));
    var l_Ct: vec3<f32> = (*ctx).Cs;
    let t = (p_texturename != 0x811c9dc5u /* "" */);
    var m = (*ctx).is_active & t;
    if rsl_wg_any(ctx, m) {
        var l_ss_1: f32 = (((*ctx).s * p_sscale) + p_soffset);
        var l_tt_1: f32 = (((*ctx).t * p_tscale) + p_toffset);
        var opts_1 = rsl_tex_opts();
        opts_1.blur = vec2<f32>(p_blur);
        l_Ct = select(l_Ct, (l_Ct * rsl_texture(ctx, p_texturename, 0u, rsl_st_quad(ctx, l_ss_1, l_tt_1), opts_1).xyz), m);
    }
    (*ctx).Oi = (*ctx).Os;
    (*ctx).Ci = ((*ctx).Os * ((l_Ct * ((p_Ka * rsl_ambient(ctx)) + (p_Kd * rsl_diffuse(ctx, l_Nf)))) + ((p_specularcolor * p_Ks) * rsl_specular(ctx, l_Nf, l_V, p_roughness))));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
}
