//! Image files: writing the rendered frame as the RIB `Display` asks, and
//! reading PNG/TIFF/EXR back (for tests and comparisons).
//!
//! The pipeline's [`Image`] is linear RGBA, premultiplied by alpha. Files get
//! the samples as they are: no gamma and no exposure (RenderMan's default
//! `Exposure 1 1` is the identity), 8-bit samples clamped to [0, 1] and
//! rounded. Alpha follows each format's own convention:
//! - TIFF stores associated (premultiplied) alpha, marked `ExtraSamples = 1`,
//!   which is what RenderMan renderers write, so samples go out unchanged.
//! - OpenEXR defines associated alpha and linear float samples: half by
//!   default, 32-bit float with `--float`; nothing is clamped.
//! - PNG defines unassociated alpha, so colour is divided by alpha on the
//!   way out and multiplied back on the way in.
//!
//! An "rgb" file holds the premultiplied colour, i.e. the frame composited
//! over black, which is what a viewer shows for it.

use reyes_pipeline::Image;
use std::path::Path;

pub mod exr_file;
pub mod imaging;
mod png_file;
#[cfg(test)]
mod tests;
mod tiff_file;

/// The channels a `Display` mode asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Channels {
    Rgb,
    Rgba,
    /// "a": alpha alone, written as a grey image.
    Alpha,
}

impl Channels {
    fn parse(mode: &str) -> Result<Self, String> {
        match mode.to_ascii_lowercase().as_str() {
            "rgb" => Ok(Channels::Rgb),
            "rgba" => Ok(Channels::Rgba),
            "a" => Ok(Channels::Alpha),
            m if m.contains('z') => Err(format!(
                "display mode \"{mode}\" has depth: write it with write_depth"
            )),
            _ => Err(format!(
                "display mode \"{mode}\" not supported (use \"rgb\", \"rgba\" or \"a\")"
            )),
        }
    }

    fn count(self) -> usize {
        match self {
            Channels::Rgb => 3,
            Channels::Rgba => 4,
            Channels::Alpha => 1,
        }
    }
}

/// The file formats, chosen by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Png,
    Tiff,
    Exr,
}

impl Format {
    fn of(path: &Path) -> Result<Self, String> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("tif" | "tiff") => Ok(Format::Tiff),
            Some("exr") => Ok(Format::Exr),
            _ => Err(format!(
                "{}: unsupported image file type (use .png, .tif, .tiff or .exr)",
                path.display()
            )),
        }
    }
}

/// Checks before rendering that `path` names a format this module writes
/// with the samples asked for (`float`: 32-bit float), so that a render is
/// never thrown away for want of a writer.
pub fn check_path(path: &Path, float: bool) -> Result<(), String> {
    match Format::of(path)? {
        Format::Png if float => Err(format!(
            "{}: PNG has no float samples; use .tif or .exr with --float",
            path.display()
        )),
        _ => Ok(()),
    }
}

/// The image file extension a RIB `Display` type implies when its name has
/// none: OpenEXR drivers write `.exr`, every other driver TIFF, as
/// RenderMan's "file" display does.
pub fn extension_for_display_type(kind: &str) -> &'static str {
    match kind.to_ascii_lowercase().as_str() {
        "exr" | "openexr" => "exr",
        "png" => "png",
        _ => "tif",
    }
}

/// Writes `image` to `path` in the format its extension names, with the
/// channels of the RIB `Display` `mode` ("rgb", "rgba" or "a"). `float`
/// asks for 32-bit float samples (TIFF and EXR; EXR is half otherwise).
pub fn write_image(path: &Path, image: &Image, mode: &str, float: bool) -> Result<(), String> {
    let channels = Channels::parse(mode)?;
    let format = Format::of(path)?;
    let expected = image.width as usize * image.height as usize * 4;
    if image.width == 0 || image.height == 0 {
        return Err(format!(
            "{}: cannot write an empty {}x{} image",
            path.display(),
            image.width,
            image.height
        ));
    }
    if image.rgba.len() != expected {
        return Err(format!(
            "{}: image data has {} floats, {}x{} RGBA needs {expected}",
            path.display(),
            image.rgba.len(),
            image.width,
            image.height
        ));
    }
    let result = match (format, float) {
        (Format::Png, true) => {
            Err("PNG has no float samples; use .tif or .exr for float output".into())
        }
        (Format::Png, false) => png_file::write(path, image, channels),
        (Format::Tiff, _) => tiff_file::write(path, image, channels, float),
        (Format::Exr, _) => write_exr(path, image, channels, float),
    };
    result.map_err(|e| format!("{}: {e}", path.display()))
}

/// Whether the `Display` mode has the depth channel (`z`, `rgbz`, `rgbaz`).
pub fn mode_has_depth(mode: &str) -> bool {
    matches!(mode.to_ascii_lowercase().as_str(), "z" | "rgbz" | "rgbaz")
}

