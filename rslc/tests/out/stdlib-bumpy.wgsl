// displacement shader 'bumpy'

fn sh_bumpy__p_Km(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_bumpy__p_texturename(params: u32) -> u32 {
    return rsl_params[params + 1u];
}

fn sh_bumpy(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Km: f32 = sh_bumpy__p_Km(params);
    var p_texturename: u32 = sh_bumpy__p_texturename(params);
    rsl_message_out(ctx, 6u, 1139727781u, 1u, vec3<f32>(p_Km));
    rsl_message_out(ctx, 6u, 3004290287u, 4u, vec3<f32>(bitcast<f32>(p_texturename), 0.0, 0.0));
    var opts = rsl_tex_opts();
    var l_amp: f32 = (p_Km * rsl_texture(ctx, p_texturename, 0u, rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts).x);
    (*ctx).P = ((*ctx).P + (l_amp * normalize((*ctx).N)));
    (*ctx).N = rsl_calculatenormal(ctx, (*ctx).P);
}
