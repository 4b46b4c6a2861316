//! The CPU reference of the texture filter that `shaders/texture.wgsl`
//! implements, in f64 on the same packed data.
//!
//! See [`sample_texture`]: an anisotropic footprint (the covariance of the
//! st parallelogram plus the blur, in level-0 texel units) is covered by up
//! to [`MAX_TAPS`] trilinear taps along its major axis, weighted by the
//! filter. The WGSL computes in f32, this reference in f64 on the same packed
//! data; `tests/texture_filter.rs` checks that they agree.

use crate::gpu::texture_pack::*;
use crate::gpu::texture_pages::{tile_height, LEVEL_PAGED, NOT_RESIDENT, TILE_WIDTH};

/// The options of a lookup: a mirror of WGSL's `RslTexOpts`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexOpts {
    /// (sblur, tblur), in s and t units.
    pub blur: [f32; 2],
    /// (swidth, twidth): multiply the footprint's axes.
    pub width: [f32; 2],
    /// The least number of taps (at most [`MAX_TAPS`]).
    pub samples: f32,
    /// For shadow maps; texture and environment lookups ignore it.
    pub bias: f32,
    /// The value of channels the texture lacks, and of a missing texture.
    pub fill: f32,
    /// [`string_hash`] of the filter name; 0 is the default (gaussian).
    pub filter: u32,
}

impl Default for TexOpts {
    /// As `rsl_tex_opts()` in context.wgsl.
    fn default() -> TexOpts {
        TexOpts {
            blur: [0.0; 2],
            width: [1.0; 2],
            samples: 1.0,
            bias: 0.0,
            fill: 0.0,
            filter: 0,
        }
    }
}

/// One texture's record in a packed table.
#[derive(Clone, Copy, Debug)]
struct Record {
    channels: u32,
    format: u32,
    levels: u32,
    /// The first level stored whole (0 unless the texture is paged).
    tail: u32,
    width: u32,
    height: u32,
    level_base: usize,
    words: u32,
}

fn find(buffers: &TextureBuffers, name: u32) -> Option<Record> {
    let t = &buffers.table;
    let count = (*t.first()? as usize).min(MAX_TEXTURES);
    (0..count).find_map(|i| {
        let r = t.get(HEADER_WORDS + i * RECORD_WORDS..HEADER_WORDS + (i + 1) * RECORD_WORDS)?;
        (r[0] == name).then_some(Record {
            channels: r[1],
            format: r[2],
            levels: (r[3] & 0xffff).max(1),
            tail: r[3] >> 16,
            width: r[4],
            height: r[5],
            level_base: r[6] as usize,
            words: r[7],
        })
    })
}

/// Picks channels `channel..channel + 4` of a filtered texel, `fill` where
/// the texture has none. A grey texture (1 channel, or 2: grey and alpha)
/// read from channel 0 gives its grey in x, y and z (w: the alpha, or
/// fill), as PRMan and Aqsis replicate a one-channel map for a colour
/// lookup; a float lookup reads x, so it sees the grey either way.
fn select(v: [f64; 4], channels: u32, channel: u32, fill: f32) -> [f32; 4] {
    if channels <= 2 && channel == 0 {
        let w = if channels == 2 { v[1] } else { fill as f64 };
        return [v[0] as f32, v[0] as f32, v[0] as f32, w as f32];
    }
    let mut out = [fill; 4];
    for (k, o) in out.iter_mut().enumerate() {
        if (k as u32) < channels && channel < channels - k as u32 {
            *o = v[(channel as usize) + k] as f32;
        }
    }
    out
}

