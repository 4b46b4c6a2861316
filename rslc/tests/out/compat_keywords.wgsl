// surface shader 'keywords'

fn sh_keywords__p_surface(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_keywords__p_displacement(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_keywords(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_surface: f32 = sh_keywords__p_surface(params);
    var p_displacement: vec3<f32> = sh_keywords__p_displacement(params);
    rsl_message_out(ctx, 5u, 425316092u, 1u, vec3<f32>(p_surface));
    rsl_message_out(ctx, 5u, 2229323734u, 2u, vec3<f32>(p_displacement));
    var a_x: f32 = p_surface;
    var r_light: f32;
    r_light = (2.0 * a_x);
    var l_volume: f32 = r_light;
    var l_imager: f32 = (l_volume + 1.0);
    (*ctx).Ci = (p_displacement * l_imager);
    rsl_message_out(ctx, 5u, 425316092u, 1u, vec3<f32>(p_surface));
}

// surface shader 'showsnormal'

fn sh_showsnormal(ctx: ptr<function, ShadingContext>, params: u32) {
    (*ctx).Ci = ((normalize((*ctx).N) * 0.5) + 0.5);
    var l_p: vec3<f32> = (*ctx).Cs;
    (*ctx).Oi = l_p;
}

// surface shader 'gathername'

fn sh_gathername(ctx: ptr<function, ShadingContext>, params: u32) {
    var a_x: f32 = 1.0;
    var r_gather: f32;
    r_gather = (3.0 * a_x);
    var a_x_1: f32 = 2.0;
    var r_gather_1: f32;
    r_gather_1 = (3.0 * a_x_1);
    var l_g: f32 = r_gather_1;
    (*ctx).Ci = vec3<f32>(l_g);
}
