// Texture lookups for RSL texture(), environment() and shadow() (see
// rslc/ABI.md "Textures"). Needs context.wgsl (ShadingContext, RslQuad,
// RslDirQuad, RslTexOpts) before it. pipeline/src/texture.rs packs the
// buffers and holds the f64 reference of exactly this filter; keep the two
// in step (tests/texture_filter.rs compares them on the GPU).
//
// texture_table: [count, version, first page-table entry, pages], then
//   `count` records of 8 words [name hash, channels, format, levels | tail
//   << 16, width, height, first level record, words per texel], then level
//   records of 4 words [width, height, first texel word, 0], finest first,
//   then the page table. A paged level (gpu/texture_pages.rs) is [width,
//   height, first page-table entry, LEVEL_PAGED | tiles across]: tiles of
//   64 x (128 / words) texels, each entry the first texel word of the
//   tile's atlas slot or NOT_RESIDENT; levels from `tail` on are whole.
// texture_texels: the levels' texels, row-major, top row first; format 0:
//   rgba8 unorm in one word; 1: unorm16 pairs; 2: f16 pairs (one word for
//   1-2 channels, two for 3-4), channel 0 in the low bits; 3: a shadow
//   (depth) map, one f32 depth per texel, one level, whose level record's
//   last word is the first of 16 f32 words (4 rows) mapping a current-space
//   point to (screen x, screen y, light-camera z, w) of the light's camera
//   (texture_pack.rs `shadow_rows`).
//
// Conventions: s = t = 0 is the top-left of the image, t grows downward;
// texture() wraps periodically in s and t. A missing texture gives
// opts.fill in every component (the host warns). No barriers (callers may
// be in non-uniform control flow) and every loop has a small constant bound.

@group(0) @binding(16) var<storage, read> texture_table: array<u32>;
@group(0) @binding(17) var<storage, read> texture_texels: array<u32>;
// One bit a page of the paged textures: set by every fetch from the page
// (gpu/texture_pages.rs reads it to load what lookups need).
@group(0) @binding(32) var<storage, read_write> texture_pages: array<atomic<u32>>;

const RSL_TEX_HEADER: u32 = 4u;
const RSL_TEX_RECORD: u32 = 8u;
const RSL_TEX_LEVEL: u32 = 4u;
// texture_pages.rs LEVEL_PAGED, NOT_RESIDENT, TILE_WIDTH, PAGE_WORDS.
const RSL_TEX_LEVEL_PAGED: u32 = 0x80000000u;
const RSL_TEX_NOT_RESIDENT: u32 = 0xffffffffu;
const RSL_TEX_TILE_WIDTH: u32 = 64u;
const RSL_TEX_PAGE_WORDS: u32 = 8192u;
// The search bound, texture.rs MAX_TEXTURES.
const RSL_TEX_MAX_TEXTURES: u32 = 4096u;
// The most taps a lookup takes, texture.rs MAX_TAPS.
const RSL_TEX_MAX_TAPS: u32 = 16u;
// FNV-1a 32 of the filter names; any other name (or 0) is gaussian.
const RSL_TEX_FILTER_BOX: u32 = 0x70c67e32u;
const RSL_TEX_FILTER_TRIANGLE: u32 = 0x05025085u;
const RSL_TEX_FILTER_DISK: u32 = 0x456040a4u;
// The shadow-map format, texture_pack.rs FORMAT_DEPTH.
const RSL_TEX_FORMAT_DEPTH: u32 = 3u;
// The most samples (a side of the sample grid squared) one shadow lookup
// takes, texture.rs MAX_SHADOW_SIDE.
const RSL_SHADOW_MAX_SIDE: u32 = 8u;

struct RslTexRecord {
    found: bool,
    // records visited by the search (loop iterations, for the budget)
    visited: u32,
    channels: u32,
    format: u32,
    levels: u32,
    // the first level stored whole (0 unless paged)
    tail: u32,
    size: vec2<f32>,
    level_base: u32,
    words: u32,
}

