// Colour packing shared by the sampler and the composite stage.

// Shared-exponent colour, 9-bit mantissas (the rgb9e5 format).
fn pack_rgb9e5(c: vec3<f32>) -> u32 {
    let maxv = 65408.0;
    let rc = clamp(c, vec3<f32>(0.0), vec3<f32>(maxv));
    let m = max(rc.r, max(rc.g, rc.b));
    var e = 0;
    if m > 0.0 {
        e = max(-16, i32(floor(log2(m)))) + 16;
    }
    var scale = exp2(f32(e - 15 - 9));
    var maxm = u32(floor(m / scale + 0.5));
    if maxm == 512u {
        e += 1;
        scale *= 2.0;
    }
    e = clamp(e, 0, 30);
    scale = exp2(f32(e - 15 - 9));
    let q = min(vec3<u32>(floor(rc / scale + 0.5)), vec3<u32>(511u));
    return q.r | (q.g << 9u) | (q.b << 18u) | (u32(e) << 27u);
}

fn unpack_rgb9e5(v: u32) -> vec3<f32> {
    let e = i32(v >> 27u);
    let scale = exp2(f32(e - 15 - 9));
    return vec3<f32>(f32(v & 511u), f32((v >> 9u) & 511u), f32((v >> 18u) & 511u)) * scale;
}

