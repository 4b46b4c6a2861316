//! Geometric built-ins: components, lengths and normals, reflection and
//! refraction, transforms between spaces, matrices, colour spaces.

use super::*;

impl<'a> Lower<'a> {
    /// Points, vectors, normals, matrices and colours.
    pub(super) fn geometry(&mut self, c: &BuiltinCall) -> Option<Val> {
        let BuiltinCall {
            name,
            args,
            a,
            ty,
            span,
            ..
        } = *c;
        let at = |i: usize| a.get(i).map_or(Type::ERROR, |v| v.ty);
        Some(match (name, a.len()) {
            ("xcomp" | "ycomp" | "zcomp", 1) => {
                let c = &name[..1];
                Val::new(format!("({}).{c}", a[0].code), FLOAT)
            }
            ("setxcomp" | "setycomp" | "setzcomp", 2) => {
                let i = match &name[3..4] {
                    "x" => "0.0",
                    "y" => "1.0",
                    _ => "2.0",
                };
                if let Some((lv, lt)) = self.lvalue(&args[0]) {
                    let value = format!("rsl_setcomp({lv}, {i}, {})", self.f(&a[1]));
                    self.store(&lv, lt, &value);
                }
                Val::new("0.0", VOID)
            }
            ("length", 1) => Val::new(format!("length({})", a[0].code), FLOAT),
            ("normalize", 1) => Val::new(format!("normalize({})", a[0].code), ty),
            ("distance", 2) => Val::new(format!("distance({}, {})", a[0].code, a[1].code), FLOAT),
            ("ptlined", 3) => Val::new(
                format!("rsl_ptlined({}, {}, {})", a[0].code, a[1].code, a[2].code),
                FLOAT,
            ),
            ("faceforward", 2) => {
                self.info.globals_read.insert("Ng".into());
                Val::new(
                    format!("rsl_faceforward({}, {}, (*ctx).Ng)", a[0].code, a[1].code),
                    ty,
                )
            }
            ("faceforward", 3) => Val::new(
                format!(
                    "rsl_faceforward({}, {}, {})",
                    a[0].code, a[1].code, a[2].code
                ),
                ty,
            ),
            ("reflect", 2) => Val::new(format!("reflect({}, {})", a[0].code, a[1].code), VECTOR),
            ("refract", 3) => Val::new(
                format!("refract({}, {}, {})", a[0].code, a[1].code, self.f(&a[2])),
                VECTOR,
            ),
            ("fresnel", 5 | 7) => {
                let fr = self.fresh("fr");
                self.line(format!(
                    "let {fr} = rsl_fresnel({}, {}, {});",
                    a[0].code,
                    a[1].code,
                    self.f(&a[2])
                ));
                let fields = ["kr", "kt", "r", "t"];
                for (i, field) in fields.iter().enumerate().take(a.len() - 3) {
                    if let Some((lv, lt)) = self.lvalue(&args[3 + i]) {
                        self.store(&lv, lt, &format!("{fr}.{field}"));
                    }
                }
                Val::new("0.0", VOID)
            }
            ("transform" | "vtransform" | "ntransform", n) => {
                let x = match name {
                    "transform" => "rsl_xform_point",
                    "vtransform" => "rsl_xform_vector",
                    _ => "rsl_xform_normal",
                };
                let last = &a[n - 1];
                let cs: Vec<Option<String>> = args.iter().map(|e| self.const_str(e)).collect();
                let m = match (n, at(0).base, at(1).base) {
                    (2, Base::String, _) => {
                        let to = self.space_code(&a[0], cs[0].as_deref());
                        if to == "0u" {
                            None
                        } else {
                            Some(format!("rsl_space_to_space(ctx, 0u, {to})"))
                        }
                    }
                    (2, _, _) => Some(a[0].code.clone()),
                    (3, Base::String, Base::String) => {
                        let from = self.space_code(&a[0], cs[0].as_deref());
                        let to = self.space_code(&a[1], cs[1].as_deref());
                        if from == "0u" && to == "0u" {
                            None
                        } else {
                            Some(format!("rsl_space_to_space(ctx, {from}, {to})"))
                        }
                    }
                    _ => {
                        let from = self.space_code(&a[0], cs[0].as_deref());
                        Some(format!(
                            "({} * rsl_space_to_space(ctx, {from}, 0u))",
                            a[1].code
                        ))
                    }
                };
                match m {
                    None => Val::new(last.code.clone(), ty),
                    Some(m) => Val::new(format!("{x}({m}, {})", last.code), ty),
                }
            }
            ("depth", 1) => Val::new(format!("rsl_depth(ctx, {})", a[0].code), FLOAT),
            // prman's ray queries: every point here is seen by a camera
            // ray (depth 0), none by a shadow ray
            ("raylevel" | "isshadowray", 0) => Val::new("0.0", FLOAT),
            ("calculatenormal", 1) => {
                self.deriv(span, "calculatenormal");
                Val::new(format!("rsl_calculatenormal(ctx, {})", a[0].code), ty)
            }
            ("area", 1) => {
                self.deriv(span, "area");
                Val::new(format!("rsl_area(ctx, {})", a[0].code), FLOAT)
            }
            ("rotate", 4) => Val::new(
                format!(
                    "rsl_rotate_point({}, {}, {}, {})",
                    a[0].code,
                    self.f(&a[1]),
                    a[2].code,
                    a[3].code
                ),
                POINT,
            ),
            ("rotate", 3) => Val::new(
                format!(
                    "rsl_rotate({}, {}, {})",
                    a[0].code,
                    self.f(&a[1]),
                    a[2].code
                ),
                MATRIX,
            ),
            ("translate", 2) => Val::new(
                format!("rsl_translate({}, {})", a[0].code, self.v3(&a[1])),
                MATRIX,
            ),
            ("scale", 2) => Val::new(
                format!("rsl_scale({}, {})", a[0].code, self.v3(&a[1])),
                MATRIX,
            ),
            ("determinant", 1) => Val::new(format!("determinant({})", a[0].code), FLOAT),
            ("comp", 2) => Val::new(format!("rsl_comp({}, {})", a[0].code, self.f(&a[1])), FLOAT),
            ("comp", 3) => Val::new(
                format!(
                    "rsl_mcomp({}, {}, {})",
                    a[0].code,
                    self.f(&a[1]),
                    self.f(&a[2])
                ),
                FLOAT,
            ),
            ("setcomp", 3 | 4) => {
                if let Some((lv, lt)) = self.lvalue(&args[0]) {
                    let value = if a.len() == 3 {
                        format!("rsl_setcomp({lv}, {}, {})", self.f(&a[1]), self.f(&a[2]))
                    } else {
                        format!(
                            "rsl_setmcomp({lv}, {}, {}, {})",
                            self.f(&a[1]),
                            self.f(&a[2]),
                            self.f(&a[3])
                        )
                    };
                    self.store(&lv, lt, &value);
                }
                Val::new("0.0", VOID)
            }
            ("ctransform", 2 | 3) => {
                let mut codes = Vec::new();
                for e in &args[..a.len() - 1] {
                    match self.const_str(e).as_deref().map(consts::color_space_code) {
                        Some(Some(c)) => codes.push(format!("{c}u")),
                        Some(None) => {
                            self.error(e.span, "unknown colour space");
                            codes.push("0u".into());
                        }
                        None => {
                            self.error(e.span, "the colour space must be a constant string");
                            codes.push("0u".into());
                        }
                    }
                }
                let (from, to) = if codes.len() == 2 {
                    (codes[0].clone(), codes[1].clone())
                } else {
                    ("0u".to_string(), codes[0].clone())
                };
                Val::new(
                    format!("rsl_ctransform({from}, {to}, {})", a[a.len() - 1].code),
                    COLOR,
                )
            }
            _ => return None,
        })
    }
}
