// surface shader 'defaultsurface'

fn sh_defaultsurface__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_defaultsurface__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_defaultsurface(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_defaultsurface__p_Kd(params);
    var p_Ka: f32 = sh_defaultsurface__p_Ka(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    var l_d: f32 = dot(normalize((*ctx).I), normalize((*ctx).N));
    (*ctx).Ci = (((*ctx).Os * (*ctx).Cs) * (p_Ka + ((p_Kd * l_d) * l_d)));
    (*ctx).Oi = (*ctx).Os;
}
