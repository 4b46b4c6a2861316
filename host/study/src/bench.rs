//! What the benchmark binaries and the trade-off study share: bringing the
//! GPU up to speed before timing, the median of the timed frames, and the
//! renderer a binary exits without.
//!
//! Every measured case starts after untimed frames that last a fixed time
//! (at least one frame): the pipelines are compiled, the queues and pools
//! sized, and the GPU under steady load, whatever ran before.
//!
//! A short warm-up does not undo the one history effect measured so far:
//! on the H100 and H200, frames right after any cold compile of a
//! pipeline by the driver took up to 6x longer, fading over a second or
//! two (`history-bench`, BENCHMARKS.md "Performance history"); pipelines
//! from the driver's disk cache do not show it. So `reyes-bench`, which compares executors, makes a new
//! renderer for every case, and the study (`tradeoff`) renders its
//! multipass points in a renderer of their own (its H100 run in
//! `docs/tradeoff_h100.md` predates that and carries the effect).

use reyes_pipeline::{PreparedScene, RenderError, RenderSettings, Renderer};
use std::time::{Duration, Instant};

/// Renders `scene` untimed: at least `frames` frames, and until `min`
/// has passed.
pub fn warm_up(
    renderer: &mut Renderer,
    scene: &PreparedScene,
    settings: &RenderSettings,
    frames: usize,
    min: Duration,
) -> Result<(), RenderError> {
    let start = Instant::now();
    let mut done = 0;
    while done < frames || start.elapsed() < min {
        renderer.render_prepared(scene, settings)?;
        done += 1;
    }
    Ok(())
}

/// The median of `v` (the mean of the middle two for an even count; 0 for
/// none).
pub fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// A renderer, or `tool: <error>` on stderr and exit status 2 (no GPU
/// adapter) for the benchmark binaries.
pub fn renderer_or_exit(tool: &str) -> Renderer {
    Renderer::new().unwrap_or_else(|e| {
        eprintln!("{tool}: {e}");
        std::process::exit(2);
    })
}

#[cfg(test)]
mod tests {
    use super::median;

    #[test]
    fn median_of_odd_even_and_no_values() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(&[]), 0.0);
    }
}
