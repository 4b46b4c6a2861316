//! Textures for the GPU, in the layout `shaders/texture.wgsl` reads.
//!
//! [`pack`] flattens every texture into two `array<u32>` storage buffers
//! (bindings 16 and 17 of the shading modules):
//!
//! - `texture_table`: a header of [`HEADER_WORDS`] words `[count, version,
//!   first page-table entry, pages]`, then `count` texture records of
//!   [`RECORD_WORDS`] words `[name hash, channels, format, levels | tail <<
//!   16, width, height, first level record, words per texel]`, then the
//!   level records of [`LEVEL_WORDS`] words `[width, height, first texel
//!   word, 0]`, finest level first, then the page table.
//! - `texture_texels`: the levels' texels, row-major, top row first.
//!
//! Textures past the texture memory are paged (`gpu::texture_pages`, which
//! says how; [`pack_layout`] lays them out): their levels larger than a
//! page have paged level records and page-table entries, their pages go
//! to the atlas after the texels as lookups need them, and `tail` is their
//! first level stored whole (0 for every other texture).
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
//! A shadow map ([`Texture::shadow`]) is [`FORMAT_DEPTH`]: one level of
//! f32 depths, one word each, after 16 words ([`shadow_rows`]: four rows
//! mapping a point of the current (camera) space to the light's screen x,
//! screen y, camera z and w) whose first word its level record's last word
//! gives.
//!
//! Textures are found by the FNV-1a 32 hash of their name
//! ([`crate::shading::string_hash`]) with a bounded linear search of the
//! table; the first texture of a hash wins and later ones are dropped, as
//! are textures that fail [`Texture::validate`] (the host warns for both).
//!

use super::texture_pages::{
    fits_one_page, page_count, tile_height, PagedTexels, LEVEL_PAGED, NOT_RESIDENT, PAGE_WORDS,
    TILE_WIDTH,
};
use crate::shading::string_hash;
use crate::texture::{mip_levels_above, mip_pyramid, ShadowProjection, Texture};
use glam::DMat4;

/// Texel formats of the table's `format` word.
pub const FORMAT_RGBA8: u32 = 0;
pub const FORMAT_UNORM16: u32 = 1;
pub const FORMAT_F16: u32 = 2;
pub const FORMAT_DEPTH: u32 = 3;

pub const TABLE_VERSION: u32 = 2;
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
    /// The texels stored whole; where textures are paged, the atlas's
    /// slots follow them on the GPU (not here: see [`PagedTexels`]).
    pub texels: Vec<u32>,
    /// The pages of the paged textures, `None` when there are none.
    pub paged: Option<PagedTexels>,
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

/// The rows of a shadow map's lookup matrix: from the current space
/// (`camera_to_world`: the render's camera) to the light's (screen x,
/// screen y, camera z, w), row-major.
pub fn shadow_rows(light: &ShadowProjection, camera_to_world: DMat4) -> [f32; 16] {
    let screen = light.world_to_screen * camera_to_world;
    let camera = light.world_to_camera * camera_to_world;
    let mut out = [0.0f32; 16];
    for c in 0..4 {
        out[c] = screen.col(c).x as f32;
        out[4 + c] = screen.col(c).y as f32;
        out[8 + c] = camera.col(c).z as f32;
        out[12 + c] = screen.col(c).w as f32;
    }
    out
}

/// A shadow map's format, or an image's by its values.
fn texture_format(tex: &Texture) -> u32 {
    match tex.shadow {
        Some(_) => FORMAT_DEPTH,
        None => storage_format(tex),
    }
}

fn words_per_texel(format: u32, channels: u32) -> u32 {
    if format == FORMAT_RGBA8 || format == FORMAT_DEPTH || channels <= 2 {
        1
    } else {
        2
    }
}

/// A mip level's texels, borrowed (level 0 is the texture's own).
struct LevelView<'a> {
    width: u32,
    height: u32,
    texels: &'a [f32],
}

/// Packs the textures for the GPU (see the module documentation). Invalid
/// textures, later textures of an already packed name hash, textures past
/// [`MAX_TEXTURES`] and textures whose texels would pass 2^32 words are left
/// out, so lookups of them return the fill value. `camera_to_world` is the
/// render's camera, the space shadow lookups are given points in.
pub fn pack(textures: &[Texture], camera_to_world: DMat4) -> TextureBuffers {
    pack_layout(textures, camera_to_world, &[], 0)
}

