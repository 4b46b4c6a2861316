//! Shading built-ins: `ambient`, `diffuse`, `specular`, `phong`,
//! `specularbrdf`, `trace`.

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
            ("trace", 2) => {
                self.warn(span, "trace() is not supported: it returns black");
                Val::new("vec3<f32>(0.0)", COLOR)
            }
            _ => return None,
        })
    }
}
