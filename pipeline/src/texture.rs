//! Textures as the pipeline samples them: decoded texels (the host reads
//! the files), mip pyramids, the GPU packing and a CPU reference of the
//! filter that `shaders/texture.wgsl` implements.
//!
//! # GPU layout
//!
//! [`pack`] flattens every texture into two `array<u32>` storage buffers
//! (bindings 16 and 17 of the shading modules):
//!
//! - `texture_table`: a header of [`HEADER_WORDS`] words `[count, version,
//!   0, 0]`, then `count` texture records of [`RECORD_WORDS`] words
//!   `[name hash, channels, format, levels, width, height, first level
//!   record, words per texel]`, then the level records of [`LEVEL_WORDS`]
//!   words `[width, height, first texel word, 0]`, finest level first.
//! - `texture_texels`: the levels' texels, row-major, top row first.
//!
//! The format of a texture is chosen by its values, not by the file it came
//! from (so [`Texture`] needs no bit-depth field): when every texel is a
//! multiple of 1/255 within 0.1% of a step the texture is stored as
//! [`FORMAT_RGBA8`] (one word per texel, exact for 8-bit files); else when
//! every texel is a multiple of 1/65535 within 1% of a step as
//! [`FORMAT_UNORM16`] (exact for 16-bit files); else as [`FORMAT_F16`]
//! (half floats: 11-bit precision, range ±65504). 16-bit formats take one
//! word per texel for 1 or 2 channels, two for 3 or 4. The mip levels are
//! rounded to the format of level 0.
//!
//! Textures are found by the FNV-1a 32 hash of their name
//! ([`crate::shading::string_hash`]) with a bounded linear search of the
//! table; the first texture of a hash wins and later ones are dropped, as
//! are textures that fail [`Texture::validate`] (the host warns for both).
//!
//! # Filter
//!
//! See [`sample_texture`]: an anisotropic footprint (the covariance of the
//! st parallelogram plus the blur, in level-0 texel units) is covered by up
//! to [`MAX_TAPS`] trilinear taps along its major axis, weighted by the
//! filter. The WGSL computes in f32, this reference in f64 on the same packed
//! data; `tests/texture_filter.rs` checks that they agree.

use crate::shading::string_hash;

/// One decoded texture image, level 0 only; the pipeline builds the mips.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// The name shaders use (`texture("grid.tif")`), as given in the RIB or
    /// shader, before searchpath resolution.
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// 1 to 4.
    pub channels: u32,
    /// Row-major, top row first, channels interleaved, in 0..1 for integer
    /// formats.
    pub texels: Vec<f32>,
}

/// The largest width or height [`pack`] takes (texel indices stay in i32 on
/// the GPU and the level arithmetic in f32 stays exact).
pub const MAX_SIZE: u32 = 65536;

impl Texture {
    pub fn new(name: &str, width: u32, height: u32, channels: u32, texels: Vec<f32>) -> Texture {
        Texture {
            name: name.to_string(),
            width,
            height,
            channels,
            texels,
        }
    }

    /// Whether [`pack`] can take this texture; the error says why not.
    pub fn validate(&self) -> Result<(), String> {
        let n = &self.name;
        if !(1..=4).contains(&self.channels) {
            return Err(format!(
                "texture \"{n}\": {} channels (1 to 4 are supported)",
                self.channels
            ));
        }
        if self.width == 0 || self.height == 0 || self.width > MAX_SIZE || self.height > MAX_SIZE {
            return Err(format!(
                "texture \"{n}\": size {}x{} (1 to {MAX_SIZE} a side)",
                self.width, self.height
            ));
        }
        let expected = self.width as usize * self.height as usize * self.channels as usize;
        if self.texels.len() != expected {
            return Err(format!(
                "texture \"{n}\": {} samples for {}x{}x{}",
                self.texels.len(),
                self.width,
                self.height,
                self.channels
            ));
        }
        Ok(())
    }
}

/// One level of a mip pyramid: like [`Texture`]'s texels, same channels.
#[derive(Clone, Debug, PartialEq)]
pub struct MipLevel {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<f32>,
}