/// Writes a `Display` whose mode has depth: `"z"` alone as one float
/// channel (TIFF grey float, EXR `Z`), `"rgbz"`/`"rgbaz"` as the colour
/// channels and `Z` (EXR only). `depth` is per pixel, rows top to bottom.
pub fn write_depth(path: &Path, image: &Image, depth: &[f32], mode: &str) -> Result<(), String> {
    let format = Format::of(path)?;
    let n = image.width as usize * image.height as usize;
    if depth.len() != n {
        return Err(format!(
            "{}: depth has {} values for {n} pixels",
            path.display(),
            depth.len()
        ));
    }
    let lower = mode.to_ascii_lowercase();
    let colour: &[(&str, usize)] = match lower.as_str() {
        "z" => &[],
        "rgbz" => &[("R", 0), ("G", 1), ("B", 2)],
        "rgbaz" => &[("R", 0), ("G", 1), ("B", 2), ("A", 3)],
        _ => return Err(format!("display mode {mode:?} has no depth")),
    };
    let result = match format {
        Format::Png => Err("PNG cannot hold depth; use .tif or .exr".to_string()),
        Format::Tiff if colour.is_empty() => {
            let z = Image {
                width: image.width,
                height: image.height,
                rgba: depth.iter().flat_map(|&z| [0.0, 0.0, 0.0, z]).collect(),
            };
            tiff_file::write(path, &z, Channels::Alpha, true)
        }
        Format::Tiff => Err(format!(
            "TIFF holds the colour or the depth: use .exr for \"{mode}\", or one Display for each"
        )),
        Format::Exr => {
            let mut list: Vec<exr_file::NamedChannel> = colour
                .iter()
                .map(|&(name, k)| exr_file::NamedChannel {
                    name,
                    samples: image.rgba.chunks_exact(4).map(|p| p[k]).collect(),
                })
                .collect();
            list.push(exr_file::NamedChannel {
                name: "Z",
                samples: depth.to_vec(),
            });
            exr_file::write_channels(
                path,
                image.width,
                image.height,
                list,
                exr_file::PixelType::Float,
            )
        }
    };
    result.map_err(|e| format!("{}: {e}", path.display()))
}

/// The frame as EXR channels named as the Display mode asks (`R`, `G`, `B`,
/// `A`; alpha alone is `A`).
fn write_exr(path: &Path, image: &Image, channels: Channels, float: bool) -> Result<(), String> {
    // (EXR name, index in the RGBA pixel)
    let names: &[(&str, usize)] = match channels {
        Channels::Rgb => &[("R", 0), ("G", 1), ("B", 2)],
        Channels::Rgba => &[("R", 0), ("G", 1), ("B", 2), ("A", 3)],
        Channels::Alpha => &[("A", 3)],
    };
    let list = names
        .iter()
        .map(|&(name, k)| exr_file::NamedChannel {
            name,
            samples: image.rgba.chunks_exact(4).map(|p| p[k]).collect(),
        })
        .collect();
    let pixel = if float {
        exr_file::PixelType::Float
    } else {
        exr_file::PixelType::Half
    };
    exr_file::write_channels(path, image.width, image.height, list, pixel)
}

/// Reads the OpenEXR file at `path`, whatever its name.
pub fn read_exr(path: &Path) -> Result<Image, String> {
    exr_file::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Reads a PNG, TIFF (8-bit, 16-bit or float; grey, grey+alpha, RGB or
/// RGBA) or EXR (R, G, B, A or Y) into a premultiplied [`Image`]. Integer
/// samples map to [0, 1]; grey fills all three colour channels; a file
/// without alpha is opaque.
pub fn read_image(path: &Path) -> Result<Image, String> {
    let result = match Format::of(path)? {
        Format::Png => png_file::read(path),
        Format::Tiff => tiff_file::read(path),
        Format::Exr => exr_file::read(path),
    };
    result.map_err(|e| format!("{}: {e}", path.display()))
}

/// The samples of `image` for `channels`, interleaved, in [0, 1]-ish f32.
/// `straight` divides colour by alpha (for formats with unassociated alpha);
/// where alpha is 0 the colour is left as it is (0 for a well-formed
/// premultiplied image).
fn samples(image: &Image, channels: Channels, straight: bool) -> Vec<f32> {
    let mut out = Vec::with_capacity(image.rgba.len() / 4 * channels.count());
    for p in image.rgba.chunks_exact(4) {
        match channels {
            Channels::Rgb => out.extend_from_slice(&p[..3]),
            Channels::Alpha => out.push(p[3]),
            Channels::Rgba if straight && p[3] > 0.0 => {
                out.extend(p[..3].iter().map(|c| c / p[3]));
                out.push(p[3]);
            }
            Channels::Rgba => out.extend_from_slice(p),
        }
    }
    out
}

/// An 8-bit sample: clamped to [0, 1] and rounded (NaN becomes 0).
fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Builds an [`Image`] from interleaved samples with `n` channels per
/// pixel (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA). `premultiply` multiplies
/// colour by alpha (for files with unassociated alpha).
fn from_samples(
    width: u32,
    height: u32,
    data: &[f32],
    n: usize,
    premultiply: bool,
) -> Result<Image, String> {
    let pixels = width as usize * height as usize;
    if !(1..=4).contains(&n) || data.len() < pixels * n {
        return Err(format!(
            "{} samples for {width}x{height} pixels of {n} channels",
            data.len()
        ));
    }
    let mut image = Image::new(width, height);
    for (out, p) in image.rgba.chunks_exact_mut(4).zip(data.chunks_exact(n)) {
        let (rgb, a) = match n {
            1 => ([p[0]; 3], 1.0),
            2 => ([p[0]; 3], p[1]),
            3 => ([p[0], p[1], p[2]], 1.0),
            _ => ([p[0], p[1], p[2]], p[3]),
        };
        let k = if premultiply { a } else { 1.0 };
        out.copy_from_slice(&[rgb[0] * k, rgb[1] * k, rgb[2] * k, a]);
    }
    Ok(image)
}
