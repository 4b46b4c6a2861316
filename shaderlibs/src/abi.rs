//! The names and layouts rslc writes and the pipeline reads (`rslc/ABI.md`)
//! besides the runtime library's text: the ABI version bundles carry, the
//! words a parameter value takes, the shading-context globals, the
//! globals whose computation the pipeline may skip, and the standard
//! coordinate systems.

/// The ABI version a bundle's manifest carries; the host refuses bundles
/// of another.
pub const ABI_VERSION: u32 = 3;

/// Words one `float` or `string` (its hash) value takes in a parameter
/// block.
pub const SCALAR_WORDS: u32 = 1;
/// Words one `color`, `point`, `vector` or `normal` takes.
pub const TRIPLE_WORDS: u32 = 3;
/// Words one `matrix` takes (sixteen floats, RSL row-major).
pub const MATRIX_WORDS: u32 = 16;

/// The words one value of the RSL type `name` takes in a parameter block;
/// `None` for a type parameters cannot have.
pub fn value_words(name: &str) -> Option<u32> {
    match name {
        "float" | "string" => Some(SCALAR_WORDS),
        "color" | "point" | "vector" | "normal" => Some(TRIPLE_WORDS),
        "matrix" => Some(MATRIX_WORDS),
        _ => None,
    }
}

/// The RSL globals that are fields of the runtime library's
/// `ShadingContext` under their RSL names (`ctx.P`, ...).
pub const CONTEXT_GLOBALS: &[&str] = &[
    "P", "N", "Ng", "I", "E", "dPdu", "dPdv", "dPdtime", "Cs", "Os", "Ci", "Oi", "Ps", "L", "Cl",
    "Ol", "u", "v", "du", "dv", "s", "t", "time", "dtime", "ncomps", "alpha",
];

/// Globals the pipeline computes only when a shader reads them (a
/// manifest's `globals_read`), with the WGSL constant that says so.
pub const OPTIONAL_GLOBALS: [(&str, &str); 4] = [
    ("dPdu", "RSL_READS_DPDU"),
    ("dPdv", "RSL_READS_DPDV"),
    ("du", "RSL_READS_DU"),
    ("dv", "RSL_READS_DV"),
];

/// The coordinate systems every scene has, with the WGSL constant that
/// holds each name's [`crate::hash::string_hash`] (strings are passed by
/// hash, so `transform("world", P)` compares against it).
pub const STANDARD_SPACES: [(&str, &str); 8] = [
    ("world", "RSL_HASH_WORLD"),
    ("screen", "RSL_HASH_SCREEN"),
    ("NDC", "RSL_HASH_NDC"),
    ("raster", "RSL_HASH_RASTER"),
    ("shader", "RSL_HASH_SHADER"),
    ("object", "RSL_HASH_OBJECT"),
    ("camera", "RSL_HASH_CAMERA"),
    ("current", "RSL_HASH_CURRENT"),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The fields of `struct ShadingContext` in the runtime library.
    fn context_fields() -> Vec<String> {
        let text = crate::runtime::FILES
            .iter()
            .find(|(name, _)| *name == "context.wgsl")
            .expect("context.wgsl")
            .1;
        let body = text
            .split("struct ShadingContext {")
            .nth(1)
            .and_then(|rest| rest.split('}').next())
            .expect("struct ShadingContext");
        body.lines()
            .map(str::trim)
            .filter(|l| !l.starts_with("//"))
            .filter_map(|l| l.split_once(':').map(|(name, _)| name.trim().to_string()))
            .collect()
    }

    #[test]
    fn context_globals_are_fields_of_the_shading_context() {
        let fields = context_fields();
        assert!(fields.len() > CONTEXT_GLOBALS.len(), "{fields:?}");
        for g in CONTEXT_GLOBALS {
            assert!(
                fields.iter().any(|f| f == g),
                "{g} is not a field: {fields:?}"
            );
        }
        for (g, _) in OPTIONAL_GLOBALS {
            assert!(CONTEXT_GLOBALS.contains(&g), "{g}");
        }
    }

    #[test]
    fn parameter_types_and_their_words() {
        assert_eq!(value_words("float"), Some(1));
        assert_eq!(value_words("normal"), Some(3));
        assert_eq!(value_words("matrix"), Some(16));
        assert_eq!(value_words("void"), None);
    }
}