// The first record of hash `name` (found = false if none).
fn rsl_tex_find(name: u32) -> RslTexRecord {
    var rec = RslTexRecord(false, 0u, 0u, 0u, 1u, 0u, vec2<f32>(1.0), 0u, 1u);
    let count = min(texture_table[0], RSL_TEX_MAX_TEXTURES);
    for (var i = 0u; i < RSL_TEX_MAX_TEXTURES; i++) {
        if i >= count {
            break;
        }
        rec.visited = i + 1u;
        let r = RSL_TEX_HEADER + i * RSL_TEX_RECORD;
        if texture_table[r] == name {
            rec.found = true;
            rec.channels = texture_table[r + 1u];
            rec.format = texture_table[r + 2u];
            rec.levels = max(texture_table[r + 3u] & 0xffffu, 1u);
            rec.tail = texture_table[r + 3u] >> 16u;
            rec.size = vec2<f32>(f32(texture_table[r + 4u]), f32(texture_table[r + 5u]));
            rec.level_base = texture_table[r + 6u];
            rec.words = texture_table[r + 7u];
            break;
        }
    }
    return rec;
}

fn rsl_tex_texel(rec: RslTexRecord, i: u32) -> vec4<f32> {
    let w0 = texture_texels[i];
    if rec.format == 0u {
        return unpack4x8unorm(w0);
    }
    if rec.format == RSL_TEX_FORMAT_DEPTH {
        return vec4<f32>(bitcast<f32>(w0), 0.0, 0.0, 0.0);
    }
    var w1 = 0u;
    if rec.words == 2u {
        w1 = texture_texels[i + 1u];
    }
    if rec.format == 1u {
        return vec4<f32>(unpack2x16unorm(w0), unpack2x16unorm(w1));
    }
    return vec4<f32>(rsl_tex_half(w0), rsl_tex_half(w0 >> 16u), rsl_tex_half(w1), rsl_tex_half(w1 >> 16u));
}

// The IEEE half in the low 16 bits of h, exactly. By hand rather than
// unpack2x16float, which naga validates only with the
// SHADER_FLOAT16_IN_FLOAT32 capability.
fn rsl_tex_half(h: u32) -> f32 {
    let sign = (h & 0x8000u) << 16u;
    let e = (h >> 10u) & 0x1fu;
    let m = h & 0x3ffu;
    if e == 0u {
        // zero or subnormal: m 2^-24
        return bitcast<f32>(sign | bitcast<u32>(f32(m) * (1.0 / 16777216.0)));
    }
    if e == 31u {
        return bitcast<f32>(sign | 0x7f800000u | (m << 13u));
    }
    return bitcast<f32>(sign | ((e + 112u) << 23u) | (m << 13u));
}

// i modulo n into [0, n), for any i (NaN coordinates end up somewhere valid).
fn rsl_tex_wrap(i: i32, n: u32) -> u32 {
    let m = i32(n);
    return u32(((i % m) + m) % m);
}

// One level's record: [width, height, first texel word or page-table
// entry, flags (0, or RSL_TEX_LEVEL_PAGED | tiles across)].
struct RslTexLevel {
    w: u32,
    h: u32,
    first: u32,
    flags: u32,
}

fn rsl_tex_level(lr: u32) -> RslTexLevel {
    return RslTexLevel(max(texture_table[lr], 1u), max(texture_table[lr + 1u], 1u), texture_table[lr + 2u], texture_table[lr + 3u]);
}