fn bilinear(b: &TextureBuffers, r: &Record, level: u32, st: [f64; 2], clamp_t: bool) -> [f64; 4] {
    let lr = r.level_base + level as usize * LEVEL_WORDS;
    let word = |i: usize| b.table.get(lr + i).copied().unwrap_or(0);
    let (w, h) = (word(0).max(1), word(1).max(1));
    let off = lr;
    let s = st[0] - st[0].floor();
    let t = if clamp_t {
        st[1].clamp(0.0, 1.0)
    } else {
        st[1] - st[1].floor()
    };
    let (x, y) = (s * w as f64 - 0.5, t * h as f64 - 0.5);
    let (xf, yf) = (x.floor(), y.floor());
    let (fx, fy) = (x - xf, y - yf);
    let wrap = |i: i64, n: u32| i.rem_euclid(n as i64) as usize;
    let (x0, x1) = (wrap(xf as i64, w), wrap(xf as i64 + 1, w));
    let (y0, y1) = if clamp_t {
        let c = |i: i64| i.clamp(0, h as i64 - 1) as usize;
        (c(yf as i64), c(yf as i64 + 1))
    } else {
        (wrap(yf as i64, h), wrap(yf as i64 + 1, h))
    };
    let texel = |x: usize, y: usize| texel_at(b, r, level, off, x as u32, y as u32);
    let (v00, v10, v01, v11) = (texel(x0, y0), texel(x1, y0), texel(x0, y1), texel(x1, y1));
    let mut out = [0.0; 4];
    for k in 0..4 {
        let top = v00[k] + (v10[k] - v00[k]) * fx;
        let bottom = v01[k] + (v11[k] - v01[k]) * fx;
        out[k] = top + (bottom - top) * fy;
    }
    out
}

/// Texel (x, y) of `level` (its record at `lr`), as texture.wgsl's
/// `rsl_tex_at`: stored whole, or through the page table; a page not
/// resident gives the tail level's texel at that place.
fn texel_at(b: &TextureBuffers, r: &Record, level: u32, lr: usize, x: u32, y: u32) -> [f64; 4] {
    let word = |i: usize| b.table.get(i).copied().unwrap_or(0);
    let (w, flags) = (word(lr).max(1), word(lr + 3));
    let at = |first: u32, x: u32, y: u32, w: u32| {
        decode(
            r.format,
            &b.texels,
            first as usize + (y as usize * w as usize + x as usize) * r.words as usize,
            r.words,
        )
    };
    if flags & LEVEL_PAGED == 0 {
        return at(word(lr + 2), x, y, w);
    }
    let th = tile_height(r.words);
    let across = flags & !LEVEL_PAGED;
    let entry = word(lr + 2) as usize + (y / th * across + x / TILE_WIDTH) as usize;
    match word(entry) {
        NOT_RESIDENT => {
            let tl = r.level_base + r.tail as usize * LEVEL_WORDS;
            let shift = r.tail.saturating_sub(level).min(31);
            let (tw, th) = (word(tl).max(1), word(tl + 1).max(1));
            at(
                word(tl + 2),
                (x >> shift).min(tw - 1),
                (y >> shift).min(th - 1),
                tw,
            )
        }
        slot => at(slot, x % TILE_WIDTH, y % th, TILE_WIDTH),
    }
}

fn trilinear(b: &TextureBuffers, r: &Record, st: [f64; 2], lod: f64, clamp_t: bool) -> [f64; 4] {
    let l0f = lod.floor();
    let f = lod - l0f;
    let l0 = (l0f as u32).min(r.levels - 1);
    let mut v = bilinear(b, r, l0, st, clamp_t);
    if f > 0.0 {
        let v1 = bilinear(b, r, (l0 + 1).min(r.levels - 1), st, clamp_t);
        for k in 0..4 {
            v[k] += (v1[k] - v[k]) * f;
        }
    }
    v
}

const HASH_BOX: u32 = 0x70c6_7e32;
const HASH_TRIANGLE: u32 = 0x0502_5085;
const HASH_DISK: u32 = 0x4560_40a4;

/// The weight of a tap at u in (-1, 1) along the major axis.
fn tap_weight(filter: u32, u: f64) -> f64 {
    match filter {
        HASH_BOX => 1.0,
        HASH_TRIANGLE => 1.0 - u.abs(),
        HASH_DISK => (1.0 - u * u).max(0.0).sqrt(),
        _ => (-2.0 * u * u).exp(),
    }
}

