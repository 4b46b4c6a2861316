//! The RISpec's imaging steps between the filtered pixels and the file:
//! the `Imager` (the standard `background` and `clamptoalpha`), `Exposure`
//! (gain, then gamma, on the colour channels) and `Quantize` (scale by
//! `one`, add dither, round, clamp to `[min, max]`), in that order.
//!
//! The result is still a float [`Image`]: quantized samples come out as
//! `q / one`, which the 8-bit writers store exactly when `one` is 255 (the
//! RISpec's default) and to the nearest 8-bit step otherwise. `one = 0`
//! means float output: nothing is quantized.

use super::Image;

/// The `Quantize "rgba"` numbers in force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantize {
    pub one: i32,
    pub min: i32,
    pub max: i32,
    pub dither: f64,
}

impl Quantize {
    /// `one = 0`: the RISpec's request for unquantized (float) output.
    pub fn is_float(&self) -> bool {
        self.one == 0
    }
}

/// The imager shaders run on the final pixels: the standard ones of
/// prman and Aqsis, done here as their RSL says, and RSL imager shaders,
/// which the renderer runs on the GPU ([`reyes_pipeline::Renderer::run_imager`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Imager {
    /// `background`: `Ci += (1 - alpha) * background; Oi = alpha = 1`.
    Background([f32; 3]),
    /// `clamptoalpha`: each colour channel clamped to `[0, alpha]` (so
    /// that premultiplied colour stays valid).
    ClampToAlpha,
    /// An RSL imager shader.
    Shader(std::sync::Arc<reyes_pipeline::ImagerProgram>),
}

impl Imager {
    /// Whether `Imager name` is one done here (or none: `""`, `"null"`),
    /// not an RSL shader.
    pub fn is_standard(name: &str) -> bool {
        matches!(name, "" | "null" | "background" | "clamptoalpha")
    }
}

/// Runs a standard `imager` on every pixel (premultiplied colour, alpha);
/// an RSL one was run by the renderer already.
pub fn run_imager(image: &mut Image, imager: &Imager) {
    if let Imager::Shader(_) = imager {
        return;
    }
    for p in image.rgba.chunks_exact_mut(4) {
        let alpha = p[3];
        match imager {
            Imager::Background(bg) => {
                for (c, b) in p[..3].iter_mut().zip(bg) {
                    *c += (1.0 - alpha) * b;
                }
                p[3] = 1.0;
            }
            Imager::ClampToAlpha => {
                for c in &mut p[..3] {
                    *c = c.clamp(0.0, alpha.max(0.0));
                }
            }
            Imager::Shader(_) => {}
        }
    }
}

/// `Exposure` on the colour channels: `(gain * c)^(1 / gamma)`, as the
/// RISpec orders it; the identity for `Exposure 1 1`. Colour stays
/// premultiplied (the filtered pixel is what the RISpec exposes).
pub fn expose(image: &mut Image, gain: f64, gamma: f64) {
    if gain == 1.0 && gamma == 1.0 {
        return;
    }
    let inv = 1.0 / gamma;
    for p in image.rgba.chunks_exact_mut(4) {
        for c in &mut p[..3] {
            let v = gain * *c as f64;
            // Negative colour (possible from negative filter lobes) keeps
            // its sign through the power.
            *c = (v.signum() * v.abs().powf(inv)) as f32;
        }
    }
}

/// `Quantize` on every channel, alpha included: `clamp(round(one * v +
/// dither * r), min, max) / one`, with `r` uniform in [-1, 1] from a fixed
/// hash of the pixel and channel (frames are repeatable).
pub fn quantize(image: &mut Image, q: &Quantize) {
    if q.is_float() {
        return;
    }
    let one = q.one as f64;
    for (i, v) in image.rgba.iter_mut().enumerate() {
        *v = (quantize_sample(*v, q, i as u32) / one) as f32;
    }
}

/// One sample quantized: `clamp(round(one * v + dither * r), min, max)`,
/// `r` from `index` (the sample's place in the RGBA image); NaN is 0.
pub fn quantize_sample(v: f32, q: &Quantize, index: u32) -> f64 {
    let r = dither_noise(index);
    let x = (q.one as f64 * v as f64 + q.dither * r).round();
    let x = if x.is_nan() { 0.0 } else { x };
    x.clamp(q.min as f64, q.max as f64)
}

