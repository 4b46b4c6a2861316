// surface shader 'textures'

fn sh_textures__p_tex(params: u32) -> u32 {
    return rsl_params[params + 0u];
}

fn sh_textures__p_env(params: u32) -> u32 {
    return rsl_params[params + 1u];
}

fn sh_textures__p_shad(params: u32) -> u32 {
    return rsl_params[params + 2u];
}

fn sh_textures__p_blur(params: u32) -> f32 {
    return rsl_param_f32(params + 3u);
}

fn sh_textures(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_tex: u32 = sh_textures__p_tex(params);
    var p_env: u32 = sh_textures__p_env(params);
    var p_shad: u32 = sh_textures__p_shad(params);
    var p_blur: f32 = sh_textures__p_blur(params);
    rsl_message_out(ctx, 5u, 2869024766u, 4u, vec3<f32>(bitcast<f32>(p_tex), 0.0, 0.0));
    rsl_message_out(ctx, 5u, 2022607796u, 4u, vec3<f32>(bitcast<f32>(p_env), 0.0, 0.0));
    rsl_message_out(ctx, 5u, 2825548523u, 4u, vec3<f32>(bitcast<f32>(p_shad), 0.0, 0.0));
    rsl_message_out(ctx, 5u, 1811665304u, 1u, vec3<f32>(p_blur));
    var opts = rsl_tex_opts();
    var l_c: vec3<f32> = rsl_texture(ctx, p_tex, 0u, rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts).xyz;
    var opts_1 = rsl_tex_opts();
    var l_red: f32 = rsl_texture(ctx, p_tex, u32(max(0.0, 0.0)), rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts_1).x;
    var opts_2 = rsl_tex_opts();
    opts_2.blur = vec2<f32>(p_blur);
    opts_2.width = vec2<f32>(2.0);
    var l_g: f32 = rsl_texture(ctx, p_tex, u32(max(1.0, 0.0)), rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts_2).x;
    var opts_3 = rsl_tex_opts();
    l_c = (l_c + rsl_texture(ctx, p_tex, 0u, RslQuad(vec4<f32>((*ctx).s, ((*ctx).s + 0.1), (*ctx).s, ((*ctx).s + 0.1)), vec4<f32>((*ctx).t, (*ctx).t, ((*ctx).t + 0.1), ((*ctx).t + 0.1))), opts_3).xyz);
    var opts_4 = rsl_tex_opts();
    l_c = (l_c + rsl_environment(ctx, p_env, 0u, rsl_dir_quad(ctx, reflect((*ctx).I, (*ctx).N)), opts_4).xyz);
    var opts_5 = rsl_tex_opts();
    opts_5.samples = 16.0;
    opts_5.bias = 0.01;
    l_c = (l_c * (1.0 - rsl_shadow(ctx, p_shad, u32(max(0.0, 0.0)), rsl_dir_quad(ctx, (*ctx).P), opts_5)));
    var l_msg: u32 = 0x8b0192fau;
    (*ctx).Ci = l_c;
}

// displacement shader 'gouged'

fn sh_gouged__p_Km(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_gouged__p_map(params: u32) -> u32 {
    return rsl_params[params + 1u];
}

fn sh_gouged(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Km: f32 = sh_gouged__p_Km(params);
    var p_map: u32 = sh_gouged__p_map(params);
    rsl_message_out(ctx, 6u, 1139727781u, 1u, vec3<f32>(p_Km));
    rsl_message_out(ctx, 6u, 3751997361u, 4u, vec3<f32>(bitcast<f32>(p_map), 0.0, 0.0));
    var opts = rsl_tex_opts();
    (*ctx).P = ((*ctx).P + (((-p_Km) * rsl_texture(ctx, p_map, 0u, rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts).x) * normalize((*ctx).N)));
    (*ctx).N = (rsl_calculatenormal(ctx, (*ctx).P) * ((1.0 + 0.0) + 0.0));
}

// displacement shader 'castmap'

fn sh_castmap__p_map(params: u32) -> u32 {
    return rsl_params[params + 0u];
}

fn sh_castmap(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_map: u32 = sh_castmap__p_map(params);
    rsl_message_out(ctx, 6u, 3751997361u, 4u, vec3<f32>(bitcast<f32>(p_map), 0.0, 0.0));
    var opts = rsl_tex_opts();
    (*ctx).P = ((*ctx).P + (rsl_texture(ctx, p_map, 0u, rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts).xyz * 0.1));
}
