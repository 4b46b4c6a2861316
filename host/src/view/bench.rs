//! `reyes view --bench-reload N`: reload latency from the file event to
//! the new frame being presented, over N edits.
//!
//! The scene is copied into a temporary folder and the viewer watches the
//! copy. Each edit appends a comment line, so that every reload re-reads,
//! re-parses, rebuilds, re-prepares and renders the whole scene; the next
//! edit waits until two frames after the reloaded one. Per edit it records
//! the time of the file write, of the first raw file-system event (notify),
//! of the debounced delivery, the rebuild, the frame, and the moment
//! `present` returned (after the GPU finished the blit).

use super::reload::FileEvent;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// From the first raw file event to the frame presented (the issue's
    /// measure).
    pub event_to_present_ms: f64,
    /// From before the write to the frame presented.
    pub write_to_present_ms: f64,
    /// Debounce: from the first raw event to its delivery.
    pub debounce_ms: f64,
    /// From delivery to the reload handler starting (a frame in flight).
    pub wait_ms: f64,
    /// Read, parse and build.
    pub build_ms: f64,
    /// Prepare (upload) and render of the new frame.
    pub prepare_ms: f64,
    pub render_ms: f64,
    /// Blit and present.
    pub present_ms: f64,
}

#[derive(Default, Debug)]
struct Pending {
    written: Option<Instant>,
    event: Option<FileEvent>,
    handled: Option<Instant>,
    build_ms: f64,
    generation: Option<u64>,
}

pub struct ReloadBench {
    pub file: PathBuf,
    dir: PathBuf,
    text: String,
    total: u32,
    edits: u32,
    frames_since: u32,
    pending: Option<Pending>,
    pub samples: Vec<Sample>,
}

impl ReloadBench {
    /// Copies `scene` into a fresh temporary folder.
    pub fn new(scene: &Path, edits: u32) -> Result<ReloadBench, String> {
        let text = std::fs::read_to_string(scene)
            .map_err(|e| format!("cannot read {}: {e}", scene.display()))?;
        let dir = std::env::temp_dir().join(format!("reyes-bench-reload-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let file = dir.join(scene.file_name().unwrap_or("scene.rib".as_ref()));
        std::fs::write(&file, &text).map_err(|e| format!("{}: {e}", file.display()))?;
        Ok(ReloadBench {
            file,
            dir,
            text,
            total: edits.max(1),
            edits: 0,
            frames_since: 0,
            pending: None,
            samples: Vec::new(),
        })
    }

    pub fn done(&self) -> bool {
        self.samples.len() as u32 >= self.total
    }

    /// Writes the next edit when the viewer is ready for one. Errors when a
    /// write went unnoticed for 10 s.
    pub fn tick(&mut self) -> Result<(), String> {
        if let Some(p) = &self.pending {
            if p.event.is_none()
                && p.written
                    .is_some_and(|w| w.elapsed() > Duration::from_secs(10))
            {
                return Err("no file event arrived 10 s after an edit".into());
            }
            return Ok(());
        }
        if self.done() || self.frames_since < 2 {
            return Ok(());
        }
        self.edits += 1;
        self.text
            .push_str(&format!("# reyes bench edit {}\n", self.edits));
        let written = Instant::now();
        std::fs::write(&self.file, &self.text)
            .map_err(|e| format!("{}: {e}", self.file.display()))?;
        self.pending = Some(Pending {
            written: Some(written),
            ..Pending::default()
        });
        Ok(())
    }

    /// The watcher delivered `event`; the reload handler starts now.
    pub fn on_event(&mut self, event: &FileEvent) {
        if let Some(p) = &mut self.pending {
            if p.event.is_none() {
                p.event = Some(event.clone());
                p.handled = Some(Instant::now());
            }
        }
    }

    /// The reload built generation `generation` in `build_ms`.
    pub fn on_rebuilt(&mut self, generation: u64, build_ms: f64) {
        if let Some(p) = &mut self.pending {
            if p.event.is_some() && p.generation.is_none() {
                p.generation = Some(generation);
                p.build_ms = build_ms;
            }
        }
    }

    /// A frame of `generation` was presented at `at`.
    pub fn on_presented(
        &mut self,
        generation: u64,
        prepare_ms: f64,
        render_ms: f64,
        present_ms: f64,
        at: Instant,
    ) {
        self.frames_since += 1;
        let Some(p) = &self.pending else { return };
        let (Some(target), Some(event), Some(written), Some(handled)) =
            (p.generation, &p.event, p.written, p.handled)
        else {
            return;
        };
        if generation < target {
            return;
        }
        let ms = |a: Instant, b: Instant| b.saturating_duration_since(a).as_secs_f64() * 1e3;
        self.samples.push(Sample {
            event_to_present_ms: ms(event.first_event, at),
            write_to_present_ms: ms(written, at),
            debounce_ms: ms(event.first_event, event.delivered),
            wait_ms: ms(event.delivered, handled),
            build_ms: p.build_ms,
            prepare_ms,
            render_ms,
            present_ms,
        });
        self.pending = None;
        self.frames_since = 0;
    }

    /// The table: p50 and p95 of every column.
    pub fn report(
        &self,
        adapter: &str,
        resolution: [u32; 2],
        exec: &str,
        debounce_ms: u64,
    ) -> String {
        type Column = (&'static str, fn(&Sample) -> f64);
        let cols: [Column; 8] = [
            ("file event -> presented", |s| s.event_to_present_ms),
            ("write -> presented", |s| s.write_to_present_ms),
            ("  debounce", |s| s.debounce_ms),
            ("  wait for frame in flight", |s| s.wait_ms),
            ("  read + parse + build", |s| s.build_ms),
            ("  prepare (upload)", |s| s.prepare_ms),
            ("  render", |s| s.render_ms),
            ("  blit + present", |s| s.present_ms),
        ];
        let mut out = format!(
            "reload latency over {} edits: {adapter}, {}x{}, {exec}, debounce {debounce_ms} ms, link/inline: n/a\n",
            self.samples.len(),
            resolution[0],
            resolution[1]
        );
        out.push_str(&format!("{:<28} {:>9} {:>9}\n", "ms", "p50", "p95"));
        for (name, f) in cols {
            let v: Vec<f64> = self.samples.iter().map(f).collect();
            out.push_str(&format!(
                "{name:<28} {:>9.1} {:>9.1}\n",
                percentile(&v, 50.0),
                percentile(&v, 95.0)
            ));
        }
        out
    }
}

impl Drop for ReloadBench {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Nearest-rank percentile (`NaN` for no values).
pub fn percentile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * v.len() as f64).ceil() as usize;
    v[rank.clamp(1, v.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 10.0);
        assert_eq!(percentile(&v, 95.0), 19.0);
        assert_eq!(percentile(&[3.0], 95.0), 3.0);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
