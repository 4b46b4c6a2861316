// surface shader 'functions'

fn sh_functions__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_functions(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_functions__p_Kd(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    var l_scale: f32 = 2.0;
    var l_r: f32;
    var l_g: f32;
    var l_b: f32;
    var a_c: vec3<f32> = (*ctx).Cs;
    l_r = rsl_comp(a_c, 0.0);
    l_g = rsl_comp(a_c, 1.0);
    l_b = rsl_comp(a_c, 2.0);
    var a_x: f32 = l_r;
    var r_sq: f32;
    r_sq = (a_x * a_x);
    var a_x_1: f32 = l_g;
    var r_twice: f32;
    r_twice = (a_x_1 * l_scale);
    (*ctx).Ci = (vec3<f32>(r_sq, r_twice, l_b) * p_Kd);
}
