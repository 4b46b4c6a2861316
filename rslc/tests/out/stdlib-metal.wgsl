// surface shader 'metal'

fn sh_metal__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_metal__p_Ks(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_metal__p_roughness(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_metal(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Ka: f32 = sh_metal__p_Ka(params);
    var p_Ks: f32 = sh_metal__p_Ks(params);
    var p_roughness: f32 = sh_metal__p_roughness(params);
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    rsl_message_out(ctx, 5u, 1441724923u, 1u, vec3<f32>(p_Ks));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    var l_V: vec3<f32> = (-normalize((*ctx).I));
    (*ctx).Oi = (*ctx).Os;
    (*ctx).Ci = (((*ctx).Os * (*ctx).Cs) * ((p_Ka * rsl_ambient(ctx)) + (p_Ks * rsl_specular(ctx, l_Nf, l_V, p_roughness))));
    rsl_message_out(ctx, 5u, 3139841781u, 1u, vec3<f32>(p_roughness));
}
