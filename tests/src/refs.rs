//! Reference images: small 8-bit PNGs under `tests/refs/`, checked in,
//! that renders are compared against. `UPDATE_REFS=1` (re)writes them from
//! the current renders instead of comparing; review the new files before
//! committing them.
//!
//! Renders are passed through the same PNG encoding before comparison, so
//! a render that has not changed matches its reference exactly and the
//! tolerance only has to cover real differences.

use crate::compare::{compare_images, diff_dir, Comparison, Tolerance};
use crate::{file_stem, workspace_root};
use reyes::output::{read_image, write_image};
use reyes_pipeline::Image;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The largest reference image, in pixels (320x240): the references are in
/// the repository, so render small or [`downsample`].
pub const MAX_REF_PIXELS: usize = 320 * 240;

/// `tests/refs/` in the workspace.
pub fn refs_dir() -> PathBuf {
    workspace_root().join("tests/refs")
}

/// Whether `UPDATE_REFS` asks for the references to be rewritten (set to
/// anything but empty or "0").
pub fn updating_refs() -> bool {
    std::env::var_os("UPDATE_REFS").is_some_and(|v| !v.is_empty() && v != "0")
}

/// Compares `actual` with `tests/refs/<name>.png`, or with `UPDATE_REFS=1`
/// writes it there. A missing reference is an error naming the fix.
pub fn check_ref(name: &str, actual: &Image, tolerance: Tolerance) -> Result<Comparison, String> {
    check_ref_in(&refs_dir(), updating_refs(), name, actual, tolerance)
}

/// [`check_ref`] against references in `dir`.
pub(crate) fn check_ref_in(
    dir: &Path,
    update: bool,
    name: &str,
    actual: &Image,
    tolerance: Tolerance,
) -> Result<Comparison, String> {
    let pixels = actual.width as usize * actual.height as usize;
    if pixels > MAX_REF_PIXELS {
        return Err(format!(
            "{name}: a {}x{} reference is too big (at most {MAX_REF_PIXELS} pixels); \
             render smaller or downsample",
            actual.width, actual.height
        ));
    }
    let path = dir.join(format!("{}.png", file_stem(name)));
    if update {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        write_image(&path, actual, "rgba", false)?;
        let _ = writeln!(std::io::stderr(), "UPDATED: {}", path.display());
        let stored = read_image(&path)?;
        return compare_images(name, &stored, &stored, Tolerance::EXACT);
    }
    if !path.exists() {
        return Err(format!(
            "{name}: no reference image {}; run with UPDATE_REFS=1 to create it",
            path.display()
        ));
    }
    let reference = read_image(&path)?;
    compare_images(name, &as_stored(name, actual)?, &reference, tolerance)
}

/// `image` as it reads back from a reference PNG (8-bit, straight alpha).
fn as_stored(name: &str, image: &Image) -> Result<Image, String> {
    let dir = diff_dir();
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    // Unique per process and name: tests run in parallel threads.
    let path = dir.join(format!(
        "{}.{}.stored.png",
        file_stem(name),
        std::process::id()
    ));
    write_image(&path, image, "rgba", false)?;
    let stored = read_image(&path);
    let _ = std::fs::remove_file(&path);
    stored
}

/// Shrinks `image` by `factor` in each direction with a box filter
/// (averaging premultiplied samples, which is what filtering them means).
/// A remainder of fewer than `factor` rows or columns is dropped.
///
/// # Panics
/// If `factor` is 0.
pub fn downsample(image: &Image, factor: u32) -> Image {
    assert!(factor > 0, "downsample factor 0");
    let (w, h) = (image.width / factor, image.height / factor);
    let mut out = Image::new(w, h);
    let scale = 1.0 / (factor * factor) as f32;
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 4];
            for dy in 0..factor {
                for dx in 0..factor {
                    let p = image.pixel(x * factor + dx, y * factor + dy);
                    sum.iter_mut().zip(p).for_each(|(s, v)| *s += v);
                }
            }
            let i = (y as usize * w as usize + x as usize) * 4;
            out.rgba[i..i + 4].copy_from_slice(&sum.map(|s| s * scale));
        }
    }
    out
}

#[cfg(test)]
mod tests;
