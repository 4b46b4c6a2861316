//! Utilities shared by the end-to-end tests in `tests/tests/`: finding the
//! workspace's test data, comparing images (with a diff image on failure)
//! and checking renders against the small reference images in
//! `tests/refs/`.
//!
//! The scenes live outside the repository in `../shared` (see its
//! README): present in CI, absent in a user's fresh clone. Tests that need
//! it start with [`shared_or_skip!`], which prints a `SKIP:` line that is
//! visible even under cargo's output capture, then passes.

mod compare;
mod refs;
mod render;
mod subdiv;

pub use compare::{compare_images, diff_dir, same_bits, Comparison, Tolerance};
pub use refs::{check_ref, downsample, refs_dir, updating_refs, MAX_REF_PIXELS};
pub use render::{
    default_scene_path, load_scene, overrides, render, render_all_paths, render_all_paths_with,
    render_both_executors, renderer,
};
pub use subdiv::{reference_levels, subdiv_coverage};

use std::io::Write;
use std::path::{Path, PathBuf};

/// The workspace root (the folder holding the root `Cargo.toml`).
pub fn workspace_root() -> &'static Path {
    // This crate sits one level below the root.
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("reyes-tests lives inside the workspace")
}

/// `../shared` next to the workspace, if it is there.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = workspace_root().join("../shared");
    dir.is_dir().then(|| dir.canonicalize().unwrap_or(dir))
}

/// The `.rib` files of `shared/scenes/subdiv`, sorted.
///
/// # Panics
/// If the directory cannot be read.
pub fn shared_subdiv_scenes(shared: &Path) -> Vec<PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(shared.join("scenes/subdiv"))
        .expect("scenes/subdiv")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rib"))
        .collect();
    files.sort();
    files
}

/// Prints `SKIP: ../shared not found (<what>)` where the user sees it.
pub fn print_skip(what: &str) {
    // Straight to the stderr handle: libtest captures `eprintln!` for
    // passing tests, which would hide the skip.
    let _ = writeln!(std::io::stderr(), "SKIP: ../shared not found ({what})");
}

/// The `../shared` folder, or a skip line and `return` from the calling
/// test. `what` says what is skipped:
///
/// ```no_run
/// # fn t() {
/// let shared = reyes_tests::shared_or_skip!("dragonhead coverage");
/// let rib = shared.join("scenes/bezier/dragonhead.rib");
/// # }
/// ```
#[macro_export]
macro_rules! shared_or_skip {
    ($what:expr) => {
        match $crate::shared_dir() {
            Some(dir) => dir,
            None => {
                $crate::print_skip($what);
                return;
            }
        }
    };
}

/// Makes `name` safe as a file name: anything but ASCII letters, digits,
/// `-`, `_` and `.` becomes `_` (so "subdiv/cube" cannot escape the folder).
pub(crate) fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    // A leading dot would make a hidden file, or "..".
    match stem.trim_start_matches('.') {
        "" => "unnamed".to_string(),
        s => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workspace_root_holds_the_workspace_manifest() {
        let manifest = std::fs::read_to_string(workspace_root().join("Cargo.toml")).unwrap();
        assert!(manifest.contains("[workspace]"));
    }

    #[test]
    fn shared_dir_is_next_to_the_workspace() {
        match shared_dir() {
            Some(dir) => assert!(dir.ends_with("shared") && dir.is_dir()),
            None => print_skip("shared_dir check"),
        }
    }

    #[test]
    fn skip_macro_returns_early_or_yields_the_dir() {
        fn probe(found: &mut Option<PathBuf>) {
            let dir = shared_or_skip!("macro probe");
            *found = Some(dir);
        }
        let mut found = None;
        probe(&mut found);
        assert_eq!(found, shared_dir());
    }

    #[test]
    fn file_stems_are_flat() {
        assert_eq!(file_stem("subdiv/cube"), "subdiv_cube");
        assert_eq!(file_stem("../x y"), "_x_y");
        assert_eq!(file_stem("dragon-head_2.lo"), "dragon-head_2.lo");
        assert_eq!(file_stem(".."), "unnamed");
    }
}
