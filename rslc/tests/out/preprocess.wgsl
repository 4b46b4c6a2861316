// surface shader 'preprocess'

fn sh_preprocess__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_preprocess__p_Ks(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_preprocess(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_preprocess__p_Kd(params);
    var p_Ks: f32 = sh_preprocess__p_Ks(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 1441724923u, 1u, vec3<f32>(p_Ks));
    var l_myvar: f32 = ((p_Kd * p_Kd) + 1.0);
    var l_label: u32 = 0xae907263u /* "Kd + Ks" */;
    var a_c: vec3<f32> = (*ctx).Cs;
    var r_luminance: f32;
    r_luminance = (((rsl_comp(a_c, 0.0) * 0.3) + (rsl_comp(a_c, 1.0) * 0.59)) + (rsl_comp(a_c, 2.0) * 0.11));
    (*ctx).Ci = ((((*ctx).Cs * (1.0 - l_myvar)) + (vec3<f32>(1.0, 1.0, 1.0) * l_myvar)) * r_luminance);
    var l_SQR: f32 = 1.0;
    (*ctx).Oi = ((*ctx).Os * l_SQR);
}
