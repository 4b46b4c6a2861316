// displacement shader 'dented'

fn sh_dented__p_Km(params: u32) -> f32 {
    return rsl_param_f32(params + 0u);
}

fn sh_dented__p_frequency(params: u32) -> f32 {
    return rsl_param_f32(params + 1u);
}

fn sh_dented__p_octaves(params: u32) -> f32 {
    return rsl_param_f32(params + 2u);
}

fn sh_dented(ctx: ptr<function, ShadingContext>, params: u32) {
    var p_Km: f32 = sh_dented__p_Km(params);
    var p_frequency: f32 = sh_dented__p_frequency(params);
    var p_octaves: f32 = sh_dented__p_octaves(params);
    rsl_message_out(ctx, 6u, 1139727781u, 1u, vec3<f32>(p_Km));
    rsl_message_out(ctx, 6u, 800267265u, 1u, vec3<f32>(p_frequency));
    rsl_message_out(ctx, 6u, 2394890186u, 1u, vec3<f32>(p_octaves));
    var l_size: f32 = 4.0;
    var l_magnitude: f32 = 0.0;
    var l_i: f32;
    var l_PP: vec3<f32> = (rsl_xform_point(rsl_space_to_space(ctx, 0u, 0x355d5568u /* "shader" */), (*ctx).P) * p_frequency);
    l_i = 0.0;
    var lm = (*ctx).is_active;
    loop {
        lm = lm & (l_i < p_octaves);
        if rsl_loop_over(ctx) {
            if lm { rsl_loop_cut(ctx, 0u); }
            lm = false;
        }
        if !lm { break; }
        var cm = lm;
        l_magnitude = select(l_magnitude, (l_magnitude + (abs((0.5 - rsl_noise_f(vec4<f32>((l_PP * l_size), 0.0), vec4<f32>(0.0), 3u))) / l_size)), cm);
        l_size = select(l_size, (l_size * 2.0), cm);
        l_i = select(l_i, (l_i + 1.0), lm);
        (*ctx).iterations += 1u;
    }
    (*ctx).P = ((*ctx).P - ((((p_Km * l_magnitude) * l_magnitude) * l_magnitude) * normalize((*ctx).N)));
    (*ctx).N = rsl_calculatenormal(ctx, (*ctx).P);
}
