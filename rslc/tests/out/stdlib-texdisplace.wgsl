// displacement shader 'texdisplace'

fn sh_texdisplace__p_Km(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_texdisplace__p_texturename(params: u32) -> u32 {
    return rsl_params[params + 1u];
}

fn sh_texdisplace__p_sscale(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_texdisplace__p_tscale(params: u32) -> f32 {
    return rsl_param_f32(params + 3u);
}

fn sh_texdisplace__p_offset(params: u32) -> f32 {
    return rsl_param_f32(params + 4u);
}

fn sh_texdisplace(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Km: f32 = sh_texdisplace__p_Km(params);
    var p_texturename: u32 = sh_texdisplace__p_texturename(params);
    var p_sscale: f32 = sh_texdisplace__p_sscale(params);
    var p_tscale: f32 = sh_texdisplace__p_tscale(params);
    var p_offset: f32 = sh_texdisplace__p_offset(params);
    rsl_message_out(ctx, 6u, 1139727781u, 1u, vec3<f32>(p_Km));
    rsl_message_out(ctx, 6u, 3004290287u, 4u, vec3<f32>(bitcast<f32>(p_texturename), 0.0, 0.0));
    rsl_message_out(ctx, 6u, 280052408u, 1u, vec3<f32>(p_sscale));
    rsl_message_out(ctx, 6u, 1150254331u, 1u, vec3<f32>(p_tscale));
    rsl_message_out(ctx, 6u, 348705738u, 1u, vec3<f32>(p_offset));
    let t = (p_texturename != 0x811c9dc5u /* "" */);
    var m = (*ctx).is_active & t;
    if rsl_wg_any(ctx, m) {
        var opts_1 = rsl_tex_opts();
        var l_amp_1: f32 = (p_Km * (rsl_texture(ctx, p_texturename, 0u, rsl_st_quad(ctx, ((*ctx).s * p_sscale), ((*ctx).t * p_tscale)), opts_1).x - p_offset));
        (*ctx).P = select((*ctx).P, ((*ctx).P + (l_amp_1 * normalize((*ctx).N))), m);
        (*ctx).N = select((*ctx).N, rsl_calculatenormal(ctx, (*ctx).P), m);
    }
}