/// Filters the footprint centred at `c` with axes `a`, `b` (st units,
/// already scaled by the width); see [`sample_texture`].
fn filter(
    b: &TextureBuffers,
    r: &Record,
    c: [f64; 2],
    a: [f64; 2],
    e: [f64; 2],
    opts: &TexOpts,
    clamp_t: bool,
) -> [f64; 4] {
    const LIM: f64 = 1e8;
    let sz = [r.width as f64, r.height as f64];
    let ta = [
        (a[0] * sz[0]).clamp(-LIM, LIM),
        (a[1] * sz[1]).clamp(-LIM, LIM),
    ];
    let tb = [
        (e[0] * sz[0]).clamp(-LIM, LIM),
        (e[1] * sz[1]).clamp(-LIM, LIM),
    ];
    let bl = [
        (opts.blur[0].abs() as f64 * sz[0]).clamp(0.0, LIM),
        (opts.blur[1].abs() as f64 * sz[1]).clamp(0.0, LIM),
    ];
    let (p, q) = (bl[0] * bl[0], bl[1] * bl[1]);
    // Covariance (times 12) of the parallelogram plus a box of the blur.
    let ca = ta[0] * ta[0] + tb[0] * tb[0] + p;
    let cc = ta[1] * ta[1] + tb[1] * tb[1] + q;
    let cb = ta[0] * ta[1] + tb[0] * tb[1];
    // Its determinant without cancellation: every term is >= 0.
    let cross = ta[0] * tb[1] - ta[1] * tb[0];
    let det = cross * cross
        + p * (ta[1] * ta[1] + tb[1] * tb[1])
        + q * (ta[0] * ta[0] + tb[0] * tb[0])
        + p * q;
    let d = 0.5 * (ca - cc);
    let rr = (d * d + cb * cb).sqrt();
    let l1 = 0.5 * (ca + cc) + rr;
    let l2 = if l1 > 0.0 { det / l1 } else { 0.0 };
    let (major, minor) = (l1.sqrt(), l2.max(0.0).sqrt());
    let dir = if d >= 0.0 { [d + rr, cb] } else { [cb, rr - d] };
    let len = (dir[0] * dir[0] + dir[1] * dir[1]).sqrt();
    let dir = if len > 0.0 {
        [dir[0] / len, dir[1] / len]
    } else {
        [1.0, 0.0]
    };
    // Taps no further apart than the minor width (or a texel): the slack
    // keeps a round footprint at one tap despite rounding.
    let taps = (major / minor.max(1.0) - 0.01)
        .ceil()
        .clamp(1.0, MAX_TAPS as f64);
    let taps = taps.max((opts.samples as f64).floor().clamp(1.0, MAX_TAPS as f64));
    let n = (taps as u32).clamp(1, MAX_TAPS);
    let size = minor.max(major / n as f64);
    let lod = size.max(1.0).log2().clamp(0.0, (r.levels - 1) as f64);
    let mut acc = [0.0; 4];
    let mut wsum = 0.0;
    for k in 0..n {
        let u = (2 * k + 1) as f64 / n as f64 - 1.0;
        let w = tap_weight(opts.filter, u);
        let h = major * 0.5 * u;
        let st = [c[0] + dir[0] * h / sz[0], c[1] + dir[1] * h / sz[1]];
        let v = trilinear(b, r, st, lod, clamp_t);
        for i in 0..4 {
            acc[i] += w * v[i];
        }
        wsum += w;
    }
    acc.map(|x| x / wsum)
}

