// Presents the renderer's image buffer (premultiplied linear RGBA, rows top
// to bottom) on the window's surface: composited over a dark grey, no gamma
// change, so the window shows the values an 8-bit PNG of the frame holds.
// On an sRGB surface the hardware encodes what we write, so we write the
// sRGB-decoded value and the stored byte is again the PNG's.

struct Blit {
    image_size: vec2<u32>,
    surface_size: vec2<u32>,
    background: vec4<f32>,
    // 1: the surface is sRGB (decode before writing).
    srgb: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// A storage buffer, not a uniform one: lavapipe compiles a shader anew each
// time a uniform buffer that steers its branches is bound (see the
// pipeline's common.wgsl `frame`), here every frame.
@group(0) @binding(0) var<storage, read> blit: Blit;
@group(0) @binding(1) var<storage, read> image: array<vec4<f32>>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle that covers the viewport.
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let surface = vec2<f32>(max(blit.surface_size, vec2<u32>(1u)));
    let size = blit.image_size;
    var c = blit.background.rgb;
    if size.x > 0u && size.y > 0u {
        let p = vec2<u32>(floor(pos.xy * vec2<f32>(size) / surface));
        let q = min(p, size - vec2<u32>(1u));
        let s = image[q.y * size.x + q.x];
        c = s.rgb + (1.0 - clamp(s.a, 0.0, 1.0)) * blit.background.rgb;
    }
    c = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    if blit.srgb == 1u {
        c = srgb_to_linear(c);
    }
    return vec4<f32>(c, 1.0);
}
