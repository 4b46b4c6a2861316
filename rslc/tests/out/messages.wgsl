// displacement shader 'bumpout'

fn sh_bumpout__p_amount(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_bumpout__p_tag(params: u32) -> u32 {
    return rsl_params[params + 1u];
}

fn sh_bumpout(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_amount: f32 = sh_bumpout__p_amount(params);
    var p_tag: u32 = sh_bumpout__p_tag(params);
    rsl_message_out(ctx, 6u, 4152741449u, 1u, vec3<f32>(p_amount));
    rsl_message_out(ctx, 6u, 2516003219u, 4u, vec3<f32>(bitcast<f32>(p_tag), 0.0, 0.0));
    p_amount = (*ctx).s;
    rsl_message_out(ctx, 6u, 4152741449u, 1u, vec3<f32>(p_amount));
    if (*ctx).aov_name == 4152741449u { (*ctx).aov = vec3<f32>(p_amount); }
}

// surface shader 'readsall'

fn sh_readsall__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_readsall__p_result(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_readsall(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Kd: f32 = sh_readsall__p_Kd(params);
    var p_result: f32 = sh_readsall__p_result(params);
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 171406884u, 1u, vec3<f32>(p_result));
    var l_amount: f32 = 0.0;
    var lk: array<f32, 16>;
    let found = rsl_lookup(ctx, 6u, 0u, 0xf785ce49u /* "amount" */, 1u, &lk);
    l_amount = select(l_amount, lk[0], found != 0.0);
    var l_tag: u32 = 0x811c9dc5u /* "" */;
    var lk_1: array<f32, 16>;
    let found_1 = rsl_lookup(ctx, 6u, 0u, 0x95f72993u /* "tag" */, 4u, &lk_1);
    l_tag = select(l_tag, bitcast<u32>(lk_1[0]), found_1 != 0.0);
    var l_d: f32 = 0.0;
    var lk_2: array<f32, 16>;
    let found_2 = rsl_lookup(ctx, 7u, 0u, 0x72b9059bu /* "density" */, 1u, &lk_2);
    l_d = select(l_d, lk_2[0], found_2 != 0.0);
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
            var l_ns: f32 = 0.0;
            var lk_3: array<f32, 16>;
            let found_3 = rsl_lookup(ctx, 4u, k, 0xe0708857u /* "__nonspecular" */, 1u, &lk_3);
            l_ns = select(l_ns, lk_3[0], cm & (found_3 != 0.0));
            (*ctx).Ci = select((*ctx).Ci, ((*ctx).Ci + (light.Cl * (1.0 - l_ns))), cm);
        }
        k += 1u;
        (*ctx).iterations += 1u;
    }
    var l_id: u32 = 0x811c9dc5u /* "" */;
    var lk_4: array<f32, 16>;
    let found_4 = rsl_lookup(ctx, 0u, 0u, 0x5fe23f87u /* "identifier:name" */, 4u, &lk_4);
    l_id = select(l_id, bitcast<u32>(lk_4[0]), found_4 != 0.0);
    var l_pair: array<f32, 2> = array<f32, 2>(0.0, 0.0);
    var lk_5: array<f32, 16>;
    let found_5 = rsl_lookup(ctx, 0u, 0u, 0xfa23c98cu /* "user:pair" */, 1u, &lk_5);
    var t_1 = array<f32, 2>(lk_5[0], lk_5[1]);
    for (var i = 0u; i < 2u; i++) { l_pair[i] = select(l_pair[i], t_1[i], found_5 != 0.0); }
    p_result = (l_amount + l_d);
    rsl_message_out(ctx, 5u, 171406884u, 1u, vec3<f32>(p_result));
    if (*ctx).aov_name == 171406884u { (*ctx).aov = vec3<f32>(p_result); }
}