/// CPU reference of WGSL `rsl_texture`: the texture of hash `name` over the
/// footprint of corners (s[i], t[i]), channels `channel..channel + 4`.
///
/// The footprint is the parallelogram from corner 0 with axes corner 1 -
/// corner 0 and corner 3 - corner 0, each scaled by `opts.width`, centred
/// at the corners' mean, and convolved with a box of `opts.blur` (st units).
/// Its second moments give a major and a minor width (in level-0 texels);
/// `n` = ceil(major / max(minor, 1)) taps (at least `opts.samples`, at most
/// [`MAX_TAPS`]) spread evenly over the major width, each a trilinear
/// lookup at the level of max(minor, major / n), weighted by the filter
/// (gaussian by default, "box", "triangle", "disk"). s and t wrap
/// (periodic); s = t = 0 is the top-left corner of the image.
pub fn sample_texture(
    buffers: &TextureBuffers,
    name: u32,
    channel: u32,
    s: [f32; 4],
    t: [f32; 4],
    opts: &TexOpts,
) -> [f32; 4] {
    let Some(r) = find(buffers, name) else {
        return [opts.fill; 4];
    };
    let (s, t) = (s.map(|x| x as f64), t.map(|x| x as f64));
    let c = [
        (s[0] + s[1] + s[2] + s[3]) * 0.25,
        (t[0] + t[1] + t[2] + t[3]) * 0.25,
    ];
    let (ws, wt) = (opts.width[0] as f64, opts.width[1] as f64);
    let a = [(s[1] - s[0]) * ws, (t[1] - t[0]) * wt];
    let e = [(s[3] - s[0]) * ws, (t[3] - t[0]) * wt];
    select(
        filter(buffers, &r, c, a, e, opts, false),
        r.channels,
        channel,
        opts.fill,
    )
}

/// A direction's (s, t) in a latitude-longitude map, RISpec
/// `MakeLatLongEnvironment`: s = longitude / 2π from +x towards +y, t = 0 at
/// +z (the top row) to 1 at -z (t = colatitude / π). The zero vector (and
/// one not finite) maps to (0, 0.5).
pub fn latlong_st(d: [f64; 3]) -> [f64; 2] {
    let m = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || m > 3.0e38 || d.iter().any(|x| x.is_nan()) {
        return [0.0, 0.5];
    }
    let n = d.map(|x| x / m);
    let s = n[1].atan2(n[0]) / (2.0 * std::f64::consts::PI);
    let t = n[0].hypot(n[1]).atan2(n[2]) / std::f64::consts::PI;
    [s - s.floor(), t]
}

/// CPU reference of WGSL `rsl_environment`: each direction goes to the
/// lat-long map's (s, t) ([`latlong_st`]), corners 1 to 3 unwrapped in s
/// to within half a turn of corner 0, and the footprint is filtered as by
/// [`sample_texture`] except that t clamps at the poles instead of wrapping.
pub fn sample_environment(
    buffers: &TextureBuffers,
    name: u32,
    channel: u32,
    dirs: [[f32; 3]; 4],
    opts: &TexOpts,
) -> [f32; 4] {
    let Some(r) = find(buffers, name) else {
        return [opts.fill; 4];
    };
    let st = dirs.map(|d| latlong_st(d.map(|x| x as f64)));
    let ds = |i: usize| {
        let x = st[i][0] - st[0][0];
        x - (x + 0.5).floor()
    };
    let (ds1, ds2, ds3) = (ds(1), ds(2), ds(3));
    let c = [
        st[0][0] + (ds1 + ds2 + ds3) * 0.25,
        (st[0][1] + st[1][1] + st[2][1] + st[3][1]) * 0.25,
    ];
    let (ws, wt) = (opts.width[0] as f64, opts.width[1] as f64);
    let a = [ds1 * ws, (st[1][1] - st[0][1]) * wt];
    let e = [ds3 * ws, (st[3][1] - st[0][1]) * wt];
    select(
        filter(buffers, &r, c, a, e, opts, true),
        r.channels,
        channel,
        opts.fill,
    )
}

/// A shadow map's (s, t, depth, w) of a current-space point (WGSL
/// `rsl_shadow_project`): `rows` are [`shadow_rows`]' words.
fn shadow_project(rows: &[f64; 16], p: [f64; 3]) -> [f64; 4] {
    let mut h = [0.0; 4];
    for (r, x) in h.iter_mut().enumerate() {
        let m = &rows[4 * r..4 * r + 4];
        *x = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
    }
    if h[3] > 0.0 {
        [0.5 + 0.5 * h[0] / h[3], 0.5 - 0.5 * h[1] / h[3], h[2], h[3]]
    } else {
        [0.0, 0.0, h[2], h[3]]
    }
}