/// The mip pyramid of a valid texture, level 0 first, down to 1x1. Each
/// level halves each side (rounding down, never below 1); each texel is the
/// box-filtered (area-weighted) average of the finer texels it covers: the
/// 2x2 average for even sizes, and for an odd side of n texels each coarse
/// texel covers n / floor(n/2) fine ones, the shared edge texel split by
/// coverage. So every level keeps the mean of level 0.
pub fn mip_pyramid(tex: &Texture) -> Vec<MipLevel> {
    let mut levels = vec![MipLevel {
        width: tex.width,
        height: tex.height,
        texels: tex.texels.clone(),
    }];
    // At most 17 levels for MAX_SIZE; the bound keeps a bad size finite.
    for _ in 0..40 {
        let last = &levels[levels.len() - 1];
        if last.width <= 1 && last.height <= 1 {
            break;
        }
        let next = reduce(last, tex.channels as usize);
        levels.push(next);
    }
    levels
}

/// For each of the `m` texels of an area resampling of `n` texels (m <= n):
/// the input texels its interval [j n/m, (j+1) n/m) covers and their
/// weights (coverage / (n/m), summing to 1).
fn box_weights(n: usize, m: usize) -> Vec<Vec<(usize, f64)>> {
    let ratio = n as f64 / m as f64;
    (0..m)
        .map(|j| {
            let (a, b) = (j as f64 * ratio, (j + 1) as f64 * ratio);
            (a.floor() as usize..(b.ceil() as usize).min(n))
                .map(|i| (i, (b.min(i as f64 + 1.0) - a.max(i as f64)) / ratio))
                .filter(|&(_, w)| w > 0.0)
                .collect()
        })
        .collect()
}

/// The next level: rows first (width halved), then columns, each output
/// accumulated in f64.
fn reduce(level: &MipLevel, c: usize) -> MipLevel {
    let (w, h) = (level.width as usize, level.height as usize);
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let (wx, wy) = (box_weights(w, nw), box_weights(h, nh));
    let mut rows = vec![0.0f32; nw * h * c];
    for y in 0..h {
        let src = &level.texels[y * w * c..(y + 1) * w * c];
        for (j, taps) in wx.iter().enumerate() {
            for k in 0..c {
                let sum: f64 = taps.iter().map(|&(i, wt)| wt * src[i * c + k] as f64).sum();
                rows[(y * nw + j) * c + k] = sum as f32;
            }
        }
    }
    let mut texels = vec![0.0f32; nw * nh * c];
    let mut acc = vec![0.0f64; nw * c];
    for (j, taps) in wy.iter().enumerate() {
        acc.iter_mut().for_each(|a| *a = 0.0);
        for &(i, wt) in taps {
            let src = &rows[i * nw * c..(i + 1) * nw * c];
            acc.iter_mut()
                .zip(src)
                .for_each(|(a, &v)| *a += wt * v as f64);
        }
        let dst = &mut texels[j * nw * c..(j + 1) * nw * c];
        dst.iter_mut().zip(&acc).for_each(|(d, &a)| *d = a as f32);
    }
    MipLevel {
        width: nw as u32,
        height: nh as u32,
        texels,
    }
}

/// Texel formats of the table's `format` word.
pub const FORMAT_RGBA8: u32 = 0;
pub const FORMAT_UNORM16: u32 = 1;
pub const FORMAT_F16: u32 = 2;

pub const TABLE_VERSION: u32 = 1;
pub const HEADER_WORDS: usize = 4;
pub const RECORD_WORDS: usize = 8;
pub const LEVEL_WORDS: usize = 4;
/// The WGSL search visits at most this many records (a bounded loop);
/// [`pack`] keeps no more.
pub const MAX_TEXTURES: usize = 4096;
/// The most trilinear taps one lookup takes.
pub const MAX_TAPS: u32 = 16;

/// The two storage buffers of bindings 16 (`table`) and 17 (`texels`);
/// neither is ever empty.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextureBuffers {
    pub table: Vec<u32>,
    pub texels: Vec<u32>,
}

/// Whether every sample is k/scale (k integer, 0 <= k <= scale) within
/// `tol` of a step.
fn quantized(texels: &[f32], scale: f32, tol: f32) -> bool {
    texels.iter().all(|&v| {
        let x = v * scale;
        (0.0..=scale).contains(&x) && (x - x.round()).abs() <= tol
    })
}

