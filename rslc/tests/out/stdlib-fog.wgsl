// volume shader 'fog'

fn sh_fog__p_distance(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_fog__p_background(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_fog(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_distance: f32 = sh_fog__p_distance(params);
    var p_background: vec3<f32> = sh_fog__p_background(params);
    rsl_message_out(ctx, 7u, 783488098u, 1u, vec3<f32>(p_distance));
    rsl_message_out(ctx, 7u, 1269553309u, 2u, vec3<f32>(p_background));
    var l_d: f32 = (1.0 - exp(((-length((*ctx).I)) / p_distance)));
    (*ctx).Ci = mix((*ctx).Ci, p_background, l_d);
    (*ctx).Oi = mix((*ctx).Oi, vec3<f32>(1.0, 1.0, 1.0), l_d);
    rsl_message_out(ctx, 7u, 1269553309u, 2u, vec3<f32>(p_background));
}
