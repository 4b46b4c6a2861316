//! PNG through the `image` crate: 8-bit out, 8- or 16-bit in. PNG alpha is
//! unassociated, so colour is un-premultiplied on write and premultiplied
//! again on read.

use super::{from_samples, samples, to_u8, Channels};
use image::{ExtendedColorType, ImageFormat};
use reyes_pipeline::Image;
use std::path::Path;

pub(super) fn write(path: &Path, image: &Image, channels: Channels) -> Result<(), String> {
    let bytes: Vec<u8> = samples(image, channels, true)
        .into_iter()
        .map(to_u8)
        .collect();
    let color = match channels {
        Channels::Rgb => ExtendedColorType::Rgb8,
        Channels::Rgba => ExtendedColorType::Rgba8,
        Channels::Alpha => ExtendedColorType::L8,
    };
    image::save_buffer_with_format(
        path,
        &bytes,
        image.width,
        image.height,
        color,
        ImageFormat::Png,
    )
    .map_err(|e| e.to_string())
}

pub(super) fn read(path: &Path) -> Result<Image, String> {
    let decoded = image::ImageReader::open(path)
        .map_err(|e| e.to_string())?
        .with_guessed_format()
        .map_err(|e| e.to_string())?
        .decode()
        .map_err(|e| e.to_string())?;
    let (width, height) = (decoded.width(), decoded.height());
    // The conversions scale 8- and 16-bit samples to [0, 1] and spread grey
    // over RGB.
    if decoded.color().has_alpha() {
        let rgba = decoded.into_rgba32f();
        from_samples(width, height, rgba.as_raw(), 4, true)
    } else {
        let rgb = decoded.into_rgb32f();
        from_samples(width, height, rgb.as_raw(), 3, false)
    }
}
