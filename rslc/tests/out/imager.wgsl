// imager shader 'vignette'

fn sh_vignette__p_strength(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_vignette__p_width(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_vignette__p_height(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_vignette__p_bg(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 3u);
}

fn sh_vignette(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_strength: f32 = sh_vignette__p_strength(params);
    var p_width: f32 = sh_vignette__p_width(params);
    var p_height: f32 = sh_vignette__p_height(params);
    var p_bg: vec3<f32> = sh_vignette__p_bg(params);
    var l_dx: f32 = ((((*ctx).P).x / p_width) - 0.5);
    var l_dy: f32 = ((((*ctx).P).y / p_height) - 0.5);
    var l_fade: f32 = (1.0 - (p_strength * ((l_dx * l_dx) + (l_dy * l_dy))));
    (*ctx).Ci = (((*ctx).Ci * l_fade) + ((1.0 - (*ctx).alpha) * p_bg));
    var l_edge: f32 = abs(rsl_Du_f(ctx, l_fade));
    (*ctx).Ci = ((*ctx).Ci + l_edge);
    (*ctx).Oi = vec3<f32>(1.0);
    (*ctx).alpha = 1.0;
}
