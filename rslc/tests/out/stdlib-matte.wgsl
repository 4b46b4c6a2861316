// surface shader 'matte'

fn sh_matte__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_matte__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_matte(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Ka: f32 = sh_matte__p_Ka(params);
    var p_Kd: f32 = sh_matte__p_Kd(params);
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    (*ctx).Oi = (*ctx).Os;
    (*ctx).Ci = (((*ctx).Os * (*ctx).Cs) * ((p_Ka * rsl_ambient(ctx)) + (p_Kd * rsl_diffuse(ctx, l_Nf))));
}
