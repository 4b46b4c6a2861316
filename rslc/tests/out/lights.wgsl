// surface shader 'lights'

fn sh_lights__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_lights(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_lights__p_Kd(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    var l_C: vec3<f32> = vec3<f32>(0.0);
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    let t = (*ctx).P;
    let nl = select(0u, rsl_light_count(ctx), (*ctx).is_active);
    let nlmax = rsl_wg_max(ctx, nl);
    var lm = (*ctx).is_active;
    var k = 0u;
    loop {
        if k >= nlmax { break; }
        var light = RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
        if lm & (k < nl) {
            light = rsl_light_eval(ctx, k, t);
        }
        let Lsurf = -light.L;
        var cm = lm & (light.state == RSL_LIGHT_LIT);
        if cm {
            l_C = select(l_C, (l_C + light.Cl), cm);
        }
        k += 1u;
        (*ctx).iterations += 1u;
    }
    let t_1 = (*ctx).P;
    let t_2 = (RSL_PI / 2.0);
    let nl_1 = select(0u, rsl_light_count(ctx), (*ctx).is_active);
    let nlmax_1 = rsl_wg_max(ctx, nl_1);
    var lm_1 = (*ctx).is_active;
    var k_1 = 0u;
    loop {
        if k_1 >= nlmax_1 { break; }
        var light_1 = RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
        if lm_1 & (k_1 < nl_1) {
            light_1 = rsl_light_eval(ctx, k_1, t_1);
        }
        let Lsurf_1 = -light_1.L;
        var cm_1 = lm_1 & (light_1.state == RSL_LIGHT_LIT) & rsl_in_cone(Lsurf_1, l_Nf, t_2);
        if cm_1 {
            l_C = select(l_C, (l_C + (light_1.Cl * dot(normalize(Lsurf_1), l_Nf))), cm_1);
        }
        k_1 += 1u;
        (*ctx).iterations += 1u;
    }
    let t_3 = (*ctx).P;
    let t_4 = (RSL_PI / 2.0);
    let nl_2 = select(0u, rsl_light_count(ctx), (*ctx).is_active);
    let nlmax_2 = rsl_wg_max(ctx, nl_2);
    var lm_2 = (*ctx).is_active;
    var k_2 = 0u;
    loop {
        if k_2 >= nlmax_2 { break; }
        var light_2 = RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
        if lm_2 & (k_2 < nl_2) {
            light_2 = rsl_light_eval(ctx, k_2, t_3);
        }
        let Lsurf_2 = -light_2.L;
        var cm_2 = lm_2 & (light_2.state == RSL_LIGHT_LIT) & (rsl_light_matches(ctx, k_2, 0xbe73c6e0u /* "specular" */)) & rsl_in_cone(Lsurf_2, l_Nf, t_4);
        if cm_2 {
            l_C = select(l_C, (l_C + light_2.Cl), cm_2);
        }
        k_2 += 1u;
        (*ctx).iterations += 1u;
    }
    let t_5 = (*ctx).P;
    let t_6 = (RSL_PI / 2.0);
    let nl_3 = select(0u, rsl_light_count(ctx), (*ctx).is_active);
    let nlmax_3 = rsl_wg_max(ctx, nl_3);
    var lm_3 = (*ctx).is_active;
    var k_3 = 0u;
    loop {
        if k_3 >= nlmax_3 { break; }
        var light_3 = RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
        if lm_3 & (k_3 < nl_3) {
            light_3 = rsl_light_eval(ctx, k_3, t_5);
        }
        let Lsurf_3 = -light_3.L;
        var cm_3 = lm_3 & (light_3.state == RSL_LIGHT_LIT) & (!rsl_light_matches(ctx, k_3, 0x546e2a3du /* "diffuse" */)) & rsl_in_cone(Lsurf_3, l_Nf, t_6);
        if cm_3 {
            var l_nondiff: f32 = 0.0;
            var lk: array<f32, 16>;
            let found = rsl_lookup(ctx, 4u, k_3, 0x8fd07ec0u /* "__nondiffuse" */, 1u, &lk);
            l_nondiff = select(l_nondiff, lk[0], cm_3 & (found != 0.0));
            l_C = select(l_C, (l_C + ((1.0 - l_nondiff) * light_3.Cl)), cm_3);
        }
        k_3 += 1u;
        (*ctx).iterations += 1u;
    }
    (*ctx).Ci = (l_C * p_Kd);
}

// light shader 'facing'

fn sh_facing__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_facing(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_facing__p_intensity(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = (-(*ctx).N);
    var m = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        (*ctx).Cl = select((*ctx).Cl, vec3<f32>((p_intensity * max(0.0, dot((*ctx).N, vec3<f32>(0.0, 0.0, (-1.0)))))), m);
    }
}

// light shader 'lightloops'

fn sh_lightloops__p_from(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 0u);
}

fn sh_lightloops__p_dir(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 3u);
}

fn sh_lightloops(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_from: vec3<f32> = sh_lightloops__p_from(params);
    var p_dir: vec3<f32> = sh_lightloops__p_dir(params);
    rsl_message_out(ctx, 4u, 2513272949u, 3u, vec3<f32>(p_from));
    rsl_message_out(ctx, 4u, 3915559316u, 3u, vec3<f32>(p_dir));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = (*ctx).Ps - p_from;
    var m = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        (*ctx).Cl = select((*ctx).Cl, vec3<f32>(1.0), m);
    }
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv_1 = (*ctx).Ps - p_from;
    var m_1 = (*ctx).is_active & rsl_in_cone(Lv_1, p_dir, (RSL_PI / 4.0));
    (*ctx).L = select((*ctx).L, Lv_1, m_1);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m_1);
    if m_1 {
        (*ctx).Cl = select((*ctx).Cl, vec3<f32>((1.0 / dot((*ctx).L, (*ctx).L))), m_1);
    }
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv_2 = (-(*ctx).N);
    var m_2 = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv_2, m_2);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m_2);
    if m_2 {
        (*ctx).Cl = select((*ctx).Cl, vec3<f32>(0.5), m_2);
    }
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv_3 = p_dir;
    var m_3 = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv_3, m_3);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m_3);
    if m_3 {
        (*ctx).Cl = select((*ctx).Cl, vec3<f32>(0.25), m_3);
    }
}

// surface shader 'usesloop'

fn sh_usesloop(ctx: ptr<function, ShadingContext>, params: u32) {
    var a_n: vec3<f32> = normalize((*ctx).N);
    var r_lightloop: vec3<f32>;
    var l_C: vec3<f32> = vec3<f32>(0.0);
    let t = (*ctx).P;
    let t_1 = (RSL_PI / 2.0);
    let nl = select(0u, rsl_light_count(ctx), (*ctx).is_active);
    let nlmax = rsl_wg_max(ctx, nl);
    var lm = (*ctx).is_active;
    var k = 0u;
    loop {
        if k >= nlmax { break; }
        var light = RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
        if lm & (k < nl) {
            light = rsl_light_eval(ctx, k, t);
        }
        let Lsurf = -light.L;
        var cm = lm & (light.state == RSL_LIGHT_LIT) & rsl_in_cone(Lsurf, a_n, t_1);
        if cm {
            l_C = select(l_C, (l_C + (light.Cl * dot(a_n, normalize(Lsurf)))), cm);
        }
        k += 1u;
        (*ctx).iterations += 1u;
    }
    r_lightloop = l_C;
    (*ctx).Ci = r_lightloop;
}
