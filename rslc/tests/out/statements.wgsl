// surface shader 'statements'

fn sh_statements__p_n(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_statements(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_n: f32 = sh_statements__p_n(params);
    rsl_message_out(ctx, 5u, 3943445553u, 1u, vec3<f32>(p_n));
    var l_i: f32;
    var l_j: f32;
    var l_sum: f32 = 0.0;
    l_i = 0.0;
    var lm = (*ctx).is_active;
    loop {
        lm = lm & (l_i < p_n);
        if rsl_loop_over(ctx) {
            if lm { rsl_loop_cut(ctx, 0u); }
            lm = false;
        }
        if !lm { break; }
        var cm = lm;
        l_j = select(l_j, 0.0, cm);
        var lm_1 = cm;
        loop {
            lm_1 = lm_1 & (l_j < p_n);
            if rsl_loop_over(ctx) {
                if lm_1 { rsl_loop_cut(ctx, 1u); }
                lm_1 = false;
            }
            if !lm_1 { break; }
            var cm_1 = lm_1;
            let t = (l_j > l_i);
            if t {
                let b = cm_1;
                cm = cm & !b;
                lm_1 = lm_1 & !b;
                cm_1 = cm_1 & !b;
            } else {
                let t_1 = (l_j == l_i);
                if t_1 {
                    let b_1 = cm_1;
                    lm_1 = lm_1 & !b_1;
                    cm_1 = cm_1 & !b_1;
                } else {
                    l_sum = select(l_sum, (l_sum + (l_i * l_j)), cm_1);
                }
            }
            let t_2 = (l_sum > 100.0);
            if t_2 {
                let b_2 = cm_1;
                lm = lm & !b_2;
                cm = cm & !b_2;
                lm_1 = lm_1 & !b_2;
                cm_1 = cm_1 & !b_2;
            }
            l_j = select(l_j, (l_j + 1.0), lm_1);
            (*ctx).iterations += 1u;
        }
        l_i = select(l_i, (l_i + 1.0), lm);
        (*ctx).iterations += 1u;
    }
    var lm_2 = (*ctx).is_active;
    loop {
        lm_2 = lm_2 & (l_sum > 1.0);
        if rsl_loop_over(ctx) {
            if lm_2 { rsl_loop_cut(ctx, 2u); }
            lm_2 = false;
        }
        if !lm_2 { break; }
        var cm_2 = lm_2;
        l_sum = select(l_sum, (l_sum / 2.0), cm_2);
        (*ctx).iterations += 1u;
    }
    var lm_3 = (*ctx).is_active;
    loop {
        if rsl_loop_over(ctx) {
            if lm_3 { rsl_loop_cut(ctx, 3u); }
            lm_3 = false;
        }
        if !lm_3 { break; }
        var cm_3 = lm_3;
        let b_3 = cm_3;
        lm_3 = lm_3 & !b_3;
        cm_3 = cm_3 & !b_3;
        (*ctx).iterations += 1u;
    }
    var l_inner: f32 = l_sum;
    (*ctx).Ci = vec3<f32>(l_inner);
    let t_3 = (l_sum < 0.0);
    if t_3 {
    }
    (*ctx).Oi = vec3<f32>(1.0);
}

// surface shader 'gridcolour'

fn sh_gridcolour(ctx: ptr<function, ShadingContext>, params: u32) {
    var l_c: vec3<f32> = vec3<f32>(rsl_random_grid_f(ctx), rsl_random_grid_f(ctx), rsl_random_grid_f(ctx));
    var l_k: f32;
    l_k = rsl_random_grid_f(ctx);
    (*ctx).Ci = ((l_c * l_k) * rsl_random_v(ctx));
}
