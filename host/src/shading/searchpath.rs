//! `Option "searchpath" "shader" "dir1:dir2:&:@"` (RISpec / PRMan syntax):
//! directories separated by `:`, `&` the previous value, `@` the embedded
//! standard library. Relative directories are relative to the RIB file's
//! directory, so a scene finds its shaders wherever it is rendered from.

use std::path::{Component, Path, PathBuf};

/// One place to look for a shader.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum PathEntry {
    /// A directory (already joined with the RIB's directory when relative).
    Dir(PathBuf),
    /// `@`: the standard library embedded in the binary.
    Stdlib,
}

/// The default shader searchpath: the RIB file's directory, then `@`.
pub fn default_shader_path(base_dir: &Path) -> Vec<PathEntry> {
    vec![PathEntry::Dir(base_dir.to_path_buf()), PathEntry::Stdlib]
}

/// The default texture searchpath: the RIB file's directory.
pub fn default_texture_path(base_dir: &Path) -> Vec<PathBuf> {
    vec![base_dir.to_path_buf()]
}

/// A directory of a searchpath, relative ones joined with `base_dir`;
/// `a/../b` is shortened to `b` (lexically, so that messages read well).
pub fn resolve_dir(dir: &str, base_dir: &Path) -> PathBuf {
    let p = Path::new(dir);
    let joined = if p.is_absolute() || base_dir.as_os_str().is_empty() {
        p.to_path_buf()
    } else {
        base_dir.join(p)
    };
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// Parses a shader searchpath; `previous` is what `&` stands for. Empty
/// elements (`a::b`, a trailing `:`) are skipped, as PRMan does.
pub fn parse_shader_path(spec: &str, previous: &[PathEntry], base_dir: &Path) -> Vec<PathEntry> {
    let mut out = Vec::new();
    for part in spec.split(':').map(str::trim) {
        match part {
            "" => {}
            "&" => out.extend(previous.iter().cloned()),
            "@" => out.push(PathEntry::Stdlib),
            dir => out.push(PathEntry::Dir(resolve_dir(dir, base_dir))),
        }
    }
    dedup(out)
}

/// Parses a texture searchpath. `@` (the standard library has no
/// textures) is reported back so that the caller can warn.
pub fn parse_texture_path(
    spec: &str,
    previous: &[PathBuf],
    base_dir: &Path,
) -> (Vec<PathBuf>, bool) {
    let mut out = Vec::new();
    let mut had_stdlib = false;
    for part in spec.split(':').map(str::trim) {
        match part {
            "" => {}
            "&" => out.extend(previous.iter().cloned()),
            "@" => had_stdlib = true,
            dir => out.push(resolve_dir(dir, base_dir)),
        }
    }
    (dedup(out), had_stdlib)
}

/// Later repeats of an entry are dropped: they can never be reached first.
fn dedup<T: PartialEq>(v: Vec<T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::with_capacity(v.len());
    for e in v {
        if !out.contains(&e) {
            out.push(e);
        }
    }
    out
}

/// The searchpath as text for messages: `dir1:dir2:@`.
pub fn describe(path: &[PathEntry]) -> String {
    let parts: Vec<String> = path
        .iter()
        .map(|e| match e {
            PathEntry::Dir(d) if d.as_os_str().is_empty() => ".".to_string(),
            PathEntry::Dir(d) => d.display().to_string(),
            PathEntry::Stdlib => "@".to_string(),
        })
        .collect();
    parts.join(":")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(p: &str) -> PathEntry {
        PathEntry::Dir(PathBuf::from(p))
    }

    #[test]
    fn ampersand_is_the_previous_value_and_at_the_stdlib() {
        let base = Path::new("/scenes/a");
        let prev = default_shader_path(base);
        assert_eq!(prev, vec![dir("/scenes/a"), PathEntry::Stdlib]);
        let p = parse_shader_path("shaders:/abs/sl:&", &prev, base);
        assert_eq!(
            p,
            vec![
                dir("/scenes/a/shaders"),
                dir("/abs/sl"),
                dir("/scenes/a"),
                PathEntry::Stdlib
            ]
        );
        // `@` first, then the previous value (whose `@` is already there).
        let q = parse_shader_path("@:&", &p, base);
        assert_eq!(q[0], PathEntry::Stdlib);
        assert_eq!(q.len(), 4);
        // Without `&` the old path is gone; empty elements are skipped.
        assert_eq!(parse_shader_path("x::", &q, base), vec![dir("/scenes/a/x")]);
        assert_eq!(describe(&q), "@:/scenes/a/shaders:/abs/sl:/scenes/a");
    }

    #[test]
    fn relative_dirs_without_a_base_stay_relative() {
        assert_eq!(resolve_dir("sl", Path::new("")), PathBuf::from("sl"));
        assert_eq!(resolve_dir("sl", Path::new("d")), PathBuf::from("d/sl"));
        assert_eq!(
            resolve_dir("../sl", Path::new("a/b")),
            PathBuf::from("a/sl")
        );
        assert_eq!(
            resolve_dir("../../x", Path::new("a")),
            PathBuf::from("../x")
        );
        assert_eq!(resolve_dir("./sl", Path::new("/r")), PathBuf::from("/r/sl"));
    }

    #[test]
    fn texture_paths() {
        let base = Path::new("/r");
        let prev = default_texture_path(base);
        let (p, at) = parse_texture_path("maps:&:@", &prev, base);
        assert_eq!(p, vec![PathBuf::from("/r/maps"), PathBuf::from("/r")]);
        assert!(at);
    }
}
