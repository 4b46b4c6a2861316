//! Texture files: finding them on the texture searchpath and decoding them
//! into the pipeline's [`Texture`] (level 0 only; the pipeline builds the
//! mips).
//!
//! TIFF (the RenderMan texture container) is read with the `tiff` crate:
//! the first directory only, 8/16/32-bit unsigned integer or 32/64-bit
//! float samples (16-bit float too), grey, grey + alpha, RGB, RGBA (and
//! BlackIsZero images of 2 to 4 samples), stripped or tiled, either byte
//! order, any compression the crate decodes. PNG goes through `image`.
//! Integer samples are normalised to 0..1; samples are kept as stored
//! (alpha is not premultiplied or divided out: a texture is data). The file
//! kind is told by its first bytes, not its name (`.tx`, `.tex` are TIFF).

use reyes_pipeline::Texture;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;
use tiff::ColorType;

/// The largest decoded image, in bytes (the `tiff` default of 256 MiB
/// refuses 8k 16-bit RGBA maps).
const MAX_DECODED_BYTES: usize = 1 << 30;

/// Where texture `name` is: an absolute name if it is a file; a relative
/// one joined with each searchpath directory in order, then `base_dir`
/// (the RIB file's directory), the first that is a file. `None` if none is.
/// The searchpath directories come resolved (relative ones already joined
/// with the RIB's directory, `host::shading::searchpath`).
pub fn resolve_texture(name: &str, searchpath: &[PathBuf], base_dir: &Path) -> Option<PathBuf> {
    let p = Path::new(name);
    if name.is_empty() {
        return None;
    }
    if p.is_absolute() {
        return p.is_file().then(|| p.to_path_buf());
    }
    searchpath
        .iter()
        .map(|d| d.join(p))
        .chain(std::iter::once(base_dir.join(p)))
        .find(|c| c.is_file())
}

/// Reads the texture file at `path` as the texture shaders call `name`.
/// Errors are readable and name the file.
pub fn load_texture(path: &Path, name: &str) -> Result<Texture, String> {
    let at = |e: String| format!("{}: {e}", path.display());
    let bytes = std::fs::read(path).map_err(|e| at(e.to_string()))?;
    decode_texture(&bytes, &path.display().to_string(), name)
}

/// Decodes the bytes of texture file `file` (for messages) as the texture
/// shaders call `name`: TIFF (a shadow map when it has the light camera's
/// matrices), PNG, or a zfile (a shadow map too).
pub fn decode_texture(bytes: &[u8], file: &str, name: &str) -> Result<Texture, String> {
    let at = |e: String| format!("{file}: {e}");
    let texture = if is_tiff(bytes) {
        read_tiff(bytes, name)
    } else if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        read_png(bytes, name)
    } else if crate::shadow_map::is_zfile(bytes) {
        // its messages name the file already
        let map = crate::shadow_map::read_zfile(bytes, file)?;
        Ok(map.into_texture(name))
    } else {
        Err(unsupported_kind(Path::new(file), bytes))
    }
    .map_err(at)?;
    texture.validate().map_err(at)?;
    Ok(texture)
}

/// What a texture file that is neither TIFF nor PNG is, and how to make
/// one this renderer reads.
fn unsupported_kind(path: &Path, b: &[u8]) -> String {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let convert = "convert its source image to TIFF or PNG (`reyes maketx in.exr out.tif` reads OpenEXR; for other formats e.g. `oiiotool in -o out.tif`)";
    if b.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        format!("an OpenEXR file: EXR textures are not read yet; {convert}")
    } else if b.starts_with(&[0xff, 0xd8, 0xff]) {
        format!("a JPEG file: JPEG textures are not read; {convert}")
    } else if matches!(ext.as_deref(), Some("tx" | "tex" | "txr")) {
        format!(
            "not TIFF: a texture in prman's own format (made by prman's txmake), which only prman reads; {convert}"
        )
    } else {
        format!("not a TIFF or PNG file; {convert}")
    }
}

fn is_tiff(b: &[u8]) -> bool {
    // Classic and BigTIFF, little- and big-endian.
    [b"II*\0", b"MM\0*", b"II+\0", b"MM\0+"]
        .iter()
        .any(|m| b.starts_with(*m))
}

fn tiff_error(e: tiff::TiffError) -> String {
    format!("bad or unsupported TIFF: {e}")
}

