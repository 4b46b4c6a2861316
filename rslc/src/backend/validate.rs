//! naga validation of generated WGSL: each shader with the runtime library
//! and the pipeline stubs must form a valid module.

use super::runtime;
use std::sync::OnceLock;

fn prelude() -> &'static str {
    static P: OnceLock<String> = OnceLock::new();
    P.get_or_init(|| format!("{}\n{}\n", runtime::library(), runtime::PIPELINE_STUBS))
}

/// Validates `chunk` (generated code) in a module with the runtime library.
/// The error text names the failing construct.
pub fn validate(chunk: &str) -> Result<(), String> {
    let src = format!("{}{chunk}", prelude());
    let module = naga::front::wgsl::parse_str(&src).map_err(|e| e.emit_to_string(&src))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map(|_| ())
    .map_err(|e| e.emit_to_string(&src))
}

#[cfg(test)]
mod tests {
    #[test]
    fn runtime_library_alone_is_valid() {
        super::validate("").unwrap();
    }

    #[test]
    fn invalid_code_is_reported() {
        assert!(super::validate("fn broken() { let x: f32 = 1u; }").is_err());
    }
}
