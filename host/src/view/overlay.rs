//! What the viewer tells the user: the window title (fps, ms per frame,
//! micropolygons, executor, shading mode, samples per pixel, errors) and
//! the key help printed in the terminal. There is no in-window overlay yet:
//! the title carries everything, with the first located line of an error
//! (rslc's `shader.sl:line:col` for a shader that does not compile), and
//! errors are printed in full in the terminal.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Frames per second over the last second.
#[derive(Default)]
pub struct FpsCounter {
    presented: VecDeque<Instant>,
}

impl FpsCounter {
    pub fn frame(&mut self, at: Instant) {
        self.presented.push_back(at);
        while let Some(&first) = self.presented.front() {
            if at.duration_since(first) > Duration::from_secs(1) && self.presented.len() > 2 {
                self.presented.pop_front();
            } else {
                break;
            }
        }
    }

    pub fn fps(&self) -> f64 {
        match (self.presented.front(), self.presented.back()) {
            (Some(a), Some(b)) if self.presented.len() > 1 => {
                let s = b.duration_since(*a).as_secs_f64();
                if s > 0.0 {
                    (self.presented.len() - 1) as f64 / s
                } else {
                    0.0
                }
            }
            _ => 0.0,
        }
    }
}

/// Everything the title shows.
#[derive(Clone, Debug, Default)]
pub struct TitleInfo {
    pub file: String,
    pub resolution: [u32; 2],
    pub fps: f64,
    /// Wall time of the last frame (render, present) and the GPU's part.
    pub frame_ms: f64,
    pub gpu_ms: f64,
    pub micropolygons: u64,
    pub exec: String,
    /// `link`, `inline` or `builtin`.
    pub shading: String,
    pub pixel_samples: [u32; 2],
    /// The first line of the current error, if any.
    pub error: Option<String>,
}

/// `1234567` as `1.23M`.
fn count(n: u64) -> String {
    match n {
        0..=9_999 => n.to_string(),
        10_000..=999_999 => format!("{:.1}k", n as f64 / 1e3),
        _ => format!("{:.2}M", n as f64 / 1e6),
    }
}

pub fn title(t: &TitleInfo) -> String {
    let [sx, sy] = t.pixel_samples;
    let mut s = String::new();
    if let Some(e) = &t.error {
        let e: String = e.chars().take(120).collect();
        s.push_str(&format!("error: see terminal — {e} | "));
    }
    s.push_str(&format!(
        "reyes view {} {}x{} | {:.1} fps | {:.1} ms/frame (gpu {:.1} ms) | {} micropolygons | {} | {} mode | {} spp ({sx}x{sy})",
        t.file,
        t.resolution[0],
        t.resolution[1],
        t.fps,
        t.frame_ms,
        t.gpu_ms,
        count(t.micropolygons),
        t.exec,
        t.shading,
        sx * sy,
    ));
    s
}

/// The keys and mouse bindings (printed on H and at start).
pub const HELP: &str = "\
reyes view — keys and mouse
  left drag            orbit about the pivot (turntable about the world axis nearest the RIB camera's up)
  right drag, shift+left drag   pan
  middle drag, ctrl+left drag   dolly (vertical motion)
  wheel                dolly towards / away from the pivot
  W A S D              fly forward / left / back / right (along camera +z / -x / -z / +x)
  Q E                  fly down / up (camera -y / +y); hold shift for 4x speed
  R                    reset to the RIB camera
  M                    toggle the executor: megakernel / multipass
  L                    toggle the RSL shading mode: link (generic dispatch) / inline (specialised megakernel)
  V                    cycle the view: shaded, dice size, micropolygon size, patch kind
  1 2 4 8              samples per pixel: 1x1, 2x1, 2x2, 4x2 (PixelSamples x y)
  0                    samples per pixel from the RIB (or --samples)
  P                    screenshot to PNG (a read-back render of the current view)
  H                    this help
  Esc                  quit
Saving the RIB, a shader (.sl, its includes) or a texture it uses reloads
it; an error keeps the last good frame, shown in the title and printed here.
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn title_shows_the_numbers_and_the_error() {
        let t = TitleInfo {
            file: "a.rib".into(),
            resolution: [640, 480],
            fps: 12.34,
            frame_ms: 81.0,
            gpu_ms: 70.0,
            micropolygons: 1_234_567,
            exec: "megakernel".into(),
            shading: "inline".into(),
            pixel_samples: [4, 2],
            error: Some("a.rib:3:1: error: bad".into()),
        };
        let s = title(&t);
        assert!(
            s.starts_with("error: see terminal — a.rib:3:1: error: bad | "),
            "{s}"
        );
        for part in [
            "12.3 fps",
            "81.0 ms/frame",
            "gpu 70.0 ms",
            "1.23M micropolygons",
            "megakernel",
            "inline mode",
            "8 spp (4x2)",
        ] {
            assert!(s.contains(part), "{part} in {s}");
        }
    }

    #[test]
    fn fps_counts_the_last_second() {
        let mut f = FpsCounter::default();
        let t = Instant::now();
        for i in 0..21 {
            f.frame(t + Duration::from_millis(50 * i));
        }
        assert!((f.fps() - 20.0).abs() < 0.5, "{}", f.fps());
    }
}