/// CPU reference of WGSL `rsl_shadow`: the fraction of the footprint in
/// shadow (0 lit, 1 shadowed). The footprint is centred at the points'
/// mean (its depth the mean's), its axes corner 1 minus corner 0 and
/// corner 3 minus corner 0 in (s, t) times the width, widened by the blur; a k × k grid
/// of samples (k² >= samples, k <= [`crate::texture::MAX_SHADOW_SIDE`])
/// covers it, each a bilinear percentage-closer test of depth - bias
/// against the four nearest texels (off the map: lit). A missing map, one
/// that is not a shadow map, or a point behind the light's camera is lit.
pub fn sample_shadow(
    buffers: &TextureBuffers,
    name: u32,
    points: [[f32; 3]; 4],
    opts: &TexOpts,
) -> f32 {
    let Some(r) = find(buffers, name).filter(|r| r.format == FORMAT_DEPTH) else {
        return 0.0;
    };
    let word = |i: usize| buffers.table.get(r.level_base + i).copied().unwrap_or(0);
    let (w, h, first, at) = (word(0), word(1), word(2) as usize, word(3) as usize);
    let mut rows = [0.0f64; 16];
    for (k, x) in rows.iter_mut().enumerate() {
        *x = f32::from_bits(buffers.texels.get(at + k).copied().unwrap_or(0)) as f64;
    }
    let p = points.map(|q| q.map(|x| x as f64));
    let mean = [0, 1, 2].map(|j| (p[0][j] + p[1][j] + p[2][j] + p[3][j]) * 0.25);
    let c = shadow_project(&rows, mean);
    if c[3] <= 0.0 || c[3].is_nan() {
        return 0.0;
    }
    let corner = [p[0], p[1], p[3]].map(|q| {
        let s = shadow_project(&rows, q);
        if s[3] > 0.0 {
            [s[0], s[1]]
        } else {
            [c[0], c[1]]
        }
    });
    let width = opts.width.map(|x| x as f64);
    let a = [0, 1].map(|j| (corner[1][j] - corner[0][j]) * width[j]);
    let b = [0, 1].map(|j| (corner[2][j] - corner[0][j]) * width[j]);
    let samples = (opts.samples as f64).clamp(1.0, 64.0);
    let side = ((samples.sqrt() - 1e-3).ceil() as u32).clamp(1, crate::texture::MAX_SHADOW_SIDE);
    let z = c[2] - opts.bias as f64;
    let depth = |x: i64, y: i64| -> Option<f64> {
        if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
            return None;
        }
        let i = first + y as usize * w as usize + x as usize;
        Some(f32::from_bits(buffers.texels.get(i).copied().unwrap_or(0)) as f64)
    };
    let pcf = |st: [f64; 2]| {
        let (x, y) = (st[0] * w as f64 - 0.5, st[1] * h as f64 - 0.5);
        let (fx, fy) = (x.floor(), y.floor());
        let occ = |dx: i64, dy: i64| match depth(fx as i64 + dx, fy as i64 + dy) {
            Some(d) if z > d => 1.0,
            _ => 0.0,
        };
        let (u, v) = (x - fx, y - fy);
        let top = occ(0, 0) + (occ(1, 0) - occ(0, 0)) * u;
        let bottom = occ(0, 1) + (occ(1, 1) - occ(0, 1)) * u;
        top + (bottom - top) * v
    };
    let blur = opts.blur.map(|x| x as f64);
    let mut occluded = 0.0;
    for i in 0..side * side {
        let u = ((i % side) as f64 + 0.5) / side as f64 - 0.5;
        let v = ((i / side) as f64 + 0.5) / side as f64 - 0.5;
        let st = [0, 1].map(|j| c[j] + u * a[j] + v * b[j] + [u, v][j] * blur[j]);
        // as f32 on the GPU: a place that is not finite is lit
        if st.iter().all(|x| (*x as f32).is_finite()) {
            occluded += pcf(st);
        }
    }
    (occluded / (side * side) as f64) as f32
}
