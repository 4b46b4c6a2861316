// surface shader 'backend'

fn sh_backend__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_backend__p_freq(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_backend__p_mapname(params: u32) -> u32 {
    return rsl_params[params + 2u];
}

fn sh_backend__p_tint(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 3u);
}

fn sh_backend__p_basis(params: u32) -> mat4x4<f32> {
    return rsl_param_mat4(params + 6u);
}

fn sh_backend__p_weights(params: u32, i: u32) -> f32 {
    return rsl_param_f32(params + 22u + i * 1u);
}

fn sh_backend__p_mark(params: u32) -> f32 {
    return rsl_param_f32(params + 24u);
}

fn sh_backend__p___category(params: u32) -> u32 {
    return rsl_params[params + 25u];
}

fn sh_backend(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_backend__p_Kd(params);
    var p_freq: f32 = sh_backend__p_freq(params);
    var p_mapname: u32 = sh_backend__p_mapname(params);
    var p_tint: vec3<f32> = sh_backend__p_tint(params);
    var p_basis: mat4x4<f32> = sh_backend__p_basis(params);
    var p_weights: array<f32, 2> = array<f32, 2>(sh_backend__p_weights(params, 0u), sh_backend__p_weights(params, 1u));
    var p_mark: f32 = sh_backend__p_mark(params);
    var p___category: u32 = sh_backend__p___category(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 2377374711u, 1u, vec3<f32>(p_freq));
    rsl_message_out(ctx, 5u, 381973866u, 4u, vec3<f32>(bitcast<f32>(p_mapname), 0.0, 0.0));
    rsl_message_out(ctx, 5u, 1547034252u, 2u, vec3<f32>(p_tint));
    rsl_message_out(ctx, 5u, 3346719904u, 1u, vec3<f32>(p_mark));
    rsl_message_out(ctx, 5u, 4231450695u, 4u, vec3<f32>(bitcast<f32>(p___category), 0.0, 0.0));
    var l_label: u32 = 0xa91d33cbu /* "woodgrain" */;
    var l_fmt: u32 = 0xe281fcf3u /* "woodgrain-3" */;
    var l_hit: f32 = 1.0;
    var l_Pw: vec3<f32> = rsl_xform_point(rsl_space_to_space(ctx, 0u, 0x37a3e893u /* "world" */), (*ctx).P);
    var l_Po: vec3<f32> = rsl_xform_point(rsl_space_to_space(ctx, 0xb8c60cbau /* "object" */, 0x37a3e893u /* "world" */), (*ctx).P);
    var l_Vw: vec3<f32> = rsl_xform_vector(rsl_space_to_space(ctx, 0u, 0x355d5568u /* "shader" */), (*ctx).I);
    var l_Nw: vec3<f32> = rsl_xform_normal(rsl_space_to_space(ctx, 0u, 0x37a3e893u /* "world" */), (*ctx).N);
    var l_Pm: vec3<f32> = rsl_xform_point(p_basis, (*ctx).P);
    var l_n1: f32 = rsl_noise_f(vec4<f32>(((*ctx).s * p_freq), 0.0, 0.0, 0.0), vec4<f32>(0.0), 1u);
    var l_n2: f32 = rsl_noise_f(vec4<f32>((*ctx).s, (*ctx).t, 0.0, 0.0), vec4<f32>(0.0), 2u);
    var l_n3: vec3<f32> = rsl_noise_v(vec4<f32>(l_Pw, 0.0), vec4<f32>(0.0), 3u);
    var l_n4: vec3<f32> = rsl_noise_v(vec4<f32>(l_Pw, (*ctx).time), vec4<f32>(0.0), 4u);
    var l_pn: f32 = rsl_noise_f(vec4<f32>(l_Pw, 0.0), vec4<f32>(vec3<f32>(4.0, 4.0, 4.0), 0.0), 3u);
    var l_cn: vec3<f32> = rsl_cellnoise_v(vec4<f32>(l_Po, 0.0));
    var l_r: f32 = rsl_random_f(ctx);
    var knots = array<vec3<f32>, 5>(vec3<f32>(0.0), vec3<f32>(1.0), vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0), vec3<f32>(1.0));
    let sp = rsl_spline_at(2u, (*ctx).t, 5u);
    let w = rsl_spline_weights(2u, sp.t);
    var l_sp: vec3<f32> = (w.x * knots[min(sp.first + 0u, 4u)] + w.y * knots[min(sp.first + 1u, 4u)] + w.z * knots[min(sp.first + 2u, 4u)] + w.w * knots[min(sp.first + 3u, 4u)]);
    var knots_1 = array<f32, 5>(0.0, 0.25, 0.5, 1.0, 1.0);
    let sp_1 = rsl_spline_at(0u, (*ctx).s, 5u);
    let w_1 = rsl_spline_weights(0u, sp_1.t);
    var l_sf: f32 = (w_1.x * knots_1[min(sp_1.first + 0u, 4u)] + w_1.y * knots_1[min(sp_1.first + 1u, 4u)] + w_1.z * knots_1[min(sp_1.first + 2u, 4u)] + w_1.w * knots_1[min(sp_1.first + 3u, 4u)]);
    var knots_2 = array<vec3<f32>, 4>(l_Pw, l_Po, l_Pm, l_Pw);
    let sp_2 = rsl_spline_at(3u, (*ctx).s, 4u);
    let w_2 = rsl_spline_weights(3u, sp_2.t);
    var l_pp: vec3<f32> = (w_2.x * knots_2[min(sp_2.first + 0u, 3u)] + w_2.y * knots_2[min(sp_2.first + 1u, 3u)] + w_2.z * knots_2[min(sp_2.first + 2u, 3u)] + w_2.w * knots_2[min(sp_2.first + 3u, 3u)]);
    var l_hsv: vec3<f32> = rsl_ctransform(0u, 1u, (*ctx).Cs);
    var l_back: vec3<f32> = rsl_ctransform(2u, 0u, l_hsv);
    var l_dsdu: f32 = rsl_Du_f(ctx, (*ctx).s);
    var l_dpdv: vec3<f32> = rsl_Dv_v(ctx, (*ctx).P);
    var l_dd: f32 = rsl_Deriv_f(ctx, ((*ctx).s * (*ctx).s), (*ctx).s);
    var l_cn2: vec3<f32> = rsl_calculatenormal(ctx, (*ctx).P);
    var l_a: f32 = rsl_area(ctx, (*ctx).P);
    var l_fw: f32 = rsl_filterwidth(ctx, (*ctx).s);
    var l_st: f32 = (rsl_filterstep(ctx, 0.5, (*ctx).s, 1.0) + rsl_filterstep2(0.5, (*ctx).s, ((*ctx).s + 0.1)));
    var l_kr: f32;
    var l_kt: f32;
    var l_R: vec3<f32>;
    var l_T: vec3<f32>;
    let fr = rsl_fresnel(normalize((*ctx).I), normalize((*ctx).N), (1.0 / 1.5));
    l_kr = fr.kr;
    l_kt = fr.kt;
    l_R = fr.r;
    l_T = fr.t;
    var l_m: mat4x4<f32> = (rsl_rotate(p_basis, (RSL_PI / 4.0), vec3<f32>(0.0, 0.0, 1.0)) * rsl_translate(p_basis, vec3<f32>(1.0, 2.0, 3.0)));
    l_m = (rsl_inverse(l_m) * rsl_scale(l_m, vec3<f32>(2.0, 2.0, 2.0)));
    var l_det: f32 = (determinant(l_m) + rsl_mcomp(l_m, 3.0, 0.0));
    l_m = rsl_setmcomp(l_m, 0.0, 0.0, 2.0);
    var l_c: vec3<f32> = vec3<f32>(0.0);
    var l_i: f32;
    l_i = 0.0;
    var lm = (*ctx).is_active;
    loop {
        lm = lm & (l_i < (l_n1 * 8.0));
        if rsl_loop_over(ctx) {
            if lm { rsl_loop_cut(ctx, 0u); }
            lm = false;
        }
        if !rsl_wg_any(ctx, lm) { break; }
        var cm = lm;
        let t = ((l_i > 5.0) & (rsl_Du_f(ctx, (l_i * (*ctx).s)) > 0.0));
        var m = cm & t;
        if m {
            let b = m;
            lm = lm & !b;
            cm = cm & !b;
            m = m & !b;
        }
        l_c = select(l_c, (l_c + rsl_Dv_v(ctx, vec3<f32>((*ctx).s, (*ctx).t, l_i))), cm);
        l_i = select(l_i, (l_i + 1.0), lm);
        (*ctx).iterations += 1u;
    }
    let t_1 = (l_n2 > 0.5);
    var m_1 = (*ctx).is_active & t_1;
    if rsl_wg_any(ctx, m_1) {
        var opts = rsl_tex_opts();
        opts.blur = vec2<f32>(0.01);
        opts.width = vec2<f32>(2.0);
        l_c = select(l_c, (l_c + rsl_texture(ctx, p_mapname, 0u, rsl_st_quad(ctx, (*ctx).s, (*ctx).t), opts).xyz), m_1);
    }
    var m_2 = (*ctx).is_active & !t_1;
    if m_2 {
        l_c = select(l_c, (l_c + p_tint), m_2);
    }
    var l_q: vec3<f32> = (*ctx).P;
    var a_x: f32 = ((l_n1 * 2.0) - 0.5);
    var r_ramp: f32;
    var live = (*ctx).is_active;
    let t_2 = (a_x < 0.0);
    if t_2 {
        r_ramp = select(r_ramp, 0.0, live);
        let b_1 = live;
        live = live & !b_1;
    }
    let t_3 = (a_x > 1.0);
    if t_3 {
        r_ramp = select(r_ramp, 1.0, live);
        let b_2 = live;
        live = live & !b_2;
    }
    r_ramp = select(r_ramp, a_x, live);
    let b_3 = live;
    live = live & !b_3;
    var a_amount: f32 = r_ramp;
    l_q = rsl_setcomp(l_q, 0.0, ((l_q).x + a_amount));
    var l_found: f32 = 0.0;
    var lk: array<f32, 16>;
    let found = rsl_lookup(ctx, 0u, 0u, 0x5fe23f87u /* "identifier:name" */, 1u, &lk);
    l_found = select(l_found, lk[0], found != 0.0);
    var l_depthv: f32 = rsl_depth(ctx, (*ctx).P);
    let t_4 = min(u32(max(1.0, 0.0)), 1u);
    var l_ang: f32 = (atan2((l_Pw).y, (l_Pw).x) + p_weights[t_4]);
    p_mark = (((l_hit + l_r) + l_ang) + l_depthv);
    (*ctx).Ci = ((((((p_Kd * l_c) * ((l_sp + l_hsv) + l_back)) * ((((((((((l_sf + l_dsdu) + l_dd) + l_a) + l_fw) + l_st) + l_kr) + l_kt) + l_det) + l_pn) + l_found)) + l_cn) + l_n3) + (length(((((((((l_dpdv + l_cn2) + l_R) + l_T) + l_n4) + l_Vw) + l_Nw) + l_pp) + (l_q - (*ctx).P))) * 0.01));
    rsl_message_out(ctx, 5u, 3346719904u, 1u, vec3<f32>(p_mark));
    if (*ctx).aov_name == 3346719904u { (*ctx).aov = vec3<f32>(p_mark); }
}

