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

use std::path::{Path, PathBuf};
use std::sync::Arc;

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
