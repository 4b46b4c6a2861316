//! Helpers shared by the viewer tests: temporary folders, frames and
//! their centre pixel, a one-colour PNG, and an X display (Xvfb) for the
//! tests that open a real window. Each test binary uses part of it.
#![allow(dead_code)]

use reyes::view::session::Session;
use reyes_pipeline::Image;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A fresh, empty folder for this test process.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("reyes-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.canonicalize().expect("canonical temp dir")
}

pub fn centre(image: &Image) -> [f32; 4] {
    let (w, h) = (image.width as usize, image.height as usize);
    let i = ((h / 2) * w + w / 2) * 4;
    [
        image.rgba[i],
        image.rgba[i + 1],
        image.rgba[i + 2],
        image.rgba[i + 3],
    ]
}

pub fn frame(session: &mut Session) -> Image {
    session
        .frame(true)
        .expect("render")
        .expect("a scene has built")
        .1
        .image
}

pub fn assert_close(got: [f32; 4], want: [f32; 4]) {
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 0.02, "{got:?} != {want:?}");
    }
}

/// A 4x4 PNG of one colour.
pub fn png(rgb: [u8; 3]) -> Vec<u8> {
    let img = image::RgbImage::from_pixel(4, 4, image::Rgb(rgb));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("encode png");
    out.into_inner()
}

/// An Xvfb we started, killed on drop.
pub struct Xvfb(Child);

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A display to use: `DISPLAY`, else a fresh Xvfb. `Err` says why none.
pub fn display() -> Result<(String, Option<Xvfb>), String> {
    if let Ok(d) = std::env::var("DISPLAY") {
        if !d.is_empty() {
            return Ok((d, None));
        }
    }
    let base = 40 + std::process::id() % 200;
    for n in base..base + 20 {
        if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
            || Path::new(&format!("/tmp/.X{n}-lock")).exists()
        {
            continue;
        }
        let child = Command::new("Xvfb")
            .args([
                &format!(":{n}"),
                "-screen",
                "0",
                "1024x768x24",
                "-nolisten",
                "tcp",
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start Xvfb: {e}"))?;
        let mut x = Xvfb(child);
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            if socket.exists() {
                return Ok((format!(":{n}"), Some(x)));
            }
            if let Ok(Some(_)) = x.0.try_wait() {
                break; // this display number was taken; try the next
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
    Err("Xvfb did not come up on any display number".into())
}
