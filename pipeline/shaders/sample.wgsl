// Sample stage: rasterize one micropolygon (a quad of four shaded grid
// points) at the jittered subpixel sample positions inside its raster box,
// with a z-test that is exact under concurrency.
//
// Samples store the bitwise complement of the key, so that a cleared (zero)
// buffer means "empty" and atomicMax of the complement is atomicMin of the key:
// - with 64-bit atomics: key = depth bits << 32 | rgb9e5 colour, one atomic;
// - fallback: a depth pass (atomicMax of ~depth) then a colour pass that
//   writes ~rgb9e5 where its depth won. Ties resolve to the smaller colour in
//   both paths, so the image does not depend on execution order.

#ifdef INT64
@group(0) @binding(8) var<storage, read_write> samples: array<atomic<u64>>;
#else
@group(0) @binding(8) var<storage, read_write> sample_depth: array<atomic<u32>>;
@group(0) @binding(9) var<storage, read_write> sample_colour: array<atomic<u32>>;
#endif

// Solid fragments (constructive solid geometry, solid.wgsl resolves
// them): words [0, samples) are each sample's list head (1 + fragment,
// 0: empty), then 4 words per fragment: depth bits, rgb9e5 colour, info
// (the material's solid id, SOLID_FRAGMENT_ENTERING, _COVERED), next.
@group(0) @binding(21) var<storage, read_write> solid_fragments: array<atomic<u32>>;


// Adds a fragment of a solid's surface to sample `index`'s list. The
// fallback's colour pass adds none: the resolve after its depth pass wrote
// the visible ones.
fn push_solid_fragment(index: u32, depth: f32, packed: u32, info: u32) {
    if frame.raster_pass == 2u {
        return;
    }
    let f = atomicAdd(&control.solid_alloc, 1u);
    if f >= frame.solid_capacity {
        atomicOr(&control.failure, FAIL_SOLID_OVERFLOW);
        return;
    }
    let base = sample_count() + 4u * f;
    atomicStore(&solid_fragments[base], bitcast<u32>(depth));
    atomicStore(&solid_fragments[base + 1u], packed);
    atomicStore(&solid_fragments[base + 2u], info);
    atomicStore(&solid_fragments[base + 3u], atomicExchange(&solid_fragments[index], f + 1u));
}

// Trim loops (TrimCurve; host/src/scene_builder/trim.rs flattens them,
// pipeline/src/gpu/trim_pack.rs bands them by v): per set a header (v min,
// v max, bands), the bands' (first, count), their segments (u0, v0, u1, v1).
@group(0) @binding(23) var<storage, read> trim_data: array<vec4<u32>>;

struct TrimTest {
    keeps: bool,
    // segments walked (for the back-edge budget)
    cost: u32,
}

// Whether the point (u, v) of a surface with material `mat` survives its
// trim loops: a ray towards +u crosses the segments of its v band an odd
// number of times (the inside is kept), or an even one with
// TRIM_KEEP_OUTSIDE. The CPU mirror is gpu::trim_pack::inside.
fn trim_keeps(mat: Material, uv: vec2<f32>) -> TrimTest {
    let keep_inside = (mat.trim_flags & TRIM_KEEP_OUTSIDE) == 0u;
    let h = trim_data[mat.trim - 1u];
    let lo = bitcast<f32>(h.x);
    let hi = bitcast<f32>(h.y);
    if !(uv.y >= lo && uv.y <= hi) {
        return TrimTest(!keep_inside, 1u);
    }
    let bands = h.z;
    let f = (uv.y - lo) / max(hi - lo, 1e-30) * f32(bands);
    let b = trim_data[mat.trim + min(u32(max(f, 0.0)), bands - 1u)];
    var odd = false;
    for (var i = 0u; i < b.y; i++) {
        let s = bitcast<vec4<f32>>(trim_data[b.x + i]);
        if (s.y > uv.y) != (s.w > uv.y) {
            let x = s.x + (uv.y - s.y) * (s.z - s.x) / (s.w - s.y);
            if x > uv.x {
                odd = !odd;
            }
        }
    }
    return TrimTest(odd == keep_inside, b.y + 1u);
}

// Samples visited per micropolygon at most; a larger raster box is clamped
// (and counted) so that one loop stays bounded.
const MAX_SAMPLES_PER_MICROPOLYGON: u32 = 1024u;

