// light shader 'ambientlight'

fn sh_ambientlight__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_ambientlight__p_lightcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_ambientlight(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_ambientlight__p_intensity(params);
    var p_lightcolor: vec3<f32> = sh_ambientlight__p_lightcolor(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    rsl_message_out(ctx, 4u, 1953294142u, 2u, vec3<f32>(p_lightcolor));
    (*ctx).Cl = (p_intensity * p_lightcolor);
    (*ctx).L = vec3<f32>(0.0);
}