/// [`pack`], with the textures `paged[i]` marks (images only) in pages of
/// an atlas of `slots` slots (see `gpu::texture_pages`): their levels
/// larger than one page have page tables, the smaller ones (the tail) are
/// stored whole.
pub(crate) fn pack_layout(
    textures: &[Texture],
    camera_to_world: DMat4,
    paged: &[bool],
    slots: u32,
) -> TextureBuffers {
    let mut records: Vec<[u32; RECORD_WORDS]> = Vec::new();
    let mut packed = std::collections::HashSet::new();
    let mut levels: Vec<[u32; LEVEL_WORDS]> = Vec::new();
    let mut texels: Vec<u32> = Vec::new();
    let mut pages = PagedTexels::default();
    for (ti, tex) in textures.iter().enumerate() {
        let hash = string_hash(&tex.name);
        if tex.validate().is_err() || records.len() >= MAX_TEXTURES || packed.contains(&hash) {
            continue;
        }
        let format = texture_format(tex);
        let words = words_per_texel(format, tex.channels);
        // depths do not average: a shadow map has one level
        let above = match tex.shadow {
            Some(_) => Vec::new(),
            None => mip_levels_above(tex),
        };
        let pyramid: Vec<LevelView> = std::iter::once(LevelView {
            width: tex.width,
            height: tex.height,
            texels: &tex.texels,
        })
        .chain(above.iter().map(|l| LevelView {
            width: l.width,
            height: l.height,
            texels: &l.texels,
        }))
        .collect();
        let is_paged = paged.get(ti) == Some(&true) && tex.shadow.is_none();
        let tail = if is_paged {
            pyramid
                .iter()
                .position(|l| fits_one_page(l.width, l.height, words))
                .unwrap_or(pyramid.len() - 1)
        } else {
            0
        };
        let direct: u64 = pyramid[tail..]
            .iter()
            .map(|l| l.width as u64 * l.height as u64 * words as u64)
            .sum();
        let paged_words = pyramid[..tail]
            .iter()
            .map(|l| page_count(l.width, l.height, words) * PAGE_WORDS as u64)
            .sum::<u64>();
        if texels.len() as u64 + direct + 16 > u32::MAX as u64
            || pages.words.len() as u64 + paged_words > u32::MAX as u64
        {
            continue;
        }
        let rows = match &tex.shadow {
            Some(light) => {
                let at = texels.len() as u32;
                texels.extend(shadow_rows(light, camera_to_world).map(f32::to_bits));
                at
            }
            None => 0,
        };
        packed.insert(hash);
        records.push([
            hash,
            tex.channels,
            format,
            pyramid.len() as u32 | (tail as u32) << 16,
            tex.width,
            tex.height,
            levels.len() as u32, // made absolute below
            words,
        ]);
        let c = tex.channels as usize;
        let texel = |level: &LevelView, x: u32, y: u32| {
            let i = (y as usize * level.width as usize + x as usize) * c;
            let mut v = [0.0f32; 4];
            v[..c].copy_from_slice(&level.texels[i..i + c]);
            v
        };
        for (li, level) in pyramid.iter().enumerate() {
            if li < tail {
                // page by page, each a tile of the level (zero past its
                // edges); the entry is made absolute below
                let tile = [TILE_WIDTH, tile_height(words)];
                let across = level.width.div_ceil(tile[0]);
                let down = level.height.div_ceil(tile[1]);
                levels.push([
                    level.width,
                    level.height,
                    pages.level.len() as u32,
                    LEVEL_PAGED | across,
                ]);
                for ty in 0..down {
                    for tx in 0..across {
                        for row in 0..tile[1] {
                            for col in 0..tile[0] {
                                let (x, y) = (tx * tile[0] + col, ty * tile[1] + row);
                                if x < level.width && y < level.height {
                                    encode(format, words, texel(level, x, y), &mut pages.words);
                                } else {
                                    pages.words.extend((0..words).map(|_| 0));
                                }
                            }
                        }
                        pages.level.push(li as u8);
                    }
                }
                continue;
            }
            levels.push([level.width, level.height, texels.len() as u32, rows]);
            for texel in level.texels.chunks_exact(c) {
                let mut v = [0.0f32; 4];
                v[..c].copy_from_slice(texel);
                encode(format, words, v, &mut texels);
            }
        }
    }
    let level_base = HEADER_WORDS + records.len() * RECORD_WORDS;
    let page_table = level_base + levels.len() * LEVEL_WORDS;
    let num_pages = pages.level.len();
    let mut table = vec![
        records.len() as u32,
        TABLE_VERSION,
        if num_pages > 0 { page_table as u32 } else { 0 },
        num_pages as u32,
    ];
    for mut r in records {
        r[6] = (level_base + r[6] as usize * LEVEL_WORDS) as u32;
        table.extend_from_slice(&r);
    }
    for mut l in levels {
        if l[3] & LEVEL_PAGED != 0 {
            l[2] += page_table as u32;
        }
        table.extend_from_slice(&l);
    }
    table.extend((0..num_pages).map(|_| NOT_RESIDENT));
    if texels.is_empty() {
        texels.push(0); // wgpu cannot bind an empty buffer
    }
    let paged = (num_pages > 0).then(|| PagedTexels {
        table_start: page_table as u32,
        atlas_start: texels.len() as u32,
        slots: slots.clamp(1, num_pages as u32),
        ..pages
    });
    TextureBuffers {
        table,
        texels,
        paged,
    }
}

