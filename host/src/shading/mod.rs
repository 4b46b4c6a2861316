//! RSL shaders for the scene: finding them on the shader searchpath
//! ([`searchpath`], [`resolve`]), compiling them in process with `rslc` or
//! loading prebuilt bundles ([`cache`], [`bundle`]), the embedded standard
//! library ([`stdlib`]), and turning manifests and RIB parameter lists into
//! the pipeline's shader code and parameter blocks ([`convert`],
//! [`params`]). The scene builder (`scene_builder/rsl.rs`) drives this.

pub mod bundle;
pub mod cache;
pub mod convert;
pub mod loader;
pub mod params;
pub mod resolve;
pub mod searchpath;
pub mod stdlib;

pub use bundle::LoadedBundle;
pub use cache::ShaderCache;
pub use resolve::{load_shader, LoadError, Resolved};
pub use searchpath::PathEntry;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The viewer's strict mode (`reyes view`): a shader that cannot be used
/// fails the build with a located error instead of a warning and the
/// `defaultsurface` (or no-light) fallback, so that the viewer keeps the
/// last good scene on screen while a file is being edited. It covers:
///
/// - a `.sl` that does not compile (rslc's located diagnostics in the
///   message) or cannot be used (unreadable, not UTF-8, no such shader in
///   it, a broken bundle);
/// - a shader not found whose source was in `required` (it was found
///   before and has gone: an editor replacing it, a rename);
/// - a texture file in `required` that is missing or does not decode (a
///   save in progress).
///
/// Shaders and textures never found stay warnings, as in `reyes render`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Strict {
    /// The files the last good build read ([`normalize_path`]ed).
    pub required: BTreeSet<PathBuf>,
}

/// A file's absolute path with its folder canonicalized (the file itself
/// may be missing, for a moment while an editor replaces it, or for good),
/// so that the paths a build records match the file watcher's.
pub fn normalize_path(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match (abs.parent(), abs.file_name()) {
        (Some(dir), Some(name)) => dir
            .canonicalize()
            .unwrap_or_else(|_| dir.to_path_buf())
            .join(name),
        _ => abs,
    }
}

/// How a build finds and compiles shaders.
#[derive(Clone, Debug)]
pub struct ShaderEnv {
    /// `false`: built-in shading only; the scene's RSL fields stay empty
    /// (`surface_shader` is `None`, `light_shaders` all `None`).
    pub enabled: bool,
    /// The RIB file's directory: the default searchpaths, and what relative
    /// searchpath directories are relative to.
    pub base_dir: PathBuf,
    pub cache: Arc<ShaderCache>,
}

impl ShaderEnv {
    /// Shaders on, for the RIB file `file` (its directory is the base),
    /// with the process-wide cache.
    pub fn for_file(file: &str) -> ShaderEnv {
        ShaderEnv {
            enabled: true,
            base_dir: Path::new(file)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
            cache: ShaderCache::global(),
        }
    }

    /// Built-in shading only.
    pub fn disabled() -> ShaderEnv {
        ShaderEnv {
            enabled: false,
            base_dir: PathBuf::new(),
            cache: ShaderCache::global(),
        }
    }
}