// Texel (x, y) of `level` (its record lv): stored whole, or through the
// page table, marking the page touched; a page not resident gives the tail
// level's texel at that place (the host loads the page and runs again).
fn rsl_tex_at(rec: RslTexRecord, level: u32, lv: RslTexLevel, x: u32, y: u32) -> vec4<f32> {
    if (lv.flags & RSL_TEX_LEVEL_PAGED) == 0u {
        return rsl_tex_texel(rec, lv.first + (y * lv.w + x) * rec.words);
    }
    let th = RSL_TEX_PAGE_WORDS / RSL_TEX_TILE_WIDTH / rec.words;
    let across = lv.flags & ~RSL_TEX_LEVEL_PAGED;
    let entry = lv.first + (y / th) * across + x / RSL_TEX_TILE_WIDTH;
    let page = entry - texture_table[2];
    let bit = 1u << (page & 31u);
    if (atomicLoad(&texture_pages[page >> 5u]) & bit) == 0u {
        atomicOr(&texture_pages[page >> 5u], bit);
    }
    let slot = texture_table[entry];
    if slot != RSL_TEX_NOT_RESIDENT {
        return rsl_tex_texel(rec, slot + ((y % th) * RSL_TEX_TILE_WIDTH + x % RSL_TEX_TILE_WIDTH) * rec.words);
    }
    let tail = rsl_tex_level(rec.level_base + rec.tail * RSL_TEX_LEVEL);
    let shift = min(rec.tail - min(level, rec.tail), 31u);
    let tx = min(x >> shift, tail.w - 1u);
    let ty = min(y >> shift, tail.h - 1u);
    return rsl_tex_texel(rec, tail.first + (ty * tail.w + tx) * rec.words);
}

// Bilinear at one level; clamp_t clamps t (lat-long maps) instead of
// wrapping it.
fn rsl_tex_bilinear(rec: RslTexRecord, level: u32, st: vec2<f32>, clamp_t: bool) -> vec4<f32> {
    let lv = rsl_tex_level(rec.level_base + level * RSL_TEX_LEVEL);
    let w = lv.w;
    let h = lv.h;
    let s = st.x - floor(st.x);
    var t = st.y - floor(st.y);
    if clamp_t {
        t = clamp(st.y, 0.0, 1.0);
    }
    let x = s * f32(w) - 0.5;
    let y = t * f32(h) - 0.5;
    let xf = floor(x);
    let yf = floor(y);
    let fx = x - xf;
    let fy = y - yf;
    let x0 = rsl_tex_wrap(i32(xf), w);
    let x1 = rsl_tex_wrap(i32(xf) + 1, w);
    var y0 = rsl_tex_wrap(i32(yf), h);
    var y1 = rsl_tex_wrap(i32(yf) + 1, h);
    if clamp_t {
        y0 = u32(clamp(i32(yf), 0, i32(h) - 1));
        y1 = u32(clamp(i32(yf) + 1, 0, i32(h) - 1));
    }
    let v00 = rsl_tex_at(rec, level, lv, x0, y0);
    let v10 = rsl_tex_at(rec, level, lv, x1, y0);
    let v01 = rsl_tex_at(rec, level, lv, x0, y1);
    let v11 = rsl_tex_at(rec, level, lv, x1, y1);
    let top = v00 + (v10 - v00) * fx;
    let bottom = v01 + (v11 - v01) * fx;
    return top + (bottom - top) * fy;
}

fn rsl_tex_trilinear(rec: RslTexRecord, st: vec2<f32>, lod: f32, clamp_t: bool) -> vec4<f32> {
    let l0f = floor(lod);
    let f = lod - l0f;
    let l0 = min(u32(l0f), rec.levels - 1u);
    var v = rsl_tex_bilinear(rec, l0, st, clamp_t);
    if f > 0.0 {
        let v1 = rsl_tex_bilinear(rec, min(l0 + 1u, rec.levels - 1u), st, clamp_t);
        v = v + (v1 - v) * f;
    }
    return v;
}

// The weight of a tap at u in (-1, 1) along the footprint's major axis.
fn rsl_tex_weight(kind: u32, u: f32) -> f32 {
    switch kind {
        case RSL_TEX_FILTER_BOX: {
            return 1.0;
        }
        case RSL_TEX_FILTER_TRIANGLE: {
            return 1.0 - abs(u);
        }
        case RSL_TEX_FILTER_DISK: {
            return sqrt(max(1.0 - u * u, 0.0));
        }
        default: {
            return exp(-2.0 * u * u);
        }
    }
}

