//! Screenshots: one more render of the current view with the image read
//! back, written by `host::output` exactly as `reyes render` writes it.

use super::session::Session;
use crate::output;
use std::path::{Path, PathBuf};

/// `reyes-view-<stem>-<n>.png` in the current directory, the first `n` not
/// taken.
pub fn next_path(scene: &Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    (1..)
        .map(|n| PathBuf::from(format!("reyes-view-{stem}-{n}.png")))
        .find(|p| !p.exists())
        .expect("some screenshot name is free")
}

/// Renders the current view with read-back and writes it to `path` with
/// the RIB's `Display` mode.
pub fn save(session: &mut Session, path: &Path) -> Result<(), String> {
    let mode = session
        .state
        .loaded()
        .map_or_else(|| "rgba".to_string(), |l| l.job.display_mode.clone());
    let frame = session
        .frame(true)
        .map_err(|e| e.to_string())?
        .ok_or("no scene has built yet: nothing to save")?
        .1;
    output::write_image(path, &frame.image, &mode, false)
}
