//! The files the in-process compiler reads: `@/<name>.sl` from the
//! embedded standard library, anything else from the file system.

use super::stdlib;
use rslc::{FsLoader, Loader};
use std::path::Path;

/// [`Loader`] for shader sources and their includes.
pub struct ShaderFiles;

impl Loader for ShaderFiles {
    fn load(&self, path: &Path) -> Option<String> {
        let text = path.to_str().unwrap_or_default();
        if text.starts_with(stdlib::PREFIX) {
            return stdlib::file(text).map(str::to_string);
        }
        FsLoader.load(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stdlib_paths_are_virtual() {
        assert!(ShaderFiles.load(Path::new("@/matte.sl")).is_some());
        assert!(ShaderFiles.load(Path::new("@/nothing.sl")).is_none());
    }
}
