// light shader 'shadowdistant'

fn sh_shadowdistant__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_shadowdistant__p_lightcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_shadowdistant__p_from(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 4u);
}

fn sh_shadowdistant__p_to(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 7u);
}

fn sh_shadowdistant__p_shadowname(params: u32) -> u32 {
    return rsl_params[params + 10u];
}

fn sh_shadowdistant__p_samples(params: u32) -> f32 {
    return rsl_param_f32(params + 11u);
}

fn sh_shadowdistant__p_blur(params: u32) -> f32 {
    return rsl_param_f32(params + 12u);
}

fn sh_shadowdistant__p_bias(params: u32) -> f32 {
    return rsl_param_f32(params + 13u);
}

fn sh_shadowdistant__p_width(params: u32) -> f32 {
    return rsl_param_f32(params + 14u);
}

fn sh_shadowdistant(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_shadowdistant__p_intensity(params);
    var p_lightcolor: vec3<f32> = sh_shadowdistant__p_lightcolor(params);
    var p_from: vec3<f32> = sh_shadowdistant__p_from(params);
    var p_to: vec3<f32> = sh_shadowdistant__p_to(params);
    var p_shadowname: u32 = sh_shadowdistant__p_shadowname(params);
    var p_samples: f32 = sh_shadowdistant__p_samples(params);
    var p_blur: f32 = sh_shadowdistant__p_blur(params);
    var p_bias: f32 = sh_shadowdistant__p_bias(params);
    var p_width: f32 = sh_shadowdistant__p_width(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    rsl_message_out(ctx, 4u, 1953294142u, 2u, vec3<f32>(p_lightcolor));
    rsl_message_out(ctx, 4u, 2513272949u, 3u, vec3<f32>(p_from));
    rsl_message_out(ctx, 4u, 1111836708u, 3u, vec3<f32>(p_to));
    rsl_message_out(ctx, 4u, 1401658586u, 4u, vec3<f32>(bitcast<f32>(p_shadowname), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 1546056636u, 1u, vec3<f32>(p_samples));
    rsl_message_out(ctx, 4u, 1811665304u, 1u, vec3<f32>(p_blur));
    rsl_message_out(ctx, 4u, 3125182148u, 1u, vec3<f32>(p_bias));
    rsl_message_out(ctx, 4u, 2508680735u, 1u, vec3<f32>(p_width));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = (p_to - p_from);
    var m = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        (*ctx).Cl = select((*ctx).Cl, (p_intensity * p_lightcolor), m);
        let t = (p_shadowname != 0x811c9dc5u /* "" */);
        if t {
            var opts = rsl_tex_opts();
            opts.samples = p_samples;
            opts.blur = vec2<f32>(p_blur);
            opts.bias = p_bias;
            opts.width = vec2<f32>(p_width);
            (*ctx).Cl = select((*ctx).Cl, ((*ctx).Cl * (1.0 - rsl_shadow(ctx, p_shadowname, 0u, RslDirQuad((*ctx).Ps, (*ctx).Ps, (*ctx).Ps, (*ctx).Ps), opts))), m);
        }
    }
}