fn read_tiff(bytes: &[u8], name: &str) -> Result<Texture, String> {
    let mut limits = Limits::default();
    limits.decoding_buffer_size = MAX_DECODED_BYTES;
    let mut decoder = Decoder::new(Cursor::new(bytes))
        .map_err(tiff_error)?
        .with_limits(limits);
    let (width, height) = decoder.dimensions().map_err(tiff_error)?;
    let (channels, bits) = match decoder.colortype().map_err(tiff_error)? {
        ColorType::Gray(b) => (1, b),
        ColorType::GrayA(b) => (2, b),
        ColorType::RGB(b) => (3, b),
        ColorType::RGBA(b) => (4, b),
        // Grey with extra samples (alpha) comes as multiband.
        ColorType::Multiband {
            bit_depth,
            num_samples: n @ 2..=4,
        } => (n as u32, bit_depth),
        other => {
            return Err(format!(
                "unsupported TIFF colour type {other:?} (grey, grey + alpha, RGB and RGBA are read)"
            ))
        }
    };
    if ![8, 16, 32, 64].contains(&bits) {
        return Err(format!(
            "unsupported TIFF sample size of {bits} bits (8, 16, 32 and 64 are read)"
        ));
    }
    // The crate reads only the first plane of a planar (separate) image.
    let planar = decoder
        .find_tag_unsigned::<u16>(Tag::PlanarConfiguration)
        .map_err(tiff_error)?;
    if planar == Some(2) && channels > 1 {
        return Err("unsupported TIFF planar configuration (samples in separate planes)".into());
    }
    let samples: Vec<f32> = match decoder.read_image().map_err(tiff_error)? {
        DecodingResult::U8(v) => v.into_iter().map(|s| f32::from(s) / 255.0).collect(),
        DecodingResult::U16(v) => v.into_iter().map(|s| f32::from(s) / 65535.0).collect(),
        DecodingResult::U32(v) => v
            .into_iter()
            .map(|s| (s as f64 / u32::MAX as f64) as f32)
            .collect(),
        DecodingResult::U64(v) => v
            .into_iter()
            .map(|s| (s as f64 / u64::MAX as f64) as f32)
            .collect(),
        DecodingResult::F16(v) => v.into_iter().map(|s| s.to_f32()).collect(),
        DecodingResult::F32(v) => v,
        DecodingResult::F64(v) => v.into_iter().map(|s| s as f32).collect(),
        _ => return Err("unsupported TIFF sample format (signed integers)".into()),
    };
    let expected = width as usize * height as usize * channels as usize;
    if samples.len() != expected {
        return Err(format!(
            "TIFF decoded to {} samples, expected {width}x{height}x{channels}",
            samples.len()
        ));
    }
    let shadow = match channels {
        1 => crate::shadow_map::tiff_light_camera(&mut decoder),
        _ => None,
    };
    Ok(Texture {
        shadow,
        ..Texture::new(name, width, height, channels, samples)
    })
}

fn read_png(bytes: &[u8], name: &str) -> Result<Texture, String> {
    use image::DynamicImage as D;
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| format!("bad PNG: {e}"))?;
    let (w, h) = (img.width(), img.height());
    let n8 = |v: &[u8]| {
        v.iter()
            .map(|&s| f32::from(s) / 255.0)
            .collect::<Vec<f32>>()
    };
    let n16 = |v: &[u16]| {
        v.iter()
            .map(|&s| f32::from(s) / 65535.0)
            .collect::<Vec<f32>>()
    };
    let (channels, texels) = match &img {
        D::ImageLuma8(b) => (1, n8(b.as_raw())),
        D::ImageLumaA8(b) => (2, n8(b.as_raw())),
        D::ImageRgb8(b) => (3, n8(b.as_raw())),
        D::ImageRgba8(b) => (4, n8(b.as_raw())),
        D::ImageLuma16(b) => (1, n16(b.as_raw())),
        D::ImageLumaA16(b) => (2, n16(b.as_raw())),
        D::ImageRgb16(b) => (3, n16(b.as_raw())),
        D::ImageRgba16(b) => (4, n16(b.as_raw())),
        other => (4, other.to_rgba32f().into_raw()),
    };
    Ok(Texture::new(name, w, h, channels, texels))
}