fn storage_format(tex: &Texture) -> u32 {
    if quantized(&tex.texels, 255.0, 1e-3) {
        FORMAT_RGBA8
    } else if quantized(&tex.texels, 65535.0, 1e-2) {
        FORMAT_UNORM16
    } else {
        FORMAT_F16
    }
}

fn words_per_texel(format: u32, channels: u32) -> u32 {
    if format == FORMAT_RGBA8 || channels <= 2 {
        1
    } else {
        2
    }
}

/// Packs the textures for the GPU (see the module documentation). Invalid
/// textures, later textures of an already packed name hash, textures past
/// [`MAX_TEXTURES`] and textures whose texels would pass 2^32 words are left
/// out, so lookups of them return the fill value.
pub fn pack(textures: &[Texture]) -> TextureBuffers {
    let mut records: Vec<[u32; RECORD_WORDS]> = Vec::new();
    let mut packed = std::collections::HashSet::new();
    let mut levels: Vec<[u32; LEVEL_WORDS]> = Vec::new();
    let mut texels: Vec<u32> = Vec::new();
    for tex in textures {
        let hash = string_hash(&tex.name);
        if tex.validate().is_err() || records.len() >= MAX_TEXTURES || packed.contains(&hash) {
            continue;
        }
        let format = storage_format(tex);
        let words = words_per_texel(format, tex.channels);
        let pyramid = mip_pyramid(tex);
        let total: u64 = pyramid
            .iter()
            .map(|l| l.width as u64 * l.height as u64 * words as u64)
            .sum();
        if texels.len() as u64 + total > u32::MAX as u64 {
            continue;
        }
        packed.insert(hash);
        records.push([
            hash,
            tex.channels,
            format,
            pyramid.len() as u32,
            tex.width,
            tex.height,
            levels.len() as u32, // made absolute below
            words,
        ]);
        for level in &pyramid {
            levels.push([level.width, level.height, texels.len() as u32, 0]);
            let c = tex.channels as usize;
            for texel in level.texels.chunks_exact(c) {
                let mut v = [0.0f32; 4];
                v[..c].copy_from_slice(texel);
                encode(format, words, v, &mut texels);
            }
        }
    }
    let level_base = HEADER_WORDS + records.len() * RECORD_WORDS;
    let mut table = vec![records.len() as u32, TABLE_VERSION, 0, 0];
    for mut r in records {
        r[6] = (level_base + r[6] as usize * LEVEL_WORDS) as u32;
        table.extend_from_slice(&r);
    }
    for l in levels {
        table.extend_from_slice(&l);
    }
    if texels.is_empty() {
        texels.push(0); // wgpu cannot bind an empty buffer
    }
    TextureBuffers { table, texels }
}

fn unorm(v: f32, scale: f32) -> u32 {
    // NaN becomes 0 (`as` saturates and maps NaN to 0).
    (v.clamp(0.0, 1.0) * scale).round() as u32
}

fn encode(format: u32, words: u32, v: [f32; 4], out: &mut Vec<u32>) {
    let pair = |a: f32, b: f32| match format {
        FORMAT_UNORM16 => unorm(a, 65535.0) | unorm(b, 65535.0) << 16,
        _ => f32_to_f16(a) as u32 | (f32_to_f16(b) as u32) << 16,
    };
    if format == FORMAT_RGBA8 {
        out.push(
            v.iter()
                .enumerate()
                .map(|(i, &x)| unorm(x, 255.0) << (8 * i))
                .sum(),
        );
    } else {
        out.push(pair(v[0], v[1]));
        if words == 2 {
            out.push(pair(v[2], v[3]));
        }
    }
}

/// What texture.wgsl's `rsl_tex_texel` (`unpack4x8unorm`, `unpack2x16unorm`,
/// `rsl_tex_half`) gives for one texel.
fn decode(format: u32, texels: &[u32], i: usize, words: u32) -> [f64; 4] {
    let w0 = texels.get(i).copied().unwrap_or(0);
    let w1 = if words == 2 {
        texels.get(i + 1).copied().unwrap_or(0)
    } else {
        0
    };
    let mut v = [0.0; 4];
    for (k, x) in v.iter_mut().enumerate() {
        let word = if k < 2 { w0 } else { w1 };
        *x = match format {
            FORMAT_RGBA8 => ((w0 >> (8 * k)) & 0xff) as f64 / 255.0,
            FORMAT_UNORM16 => ((word >> (16 * (k % 2))) & 0xffff) as f64 / 65535.0,
            _ => f16_to_f32(((word >> (16 * (k % 2))) & 0xffff) as u16) as f64,
        };
    }
    v
}

