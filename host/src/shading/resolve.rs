//! Shader name → bundle, through the shader searchpath.
//!
//! Each searchpath entry is tried in order; in a directory `dir`:
//!
//! 1. `dir/<name>.sl`: compiled in process (through the cache);
//! 2. `dir/<name>.bundle/`: a prebuilt bundle (`rslc -o <name>.bundle ...`);
//! 3. any other `dir/*.bundle/` (in name order) whose manifest lists the
//!    shader, so that one `rslc -o lib.bundle a.sl b.sl` serves both names.
//!
//! The source wins over a bundle in the same directory: it is the truth, and
//! the cache makes it as cheap. `@` is the embedded standard library.

use super::bundle::LoadedBundle;
use super::cache::ShaderCache;
use super::searchpath::{describe, PathEntry};
use super::stdlib;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A shader's bundle and where it came from (for messages).
#[derive(Clone, Debug)]
pub struct Resolved {
    pub bundle: Arc<LoadedBundle>,
    /// `dir/name.sl`, `@/name.sl` or the bundle directory.
    pub origin: String,
}

/// Why a shader could not be loaded.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// Not on the searchpath (the searchpath as text).
    NotFound { searched: String },
    /// rslc reported errors (its rendered diagnostics).
    Compile { file: String, diagnostics: String },
    /// A file that exists could not be used: unreadable, a bad bundle, a
    /// source that does not define the shader.
    Unusable { message: String },
}

impl LoadError {
    /// The warning text; `then` says what the renderer does instead. rslc's
    /// diagnostics, when there are any, come last, on their own lines.
    pub fn describe(&self, name: &str, then: &str) -> String {
        match self {
            LoadError::NotFound { searched } => {
                format!("shader {name:?} not found on the shader searchpath {searched:?}; {then}")
            }
            LoadError::Compile { file, diagnostics } => format!(
                "shader {name:?} ({file}) does not compile; {then}:\n{}",
                diagnostics.trim_end()
            ),
            LoadError::Unusable { message } => format!("shader {name:?}: {message}; {then}"),
        }
    }
}

/// Finds `name` on `path` and compiles or loads it.
pub fn load_shader(
    name: &str,
    path: &[PathEntry],
    cache: &ShaderCache,
) -> Result<Resolved, LoadError> {
    let include_dirs: Vec<PathBuf> = path
        .iter()
        .map(|e| match e {
            PathEntry::Dir(d) => d.clone(),
            PathEntry::Stdlib => PathBuf::from("@"),
        })
        .collect();
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(LoadError::Unusable {
            message: "a shader name is a file name without directories".into(),
        });
    }
    for entry in path {
        let found = match entry {
            PathEntry::Stdlib => stdlib::source(name).map(|text| {
                let label = format!("{}{name}.sl", stdlib::PREFIX);
                compile(cache, name, &label, text, &include_dirs)
            }),
            PathEntry::Dir(dir) => in_dir(dir, name, cache, &include_dirs),
        };
        if let Some(r) = found {
            return r;
        }
    }
    Err(LoadError::NotFound {
        searched: describe(path),
    })
}

/// `dir`'s candidates in the documented order; `None` when none exists.
fn in_dir(
    dir: &Path,
    name: &str,
    cache: &ShaderCache,
    include_dirs: &[PathBuf],
) -> Option<Result<Resolved, LoadError>> {
    let source = dir.join(format!("{name}.sl"));
    if source.is_file() {
        let label = source.display().to_string();
        return Some(match std::fs::read(&source) {
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(text) => compile(cache, name, &label, &text, include_dirs),
                Err(_) => Err(LoadError::Unusable {
                    message: format!("{label} is not UTF-8 text"),
                }),
            },
            Err(e) => Err(LoadError::Unusable {
                message: format!("{label}: {e}"),
            }),
        });
    }
    let own = dir.join(format!("{name}.bundle"));
    if own.join("manifest.json").is_file() {
        return Some(prebuilt(cache, name, &own));
    }
    let mut others: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "bundle") && p != &own)
        .filter(|p| p.join("manifest.json").is_file())
        .collect();
    others.sort();
    others.into_iter().find_map(|b| match cache.prebuilt(&b) {
        Ok(bundle) if bundle.shader(name).is_some() => Some(Ok(Resolved {
            bundle,
            origin: b.display().to_string(),
        })),
        // A broken bundle that may not even hold this shader is skipped
        // here; it is reported when it is looked up by its own name.
        _ => None,
    })
}

fn compile(
    cache: &ShaderCache,
    name: &str,
    label: &str,
    text: &str,
    include_dirs: &[PathBuf],
) -> Result<Resolved, LoadError> {
    let bundle = cache
        .compile(label, text, include_dirs)
        .map_err(|diagnostics| LoadError::Compile {
            file: label.to_string(),
            diagnostics,
        })?;
    if bundle.shader(name).is_none() {
        return Err(LoadError::Unusable {
            message: format!("{label} does not define a shader named {name:?}"),
        });
    }
    Ok(Resolved {
        bundle,
        origin: label.to_string(),
    })
}

fn prebuilt(cache: &ShaderCache, name: &str, dir: &Path) -> Result<Resolved, LoadError> {
    let origin = dir.display().to_string();
    let bundle = cache
        .prebuilt(dir)
        .map_err(|message| LoadError::Unusable { message })?;
    if bundle.shader(name).is_none() {
        return Err(LoadError::Unusable {
            message: format!("the bundle {origin} holds no shader named {name:?}"),
        });
    }
    Ok(Resolved { bundle, origin })
}
