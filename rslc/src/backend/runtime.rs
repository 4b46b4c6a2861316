//! The WGSL runtime library (`shaderlibs/wgsl/`), embedded in the compiler.

/// The library files, in the order they are concatenated.
pub const FILES: &[(&str, &str)] = &[
    (
        "context.wgsl",
        include_str!("../../../shaderlibs/wgsl/context.wgsl"),
    ),
    (
        "math.wgsl",
        include_str!("../../../shaderlibs/wgsl/math.wgsl"),
    ),
    (
        "noise.wgsl",
        include_str!("../../../shaderlibs/wgsl/noise.wgsl"),
    ),
    (
        "lighting.wgsl",
        include_str!("../../../shaderlibs/wgsl/lighting.wgsl"),
    ),
];

/// Stand-ins for the pipeline-provided declarations, for validation only.
pub const PIPELINE_STUBS: &str = include_str!("../../../shaderlibs/wgsl/pipeline_stubs.wgsl");

/// The whole runtime library as one WGSL text (the bundle's runtime.wgsl).
pub fn library() -> String {
    let mut s = String::new();
    for (name, text) in FILES {
        s.push_str(&format!("// ---- {name} ----\n"));
        s.push_str(text);
        s.push('\n');
    }
    s
}
