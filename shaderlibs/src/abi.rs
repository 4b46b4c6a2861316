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

/// `rsl_lookup`'s selectors (`RSL_LOOKUP_*` in `context.wgsl`): which
/// lookup a call is, and for message passing which shader's values a
/// lookup reads.
pub const LOOKUP_ATTRIBUTE: u32 = 0;
pub const LOOKUP_OPTION: u32 = 1;
pub const LOOKUP_RENDERERINFO: u32 = 2;
pub const LOOKUP_TEXTUREINFO: u32 = 3;
pub const LOOKUP_LIGHTSOURCE: u32 = 4;
pub const LOOKUP_SURFACE: u32 = 5;
pub const LOOKUP_DISPLACEMENT: u32 = 6;
pub const LOOKUP_ATMOSPHERE: u32 = 7;
pub const LOOKUP_INCIDENT: u32 = 8;
pub const LOOKUP_OPPOSITE: u32 = 9;

/// The types of message-passing and `attribute()` values (`RSL_MSG_*` in
/// `context.wgsl`): point, vector and normal are one; 0 is a type no
/// value has.
pub const MSG_FLOAT: u32 = 1;
pub const MSG_COLOR: u32 = 2;
pub const MSG_POINT: u32 = 3;
pub const MSG_STRING: u32 = 4;
/// `attribute()` only.
pub const MSG_MATRIX: u32 = 5;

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

    /// The lookup selectors and value types are the runtime library's.
    #[test]
    fn lookup_and_message_codes_are_the_runtime_librarys() {
        let text = crate::runtime::FILES
            .iter()
            .find(|(name, _)| *name == "context.wgsl")
            .expect("context.wgsl")
            .1;
        for (name, value) in [
            ("RSL_LOOKUP_ATTRIBUTE", LOOKUP_ATTRIBUTE),
            ("RSL_LOOKUP_OPTION", LOOKUP_OPTION),
            ("RSL_LOOKUP_RENDERERINFO", LOOKUP_RENDERERINFO),
            ("RSL_LOOKUP_TEXTUREINFO", LOOKUP_TEXTUREINFO),
            ("RSL_LOOKUP_LIGHTSOURCE", LOOKUP_LIGHTSOURCE),
            ("RSL_LOOKUP_SURFACE", LOOKUP_SURFACE),
            ("RSL_LOOKUP_DISPLACEMENT", LOOKUP_DISPLACEMENT),
            ("RSL_LOOKUP_ATMOSPHERE", LOOKUP_ATMOSPHERE),
            ("RSL_LOOKUP_INCIDENT", LOOKUP_INCIDENT),
            ("RSL_LOOKUP_OPPOSITE", LOOKUP_OPPOSITE),
            ("RSL_MSG_FLOAT", MSG_FLOAT),
            ("RSL_MSG_COLOR", MSG_COLOR),
            ("RSL_MSG_POINT", MSG_POINT),
            ("RSL_MSG_STRING", MSG_STRING),
            ("RSL_MSG_MATRIX", MSG_MATRIX),
        ] {
            let want = format!("const {name}: u32 = {value}u;");
            assert!(text.contains(&want), "{want}");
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