// The footprint centred at c with axes a, b (st units, width applied),
// convolved with a box of opts.blur: its second moments (times 12, in
// level-0 texels) give a major width along `dir` and a minor width; up to
// RSL_TEX_MAX_TAPS trilinear taps spread over the major width at the level
// of max(minor, major / taps), weighted by the filter.
fn rsl_tex_filter(rec: RslTexRecord, c: vec2<f32>, a: vec2<f32>, b: vec2<f32>, opts: RslTexOpts, clamp_t: bool) -> vec4<f32> {
    let lim = vec2<f32>(1e8);
    let sz = rec.size;
    let ta = clamp(a * sz, -lim, lim);
    let tb = clamp(b * sz, -lim, lim);
    let bl = clamp(abs(opts.blur) * sz, vec2<f32>(0.0), lim);
    let p = bl.x * bl.x;
    let q = bl.y * bl.y;
    let ca = ta.x * ta.x + tb.x * tb.x + p;
    let cc = ta.y * ta.y + tb.y * tb.y + q;
    let cb = ta.x * ta.y + tb.x * tb.y;
    // The determinant as a sum of non-negative terms (no cancellation).
    let cr = ta.x * tb.y - ta.y * tb.x;
    let det = cr * cr + p * (ta.y * ta.y + tb.y * tb.y) + q * (ta.x * ta.x + tb.x * tb.x) + p * q;
    let d = 0.5 * (ca - cc);
    let r = sqrt(d * d + cb * cb);
    let l1 = 0.5 * (ca + cc) + r;
    var l2 = 0.0;
    if l1 > 0.0 {
        l2 = det / l1;
    }
    let major = sqrt(l1);
    let minor = sqrt(max(l2, 0.0));
    var dir = vec2<f32>(cb, r - d);
    if d >= 0.0 {
        dir = vec2<f32>(d + r, cb);
    }
    let len = length(dir);
    if len > 0.0 {
        dir = dir / len;
    } else {
        dir = vec2<f32>(1.0, 0.0);
    }
    // Taps no further apart than the minor width or a texel; the slack keeps
    // a round footprint at one tap despite rounding.
    let maxf = f32(RSL_TEX_MAX_TAPS);
    var taps = clamp(ceil(major / max(minor, 1.0) - 0.01), 1.0, maxf);
    taps = max(taps, clamp(floor(opts.samples), 1.0, maxf));
    let n = clamp(u32(taps), 1u, RSL_TEX_MAX_TAPS);
    let nf = f32(n);
    let size = max(minor, major / nf);
    let lod = clamp(log2(max(size, 1.0)), 0.0, f32(rec.levels - 1u));
    var acc = vec4<f32>(0.0);
    var wsum = 0.0;
    for (var k = 0u; k < RSL_TEX_MAX_TAPS; k++) {
        if k >= n {
            break;
        }
        let u = f32(2u * k + 1u) / nf - 1.0;
        let w = rsl_tex_weight(opts.filter_name, u);
        let h = major * 0.5 * u;
        let st = c + dir * h / sz;
        acc += w * rsl_tex_trilinear(rec, st, lod, clamp_t);
        wsum += w;
    }
    return acc / wsum;
}

// Channels channel .. channel + 3 of a filtered texel, fill where the
// texture has none. A grey texture (1 channel, or 2: grey and alpha) read
// from channel 0 gives its grey in x, y and z (w: the alpha, or fill): PRMan
// and Aqsis replicate a one-channel map for a colour lookup, and a float
// lookup (.x) sees the grey either way.
fn rsl_tex_select(v: vec4<f32>, channels: u32, channel: u32, fill: f32) -> vec4<f32> {
    if channels <= 2u && channel == 0u {
        var w = fill;
        if channels == 2u {
            w = v.y;
        }
        return vec4<f32>(v.x, v.x, v.x, w);
    }
    var res = vec4<f32>(fill);
    for (var k = 0u; k < 4u; k++) {
        if k < channels && channel < channels - k {
            res[k] = v[channel + k];
        }
    }
    return res;
}

// The loop iterations of a lookup go into ctx.iterations, which the
// megakernel's back-edge budget counts: the search, the taps, the channels.
fn rsl_tex_count(ctx: ptr<function, ShadingContext>, rec: RslTexRecord) {
    (*ctx).iterations += rec.visited + select(0u, RSL_TEX_MAX_TAPS + 4u, rec.found);
}

