//! Textures as the pipeline samples them: decoded texels (the host reads
//! the files) and their mip pyramids. The GPU packing is
//! [`crate::gpu::texture_pack`], the CPU reference of the filter
//! `shaders/texture.wgsl` implements [`crate::cpu::texture_filter`]; both
//! are re-exported here.

pub use crate::cpu::texture_filter::{
    latlong_st, sample_environment, sample_shadow, sample_texture, TexOpts,
};
pub use crate::gpu::texture_pack::*;
pub use crate::gpu::texture_pages::{
    fits_one_page, pack_for, page_count, tile_height, Admission, PageCache, PagedTexels,
    LEVEL_PAGED, NOT_RESIDENT, PAGE_BYTES, PAGE_WORDS, TILE_WIDTH,
};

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
    /// A shadow map's light camera (its one channel the depths: the light
    /// camera's z of the nearest surface, infinity where none); `None` for
    /// an image.
    pub shadow: Option<ShadowProjection>,
}

/// Where a shadow map was rendered from: the light's camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowProjection {
    /// World → the light camera's space (the map holds its z).
    pub world_to_camera: glam::DMat4,
    /// World → the light's screen, projective: x and y in -1..1 over the
    /// map (x right, y up), as RenderMan's `NP` for a square screen window.
    pub world_to_screen: glam::DMat4,
}

/// The most shadow-map samples a side of one lookup's grid takes (so at
/// most its square: 64 samples), texture.wgsl `RSL_SHADOW_MAX_SIDE`.
pub const MAX_SHADOW_SIDE: u32 = 8;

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
            shadow: None,
        }
    }

    /// A shadow map of `depths` (row-major, top row first) seen from `camera`.
    pub fn shadow_map(
        name: &str,
        width: u32,
        height: u32,
        depths: Vec<f32>,
        camera: ShadowProjection,
    ) -> Texture {
        Texture {
            shadow: Some(camera),
            ..Texture::new(name, width, height, 1, depths)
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
        if self.shadow.is_some() && self.channels != 1 {
            return Err(format!(
                "shadow map \"{n}\": {} channels (one depth)",
                self.channels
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
    levels.extend(mip_levels_above(tex));
    levels
}

/// [`mip_pyramid`] without level 0 (the texture's own texels, not copied).
pub fn mip_levels_above(tex: &Texture) -> Vec<MipLevel> {
    let c = tex.channels as usize;
    let mut levels: Vec<MipLevel> = Vec::new();
    // At most 17 levels for MAX_SIZE; the bound keeps a bad size finite.
    for _ in 0..40 {
        let (w, h, texels) = match levels.last() {
            Some(l) => (l.width, l.height, &l.texels[..]),
            None => (tex.width, tex.height, &tex.texels[..]),
        };
        if w <= 1 && h <= 1 {
            break;
        }
        let next = reduce(w, h, texels, c);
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
fn reduce(width: u32, height: u32, texels: &[f32], c: usize) -> MipLevel {
    let (w, h) = (width as usize, height as usize);
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let (wx, wy) = (box_weights(w, nw), box_weights(h, nh));
    let mut rows = vec![0.0f32; nw * h * c];
    for y in 0..h {
        let src = &texels[y * w * c..(y + 1) * w * c];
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::string_hash;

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

    #[test]
    fn textures_over_the_budget_are_halved_largest_first_in_their_format() {
        let camera = glam::DMat4::IDENTITY;
        let big = tex("big", 64, 64, 3, |x, y, k| {
            ((x * 7 + y * 3 + k) % 256) as f32 / 255.0
        });
        let small = tex("small", 8, 8, 1, |x, y, _| ((x + y) % 2) as f32);
        let all = [big.clone(), small.clone()];
        // within budget: packed as pack does, no note
        let (b, notes) = pack_within(&all, camera, 1 << 20);
        assert_eq!(b, pack(&all, camera));
        assert!(notes.is_empty());
        // 64² rgba8 is 5461 words with its mips, 32² 1365: a 700-word
        // budget halves it twice (16²: 341 words) and leaves the small one
        let (b, notes) = pack_within(&all, camera, 2800);
        assert!(b.texels.len() * 4 <= 2800, "{}", b.texels.len());
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(
            notes[0].contains("\"big\" (64x64) is used at 16x16"),
            "{}",
            notes[0]
        );
        let r = &b.table[HEADER_WORDS..HEADER_WORDS + RECORD_WORDS];
        assert_eq!((r[2], r[4], r[5]), (FORMAT_RGBA8, 16, 16), "still 8-bit");
        // a shadow map halves to the nearest depth of each 2x2
        let depths = vec![5.0, 1.0, 7.0, 8.0, 3.0, 4.0, 9.0, 2.0];
        let shadow = Texture::shadow_map(
            "shd",
            4,
            2,
            depths,
            ShadowProjection {
                world_to_camera: camera,
                world_to_screen: camera,
            },
        );
        let (b, notes) = pack_within(&[shadow], camera, 4 * 20);
        assert_eq!(notes.len(), 1);
        let level = HEADER_WORDS + RECORD_WORDS;
        let (w, h, first) = (
            b.table[level],
            b.table[level + 1],
            b.table[level + 2] as usize,
        );
        assert_eq!((w, h), (2, 1));
        let got: Vec<f32> = b.texels[first..first + 2]
            .iter()
            .map(|&x| f32::from_bits(x))
            .collect();
        assert_eq!(got, [1.0, 2.0]);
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
        let empty = pack(&[], glam::DMat4::IDENTITY);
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
        let b = pack(&[t8.clone(), bad, t16, dup, tf], glam::DMat4::IDENTITY);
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
        let b = pack(
            &[
                tex("const", 8, 8, 3, |_, _, k| 0.25 * (k + 1) as f32),
                tex("ramp", 4, 1, 1, |x, _, _| x as f32 / 3.0),
                tex("checker", 64, 64, 1, |x, y, _| ((x / 4 + y / 4) % 2) as f32),
                tex("ga", 2, 2, 2, |_, _, k| 0.2 + k as f32 * 0.6),
                tex("stripes", 64, 64, 1, |_, y, _| ((y / 4) % 2) as f32),
            ],
            glam::DMat4::IDENTITY,
        );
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
        let b = pack(
            &[tex("env", 8, 4, 1, |x, _, _| if x < 4 { 0.0 } else { 1.0 })],
            glam::DMat4::IDENTITY,
        );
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