// displacement shader 'backend_displace'

fn sh_backend_displace__p_Km(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_backend_displace(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Km: f32 = sh_backend_displace__p_Km(params);
    rsl_message_out(ctx, 6u, 1139727781u, 1u, vec3<f32>(p_Km));
    var l_amp: f32 = (p_Km * (rsl_noise_f(vec4<f32>(((*ctx).P * 4.0), 0.0), vec4<f32>(0.0), 3u) - 0.5));
    var l_k: f32;
    l_k = 0.0;
    var lm = (*ctx).is_active;
    loop {
        lm = lm & (l_k < 2.0);
        if rsl_loop_over(ctx) {
            if lm { rsl_loop_cut(ctx, 0u); }
            lm = false;
        }
        if !lm { break; }
        var cm = lm;
        l_amp = select(l_amp, (l_amp + ((0.5 * l_amp) * rsl_noise_f(vec4<f32>((((*ctx).P * 8.0) * (l_k + 1.0)), 0.0), vec4<f32>(0.0), 3u))), cm);
        l_k = select(l_k, (l_k + 1.0), lm);
        (*ctx).iterations += 1u;
    }
    (*ctx).P = ((*ctx).P + (l_amp * normalize((*ctx).N)));
    (*ctx).N = rsl_calculatenormal(ctx, (*ctx).P);
}

// light shader 'backend_light'

fn sh_backend_light__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_backend_light__p_lightcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_backend_light__p___category(params: u32) -> u32 {
    return rsl_params[params + 4u];
}

fn sh_backend_light__p_shadowname(params: u32) -> u32 {
    return rsl_params[params + 5u];
}

fn sh_backend_light(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_backend_light__p_intensity(params);
    var p_lightcolor: vec3<f32> = sh_backend_light__p_lightcolor(params);
    var p___category: u32 = sh_backend_light__p___category(params);
    var p_shadowname: u32 = sh_backend_light__p_shadowname(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    rsl_message_out(ctx, 4u, 1953294142u, 2u, vec3<f32>(p_lightcolor));
    rsl_message_out(ctx, 4u, 4231450695u, 4u, vec3<f32>(bitcast<f32>(p___category), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 1401658586u, 4u, vec3<f32>(bitcast<f32>(p_shadowname), 0.0, 0.0));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = vec3<f32>(0.0, 0.0, 1.0);
    var m = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        (*ctx).Cl = select((*ctx).Cl, (p_intensity * p_lightcolor), m);
        let t = (((*ctx).Ps).z > 10.0);
        var m_1 = m & t;
        if m_1 {
            var opts = rsl_tex_opts();
            (*ctx).Cl = select((*ctx).Cl, ((*ctx).Cl * (1.0 - rsl_shadow(ctx, p_shadowname, 0u, RslDirQuad((*ctx).Ps, (*ctx).Ps, (*ctx).Ps, (*ctx).Ps), opts))), m_1);
        }
    }
}
