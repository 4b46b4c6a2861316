// light shader 'pointlight'

fn sh_pointlight__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_pointlight__p_lightcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_pointlight__p_from(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 4u);
}

fn sh_pointlight(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_pointlight__p_intensity(params);
    var p_lightcolor: vec3<f32> = sh_pointlight__p_lightcolor(params);
    var p_from: vec3<f32> = sh_pointlight__p_from(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    rsl_message_out(ctx, 4u, 1953294142u, 2u, vec3<f32>(p_lightcolor));
    rsl_message_out(ctx, 4u, 2513272949u, 3u, vec3<f32>(p_from));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = (*ctx).Ps - p_from;
    var m = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        (*ctx).Cl = select((*ctx).Cl, ((p_intensity * p_lightcolor) / dot((*ctx).L, (*ctx).L)), m);
    }
}
