// surface shader 'arrays'

fn sh_arrays__p_weights(params: u32, i: u32) -> f32 {
    return rsl_param_f32(params + 0u + i * 1u);
}

fn sh_arrays__p_coverage(params: u32) -> f32 {
    return rsl_param_f32(params + 3u);
}

fn sh_arrays(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_weights: array<f32, 3> = array<f32, 3>(sh_arrays__p_weights(params, 0u), sh_arrays__p_weights(params, 1u), sh_arrays__p_weights(params, 2u));
    var p_coverage: f32 = sh_arrays__p_coverage(params);
    rsl_message_out(ctx, 5u, 4159813147u, 1u, vec3<f32>(p_coverage));
    var l_i: f32;
    var l_ramp: array<vec3<f32>, 4> = array<vec3<f32>, 4>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(1.0));
    var l_acc: array<f32, 2>;
    let t = min(u32(max(0.0, 0.0)), 2u);
    let t_1 = min(u32(max(1.0, 0.0)), 2u);
    let t_2 = min(u32(max(0.0, 0.0)), 1u);
    l_acc[t_2] = (p_weights[t] + p_weights[t_1]);
    let t_3 = min(u32(max(0.0, 0.0)), 1u);
    let t_4 = min(u32(max(2.0, 0.0)), 2u);
    let t_5 = min(u32(max(1.0, 0.0)), 1u);
    l_acc[t_5] = (l_acc[t_3] * p_weights[t_4]);
    l_i = 0.0;
    var lm = (*ctx).is_active;
    loop {
        lm = lm & (l_i < 4.0);
        if rsl_loop_over(ctx) {
            if lm { rsl_loop_cut(ctx, 0u); }
            lm = false;
        }
        if !lm { break; }
        var cm = lm;
        let t_6 = min(u32(max(l_i, 0.0)), 3u);
        let t_7 = min(u32(max(1.0, 0.0)), 1u);
        (*ctx).Ci = select((*ctx).Ci, ((*ctx).Ci + (l_ramp[t_6] * l_acc[t_7])), cm);
        l_i = select(l_i, (l_i + 1.0), lm);
        (*ctx).iterations += 1u;
    }
    let t_8 = min(u32(max(0.0, 0.0)), 1u);
    p_coverage = l_acc[t_8];
    rsl_message_out(ctx, 5u, 4159813147u, 1u, vec3<f32>(p_coverage));
    if (*ctx).aov_name == 4159813147u { (*ctx).aov = vec3<f32>(p_coverage); }
}