/// The texel words [`pack`] gives `tex` (its whole pyramid; a shadow
/// map's one level and rows).
pub(crate) fn packed_words(tex: &Texture) -> u64 {
    let words = words_per_texel(texture_format(tex), tex.channels) as u64;
    if tex.shadow.is_some() {
        return tex.width as u64 * tex.height as u64 * words + 16;
    }
    let (mut w, mut h, mut total) = (tex.width as u64, tex.height as u64, 0);
    loop {
        total += w * h * words;
        if w <= 1 && h <= 1 {
            return total;
        }
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
}

/// Which textures [`pack`] packs: what it leaves out (invalid, a hash
/// already packed) takes no room.
fn packed_ones(textures: &[Texture]) -> Vec<bool> {
    let mut seen = std::collections::HashSet::new();
    textures
        .iter()
        .map(|t| t.validate().is_ok() && seen.insert(string_hash(&t.name)))
        .collect()
}

/// The texel words [`pack`] gives `textures`, but for the word it adds
/// where there are none.
pub(crate) fn packed_total(textures: &[Texture]) -> u64 {
    textures
        .iter()
        .zip(packed_ones(textures))
        .filter(|(_, p)| *p)
        .map(|(t, _)| packed_words(t))
        .sum()
}

/// Half of `tex` each way: its next mip level (a shadow map: the nearest
/// depth of each 2x2, so that nothing it shadowed is lit).
fn halved(tex: &Texture) -> Texture {
    if tex.shadow.is_none() {
        let mut level = mip_pyramid(tex).swap_remove(1);
        // kept in the source's format, as its mip levels would be
        let scale = match storage_format(tex) {
            FORMAT_RGBA8 => Some(255.0),
            FORMAT_UNORM16 => Some(65535.0),
            _ => None,
        };
        if let Some(k) = scale {
            for v in &mut level.texels {
                *v = (*v * k).round() / k;
            }
        }
        return Texture {
            width: level.width,
            height: level.height,
            texels: level.texels,
            ..tex.clone()
        };
    }
    let (w, h) = (tex.width as usize, tex.height as usize);
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let mut texels = vec![f32::INFINITY; nw * nh];
    for y in 0..h {
        for x in 0..w {
            let d = &mut texels[(y / 2).min(nh - 1) * nw + (x / 2).min(nw - 1)];
            *d = d.min(tex.texels[y * w + x]);
        }
    }
    Texture {
        width: nw as u32,
        height: nh as u32,
        texels,
        ..tex.clone()
    }
}

/// [`pack`] within `max_bytes` of texels (a device's largest buffer
/// binding): while the textures would not fit, the largest is halved each
/// way. Returns the buffers and, for each texture made smaller, a note
/// saying so.
pub fn pack_within(
    textures: &[Texture],
    camera_to_world: DMat4,
    max_bytes: u64,
) -> (TextureBuffers, Vec<String>) {
    let mut textures = textures.to_vec();
    let packs = packed_ones(&textures);
    let mut sizes: Vec<u64> = textures
        .iter()
        .zip(&packs)
        .map(|(t, &p)| if p { packed_words(t) } else { 0 })
        .collect();
    let original: Vec<[u32; 2]> = textures.iter().map(|t| [t.width, t.height]).collect();
    let max_words = max_bytes / 4;
    while sizes.iter().sum::<u64>() + 1 > max_words {
        let Some(i) = (0..textures.len())
            .filter(|&i| packs[i] && (textures[i].width > 1 || textures[i].height > 1))
            .max_by_key(|&i| sizes[i])
        else {
            break;
        };
        textures[i] = halved(&textures[i]);
        sizes[i] = packed_words(&textures[i]);
    }
    let limit = match max_bytes >> 20 {
        0 => format!("{max_bytes} bytes"),
        mib => format!("{mib} MiB"),
    };
    let notes = textures
        .iter()
        .zip(&original)
        .filter(|(t, o)| [t.width, t.height] != **o)
        .map(|(t, o)| {
            format!(
                "texture \"{}\" ({}x{}) is used at {}x{}: the textures exceed the {limit} this device binds at once (large textures are not paged yet)",
                t.name,
                o[0],
                o[1],
                t.width,
                t.height,
            )
        })
        .collect();
    (pack(&textures, camera_to_world), notes)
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
    if format == FORMAT_DEPTH {
        out.push(v[0].to_bits());
    } else if format == FORMAT_RGBA8 {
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
pub(crate) fn decode(format: u32, texels: &[u32], i: usize, words: u32) -> [f64; 4] {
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
            FORMAT_DEPTH if k == 0 => f32::from_bits(w0) as f64,
            FORMAT_DEPTH => 0.0,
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
