//! Shading built-ins: `ambient`, `diffuse`, `specular`, `phong`,
//! `specularbrdf`, and the fallbacks of what needs ray tracing or point
//! clouds (`trace`, `occlusion`, `indirectdiffuse`, `transmission`,
//! `bake3d`, `texture3d`: COMPAT.md), each warned once per shader.

use super::*;

impl<'a> Lower<'a> {
    /// The illumination functions.
    pub(super) fn shading(&mut self, c: &BuiltinCall) -> Option<Val> {
        let BuiltinCall { name, a, span, .. } = *c;
        Some(match (name, a.len()) {
            ("ambient" | "diffuse" | "specular" | "phong", _) => {
                if self.kind == ShaderKind::Light {
                    self.error(span, format!("{name}() is not available in light shaders"));
                    return Some(Val::new(zero(COLOR), COLOR));
                }
                self.info.globals_read.insert("P".into());
                let mut parts = vec!["ctx".to_string()];
                for (i, v) in a.iter().enumerate() {
                    parts.push(if i == 2 && matches!(name, "specular" | "phong") {
                        self.f(v)
                    } else {
                        v.code.clone()
                    });
                }
                Val::new(format!("rsl_{name}({})", parts.join(", ")), COLOR)
            }
            ("specularbrdf", 4) => Val::new(
                format!(
                    "vec3<f32>(rsl_specularbrdf({}, {}, {}, {}))",
                    a[0].code,
                    a[1].code,
                    a[2].code,
                    self.f(&a[3])
                ),
                COLOR,
            ),
            (
                "trace" | "occlusion" | "indirectdiffuse" | "transmission" | "bake3d" | "bake"
                | "texture3d",
                _,
            ) => {
                let (value, ty, what) = match name {
                    "trace" => ("vec3<f32>(0.0)", COLOR, "black (no ray is traced)"),
                    "occlusion" => ("0.0", FLOAT, "0 (nothing occludes: no ray is traced)"),
                    "indirectdiffuse" => (
                        "vec3<f32>(0.0)",
                        COLOR,
                        "black (no indirect light: no ray is traced)",
                    ),
                    "transmission" => (
                        "vec3<f32>(1.0)",
                        COLOR,
                        "1 (all light passes: no ray is traced)",
                    ),
                    "bake3d" => ("0.0", FLOAT, "0 and writes no point cloud"),
                    "bake" => ("0.0", VOID, "nothing and writes no bake file"),
                    _ => (
                        "0.0",
                        FLOAT,
                        "0 (no point cloud is read) and leaves its outputs as they are",
                    ),
                };
                // the rest of the shader still runs: one warning per
                // shader and function, at the first call
                if self.fallbacks_warned.insert(name.to_string()) {
                    self.warn(
                        span,
                        format!("{name}() is not supported by this renderer: it returns {what}"),
                    );
                }
                Val::new(value, ty)
            }
            _ => return None,
        })
    }
}