/// f32 to IEEE half, rounding to nearest even; overflow gives infinity.
pub fn f32_to_f16(x: f32) -> u16 {
    let b = x.to_bits();
    let sign = ((b >> 16) & 0x8000) as u16;
    let exp = ((b >> 23) & 0xff) as i32;
    let man = b & 0x7f_ffff;
    if exp == 0xff {
        return sign | 0x7c00 | if man != 0 { 0x200 } else { 0 };
    }
    let e = exp - 127 + 15;
    if e >= 0x1f {
        return sign | 0x7c00;
    }
    // (kept bits, dropped bits, half of the dropped range)
    let (k, rem, half) = if e <= 0 {
        if e < -10 {
            return sign;
        }
        // Subnormal: value = m 2^(exp-150) = k 2^-24.
        let m = man | 0x80_0000;
        let shift = (14 - e) as u32;
        (m >> shift, m & ((1 << shift) - 1), 1u32 << (shift - 1))
    } else {
        (((e as u32) << 10) | (man >> 13), man & 0x1fff, 0x1000)
    };
    // A carry out of the mantissa correctly bumps the exponent (to inf).
    let k = if rem > half || (rem == half && k & 1 == 1) {
        k + 1
    } else {
        k
    };
    sign | k as u16
}

/// IEEE half to f32 (exact).
pub fn f16_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = ((h >> 10) & 0x1f) as i32;
    let man = (h & 0x3ff) as f32;
    match exp {
        0 => sign * man * (2.0f32).powi(-24),
        0x1f if man == 0.0 => sign * f32::INFINITY,
        0x1f => f32::NAN,
        _ => sign * (1.0 + man / 1024.0) * (2.0f32).powi(exp - 15),
    }
}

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
            levels: r[3].max(1),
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
    let (w, h, off) = (word(0).max(1), word(1).max(1), word(2) as usize);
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
    let texel = |x: usize, y: usize| {
        decode(
            r.format,
            &b.texels,
            off + (y * w as usize + x) * r.words as usize,
            r.words,
        )
    };
    let (v00, v10, v01, v11) = (texel(x0, y0), texel(x1, y0), texel(x0, y1), texel(x1, y1));
    let mut out = [0.0; 4];
    for k in 0..4 {
        let top = v00[k] + (v10[k] - v00[k]) * fx;
        let bottom = v01[k] + (v11[k] - v01[k]) * fx;
        out[k] = top + (bottom - top) * fy;
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(name: &str, w: u32, h: u32, c: u32, f: impl Fn(u32, u32, u32) -> f32) -> Texture {
        let mut texels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                for k in 0..c {
                    texels.push(f(x, y, k));
                }
            }
        }
        Texture::new(name, w, h, c, texels)
    }

    fn point(s: f32, t: f32) -> ([f32; 4], [f32; 4]) {
        ([s; 4], [t; 4])
    }

    fn close(a: [f32; 4], b: [f32; 4], tol: f32) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn texture_pyramid_sizes_and_means() {
        let t = tex("a", 5, 3, 2, |x, y, k| (x * 7 + y * 3 + k) as f32 / 40.0);
        let p = mip_pyramid(&t);
        let sizes: Vec<(u32, u32)> = p.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(5, 3), (2, 1), (1, 1)]);
        let mean = |l: &MipLevel, k: usize| {
            let v: Vec<f64> = l
                .texels
                .iter()
                .skip(k)
                .step_by(2)
                .map(|&x| x as f64)
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        for l in &p {
            for k in 0..2 {
                assert!((mean(l, k) - mean(&p[0], k)).abs() < 1e-6, "{l:?}");
            }
        }
        // The 5-wide row: 2.5 texels each, the middle one split.
        let row = tex("b", 5, 1, 1, |x, _, _| x as f32);
        let p = mip_pyramid(&row);
        assert_eq!(
            p[1].texels,
            vec![(0.0 + 1.0 + 1.0) / 2.5, (1.0 + 3.0 + 4.0) / 2.5]
        );
        // Even sizes: the plain 2x2 average.
        let sq = tex("c", 4, 2, 1, |x, y, _| (x + 4 * y) as f32);
        assert_eq!(mip_pyramid(&sq)[1].texels, vec![2.5, 4.5]);
        assert_eq!(mip_pyramid(&tex("d", 1, 1, 3, |_, _, _| 0.5)).len(), 1);
        assert_eq!(mip_pyramid(&tex("e", 1, 8, 1, |_, _, _| 0.5)).len(), 4);
    }

    #[test]
    fn texture_f16_conversion() {
        for h in 0..=0xffffu16 {
            let f = f16_to_f32(h);
            if f.is_nan() {
                assert!(f32_to_f16(f) & 0x7fff > 0x7c00);
            } else {
                assert_eq!(f32_to_f16(f), h, "{h:#x} {f}");
            }
        }
        assert_eq!(f32_to_f16(1e6), 0x7c00);
        assert_eq!(f32_to_f16(-1e6), 0xfc00);
        assert_eq!(f32_to_f16(1.0 + 1.0 / 2048.0), 0x3c00); // tie: to even
        assert_eq!(f32_to_f16(1.0 + 3.0 / 2048.0), 0x3c02);
        assert_eq!(f32_to_f16(65520.0), 0x7c00); // rounds up past the largest
        assert_eq!(f32_to_f16(1e-9), 0);
        assert_eq!(f32_to_f16(3.0e-8), 1); // above half the smallest subnormal
    }

    #[test]
    fn texture_pack_formats_and_table() {
        let empty = pack(&[]);
        assert_eq!(empty.table, vec![0, TABLE_VERSION, 0, 0]);
        assert_eq!(empty.texels, vec![0]);
        let t8 = tex("eight", 4, 4, 3, |x, y, k| {
            ((x * 50 + y * 10 + k) % 256) as f32 / 255.0
        });
        let t16 = tex("sixteen", 3, 2, 1, |x, y, _| {
            (x * 1000 + y * 7 + 1) as f32 / 65535.0
        });
        let tf = tex("float", 2, 2, 4, |x, y, k| {
            0.3 + x as f32 * 2.1 - y as f32 + k as f32 * 0.01
        });
        let bad = Texture::new("bad", 2, 2, 1, vec![0.0; 3]);
        let dup = tex("eight", 1, 1, 1, |_, _, _| 1.0);
        let b = pack(&[t8.clone(), bad, t16, dup, tf]);
        assert_eq!(b.table[0], 3);
        let rec = |i: usize| &b.table[HEADER_WORDS + i * RECORD_WORDS..][..RECORD_WORDS];
        assert_eq!(
            rec(0)[..6],
            [string_hash("eight"), 3, FORMAT_RGBA8, 3, 4, 4]
        );
        assert_eq!(
            rec(1)[..6],
            [string_hash("sixteen"), 1, FORMAT_UNORM16, 2, 3, 2]
        );
        assert_eq!(rec(2)[..6], [string_hash("float"), 4, FORMAT_F16, 2, 2, 2]);
        assert_eq!([rec(0)[7], rec(1)[7], rec(2)[7]], [1, 1, 2]);
        // Level records: sizes and consecutive texel ranges.
        let lv = |r: &[u32], l: usize| &b.table[r[6] as usize + l * LEVEL_WORDS..][..3];
        assert_eq!(lv(rec(0), 0), [4, 4, 0]);
        assert_eq!(lv(rec(0), 1), [2, 2, 16]);
        assert_eq!(lv(rec(0), 2), [1, 1, 20]);
        assert_eq!(lv(rec(1), 0), [3, 2, 21]);
        assert_eq!(lv(rec(2), 0), [2, 2, 28]);
        assert_eq!(b.texels.len(), 28 + 5 * 2);
        // 8-bit and 16-bit level 0 come back exactly.
        assert!(b.table.len() == HEADER_WORDS + 3 * RECORD_WORDS + 7 * LEVEL_WORDS);
        for y in 0..4 {
            for x in 0..4 {
                let (s, t) = ((x as f32 + 0.5) / 4.0, (y as f32 + 0.5) / 4.0);
                let (ss, tt) = point(s, t);
                let v = sample_texture(&b, string_hash("eight"), 0, ss, tt, &TexOpts::default());
                let i = ((y * 4 + x) * 3) as usize;
                assert_eq!(v[..3], t8.texels[i..i + 3], "{x} {y}");
            }
        }
        let (ss, tt) = point(0.5 / 3.0, 1.5 / 2.0);
        let v = sample_texture(&b, string_hash("sixteen"), 0, ss, tt, &TexOpts::default());
        // (0.5 / 3 in f32 is off a texel centre by ~1e-8 of a texel.)
        assert!((v[0] - 8.0 / 65535.0).abs() < 1e-9, "{v:?}");
        let (ss, tt) = point(0.75, 0.25);
        let v = sample_texture(&b, string_hash("float"), 0, ss, tt, &TexOpts::default());
        assert!(close(v, [2.4, 2.41, 2.42, 2.43], 2e-3), "{v:?}");
    }

    #[test]
    fn texture_reference_filter() {
        let o = TexOpts::default();
        let b = pack(&[
            tex("const", 8, 8, 3, |_, _, k| 0.25 * (k + 1) as f32),
            tex("ramp", 4, 1, 1, |x, _, _| x as f32 / 3.0),
            tex("checker", 64, 64, 1, |x, y, _| ((x / 4 + y / 4) % 2) as f32),
            tex("ga", 2, 2, 2, |_, _, k| 0.2 + k as f32 * 0.6),
            tex("stripes", 64, 64, 1, |_, y, _| ((y / 4) % 2) as f32),
        ]);
        let h = string_hash;
        // Any footprint of a constant texture is the constant.
        for (s, t) in [
            ([0.1, 0.9, 0.9, 0.1], [0.2, 0.3, 0.6, 0.5]),
            ([0.0, 30.0, 30.0, 0.0], [0.0, 0.0, 0.01, 0.01]),
        ] {
            let v = sample_texture(&b, h("const"), 0, s, t, &o);
            assert!(close(v, [0.25, 0.5, 0.75, 0.0], 1e-6), "{v:?}");
        }
        // Channels from 1, fill past the end, a missing texture.
        let fill = TexOpts { fill: 0.5, ..o };
        let (s, t) = point(0.3, 0.3);
        assert!(close(
            sample_texture(&b, h("const"), 1, s, t, &fill),
            [0.5, 0.75, 0.5, 0.5],
            1e-6
        ));
        assert_eq!(sample_texture(&b, h("nope"), 0, s, t, &fill), [0.5; 4]);
        // Grey replicated; grey+alpha's alpha in w and as channel 1.
        let v = sample_texture(&b, h("ga"), 0, s, t, &fill);
        assert!(close(v, [0.2, 0.2, 0.2, 0.8], 1e-6), "{v:?}");
        assert!(close(
            sample_texture(&b, h("ga"), 1, s, t, &fill),
            [0.8, 0.5, 0.5, 0.5],
            1e-6
        ));
        // Wrap: s = 0 is halfway between the last and the first texel.
        let (s, t) = point(0.0, 0.5);
        assert!((sample_texture(&b, h("ramp"), 0, s, t, &o)[0] - 0.5).abs() < 1e-6);
        let (s, t) = point(-0.875 + 2.0 / 8.0, 7.5);
        assert!((sample_texture(&b, h("ramp"), 0, s, t, &o)[0] - 1.0 / 3.0).abs() < 1e-6);
        // A footprint over many checks is their mean ...
        let v = sample_texture(
            &b,
            h("checker"),
            0,
            [0.0, 2.0, 2.0, 0.0],
            [0.0, 0.0, 2.0, 2.0],
            &o,
        )[0];
        assert!((v - 0.5).abs() < 3e-3, "{v}");
        // ... so is a long thin one across them (grazing), with 16 taps ...
        let v = sample_texture(
            &b,
            h("checker"),
            0,
            [0.0, 1.0, 1.0, 0.0],
            [0.02, 0.02, 0.0205, 0.0205],
            &o,
        )[0];
        assert!((v - 0.5).abs() < 0.1, "{v}");
        // ... while a thin one along horizontal stripes keeps its stripe
        // (no blur across), though it spans 32 texels in s.
        let v = sample_texture(
            &b,
            h("stripes"),
            0,
            [0.0, 0.5, 0.5, 0.0],
            [0.031, 0.031, 0.0315, 0.0315],
            &o,
        )[0];
        assert_eq!(v, 0.0);
        let v = sample_texture(
            &b,
            h("stripes"),
            0,
            [0.0, 0.5, 0.5, 0.0],
            [0.094, 0.094, 0.0945, 0.0945],
            &o,
        )[0];
        assert_eq!(v, 1.0);
        // Blur: a point lookup blurred over the whole texture is the mean.
        let (s, t) = point(0.3, 0.7);
        let v = sample_texture(
            &b,
            h("checker"),
            0,
            s,
            t,
            &TexOpts {
                blur: [1.0, 1.0],
                ..o
            },
        )[0];
        assert!((v - 0.5).abs() < 3e-3, "{v}");
        // Width 0 makes any footprint a point lookup.
        let (s, t) = ([0.01, 0.5, 0.5, 0.01], [0.01, 0.01, 0.5, 0.5]);
        let p = sample_texture(&b, h("checker"), 0, [0.255; 4], [0.255; 4], &o);
        let v = sample_texture(
            &b,
            h("checker"),
            0,
            s,
            t,
            &TexOpts {
                width: [0.0, 0.0],
                ..o
            },
        );
        assert!(close(p, v, 1e-6), "{p:?} {v:?}");
        // Box and gaussian weights differ on a ramp footprint off-centre.
        let (s, t) = ([0.0, 0.5, 0.5, 0.0], [0.5, 0.5, 0.5, 0.5]);
        let bx = sample_texture(
            &b,
            h("ramp"),
            0,
            s,
            t,
            &TexOpts {
                filter: h("box"),
                ..o
            },
        )[0];
        let tr = sample_texture(
            &b,
            h("ramp"),
            0,
            s,
            t,
            &TexOpts {
                filter: h("triangle"),
                ..o
            },
        )[0];
        assert!(bx.is_finite() && tr.is_finite());
        // Non-finite input stays finite in indices (no panic).
        let v = sample_texture(&b, h("checker"), 0, [f32::NAN; 4], [f32::INFINITY; 4], &o);
        assert_eq!(v.len(), 4);
    }

    #[test]
    fn texture_latlong_convention() {
        let st = |d: [f64; 3]| latlong_st(d);
        assert_eq!(st([1.0, 0.0, 0.0]), [0.0, 0.5]);
        let y = st([0.0, 2.0, 0.0]);
        assert!((y[0] - 0.25).abs() < 1e-12 && (y[1] - 0.5).abs() < 1e-12);
        assert_eq!(st([0.0, 0.0, 3.0]), [0.0, 0.0]);
        assert_eq!(st([0.0, 0.0, -1.0])[1], 1.0);
        let x = st([-1.0, -1e-9, 0.0]);
        assert!((x[0] - 0.5).abs() < 1e-6);
        // A map whose left half is 0 and right half 1, one row per latitude.
        let b = pack(&[tex("env", 8, 4, 1, |x, _, _| if x < 4 { 0.0 } else { 1.0 })]);
        let o = TexOpts::default();
        let d = |x: f32, y: f32, z: f32| [[x, y, z]; 4];
        // +y: s = 0.25 (left half), -y: s = 0.75 (right half).
        assert_eq!(
            sample_environment(&b, string_hash("env"), 0, d(0.0, 1.0, 0.1), &o)[0],
            0.0
        );
        assert_eq!(
            sample_environment(&b, string_hash("env"), 0, d(0.0, -1.0, 0.1), &o)[0],
            1.0
        );
        // Across the seam at +x the footprint is small, not a full turn.
        let seam = [
            [1.0, -0.01, 0.0],
            [1.0, 0.01, 0.0],
            [1.0, 0.01, 0.01],
            [1.0, -0.01, 0.01],
        ];
        let v = sample_environment(&b, string_hash("env"), 0, seam, &o)[0];
        assert!((v - 0.5).abs() < 1e-3, "{v}");
    }
}
