// light shader 'spotlight'

fn sh_spotlight__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_spotlight__p_lightcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_spotlight__p_from(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 4u);
}

fn sh_spotlight__p_to(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 7u);
}

fn sh_spotlight__p_coneangle(params: u32) -> f32 {
    return rsl_param_f32(params + 10u);
}

fn sh_spotlight__p_conedeltaangle(params: u32) -> f32 {
    return rsl_param_f32(params + 11u);
}

fn sh_spotlight__p_beamdistribution(params: u32) -> f32 {
    return rsl_param_f32(params + 12u);
}

fn sh_spotlight(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_spotlight__p_intensity(params);
    var p_lightcolor: vec3<f32> = sh_spotlight__p_lightcolor(params);
    var p_from: vec3<f32> = sh_spotlight__p_from(params);
    var p_to: vec3<f32> = sh_spotlight__p_to(params);
    var p_coneangle: f32 = sh_spotlight__p_coneangle(params);
    var p_conedeltaangle: f32 = sh_spotlight__p_conedeltaangle(params);
    var p_beamdistribution: f32 = sh_spotlight__p_beamdistribution(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    rsl_message_out(ctx, 4u, 1953294142u, 2u, vec3<f32>(p_lightcolor));
    rsl_message_out(ctx, 4u, 2513272949u, 3u, vec3<f32>(p_from));
    rsl_message_out(ctx, 4u, 1111836708u, 3u, vec3<f32>(p_to));
    rsl_message_out(ctx, 4u, 2750430025u, 1u, vec3<f32>(p_coneangle));
    rsl_message_out(ctx, 4u, 568332967u, 1u, vec3<f32>(p_conedeltaangle));
    rsl_message_out(ctx, 4u, 2126004416u, 1u, vec3<f32>(p_beamdistribution));
    var l_atten: f32;
    var l_cosangle: f32;
    var l_A: vec3<f32> = ((p_to - p_from) / length((p_to - p_from)));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = (*ctx).Ps - p_from;
    var m = (*ctx).is_active & rsl_in_cone(Lv, l_A, p_coneangle);
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        l_cosangle = select(l_cosangle, (dot((*ctx).L, l_A) / length((*ctx).L)), m);
        l_atten = select(l_atten, (pow(l_cosangle, p_beamdistribution) / dot((*ctx).L, (*ctx).L)), m);
        l_atten = select(l_atten, (l_atten * rsl_smoothstep(cos(p_coneangle), cos((p_coneangle - p_conedeltaangle)), l_cosangle)), m);
        (*ctx).Cl = select((*ctx).Cl, ((l_atten * p_intensity) * p_lightcolor), m);
    }
    rsl_message_out(ctx, 4u, 2750430025u, 1u, vec3<f32>(p_coneangle));
    rsl_message_out(ctx, 4u, 2126004416u, 1u, vec3<f32>(p_beamdistribution));
}
