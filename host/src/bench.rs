//! What the benchmark binaries and the trade-off study share: bringing the
//! GPU up to speed before timing.
//!
//! Measured on the H100, the same frame took 1.0 ms in a renderer just
//! created and 5.1 ms in one that had rendered other cases before (even
//! the trivial composite pass: 0.035 against 0.168 ms), which points at
//! the GPU's clocks, lowered while it idles between short frames (the host
//! reads every frame back). Rendering untimed frames for a fixed time
//! before each measurement holds the load steady whatever ran before.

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