// texture(): the footprint is the parallelogram from corner 0 with axes
// corner 1 - corner 0 and corner 3 - corner 0 scaled by opts.width, centred
// at the corners' mean. opts.bias (for shadow maps) is ignored.
fn rsl_texture(ctx: ptr<function, ShadingContext>, name: u32, channel: u32, st: RslQuad, opts: RslTexOpts) -> vec4<f32> {
    let rec = rsl_tex_find(name);
    rsl_tex_count(ctx, rec);
    if !rec.found {
        return vec4<f32>(opts.fill);
    }
    let c = vec2<f32>(dot(st.s, vec4<f32>(0.25)), dot(st.t, vec4<f32>(0.25)));
    let a = vec2<f32>(st.s.y - st.s.x, st.t.y - st.t.x) * opts.width;
    let b = vec2<f32>(st.s.w - st.s.x, st.t.w - st.t.x) * opts.width;
    return rsl_tex_select(rsl_tex_filter(rec, c, a, b, opts, false), rec.channels, channel, opts.fill);
}

// atan of r in [0, 1]: halved once (atan r = 2 atan(r / (1 + sqrt(1 +
// r^2))), leaving |z| <= tan(pi/8)) and summed to z^15, truncation error
// < 4e-8. By hand because Vulkan lets atan/acos be loose: with lavapipe's
// built-ins, environment lookups in tests/texture_filter.rs were off from
// the f64 reference by up to 5e-4 (relative); with these, by < 1e-6.
fn rsl_tex_atan01(r: f32) -> f32 {
    let z = r / (1.0 + sqrt(1.0 + r * r));
    let z2 = z * z;
    var p = -1.0 / 15.0;
    p = p * z2 + 1.0 / 13.0;
    p = p * z2 - 1.0 / 11.0;
    p = p * z2 + 1.0 / 9.0;
    p = p * z2 - 1.0 / 7.0;
    p = p * z2 + 1.0 / 5.0;
    p = p * z2 - 1.0 / 3.0;
    p = p * z2 + 1.0;
    return 2.0 * z * p;
}

// atan2(y, x) in [-pi, pi]; 0 for (0, 0).
fn rsl_tex_atan2(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let hi = max(ax, ay);
    if !(hi > 0.0) {
        return 0.0;
    }
    var a = rsl_tex_atan01(min(ax, ay) / hi);
    if ay > ax {
        a = 0.5 * RSL_PI - a;
    }
    if x < 0.0 {
        a = RSL_PI - a;
    }
    if y < 0.0 {
        a = -a;
    }
    return a;
}

// A direction's (s, t) in a lat-long map, RISpec MakeLatLongEnvironment: s
// = longitude / 2pi measured from +x towards +y, t = 0 at +z (the image's
// top row) to 1 at -z (t = colatitude / pi, as atan2, which stays accurate
// at the poles). The zero vector maps to (0, 0.5).
fn rsl_tex_latlong(d: vec3<f32>) -> vec2<f32> {
    let m = max(max(abs(d.x), abs(d.y)), abs(d.z));
    if !(m > 0.0) || m > 3.0e38 {
        return vec2<f32>(0.0, 0.5);
    }
    let n = d / m;
    let s = rsl_tex_atan2(n.y, n.x) / (2.0 * RSL_PI);
    return vec2<f32>(s - floor(s), rsl_tex_atan2(length(n.xy), n.z) / RSL_PI);
}

