// volume shader 'depthcue'

fn sh_depthcue__p_mindistance(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_depthcue__p_maxdistance(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_depthcue__p_background(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 2u);
}

fn sh_depthcue(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_mindistance: f32 = sh_depthcue__p_mindistance(params);
    var p_maxdistance: f32 = sh_depthcue__p_maxdistance(params);
    var p_background: vec3<f32> = sh_depthcue__p_background(params);
    rsl_message_out(ctx, 7u, 3090534224u, 1u, vec3<f32>(p_mindistance));
    rsl_message_out(ctx, 7u, 3868286198u, 1u, vec3<f32>(p_maxdistance));
    rsl_message_out(ctx, 7u, 1269553309u, 2u, vec3<f32>(p_background));
    var l_d: f32 = clamp(((rsl_depth(ctx, (*ctx).P) - p_mindistance) / (p_maxdistance - p_mindistance)), 0.0, 1.0);
    (*ctx).Ci = mix((*ctx).Ci, p_background, l_d);
    (*ctx).Oi = mix((*ctx).Oi, vec3<f32>(1.0, 1.0, 1.0), l_d);
    rsl_message_out(ctx, 7u, 1269553309u, 2u, vec3<f32>(p_background));
}