/// A value in [-1, 1] from the sample index (a 32-bit integer hash).
fn dither_noise(index: u32) -> f64 {
    let mut h = index.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
    h ^= h >> 16;
    h = h.wrapping_mul(0x7FEB_352D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846C_A68B);
    h ^= h >> 16;
    h as f64 / u32::MAX as f64 * 2.0 - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_pixel(rgba: [f32; 4]) -> Image {
        let mut image = Image::new(1, 1);
        image.rgba.copy_from_slice(&rgba);
        image
    }

    #[test]
    fn the_standard_imagers_do_what_their_rsl_says() {
        // a half-covered red pixel over a blue background
        let mut image = one_pixel([0.5, 0.0, 0.0, 0.5]);
        run_imager(&mut image, &Imager::Background([0.0, 0.0, 1.0]));
        assert_eq!(image.rgba, [0.5, 0.0, 0.5, 1.0]);
        // an empty pixel is the background
        let mut empty = one_pixel([0.0; 4]);
        run_imager(&mut empty, &Imager::Background([0.2, 0.4, 0.6]));
        assert_eq!(empty.rgba, [0.2, 0.4, 0.6, 1.0]);
        // colour clamped into [0, alpha]
        let mut hot = one_pixel([0.9, -0.1, 0.3, 0.5]);
        run_imager(&mut hot, &Imager::ClampToAlpha);
        assert_eq!(hot.rgba, [0.5, 0.0, 0.3, 0.5]);
    }

    #[test]
    fn exposure_is_gain_then_gamma_on_colour_only() {
        let mut image = one_pixel([0.25, 0.5, 1.0, 0.5]);
        expose(&mut image, 2.0, 2.0);
        let want = [0.5f32.sqrt(), 1.0, 2.0f32.sqrt(), 0.5];
        for (g, w) in image.rgba.iter().zip(want) {
            assert!((g - w).abs() < 1e-6, "{:?}", image.rgba);
        }
        let mut same = one_pixel([0.3, 0.2, 0.1, 1.0]);
        expose(&mut same, 1.0, 1.0);
        assert_eq!(same.rgba, [0.3, 0.2, 0.1, 1.0]);
    }

    #[test]
    fn quantize_rounds_clamps_and_dithers_within_its_amplitude() {
        let no_dither = Quantize {
            one: 255,
            min: 10,
            max: 200,
            dither: 0.0,
        };
        let mut image = one_pixel([0.0, 0.5, 1.0, 100.4 / 255.0]);
        quantize(&mut image, &no_dither);
        assert_eq!(
            image
                .rgba
                .iter()
                .map(|v| (v * 255.0).round() as i32)
                .collect::<Vec<_>>(),
            [10, 128, 200, 100]
        );
        // Dither of amplitude d moves a value by at most d steps before
        // rounding, and spreads a constant over both neighbours.
        let dithered = Quantize {
            one: 255,
            min: 0,
            max: 255,
            dither: 0.5,
        };
        let mut flat = Image::new(64, 64);
        flat.rgba.iter_mut().for_each(|v| *v = 100.5 / 255.0);
        quantize(&mut flat, &dithered);
        let steps: Vec<i32> = flat
            .rgba
            .iter()
            .map(|v| (v * 255.0).round() as i32)
            .collect();
        assert!(steps.iter().all(|&s| s == 100 || s == 101));
        let ups = steps.iter().filter(|&&s| s == 101).count() as f64 / steps.len() as f64;
        assert!((0.4..0.6).contains(&ups), "{ups}");
        // one = 0: float output, untouched.
        let mut float = one_pixel([1.7, -0.2, 0.3, 1.0]);
        quantize(
            &mut float,
            &Quantize {
                one: 0,
                min: 0,
                max: 0,
                dither: 0.0,
            },
        );
        assert_eq!(float.rgba, [1.7, -0.2, 0.3, 1.0]);
    }
}
