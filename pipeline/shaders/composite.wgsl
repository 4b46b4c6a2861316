// Composite stage: filter the subpixel samples into pixels with the
// PixelFilter (RISpec filter functions), premultiplied RGBA out.

#ifdef INT64
@group(0) @binding(8) var<storage, read> sample_words: array<vec2<u32>>;
#else
@group(0) @binding(8) var<storage, read> sample_depth: array<u32>;
@group(0) @binding(9) var<storage, read> sample_colour: array<u32>;
#endif
@group(0) @binding(12) var<storage, read_write> image: array<vec4<f32>>;
// With frame.write_depth: per pixel the nearest sample's camera-space z
// (the RISpec's depth, "depthfilter" "min"), infinity where none was hit.
@group(0) @binding(24) var<storage, read_write> depth_image: array<f32>;
// A variable pass's values, 3 words per sample (sample.wgsl).
@group(0) @binding(25) var<storage, read> variable_samples: array<u32>;
#ifdef INT64
// The samples' keys, copied for the variable passes to read.
@group(0) @binding(26) var<storage, read_write> sample_keys: array<vec2<u32>>;
#endif

const PI: f32 = 3.14159265358979;

fn sinc(x: f32) -> f32 {
    if abs(x) < 1e-6 {
        return 1.0;
    }
    return sin(PI * x) / (PI * x);
}

fn filter_weight(d: vec2<f32>) -> f32 {
    let w = frame.filter_width;
    switch frame.filter_kind {
        case 0u: {
            return 1.0;
        }
        case 1u: {
            let x = 2.0 * d / w;
            return exp(-2.0 * dot(x, x));
        }
        case 2u: {
            let t = max(vec2<f32>(0.0), 1.0 - abs(d) / (0.5 * w));
            return t.x * t.y;
        }
        case 3u: {
            let r = length(d);
            if r < 1.0 {
                return 1.5 * r * r * r - 2.5 * r * r + 1.0;
            }
            if r < 2.0 {
                return -0.5 * r * r * r + 2.5 * r * r - 4.0 * r + 2.0;
            }
            return 0.0;
        }
        default: {
            return sinc(d.x) * sinc(d.y);
        }
    }
}

// The camera-space depth of one sample (infinity where it is empty).
fn sample_depth_of(index: u32) -> f32 {
#ifdef INT64
    let words = sample_words[index];
    if words.x == 0u && words.y == 0u {
        return bitcast<f32>(0x7f800000u);
    }
    return bitcast<f32>(~words.y);
#else
    let d = sample_depth[index];
    if d == 0u {
        return bitcast<f32>(0x7f800000u);
    }
    return bitcast<f32>(~d);
#endif
}

// Colour and coverage of one sample.
fn read_sample(index: u32) -> vec4<f32> {
#ifdef INT64
    let words = sample_words[index];
    // empty, or held out by a matte surface
    if (words.x == 0u && words.y == 0u) || ~words.x == MATTE_COLOUR {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(unpack_rgb9e5(~words.x), 1.0);
#else
    let c = sample_colour[index];
    if c == 0u || ~c == MATTE_COLOUR {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(unpack_rgb9e5(~c), 1.0);
#endif
}

// The output variable of one sample, with its coverage (the colour's).
fn read_variable(index: u32) -> vec4<f32> {
    let covered = read_sample(index).a;
    let b = 3u * index;
    let v = vec3<f32>(from_ordered_bits(variable_samples[b]), from_ordered_bits(variable_samples[b + 1u]), from_ordered_bits(variable_samples[b + 2u]));
    return vec4<f32>(v * covered, covered);
}

// The pixel filter over the samples around pixel `gid` of the colour
// (`variable` false) or of the variable pass's values.
fn filtered(gid: vec2<u32>, variable: bool) -> vec4<f32> {
    let centre = vec2<f32>(gid.xy) + 0.5;
    let r = 0.5 * frame.filter_width;
    let ns = vec2<f32>(frame.pixel_samples);
    // the window holds every sample the bucket's pixels reach
    let lo = max(floor((centre - r) * ns), vec2<f32>(frame.window_origin));
    let hi = min(floor((centre + r) * ns), vec2<f32>(frame.window_origin + frame.window_size) - 1.0);
    var sum = vec4<f32>(0.0);
    var weight = 0.0;
    for (var gy = u32(lo.y); gy <= u32(hi.y); gy++) {
        for (var gx = u32(lo.x); gx <= u32(hi.x); gx++) {
            let d = sample_position(gx, gy) - centre;
            if abs(d.x) > r.x || abs(d.y) > r.y {
                continue;
            }
            let wgt = filter_weight(d);
            if variable {
                sum += wgt * read_variable(window_index(gx, gy));
            } else {
                sum += wgt * read_sample(window_index(gx, gy));
            }
            weight += wgt;
        }
    }
    var out = vec4<f32>(0.0);
    if abs(weight) > 1e-12 {
        out = sum / weight;
    }
    return out;
}

// A variable pass's image: its values filtered as the colour is.
@compute @workgroup_size(8, 8)
fn composite_variable(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x >= frame.tile_size.x || gid.y >= frame.tile_size.y {
        return;
    }
    image[gid.y * frame.tile_size.x + gid.x] = filtered(frame.tile_origin + gid.xy, true);
}

// Before the variable passes (64-bit path): the samples' keys copied to
// where the stages can read them.
// One invocation per sample of the sample grid (2-D: a large image's
// samples exceed one dimension's workgroup limit).
@compute @workgroup_size(16, 16)
fn copy_sample_keys(@builtin(global_invocation_id) gid: vec3<u32>) {
#ifdef INT64
    let row = frame.window_size.x;
    if gid.x < row && gid.y < frame.window_size.y {
        let i = gid.y * row + gid.x;
        sample_keys[i] = sample_words[i];
    }
#endif
}

@compute @workgroup_size(8, 8)
fn composite(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x >= frame.tile_size.x || gid.y >= frame.tile_size.y {
        return;
    }
    let pixel = frame.tile_origin + gid.xy;
    image[gid.y * frame.tile_size.x + gid.x] = filtered(pixel, false);
    if frame.write_depth != 0u {
        // the pixel's own samples (not the filter's footprint)
        var z = bitcast<f32>(0x7f800000u);
        let ps = frame.pixel_samples;
        for (var sy = 0u; sy < ps.y; sy++) {
            for (var sx = 0u; sx < ps.x; sx++) {
                z = min(z, sample_depth_of(window_index(pixel.x * ps.x + sx, pixel.y * ps.y + sy)));
            }
        }
        depth_image[gid.y * frame.tile_size.x + gid.x] = z;
    }
}
