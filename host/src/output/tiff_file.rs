//! TIFF through the `tiff` crate directly (the `image` crate cannot write
//! float TIFF or mark alpha as associated): 8-bit or 32-bit float out,
//! 8/16-bit integer or 32/64-bit float in.
//!
//! Alpha is written as associated (`ExtraSamples = 1`), RenderMan's
//! convention, so premultiplied samples go out unchanged. On read, alpha
//! marked unassociated (2) is premultiplied; associated or unspecified
//! alpha is taken as already premultiplied.

use super::{from_samples, samples, to_u8, Channels};
use reyes_pipeline::Image;
use std::fs::File;
use std::io::{BufReader, Cursor, Seek, Write};
use std::path::Path;
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::compression::DeflateLevel;
use tiff::encoder::{Compression, TiffEncoder, TiffValue};
use tiff::tags::Tag;
use tiff::ColorType as FileColor;

/// TIFF `ExtraSamples` values.
const ASSOCIATED_ALPHA: u16 = 1;
const UNASSOCIATED_ALPHA: u16 = 2;

pub(super) fn write(
    path: &Path,
    image: &Image,
    channels: Channels,
    float: bool,
) -> Result<(), String> {
    // Encode in memory: the encoder owns its writer and would drop (and
    // swallow) a failing file's last flush.
    let mut buffer = Cursor::new(Vec::new());
    let mut encoder = TiffEncoder::new(&mut buffer)
        .map_err(|e| e.to_string())?
        .with_compression(Compression::Deflate(DeflateLevel::Balanced));
    let data = samples(image, channels, false);
    let (w, h) = (image.width, image.height);
    let result = if float {
        match channels {
            Channels::Rgb => put::<colortype::RGB32Float, _>(&mut encoder, w, h, &data, false),
            Channels::Rgba => put::<colortype::RGBA32Float, _>(&mut encoder, w, h, &data, true),
            Channels::Alpha => put::<colortype::Gray32Float, _>(&mut encoder, w, h, &data, false),
        }
    } else {
        let bytes: Vec<u8> = data.into_iter().map(to_u8).collect();
        match channels {
            Channels::Rgb => put::<colortype::RGB8, _>(&mut encoder, w, h, &bytes, false),
            Channels::Rgba => put::<colortype::RGBA8, _>(&mut encoder, w, h, &bytes, true),
            Channels::Alpha => put::<colortype::Gray8, _>(&mut encoder, w, h, &bytes, false),
        }
    };
    result.map_err(|e| e.to_string())?;
    std::fs::write(path, buffer.into_inner()).map_err(|e| e.to_string())
}

/// Writes one image of colour type `C`; `alpha` marks the last sample as
/// associated alpha.
fn put<C: ColorType, W: Write + Seek>(
    encoder: &mut TiffEncoder<W>,
    width: u32,
    height: u32,
    data: &[C::Inner],
    alpha: bool,
) -> tiff::TiffResult<()>
where
    [C::Inner]: TiffValue,
{
    let mut image = encoder.new_image::<C>(width, height)?;
    if alpha {
        image
            .encoder()
            .write_tag(Tag::ExtraSamples, &[ASSOCIATED_ALPHA][..])?;
    }
    image.write_data(data)
}

pub(super) fn read(path: &Path) -> Result<Image, String> {
    let file = File::open(path).map_err(|e| e.to_string())?;
    let mut decoder = Decoder::new(BufReader::new(file))
        .map_err(|e| e.to_string())?
        // Our own renders can exceed the default buffer limit at film sizes.
        .with_limits(Limits::unlimited());
    let (width, height) = decoder.dimensions().map_err(|e| e.to_string())?;
    let n = match decoder.colortype().map_err(|e| e.to_string())? {
        FileColor::Gray(_) => 1,
        FileColor::GrayA(_) => 2,
        FileColor::RGB(_) => 3,
        FileColor::RGBA(_) => 4,
        // The decoder reports grey plus an extra sample as multiband.
        FileColor::Multiband { num_samples: 2, .. } => 2,
        other => return Err(format!("unsupported TIFF colour type {other:?}")),
    };
    let extra = decoder
        .find_tag_unsigned_vec::<u16>(Tag::ExtraSamples)
        .map_err(|e| e.to_string())?
        .unwrap_or_default();
    let premultiply = extra.first() == Some(&UNASSOCIATED_ALPHA);
    let data: Vec<f32> = match decoder.read_image().map_err(|e| e.to_string())? {
        DecodingResult::U8(v) => v.into_iter().map(|s| f32::from(s) / 255.0).collect(),
        DecodingResult::U16(v) => v.into_iter().map(|s| f32::from(s) / 65535.0).collect(),
        DecodingResult::F32(v) => v,
        DecodingResult::F64(v) => v.into_iter().map(|s| s as f32).collect(),
        _ => return Err("unsupported TIFF sample format".into()),
    };
    from_samples(width, height, &data, n, premultiply)
}
