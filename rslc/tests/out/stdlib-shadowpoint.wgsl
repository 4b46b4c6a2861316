// light shader 'shadowpoint'

fn sh_shadowpoint__p_intensity(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_shadowpoint__p_lightcolor(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 1u);
}

fn sh_shadowpoint__p_from(params: u32) -> vec3<f32> {
    return rsl_param_vec3(params + 4u);
}

fn sh_shadowpoint__p_sfpx(params: u32) -> u32 {
    return rsl_params[params + 7u];
}

fn sh_shadowpoint__p_sfnx(params: u32) -> u32 {
    return rsl_params[params + 8u];
}

fn sh_shadowpoint__p_sfpy(params: u32) -> u32 {
    return rsl_params[params + 9u];
}

fn sh_shadowpoint__p_sfny(params: u32) -> u32 {
    return rsl_params[params + 10u];
}

fn sh_shadowpoint__p_sfpz(params: u32) -> u32 {
    return rsl_params[params + 11u];
}

fn sh_shadowpoint__p_sfnz(params: u32) -> u32 {
    return rsl_params[params + 12u];
}

fn sh_shadowpoint__p_samples(params: u32) -> f32 {
    return rsl_param_f32(params + 13u);
}

fn sh_shadowpoint__p_blur(params: u32) -> f32 {
    return rsl_param_f32(params + 14u);
}

fn sh_shadowpoint__p_bias(params: u32) -> f32 {
    return rsl_param_f32(params + 15u);
}

fn sh_shadowpoint__p_width(params: u32) -> f32 {
    return rsl_param_f32(params + 16u);
}

fn sh_shadowpoint(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_intensity: f32 = sh_shadowpoint__p_intensity(params);
    var p_lightcolor: vec3<f32> = sh_shadowpoint__p_lightcolor(params);
    var p_from: vec3<f32> = sh_shadowpoint__p_from(params);
    var p_sfpx: u32 = sh_shadowpoint__p_sfpx(params);
    var p_sfnx: u32 = sh_shadowpoint__p_sfnx(params);
    var p_sfpy: u32 = sh_shadowpoint__p_sfpy(params);
    var p_sfny: u32 = sh_shadowpoint__p_sfny(params);
    var p_sfpz: u32 = sh_shadowpoint__p_sfpz(params);
    var p_sfnz: u32 = sh_shadowpoint__p_sfnz(params);
    var p_samples: f32 = sh_shadowpoint__p_samples(params);
    var p_blur: f32 = sh_shadowpoint__p_blur(params);
    var p_bias: f32 = sh_shadowpoint__p_bias(params);
    var p_width: f32 = sh_shadowpoint__p_width(params);
    rsl_message_out(ctx, 4u, 2237916426u, 1u, vec3<f32>(p_intensity));
    rsl_message_out(ctx, 4u, 1953294142u, 2u, vec3<f32>(p_lightcolor));
    rsl_message_out(ctx, 4u, 2513272949u, 3u, vec3<f32>(p_from));
    rsl_message_out(ctx, 4u, 612970372u, 4u, vec3<f32>(bitcast<f32>(p_sfpx), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 675843706u, 4u, vec3<f32>(bitcast<f32>(p_sfnx), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 629747991u, 4u, vec3<f32>(bitcast<f32>(p_sfpy), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 692621325u, 4u, vec3<f32>(bitcast<f32>(p_sfny), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 646525610u, 4u, vec3<f32>(bitcast<f32>(p_sfpz), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 642288468u, 4u, vec3<f32>(bitcast<f32>(p_sfnz), 0.0, 0.0));
    rsl_message_out(ctx, 4u, 1546056636u, 1u, vec3<f32>(p_samples));
    rsl_message_out(ctx, 4u, 1811665304u, 1u, vec3<f32>(p_blur));
    rsl_message_out(ctx, 4u, 3125182148u, 1u, vec3<f32>(p_bias));
    rsl_message_out(ctx, 4u, 2508680735u, 1u, vec3<f32>(p_width));
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_NONE, (*ctx).is_active & ((*ctx).light_state == RSL_LIGHT_AMBIENT));
    let Lv = (*ctx).Ps - p_from;
    var m = (*ctx).is_active;
    (*ctx).L = select((*ctx).L, Lv, m);
    (*ctx).light_state = select((*ctx).light_state, RSL_LIGHT_LIT, m);
    if m {
        var l_Lw: vec3<f32> = rsl_xform_vector(rsl_space_to_space(ctx, 0u, 0x37a3e893u /* "world" */), (*ctx).L);
        var l_ax: f32 = abs((l_Lw).x);
        var l_ay: f32 = abs((l_Lw).y);
        var l_az: f32 = abs((l_Lw).z);
        var l_name: u32 = 0x811c9dc5u /* "" */;
        let t = ((l_ax >= l_ay) & (l_ax >= l_az));
        var m_1 = m & t;
        if m_1 {
            l_name = select(l_name, select(p_sfnx, p_sfpx, ((l_Lw).x > 0.0)), m_1);
        }
        var m_2 = m & !t;
        if m_2 {
            let t_1 = (l_ay >= l_az);
            var m_3 = m_2 & t_1;
            if m_3 {
                l_name = select(l_name, select(p_sfny, p_sfpy, ((l_Lw).y > 0.0)), m_3);
            }
            var m_4 = m_2 & !t_1;
            if m_4 {
                l_name = select(l_name, select(p_sfnz, p_sfpz, ((l_Lw).z > 0.0)), m_4);
            }
        }
        (*ctx).Cl = select((*ctx).Cl, ((p_intensity * p_lightcolor) / dot((*ctx).L, (*ctx).L)), m);
        let t_2 = (l_name != 0x811c9dc5u /* "" */);
        var m_5 = m & t_2;
        if m_5 {
            var opts = rsl_tex_opts();
            opts.samples = p_samples;
            opts.blur = vec2<f32>(p_blur);
            opts.bias = p_bias;
            opts.width = vec2<f32>(p_width);
            (*ctx).Cl = select((*ctx).Cl, ((*ctx).Cl * (1.0 - rsl_shadow(ctx, l_name, 0u, RslDirQuad((*ctx).Ps, (*ctx).Ps, (*ctx).Ps, (*ctx).Ps), opts))), m_5);
        }
    }
}