// environment(): the four directions go to lat-long (s, t), corners 1-3
// unwrapped in s to within half a turn of corner 0; filtered as texture()
// but with t clamped at the poles rather than wrapped.
fn rsl_environment(ctx: ptr<function, ShadingContext>, name: u32, channel: u32, dirs: RslDirQuad, opts: RslTexOpts) -> vec4<f32> {
    let rec = rsl_tex_find(name);
    rsl_tex_count(ctx, rec);
    if !rec.found {
        return vec4<f32>(opts.fill);
    }
    let st0 = rsl_tex_latlong(dirs.d0);
    let st1 = rsl_tex_latlong(dirs.d1);
    let st2 = rsl_tex_latlong(dirs.d2);
    let st3 = rsl_tex_latlong(dirs.d3);
    let e = vec3<f32>(st1.x, st2.x, st3.x) - st0.x;
    let ds = e - floor(e + 0.5);
    let c = vec2<f32>(st0.x + (ds.x + ds.y + ds.z) * 0.25, (st0.y + st1.y + st2.y + st3.y) * 0.25);
    let a = vec2<f32>(ds.x, st1.y - st0.y) * opts.width;
    let b = vec2<f32>(ds.z, st3.y - st0.y) * opts.width;
    return rsl_tex_select(rsl_tex_filter(rec, c, a, b, opts, true), rec.channels, channel, opts.fill);
}

// A shadow map's occlusion at texel coordinates `xy` (st times the size)
// of a point at light-camera depth z: the four nearest texels' tests (the
// point behind the depth stored: 1) weighted bilinearly (percentage-closer
// filtering); texels off the map are lit.
fn rsl_shadow_pcf(w: u32, h: u32, first: u32, xy: vec2<f32>, z: f32) -> f32 {
    let lim = vec2<f32>(1e8);
    let p = clamp(xy - 0.5, -lim, lim);
    let f = floor(p);
    let fr = p - f;
    var occ = array<f32, 4>(0.0, 0.0, 0.0, 0.0);
    for (var k = 0u; k < 4u; k++) {
        let x = i32(f.x) + i32(k & 1u);
        let y = i32(f.y) + i32(k >> 1u);
        if x >= 0 && y >= 0 && x < i32(w) && y < i32(h) {
            let d = bitcast<f32>(texture_texels[first + u32(y) * w + u32(x)]);
            occ[k] = select(0.0, 1.0, z > d);
        }
    }
    let top = occ[0] + (occ[1] - occ[0]) * fr.x;
    let bottom = occ[2] + (occ[3] - occ[2]) * fr.x;
    return top + (bottom - top) * fr.y;
}

// (s, t, depth, w) of a current-space point in shadow map `rows` (s, t: 0
// to 1 over the map, t down; depth: the light camera's z).
fn rsl_shadow_project(rows: u32, p: vec3<f32>) -> vec4<f32> {
    var h = vec4<f32>(0.0);
    for (var r = 0u; r < 4u; r++) {
        let m = vec4<f32>(bitcast<f32>(texture_texels[rows + 4u * r]), bitcast<f32>(texture_texels[rows + 4u * r + 1u]), bitcast<f32>(texture_texels[rows + 4u * r + 2u]), bitcast<f32>(texture_texels[rows + 4u * r + 3u]));
        h[r] = dot(m.xyz, p) + m.w;
    }
    if !(h.w > 0.0) {
        return vec4<f32>(0.0, 0.0, h.z, h.w);
    }
    return vec4<f32>(0.5 + 0.5 * h.x / h.w, 0.5 - 0.5 * h.y / h.w, h.z, h.w);
}

