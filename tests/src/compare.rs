//! Image comparison with a per-channel tolerance and an allowed fraction of
//! differing pixels. A failed comparison leaves a diff image (red where the
//! images differ, the expected image dimmed elsewhere) plus both inputs in
//! `target/test-diffs/`, and its message names them.

use crate::{file_stem, workspace_root};
use reyes::output::write_image;
use reyes_pipeline::cpu::metrics::{pixels_differ, rmse};
use reyes_pipeline::Image;
use std::fmt;
use std::path::{Path, PathBuf};

/// How different two images may be and still match.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// A pixel differs when some channel differs by more than this.
    pub channel: f32,
    /// The images match when at most this fraction (0..1) of pixels differ.
    pub max_fraction: f64,
}

impl Tolerance {
    /// Bit-identical.
    pub const EXACT: Tolerance = Tolerance {
        channel: 0.0,
        max_fraction: 0.0,
    };

    pub fn new(channel: f32, max_fraction: f64) -> Self {
        Tolerance {
            channel,
            max_fraction,
        }
    }
}

/// What a comparison measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// Pixels with some channel over the tolerance.
    pub differing: usize,
    pub pixels: usize,
    /// The largest difference of any channel of any pixel.
    pub max_difference: f32,
    /// Over all RGBA channels.
    pub rmse: f64,
}

impl Comparison {
    /// The fraction of pixels that differ.
    pub fn fraction(&self) -> f64 {
        self.differing as f64 / self.pixels.max(1) as f64
    }
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} of {} pixels ({:.3}%) differ, max channel difference {}, rmse {:.6}",
            self.differing,
            self.pixels,
            100.0 * self.fraction(),
            self.max_difference,
            self.rmse
        )
    }
}

/// Where failed comparisons leave their images: `target/test-diffs/`
/// (under `CARGO_TARGET_DIR` when that is set).
pub fn diff_dir() -> PathBuf {
    let target = match std::env::var_os("CARGO_TARGET_DIR") {
        // A relative target dir is relative to where cargo ran, which for
        // the workspace's tests is the root.
        Some(dir) => workspace_root().join(dir),
        None => workspace_root().join("target"),
    };
    target.join("test-diffs")
}

/// The three files a failed comparison named `name` writes.
fn diff_paths(name: &str) -> [PathBuf; 3] {
    let (dir, stem) = (diff_dir(), file_stem(name));
    [
        dir.join(format!("{stem}.png")),
        dir.join(format!("{stem}.actual.png")),
        dir.join(format!("{stem}.expected.png")),
    ]
}

/// Compares `actual` with `expected`. Matching removes any diff files an
/// earlier failure of `name` left; failing writes them and returns a
/// message with the numbers and the diff image's path.
pub fn compare_images(
    name: &str,
    actual: &Image,
    expected: &Image,
    tolerance: Tolerance,
) -> Result<Comparison, String> {
    if (actual.width, actual.height) != (expected.width, expected.height) {
        return Err(format!(
            "{name}: image is {}x{}, expected {}x{}",
            actual.width, actual.height, expected.width, expected.height
        ));
    }
    let mut differs = Vec::with_capacity(actual.rgba.len() / 4);
    let mut max_difference = 0.0f32;
    for (p, q) in actual
        .rgba
        .chunks_exact(4)
        .zip(expected.rgba.chunks_exact(4))
    {
        let (p, q) = ([p[0], p[1], p[2], p[3]], [q[0], q[1], q[2], q[3]]);
        differs.push(pixels_differ(p, q, tolerance.channel));
        for c in 0..4 {
            // NaN compares false and would vanish from the maximum.
            let d = (p[c] - q[c]).abs();
            max_difference = if d.is_nan() {
                f32::NAN
            } else {
                max_difference.max(d)
            };
        }
    }
    let comparison = Comparison {
        differing: differs.iter().filter(|&&d| d).count(),
        pixels: differs.len(),
        max_difference,
        rmse: rmse(actual, expected),
    };
    let paths = diff_paths(name);
    if comparison.fraction() <= tolerance.max_fraction {
        for path in &paths {
            let _ = std::fs::remove_file(path);
        }
        return Ok(comparison);
    }
    let written = write_diff(&paths, actual, expected, &differs);
    let files = match written {
        Ok(()) => format!(
            "diff image: {} (actual and expected beside it)",
            paths[0].display()
        ),
        Err(e) => format!("could not write the diff image: {e}"),
    };
    Err(format!(
        "{name}: {comparison}; allowed {:.3}% over {}; {files}",
        100.0 * tolerance.max_fraction,
        tolerance.channel
    ))
}

/// Writes the diff image and both inputs.
fn write_diff(
    paths: &[PathBuf; 3],
    actual: &Image,
    expected: &Image,
    differs: &[bool],
) -> Result<(), String> {
    let dir = paths[0].parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    write_image(&paths[0], &diff_image(expected, differs), "rgb", false)?;
    write_image(&paths[1], actual, "rgba", false)?;
    write_image(&paths[2], expected, "rgba", false)
}

/// Red where `differs`, elsewhere the expected image's luminance at a third
/// so that the red stands out but the picture stays recognizable.
fn diff_image(expected: &Image, differs: &[bool]) -> Image {
    let mut out = Image::new(expected.width, expected.height);
    let pixels = out
        .rgba
        .chunks_exact_mut(4)
        .zip(expected.rgba.chunks_exact(4));
    for ((o, e), &d) in pixels.zip(differs) {
        let grey = (0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2]).clamp(0.0, 1.0) / 3.0;
        let rgb = if d { [1.0, 0.0, 0.0] } else { [grey; 3] };
        o.copy_from_slice(&[rgb[0], rgb[1], rgb[2], 1.0]);
    }
    out
}

#[cfg(test)]
mod tests;

/// Whether two float buffers (images, depths) are the same bit for bit
/// (renders that must not depend on how the work was split).
pub fn same_bits(a: &[f32], b: &[f32]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}