/// Writes `texture` as a 32-bit float TIFF this renderer reads back as it
/// is (deflate-compressed; a 4th channel is written as an unspecified
/// extra sample, which texture lookups read as data). A grey + alpha
/// texture is written as RGBA (TIFF has no grey + alpha float type here).
pub fn write_texture(path: &Path, texture: &Texture) -> Result<(), String> {
    use tiff::encoder::colortype;
    use tiff::encoder::compression::DeflateLevel;
    use tiff::encoder::{Compression, TiffEncoder};
    let at = |e: String| format!("cannot write the texture {}: {e}", path.display());
    let mut buffer = Cursor::new(Vec::new());
    let mut encoder = TiffEncoder::new(&mut buffer)
        .map_err(|e| at(e.to_string()))?
        .with_compression(Compression::Deflate(DeflateLevel::Balanced));
    let (w, h) = (texture.width, texture.height);
    let data = &texture.texels;
    let written = match texture.channels {
        1 => encoder.write_image::<colortype::Gray32Float>(w, h, data),
        3 => encoder.write_image::<colortype::RGB32Float>(w, h, data),
        4 => encoder.write_image::<colortype::RGBA32Float>(w, h, data),
        2 => {
            let rgba: Vec<f32> = data
                .chunks_exact(2)
                .flat_map(|p| [p[0], p[0], p[0], p[1]])
                .collect();
            encoder.write_image::<colortype::RGBA32Float>(w, h, &rgba)
        }
        n => return Err(at(format!("{n} channels (1 to 4 are supported)"))),
    };
    written.map_err(|e| at(e.to_string()))?;
    std::fs::write(path, buffer.into_inner()).map_err(|e| at(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use tiff::encoder::colortype::{self, ColorType as EncColor};
    use tiff::encoder::TiffEncoder;
    use tiff::tags::{PhotometricInterpretation, SampleFormat};

    /// A fresh directory under the system temp dir, removed on drop.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(test: &str) -> TempDir {
            let d = std::env::temp_dir()
                .join(format!("reyes-texture-file-{}-{test}", std::process::id()));
            let _ = std::fs::remove_dir_all(&d);
            std::fs::create_dir_all(&d).unwrap();
            TempDir(d)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// Grey + alpha for the encoder, which has no such colour type.
    struct GrayA<T>(std::marker::PhantomData<T>);
    macro_rules! gray_alpha {
        ($t:ty, $bits:expr, $fmt:expr) => {
            impl EncColor for GrayA<$t> {
                type Inner = $t;
                const TIFF_VALUE: PhotometricInterpretation =
                    PhotometricInterpretation::BlackIsZero;
                const BITS_PER_SAMPLE: &'static [u16] = &[$bits, $bits];
                const SAMPLE_FORMAT: &'static [SampleFormat] = &[$fmt, $fmt];
                fn horizontal_predict(row: &[$t], result: &mut Vec<$t>) {
                    result.extend_from_slice(row); // no predictor is used
                }
            }
        };
    }
    gray_alpha!(u8, 8, SampleFormat::Uint);
    gray_alpha!(u16, 16, SampleFormat::Uint);
    gray_alpha!(f32, 32, SampleFormat::IEEEFP);

    /// Writes a little-endian stripped TIFF of colour type C (two rows a
    /// strip, so several strips).
    fn encode<C: EncColor>(path: &Path, w: u32, h: u32, data: &[C::Inner])
    where
        [C::Inner]: tiff::encoder::TiffValue,
    {
        let mut file = std::fs::File::create(path).unwrap();
        let mut enc = TiffEncoder::new(&mut file).unwrap();
        let mut image = enc.new_image::<C>(w, h).unwrap();
        image.rows_per_strip(2).unwrap();
        if C::BITS_PER_SAMPLE.len() % 2 == 0 {
            image
                .encoder()
                .write_tag(Tag::ExtraSamples, &[2u16][..])
                .unwrap();
        }
        image.write_data(data).unwrap();
    }

    const W: u32 = 5;
    const H: u32 = 3;

    /// Sample i of a test image: distinct values covering the range.
    fn u8s(n: usize) -> Vec<u8> {
        (0..n).map(|i| (i * 37 % 256) as u8).collect()
    }
    fn u16s(n: usize) -> Vec<u16> {
        (0..n).map(|i| (i * 9973 % 65536) as u16).collect()
    }
    fn f32s(n: usize) -> Vec<f32> {
        (0..n).map(|i| i as f32 * 0.375 - 2.0).collect()
    }

    fn check(t: &Texture, c: u32, expect: Vec<f32>) {
        assert_eq!((t.width, t.height, t.channels), (W, H, c));
        assert_eq!(t.texels, expect);
        assert_eq!(t.name, "tex");
    }

    #[test]
    fn texture_file_reads_encoder_tiffs() {
        let dir = TempDir::new("encoder");
        let p = |n: &str| dir.0.join(n);
        let n = |c: u32| (W * H * c) as usize;
        let norm8 = |v: Vec<u8>| v.into_iter().map(|s| s as f32 / 255.0).collect::<Vec<_>>();
        let norm16 = |v: Vec<u16>| {
            v.into_iter()
                .map(|s| s as f32 / 65535.0)
                .collect::<Vec<_>>()
        };
        macro_rules! case {
            ($file:expr, $color:ty, $c:expr, $data:expr, $expect:expr) => {{
                encode::<$color>(&p($file), W, H, &$data);
                let t = load_texture(&p($file), "tex").unwrap_or_else(|e| panic!("{e}"));
                check(&t, $c, $expect);
            }};
        }
        case!("g8.tif", colortype::Gray8, 1, u8s(n(1)), norm8(u8s(n(1))));
        case!(
            "g16.tif",
            colortype::Gray16,
            1,
            u16s(n(1)),
            norm16(u16s(n(1)))
        );
        case!(
            "g32f.tif",
            colortype::Gray32Float,
            1,
            f32s(n(1)),
            f32s(n(1))
        );
        case!("ga8.tif", GrayA<u8>, 2, u8s(n(2)), norm8(u8s(n(2))));
        case!("ga16.tif", GrayA<u16>, 2, u16s(n(2)), norm16(u16s(n(2))));
        case!("ga32f.tif", GrayA<f32>, 2, f32s(n(2)), f32s(n(2)));
        case!("rgb8.tif", colortype::RGB8, 3, u8s(n(3)), norm8(u8s(n(3))));
        case!(
            "rgb16.tif",
            colortype::RGB16,
            3,
            u16s(n(3)),
            norm16(u16s(n(3)))
        );
        case!(
            "rgb32f.tif",
            colortype::RGB32Float,
            3,
            f32s(n(3)),
            f32s(n(3))
        );
        case!(
            "rgba8.tif",
            colortype::RGBA8,
            4,
            u8s(n(4)),
            norm8(u8s(n(4)))
        );
        case!(
            "rgba16.tif",
            colortype::RGBA16,
            4,
            u16s(n(4)),
            norm16(u16s(n(4)))
        );
        case!(
            "rgba32f.tif",
            colortype::RGBA32Float,
            4,
            f32s(n(4)),
            f32s(n(4))
        );
    }

    /// How a hand-built TIFF stores its samples.
    #[derive(Clone, Copy)]
    enum Sample {
        U8,
        U16,
        F32,
    }

    /// A TIFF built byte by byte (the encoder writes neither tiles nor
    /// big-endian files): `spp` samples of `kind` per pixel, `values[i]` the
    /// i-th sample in row-major order (an integer for U8/U16), stripped
    /// (`tile` None, two rows a strip) or in tiles of `tile` pixels, padded.
    fn build_tiff(
        big: bool,
        tile: Option<(u32, u32)>,
        w: u32,
        h: u32,
        spp: u32,
        kind: Sample,
        values: &[f64],
    ) -> Vec<u8> {
        let u16b = |v: u16| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let u32b = |v: u32| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let sample = |out: &mut Vec<u8>, v: f64| match kind {
            Sample::U8 => out.push(v as u8),
            Sample::U16 => out.extend(u16b(v as u16)),
            Sample::F32 => out.extend(u32b((v as f32).to_bits())),
        };
        let (bits, format) = match kind {
            Sample::U8 => (8, 1),
            Sample::U16 => (16, 1),
            Sample::F32 => (32, 3),
        };
        // Chunks: (x0, y0, cw, ch) in pixels; stored cw x ch (tiles padded).
        let (cw, ch) = tile.unwrap_or((w, 2));
        let mut chunks = Vec::new();
        for y0 in (0..h).step_by(ch as usize) {
            for x0 in (0..w).step_by(cw as usize) {
                chunks.push((x0, y0));
            }
        }
        let mut out: Vec<u8> = if big {
            b"MM\0*".to_vec()
        } else {
            b"II*\0".to_vec()
        };
        out.extend([0; 4]); // IFD offset, patched below
        let (mut offsets, mut counts) = (Vec::new(), Vec::new());
        for &(x0, y0) in &chunks {
            let start = out.len();
            let rows = if tile.is_some() { ch } else { ch.min(h - y0) };
            for y in y0..y0 + rows {
                for x in x0..x0 + cw {
                    for k in 0..spp {
                        let v = if x < w && y < h {
                            values[((y * w + x) * spp + k) as usize]
                        } else {
                            0.0
                        };
                        sample(&mut out, v);
                    }
                }
            }
            offsets.push(start as u32);
            counts.push((out.len() - start) as u32);
        }
        if out.len() % 2 == 1 {
            out.push(0);
        }
        // (tag, type: 3 SHORT / 4 LONG, values), ascending by tag.
        let mut e: Vec<(u16, u16, Vec<u32>)> = vec![
            (256, 4, vec![w]),
            (257, 4, vec![h]),
            (258, 3, vec![bits; spp as usize]),
            (259, 3, vec![1]),
            (262, 3, vec![if spp >= 3 { 2 } else { 1 }]),
        ];
        if tile.is_none() {
            e.push((273, 4, offsets.clone()));
        }
        e.push((277, 3, vec![spp]));
        if tile.is_none() {
            e.push((278, 4, vec![ch]));
            e.push((279, 4, counts.clone()));
        }
        e.push((284, 3, vec![1]));
        if let Some((tw, th)) = tile {
            e.extend([
                (322, 4, vec![tw]),
                (323, 4, vec![th]),
                (324, 4, offsets),
                (325, 4, counts),
            ]);
        }
        if spp == 2 || spp == 4 {
            e.push((338, 3, vec![2]));
        }
        e.push((339, 3, vec![format; spp as usize]));
        let ifd = out.len() as u32;
        out[4..8].copy_from_slice(&u32b(ifd));
        let mut extra = ifd as usize + 2 + 12 * e.len() + 4;
        let mut tail = Vec::new();
        out.extend(u16b(e.len() as u16));
        for (tag, ty, vals) in &e {
            out.extend(u16b(*tag));
            out.extend(u16b(*ty));
            out.extend(u32b(vals.len() as u32));
            let mut bytes = Vec::new();
            for &v in vals {
                if *ty == 3 {
                    bytes.extend(u16b(v as u16));
                } else {
                    bytes.extend(u32b(v));
                }
            }
            if bytes.len() <= 4 {
                bytes.resize(4, 0); // left-justified in the entry
                out.extend(bytes);
            } else {
                out.extend(u32b(extra as u32));
                extra += bytes.len();
                tail.extend(bytes);
            }
        }
        out.extend([0; 4]); // no next IFD
        out.extend(tail);
        out
    }

    #[test]
    fn texture_file_reads_tiled_and_big_endian_tiffs() {
        let dir = TempDir::new("handmade");
        let (w, h) = (20u32, 18u32);
        let cases = [
            ("le-strip-rgb8", false, None, 3, Sample::U8),
            ("le-tile-rgb8", false, Some((16, 16)), 3, Sample::U8),
            ("le-tile-ga16", false, Some((16, 16)), 2, Sample::U16),
            ("be-strip-g16", true, None, 1, Sample::U16),
            ("be-strip-rgba32f", true, None, 4, Sample::F32),
            ("be-tile-rgba8", true, Some((16, 16)), 4, Sample::U8),
            ("be-tile-g32f", true, Some((16, 32)), 1, Sample::F32),
        ];
        for (name, big, tile, spp, kind) in cases {
            let n = (w * h * spp) as usize;
            let values: Vec<f64> = (0..n)
                .map(|i| match kind {
                    Sample::U8 => (i * 37 % 256) as f64,
                    Sample::U16 => (i * 9973 % 65536) as f64,
                    Sample::F32 => i as f64 * 0.375 - 100.0,
                })
                .collect();
            let path = dir.0.join(format!("{name}.tif"));
            std::fs::write(&path, build_tiff(big, tile, w, h, spp, kind, &values)).unwrap();
            let t = load_texture(&path, name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!((t.width, t.height, t.channels), (w, h, spp), "{name}");
            let expect: Vec<f32> = values
                .iter()
                .map(|&v| match kind {
                    Sample::U8 => v as f32 / 255.0,
                    Sample::U16 => v as f32 / 65535.0,
                    Sample::F32 => v as f32,
                })
                .collect();
            assert!(t.texels == expect, "{name}: decoded samples differ");
        }
    }

    #[test]
    fn texture_file_reads_png() {
        let dir = TempDir::new("png");
        let rgb = dir.0.join("rgb.png");
        let data = u8s((W * H * 3) as usize);
        image::save_buffer(&rgb, &data, W, H, image::ExtendedColorType::Rgb8).unwrap();
        let t = load_texture(&rgb, "tex").unwrap();
        check(&t, 3, data.iter().map(|&s| s as f32 / 255.0).collect());
        let grey = dir.0.join("grey16.png");
        let data16 = u16s((W * H) as usize);
        image::ImageBuffer::<image::Luma<u16>, _>::from_raw(W, H, data16.clone())
            .unwrap()
            .save(&grey)
            .unwrap();
        let t = load_texture(&grey, "tex").unwrap();
        check(&t, 1, data16.iter().map(|&s| s as f32 / 65535.0).collect());
    }

    #[test]
    fn texture_file_errors_name_the_file() {
        let dir = TempDir::new("errors");
        let missing = dir.0.join("missing.tif");
        let e = load_texture(&missing, "x").unwrap_err();
        assert!(e.contains("missing.tif"), "{e}");
        let junk = dir.0.join("junk.tif");
        std::fs::write(&junk, b"hello, not a texture").unwrap();
        let e = load_texture(&junk, "x").unwrap_err();
        assert!(
            e.contains("junk.tif") && e.contains("not a TIFF or PNG"),
            "{e}"
        );
        // Truncated files of both kinds, at every length: errors, no panic.
        let full = build_tiff(
            false,
            Some((16, 16)),
            20,
            18,
            3,
            Sample::U8,
            &vec![7.0; 20 * 18 * 3],
        );
        let cut = dir.0.join("cut.tif");
        for len in (4..full.len()).step_by(97) {
            std::fs::write(&cut, &full[..len]).unwrap();
            if let Err(e) = load_texture(&cut, "x") {
                assert!(e.contains("cut.tif"), "{e}");
            }
        }
        let png = dir.0.join("cut.png");
        image::save_buffer(&png, &[1, 2, 3], 1, 1, image::ExtendedColorType::Rgb8).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        std::fs::File::create(&png)
            .unwrap()
            .write_all(&bytes[..bytes.len() / 2])
            .unwrap();
        let e = load_texture(&png, "x").unwrap_err();
        assert!(e.contains("cut.png"), "{e}");
        // Signed samples are refused.
        let signed = dir.0.join("signed.tif");
        encode::<colortype::GrayI16>(&signed, W, H, &vec![-5i16; (W * H) as usize]);
        let e = load_texture(&signed, "x").unwrap_err();
        assert!(e.contains("signed.tif") && e.contains("signed"), "{e}");
    }

    #[test]
    fn texture_file_resolves_on_the_searchpath() {
        let dir = TempDir::new("resolve");
        let (a, b, base) = (dir.0.join("a"), dir.0.join("b"), dir.0.join("base"));
        for d in [&a, &b, &base] {
            std::fs::create_dir_all(d.join("sub")).unwrap();
        }
        let touch = |p: PathBuf| {
            std::fs::write(&p, b"x").unwrap();
            p
        };
        let in_b = touch(b.join("t.tif"));
        touch(base.join("t.tif"));
        let only_base = touch(base.join("sub/u.tif"));
        let path = [a.clone(), b.clone()];
        assert_eq!(resolve_texture("t.tif", &path, &base), Some(in_b.clone()));
        assert_eq!(resolve_texture("sub/u.tif", &path, &base), Some(only_base));
        assert_eq!(resolve_texture("nope.tif", &path, &base), None);
        assert_eq!(resolve_texture("sub", &path, &base), None); // a directory
        assert_eq!(resolve_texture("", &path, &base), None);
        let abs = in_b.to_str().unwrap();
        assert_eq!(
            resolve_texture(abs, &[], Path::new("/nonexistent")),
            Some(in_b.clone())
        );
        let gone = dir.0.join("gone.tif");
        assert_eq!(resolve_texture(gone.to_str().unwrap(), &path, &base), None);
    }
}