// shadow(): the fraction of the footprint in shadow (0 lit, 1 shadowed).
// The footprint is the points' mean, its depth the mean's, its axes corner
// 1 - corner 0 and corner 3 - corner 0 in (s, t) times opts.width, widened
// by opts.blur (s, t units); it is covered by a k x k grid of samples (k²
// at least opts.samples, k at most RSL_SHADOW_MAX_SIDE), each a bilinear
// percentage-closer test of depth - opts.bias (the frame's Option "shadow"
// "bias", else 0, where the call gives none). A point behind the light's
// camera, or a map that is missing or not a shadow map, is lit (the host
// warns for the latter).
fn rsl_shadow(ctx: ptr<function, ShadingContext>, name: u32, channel: u32, points: RslDirQuad, opts: RslTexOpts) -> f32 {
    let rec = rsl_tex_find(name);
    (*ctx).iterations += rec.visited;
    if !rec.found || rec.format != RSL_TEX_FORMAT_DEPTH {
        return 0.0;
    }
    let level = texture_table[rec.level_base + 3u];
    let w = texture_table[rec.level_base];
    let h = texture_table[rec.level_base + 1u];
    let first = texture_table[rec.level_base + 2u];
    let c = rsl_shadow_project(level, (points.d0 + points.d1 + points.d2 + points.d3) * 0.25);
    if !(c.w > 0.0) {
        return 0.0;
    }
    var corner = array<vec2<f32>, 3>(c.xy, c.xy, c.xy);
    let pts = array<vec3<f32>, 3>(points.d0, points.d1, points.d3);
    for (var k = 0u; k < 3u; k++) {
        let q = rsl_shadow_project(level, pts[k]);
        if q.w > 0.0 {
            corner[k] = q.xy;
        }
    }
    let a = (corner[1] - corner[0]) * opts.width;
    let b = (corner[2] - corner[0]) * opts.width;
    let side = clamp(u32(ceil(sqrt(clamp(opts.samples, 1.0, 64.0)) - 1e-3)), 1u, RSL_SHADOW_MAX_SIDE);
    var bias = opts.bias;
    if bias == RSL_TEX_BIAS_UNSET {
        bias = rsl_shadow_default_bias(ctx);
    }
    let z = c.z - bias;
    let size = vec2<f32>(f32(w), f32(h));
    var occluded = 0.0;
    for (var i = 0u; i < RSL_SHADOW_MAX_SIDE * RSL_SHADOW_MAX_SIDE; i++) {
        if i >= side * side {
            break;
        }
        let u = (f32(i % side) + 0.5) / f32(side) - 0.5;
        let v = (f32(i / side) + 0.5) / f32(side) - 0.5;
        let st = c.xy + u * a + v * b + vec2<f32>(u, v) * opts.blur;
        // a sample whose place is not finite (corners at the eye plane) is
        // lit; by the bits, as a compiler may assume there is no NaN
        let bits = bitcast<vec2<u32>>(st) & vec2<u32>(0x7f800000u);
        if all(bits != vec2<u32>(0x7f800000u)) {
            occluded += rsl_shadow_pcf(w, h, first, st * size, z);
        }
    }
    (*ctx).iterations += side * side * 4u;
    return occluded / f32(side * side);
}

// Hashes of the data names textureinfo() answers (string_hash; the test
// `lookup_hashes_are_the_strings` in pipeline/src/gpu/upload_shading.rs).
const RSL_HASH_RESOLUTION: u32 = 0x1d215c8fu;
const RSL_HASH_CHANNELS: u32 = 0xfbe86875u;
const RSL_HASH_TYPE: u32 = 0x5127f14du;
const RSL_HASH_EXISTS: u32 = 0x3bbe55bdu;
const RSL_HASH_TEXTURE: u32 = 0x3c6468f4u;
const RSL_HASH_SHADOW: u32 = 0x3a43c561u;
const RSL_HASH_SHADOW_BIAS: u32 = 0x5ba38ff0u;

// textureinfo(): what the texture record `name` says of `data` (its
// name's hash) into `out`: 1 when known, else 0.
fn rsl_textureinfo(name: u32, data: u32, out: ptr<function, array<f32, 16>>) -> f32 {
    let rec = rsl_tex_find(name);
    if !rec.found {
        return 0.0;
    }
    switch data {
        case RSL_HASH_RESOLUTION: {
            (*out)[0] = rec.size.x;
            (*out)[1] = rec.size.y;
        }
        case RSL_HASH_CHANNELS: {
            (*out)[0] = f32(rec.channels);
        }
        case RSL_HASH_TYPE: {
            (*out)[0] = bitcast<f32>(select(RSL_HASH_TEXTURE, RSL_HASH_SHADOW, rec.format == RSL_TEX_FORMAT_DEPTH));
        }
        case RSL_HASH_EXISTS: {
            (*out)[0] = 1.0;
        }
        default: {
            return 0.0;
        }
    }
    return 1.0;
}
