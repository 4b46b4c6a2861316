// surface shader 'brick'

fn sh_brick__p_Ka(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_brick__p_Kd(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_brick__p_brickcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 2u);
}

fn sh_brick__p_mortarcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 5u);
}

fn sh_brick__p_brickwidth(params: u32) -> f32 {
    return rsl_param_f32(params + 8u);
}

fn sh_brick__p_brickheight(params: u32) -> f32 {
    return rsl_param_f32(params + 9u);
}

fn sh_brick__p_mortarthickness(params: u32) -> f32 {
    return rsl_param_f32(params + 10u);
}

fn sh_brick__p_variation(params: u32) -> f32 {
    return rsl_param_f32(params + 11u);
}

fn sh_brick(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Ka: f32 = sh_brick__p_Ka(params);
    var p_Kd: f32 = sh_brick__p_Kd(params);
    var p_brickcolor: vec3<f32> = sh_brick__p_brickcolor(params);
    var p_mortarcolor: vec3<f32> = sh_brick__p_mortarcolor(params);
    var p_brickwidth: f32 = sh_brick__p_brickwidth(params);
    var p_brickheight: f32 = sh_brick__p_brickheight(params);
    var p_mortarthickness: f32 = sh_brick__p_mortarthickness(params);
    var p_variation: f32 = sh_brick__p_variation(params);
    rsl_message_out(ctx, 5u, 1206838257u, 1u, vec3<f32>(p_Ka));
    rsl_message_out(ctx, 5u, 1257171114u, 1u, vec3<f32>(p_Kd));
    rsl_message_out(ctx, 5u, 363088429u, 2u, vec3<f32>(p_brickcolor));
    rsl_message_out(ctx, 5u, 1952669699u, 2u, vec3<f32>(p_mortarcolor));
    rsl_message_out(ctx, 5u, 3919300262u, 1u, vec3<f32>(p_brickwidth));
    rsl_message_out(ctx, 5u, 3039295673u, 1u, vec3<f32>(p_brickheight));
    rsl_message_out(ctx, 5u, 4210584158u, 1u, vec3<f32>(p_mortarthickness));
    rsl_message_out(ctx, 5u, 266295870u, 1u, vec3<f32>(p_variation));
    var l_bmwidth: f32 = (p_brickwidth + p_mortarthickness);
    var l_bmheight: f32 = (p_brickheight + p_mortarthickness);
    var l_mwf: f32 = ((p_mortarthickness * 0.5) / l_bmwidth);
    var l_mhf: f32 = ((p_mortarthickness * 0.5) / l_bmheight);
    var l_scoord: f32 = ((*ctx).s / l_bmwidth);
    var l_tcoord: f32 = ((*ctx).t / l_bmheight);
    let t = (rsl_mod((l_tcoord * 0.5), 1.0) > 0.5);
    var m = (*ctx).is_active & t;
    if m {
        l_scoord = select(l_scoord, (l_scoord + 0.5), m);
    }
    var l_sbrick: f32 = floor(l_scoord);
    var l_tbrick: f32 = floor(l_tcoord);
    l_scoord = (l_scoord - l_sbrick);
    l_tcoord = (l_tcoord - l_tbrick);
    var l_w: f32 = (rsl_filterstep(ctx, l_mwf, l_scoord, 1.0) - rsl_filterstep(ctx, (1.0 - l_mwf), l_scoord, 1.0));
    var l_h: f32 = (rsl_filterstep(ctx, l_mhf, l_tcoord, 1.0) - rsl_filterstep(ctx, (1.0 - l_mhf), l_tcoord, 1.0));
    var l_bc: vec3<f32> = (p_brickcolor * ((1.0 - (p_variation / 2.0)) + (p_variation * rsl_cellnoise_f(vec4<f32>(l_sbrick, l_tbrick, 0.0, 0.0)))));
    var l_Ct: vec3<f32> = mix(p_mortarcolor, l_bc, (l_w * l_h));
    var l_Nf: vec3<f32> = rsl_faceforward(normalize((*ctx).N), (*ctx).I, (*ctx).Ng);
    (*ctx).Oi = (*ctx).Os;
    (*ctx).Ci = (((*ctx).Os * l_Ct) * ((p_Ka * rsl_ambient(ctx)) + (p_Kd * rsl_diffuse(ctx, l_Nf))));
    rsl_message_out(ctx, 5u, 1952669699u, 2u, vec3<f32>(p_mortarcolor));
}
