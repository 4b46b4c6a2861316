//! Every shader module in every variant parses and validates with naga
//! (run at test time, as vello does), so a WGSL error fails `cargo test`
//! instead of a device at run time.

use super::shaders::{source, ModuleKind, SceneKinds, Variant};
use naga::valid::{Capabilities, ValidationFlags, Validator};

/// Parses and validates one module; the error names the module and variant.
pub fn validate(kind: ModuleKind, variant: Variant) -> Result<naga::Module, String> {
    let rsl = super::link::chunk(&Default::default(), super::link::LinkMode::Link);
    validate_with(kind, variant, &rsl)
}

/// Parses and validates one module with the RSL chunk `rsl` (used when
/// `variant.rsl`).
pub fn validate_with(
    kind: ModuleKind,
    variant: Variant,
    rsl: &str,
) -> Result<naga::Module, String> {
    let text = source(kind, variant, rsl);
    let mut caps = Capabilities::empty();
    if variant.int64 {
        caps |= Capabilities::SHADER_INT64 | Capabilities::SHADER_INT64_ATOMIC_MIN_MAX;
    }
    if variant.coherent {
        caps |= Capabilities::MEMORY_DECORATION_COHERENT;
    }
    validate_text(&format!("{kind:?} {variant:?}"), &text, caps)
}

/// Parses and validates the WGSL `text` with `caps`; the error starts
/// with `what` and shows the source.
pub fn validate_text(what: &str, text: &str, caps: Capabilities) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(text)
        .map_err(|e| format!("{what}: {}", e.emit_to_string(text)))?;
    Validator::new(ValidationFlags::all(), caps)
        .validate(&module)
        .map_err(|e| format!("{what}: {}", e.emit_to_string(text)))?;
    Ok(module)
}

/// The names of `module`'s variables in the uniform address space.
pub fn uniform_buffers(module: &naga::Module) -> Vec<String> {
    module
        .global_variables
        .iter()
        .filter(|(_, g)| g.space == naga::AddressSpace::Uniform)
        .map(|(_, g)| g.name.clone().unwrap_or_default())
        .collect()
}

pub fn all_variants() -> Vec<Variant> {
    let mut out = Vec::new();
    for rsl in [false, true] {
        for coherent in [false, true] {
            for int64 in [false, true] {
                // every kind on a GPU, none on a CPU adapter: both sides of
                // each switch
                for (kinds, cpu_adapter) in [(SceneKinds::ALL, false), (SceneKinds::NONE, true)] {
                    out.push(Variant {
                        int64,
                        coherent,
                        rsl,
                        cpu_adapter,
                        kinds,
                    });
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_module_validates_in_every_variant() {
        let mut errors = Vec::new();
        for kind in ModuleKind::ALL {
            for variant in all_variants() {
                if let Err(e) = validate(kind, variant) {
                    errors.push(e);
                }
            }
        }
        assert!(errors.is_empty(), "{}", errors.join("\n\n"));
    }

    /// lavapipe compiles a shader anew (and keeps it) for every uniform
    /// buffer bound whose values steer it: ~10 MB and a full compile a
    /// bucket or slice. On a CPU adapter no stage module may have one.
    #[test]
    fn no_module_has_a_uniform_buffer_on_a_cpu_adapter() {
        for kind in ModuleKind::ALL {
            for variant in all_variants() {
                let module = validate(kind, variant).unwrap();
                let uniforms = uniform_buffers(&module);
                if variant.cpu_adapter {
                    assert!(uniforms.is_empty(), "{kind:?} {variant:?}: {uniforms:?}");
                } else {
                    // the GPUs keep `frame` a uniform buffer
                    assert_eq!(uniforms, ["frame"], "{kind:?} {variant:?}");
                }
            }
        }
    }
}