// Raster positions snap to a grid of 1/SUBPIXEL of a pixel (as GPU
// rasterizers' 8 subpixel bits), where edge
// functions are exact integers: an edge two triangles share (a quad's
// diagonal, or neighbouring micropolygons' common side) is one number,
// negated, in both, whatever the compiler fuses, so a sample exactly on it
// falls in one of them at least (tests/tests/coverage_edges.rs: float edge
// functions left holes on an H200 with jitter off). A micropolygon's box
// stays below 31,000 grid steps (121 pixels; its samples a cell more), so
// no product passes 2^30; a larger micropolygon, or one beyond 2^24 steps
// from the origin, takes the float edge functions instead (both of its
// triangles: the choice is the quad's).
const SUBPIXEL: f32 = 256.0;
const FIXED_EXTENT: f32 = 31000.0;
const FIXED_RANGE: f32 = 16777216.0;

fn snap(x: vec2<f32>) -> vec2<i32> {
    return vec2<i32>(round(x * SUBPIXEL));
}

fn edge_fixed(a: vec2<i32>, b: vec2<i32>, p: vec2<i32>) -> i32 {
    let ab = b - a;
    let ap = p - a;
    return ab.x * ap.y - ab.y * ap.x;
}

fn edge_raw(a: vec2<f32>, b: vec2<f32>, p: vec2<f32>) -> f32 {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// The float edge function of a to b at p, antisymmetric where the compiler
// evaluates its one expression alike (the fallback of the fixed grid).
fn edge(a: vec2<f32>, b: vec2<f32>, p: vec2<f32>) -> f32 {
    if a.x < b.x || (a.x == b.x && a.y < b.y) {
        return edge_raw(a, b, p);
    }
    return -edge_raw(b, a, p);
}

struct Barycentric {
    // the weights of a, b and c at p (each from its own edge)
    w: vec3<f32>,
    // the signed raster area (> 0: counter-clockwise in raster space)
    area: f32,
    inside: bool,
}

// Whether a raster box (lo, hi) fits the fixed grid's arithmetic: the
// choice is made once per micropolygon, so both its triangles use it.
fn fits_fixed(lo: vec2<f32>, hi: vec2<f32>) -> bool {
    return all((hi - lo) * SUBPIXEL < vec2<f32>(FIXED_EXTENT)) && all(abs(lo) * SUBPIXEL < vec2<f32>(FIXED_RANGE)) && all(abs(hi) * SUBPIXEL < vec2<f32>(FIXED_RANGE));
}

// p (inside the box `fixed` was decided on) against triangle (a, b, c).
fn barycentric(a: vec2<f32>, b: vec2<f32>, c: vec2<f32>, p: vec2<f32>, fixed: bool) -> Barycentric {
    var out = Barycentric(vec3<f32>(0.0), 0.0, false);
    if fixed {
        let ia = snap(a);
        let ib = snap(b);
        let ic = snap(c);
        let ip = snap(p);
        let area = edge_fixed(ia, ib, ic);
        if area == 0 {
            return out;
        }
        let e = vec3<i32>(edge_fixed(ib, ic, ip), edge_fixed(ic, ia, ip), edge_fixed(ia, ib, ip));
        let sign = select(-1, 1, area > 0);
        out.inside = all(e * sign >= vec3<i32>(0));
        out.area = f32(area) / (SUBPIXEL * SUBPIXEL);
        out.w = vec3<f32>(e) / f32(area);
        return out;
    }
    let area = edge(a, b, c);
    if abs(area) < 1e-20 {
        return out;
    }
    out.area = area;
    out.w = vec3<f32>(edge(b, c, p), edge(c, a, p), edge(a, b, p)) / area;
    out.inside = all(out.w >= vec3<f32>(0.0));
    return out;
}

// The variable pass's values (3 words per sample), and (64-bit path) a
// copy of the samples' keys made after the frame, which this pass reads to
// find the surface each sample kept.
@group(0) @binding(25) var<storage, read_write> variable_samples: array<atomic<u32>>;
#ifdef INT64
@group(0) @binding(26) var<storage, read> sample_keys: array<vec2<u32>>;
#endif

// Records `value` where this fragment (its depth and packed colour) is the
// one the sample kept. Fragments of one surface may tie (hole closing
// overlaps micropolygons): each channel keeps the largest value, so the
// result does not depend on the order they come in (`ordered_bits`).
fn write_variable(index: u32, depth: f32, packed: u32, value: vec3<f32>) {
#ifdef INT64
    let key = sample_keys[index];
    let kept = key.x == ~packed && key.y == ~bitcast<u32>(depth);
#else
    let kept = atomicLoad(&sample_depth[index]) == ~bitcast<u32>(depth) && atomicLoad(&sample_colour[index]) == ~packed;
#endif
    if kept {
        atomicMax(&variable_samples[3u * index], ordered_bits(value.x));
        atomicMax(&variable_samples[3u * index + 1u], ordered_bits(value.y));
        atomicMax(&variable_samples[3u * index + 2u], ordered_bits(value.z));
    }
}

fn write_sample(index: u32, depth: f32, packed: u32) {
#ifdef INT64
    let key = (u64(bitcast<u32>(depth)) << 32u) | u64(packed);
    atomicMax(&samples[index], ~key);
#else
    let d = ~bitcast<u32>(depth);
    if frame.raster_pass == 1u {
        atomicMax(&sample_depth[index], d);
    } else if atomicLoad(&sample_depth[index]) == d {
        atomicMax(&sample_colour[index], ~packed);
    }
#endif
}

// Interpolate over triangle (a, b, c) at p if p is inside; returns whether it was.
// Colours are (rgb, alpha) with rgb not premultiplied: a sample is covered
// with probability alpha (stochastic transparency: one layer per sample,
// the pixel filter averages them), decided by a hash of the sample and the
// surface's patch (`seed`), so the choice is the same in every execution
// order and overlapping micropolygons of one surface (hole closing) agree.
// A surface of a solid (`solid`: the material's word) is not z-tested
// here: its fragment joins the sample's list, entering where the triangle
// faces the eye (raster area > 0 means dPdu x dPdv faces it) unless the
// normal points inward.
// A matte surface's samples keep MATTE_COLOUR (they occlude, and the
// composite stage counts them as empty).
// A micropolygon that a trim loop passes through (`trim`: its material's
// index, 0: none) is trimmed per sample at the (u, v) interpolated from
// its corners' `ta`, `tb`, `tc`.
// `va`, `vb`, `vc`: the corners' output variable (variable passes).
fn sample_triangle(index: u32, global: u32, seed: u32, solid: u32, trim: u32, matte: bool, fixed: bool, p: vec2<f32>, a: vec4<f32>, b: vec4<f32>, c: vec4<f32>, ca: vec4<f32>, cb: vec4<f32>, cc: vec4<f32>, ta: vec2<f32>, tb: vec2<f32>, tc: vec2<f32>, va: vec3<f32>, vb: vec3<f32>, vc: vec3<f32>) -> bool {
    // each weight from its own edge, so that an edge two triangles share
    // is one number, negated, in both (not a remainder 1 - w0 - w1)
    let bary = barycentric(a.xy, b.xy, c.xy, p, fixed);
    if !bary.inside {
        return false;
    }
    let area = bary.area;
    let w0 = bary.w.x;
    let w1 = bary.w.y;
    let w2 = bary.w.z;
    let z = w0 * a.z + w1 * b.z + w2 * c.z;
    if z < frame.clipping.x || z > frame.clipping.y {
        return true;
    }
    if SCENE_TRIMS && trim != 0u && !trim_keeps(materials[trim - 1u], w0 * ta + w1 * tb + w2 * tc).keeps {
        return true;
    }
    let colour = w0 * ca + w1 * cb + w2 * cc;
    var covered = true;
    if colour.a < 1.0 {
        let h = f32(pcg(global ^ pcg(seed)) >> 8u) * (1.0 / 16777216.0);
        covered = h < colour.a;
    }
    let packed = select(pack_rgb9e5(colour.rgb), MATTE_COLOUR, matte);
    if frame.raster_pass == RASTER_VARIABLE {
        // a solid's surfaces are kept by the resolve, not recorded here
        if covered && !(SCENE_SOLIDS && solid != 0u) {
            write_variable(index, z, packed, w0 * va + w1 * vb + w2 * vc);
        }
        return true;
    }
    if SCENE_SOLIDS && solid != 0u {
        let entering = (area > 0.0) != ((solid & SOLID_INWARD) != 0u);
        let info = (solid & SOLID_ID_MASK) | select(0u, SOLID_FRAGMENT_ENTERING, entering) | select(0u, SOLID_FRAGMENT_COVERED, covered);
        push_solid_fragment(index, z, packed, info);
        return true;
    }
    if !covered {
        return true;
    }
    write_sample(index, z, packed);
    return true;
}

struct RasterResult {
    // loop iterations spent (for the back-edge budget)
    iterations: u32,
    // Table 7.6 bucket of the raster box
    bucket: u32,
    clamped: bool,
}

// Corners in grid order (i, k), (i+1, k), (i+1, k+1), (i, k+1); xy raster, z depth.
// `trim`: 1 + the material index when a trim loop passes through the
// micropolygon (else 0), `uv` its corners' (u, v) range (u at corner 0,
// v at 0, u at 2, v at 2).
// `v0` .. `v3`: the corners' output variable (variable passes).
fn rasterize_quad(seed: u32, solid: u32, trim: u32, matte: bool, uv: vec4<f32>, p0: vec4<f32>, p1: vec4<f32>, p2: vec4<f32>, p3: vec4<f32>, c0: vec4<f32>, c1: vec4<f32>, c2: vec4<f32>, c3: vec4<f32>, v0: vec3<f32>, v1: vec3<f32>, v2: vec3<f32>, v3: vec3<f32>) -> RasterResult {
    var result = RasterResult(0u, 0u, false);
    // Hole closing (thesis §6.1): enlarge the micropolygon about its centre.
    let centre = 0.25 * (p0.xy + p1.xy + p2.xy + p3.xy);
    let grow = 1.0 + frame.hole_factor;
    let a = vec4<f32>(centre + (p0.xy - centre) * grow, p0.z, 0.0);
    let b = vec4<f32>(centre + (p1.xy - centre) * grow, p1.z, 0.0);
    let c = vec4<f32>(centre + (p2.xy - centre) * grow, p2.z, 0.0);
    let d = vec4<f32>(centre + (p3.xy - centre) * grow, p3.z, 0.0);
    let lo = min(min(a.xy, b.xy), min(c.xy, d.xy));
    let hi = max(max(a.xy, b.xy), max(c.xy, d.xy));

    // pixel centres inside the (unenlarged) box, for the statistics
    let plo = min(min(p0.xy, p1.xy), min(p2.xy, p3.xy));
    let phi = max(max(p0.xy, p1.xy), max(p2.xy, p3.xy));
    let cx = max(0.0, floor(phi.x - 0.5) - ceil(plo.x - 0.5) + 1.0);
    let cy = max(0.0, floor(phi.y - 0.5) - ceil(plo.y - 0.5) + 1.0);
    let centres = cx * cy;
    if centres >= 4.0 {
        result.bucket = 3u;
    } else if centres >= 2.0 {
        result.bucket = 2u;
    } else {
        result.bucket = u32(centres);
    }

    // the image's samples in the box, clamped the same in every bucket,
    // then those of the bucket's window (all of them with one bucket)
    let ns = vec2<f32>(frame.pixel_samples);
    let grid = vec2<f32>(frame.resolution * frame.pixel_samples);
    let g0 = max(floor(lo * ns), vec2<f32>(0.0));
    let g1 = min(floor(hi * ns), grid - 1.0);
    if g1.x < g0.x || g1.y < g0.y {
        return result;
    }
    var w = u32(g1.x) - u32(g0.x) + 1u;
    var h = u32(g1.y) - u32(g0.y) + 1u;
    if w * h > MAX_SAMPLES_PER_MICROPOLYGON || w > MAX_SAMPLES_PER_MICROPOLYGON || h > MAX_SAMPLES_PER_MICROPOLYGON {
        result.clamped = true;
        w = min(w, 32u);
        h = min(h, 32u);
    }
    let x0 = max(u32(g0.x), frame.window_origin.x);
    let y0 = max(u32(g0.y), frame.window_origin.y);
    let x1 = min(u32(g0.x) + w, frame.window_origin.x + frame.window_size.x);
    let y1 = min(u32(g0.y) + h, frame.window_origin.y + frame.window_size.y);
    if x1 <= x0 || y1 <= y0 {
        return result;
    }
    w = x1 - x0;
    h = y1 - y0;
    // one edge-function arithmetic for the quad (its triangles share a
    // diagonal): fixed point where the whole box fits
    let fixed = fits_fixed(lo, hi);
    let row = frame.resolution.x * frame.pixel_samples.x;
    // a trimmed sample walks a band's segments, twice at most (an
    // estimate: the band of the micropolygon's first corner)
    var trim_cost = 0u;
    if SCENE_TRIMS && trim != 0u {
        trim_cost = 2u * trim_keeps(materials[trim - 1u], uv.xy).cost;
        result.iterations += trim_cost;
    }
    for (var s = 0u; s < w * h; s++) {
        result.iterations += 1u;
        let gx = x0 + s % w;
        let gy = y0 + s / w;
        let p = sample_position(gx, gy);
        // the image-wide index seeds the sample's hash, so buckets agree
        let global = gy * row + gx;
        let index = window_index(gx, gy);
        let t0 = uv.xy;
        let t1 = uv.zy;
        let t2 = uv.zw;
        let t3 = uv.xw;
        if !sample_triangle(index, global, seed, solid, trim, matte, fixed, p, a, b, c, c0, c1, c2, t0, t1, t2, v0, v1, v2) {
            sample_triangle(index, global, seed, solid, trim, matte, fixed, p, a, c, d, c0, c2, c3, t0, t2, t3, v0, v2, v3);
        }
        result.iterations += trim_cost;
    }
    return result;
}
