//! Math built-ins: the scalar functions, `filterstep`/`filterwidth`,
//! derivatives, noise, `random`, `spline`.

use super::*;

impl<'a> Lower<'a> {
    /// Math functions, derivatives, noise, random numbers and splines.
    pub(super) fn math(&mut self, c: &BuiltinCall) -> Option<Val> {
        let BuiltinCall {
            name,
            args,
            a,
            ty,
            span,
            uniform,
        } = *c;
        let at = |i: usize| a.get(i).map_or(Type::ERROR, |v| v.ty);
        let triple_ret = ty.base.is_triple();
        let call1 = |s: &Self, f: &str| {
            // RSL's names that WGSL spells otherwise.
            let f = if f == "inversesqrt" { "inverseSqrt" } else { f };
            Val::new(format!("{f}({})", s.f(&a[0])), FLOAT)
        };
        Some(match (name, a.len()) {
            (
                "sin" | "cos" | "tan" | "asin" | "acos" | "atan" | "radians" | "degrees" | "sqrt"
                | "inversesqrt" | "exp" | "log" | "abs" | "sign" | "floor" | "ceil" | "round",
                1,
            ) => call1(self, name),
            ("atan", 2) => Val::new(
                format!("atan2({}, {})", self.f(&a[0]), self.f(&a[1])),
                FLOAT,
            ),
            ("log", 2) => Val::new(
                format!("rsl_log_base({}, {})", self.f(&a[0]), self.f(&a[1])),
                FLOAT,
            ),
            ("pow", 2) => Val::new(format!("pow({}, {})", self.f(&a[0]), self.f(&a[1])), FLOAT),
            ("mod", 2) => Val::new(
                format!("rsl_mod({}, {})", self.f(&a[0]), self.f(&a[1])),
                FLOAT,
            ),
            ("min" | "max" | "clamp", _) => {
                let parts: Vec<String> = a.iter().map(|v| self.coerce(v, ty)).collect();
                Val::new(format!("{name}({})", parts.join(", ")), ty)
            }
            ("mix", 3) => Val::new(
                format!(
                    "mix({}, {}, {})",
                    self.coerce(&a[0], ty),
                    self.coerce(&a[1], ty),
                    self.f(&a[2])
                ),
                ty,
            ),
            ("step", 2) => Val::new(format!("step({}, {})", self.f(&a[0]), self.f(&a[1])), FLOAT),
            ("smoothstep", 3) => Val::new(
                format!(
                    "rsl_smoothstep({}, {}, {})",
                    self.f(&a[0]),
                    self.f(&a[1]),
                    self.f(&a[2])
                ),
                FLOAT,
            ),
            ("filterstep", n) if n >= 2 => {
                let two = n >= 3 && at(2).base == Base::Float;
                let mut width = "1.0".to_string();
                let first_opt = if two { 3 } else { 2 };
                for pair in args[first_opt.min(n)..].chunks(2) {
                    match (self.const_str(&pair[0]), pair.get(1)) {
                        (Some(s), Some(_)) if s == "width" => {
                            let i = first_opt + 1;
                            width = self.f(&a[i.min(n - 1)]);
                        }
                        _ => self.warn(pair[0].span, "filterstep option ignored"),
                    }
                }
                if two {
                    Val::new(
                        format!(
                            "rsl_filterstep2({}, {}, {})",
                            self.f(&a[0]),
                            self.f(&a[1]),
                            self.f(&a[2])
                        ),
                        FLOAT,
                    )
                } else {
                    self.deriv(span, "filterstep");
                    Val::new(
                        format!(
                            "rsl_filterstep(ctx, {}, {}, {width})",
                            self.f(&a[0]),
                            self.f(&a[1])
                        ),
                        FLOAT,
                    )
                }
            }
            ("filterwidth", 1) => {
                self.deriv(span, "filterwidth");
                Val::new(format!("rsl_filterwidth(ctx, {})", self.f(&a[0])), FLOAT)
            }
            ("Du" | "Dv", 1) => {
                self.deriv(span, name);
                if at(0).base == Base::Float {
                    Val::new(format!("rsl_{name}_f(ctx, {})", a[0].code), FLOAT)
                } else {
                    Val::new(format!("rsl_{name}_v(ctx, {})", a[0].code), ty)
                }
            }
            ("Deriv", 2) => {
                self.deriv(span, name);
                if at(0).base == Base::Float {
                    Val::new(
                        format!("rsl_Deriv_f(ctx, {}, {})", a[0].code, self.f(&a[1])),
                        FLOAT,
                    )
                } else {
                    Val::new(
                        format!("rsl_Deriv_v(ctx, {}, {})", a[0].code, self.f(&a[1])),
                        ty,
                    )
                }
            }
            ("noise" | "pnoise" | "cellnoise", _) => self.noise(name, a, ty),
            ("random", 0) => {
                // stored in a uniform variable: one number per grid
                let f = if uniform {
                    "rsl_random_grid"
                } else {
                    "rsl_random"
                };
                if triple_ret {
                    Val::new(format!("{f}_v(ctx)"), ty)
                } else {
                    Val::new(format!("{f}_f(ctx)"), FLOAT)
                }
            }
            ("spline", _) => self.spline(args, a, ty, span),
            _ => return None,
        })
    }

    pub(super) fn noise(&mut self, name: &str, a: &[Val], ty: Type) -> Val {
        let triple = |t: Type| t.base.is_triple();
        let periodic = name == "pnoise";
        // (position components, dims) and periods
        let n = a.len();
        let (p, per, dims) = match (periodic, n) {
            (false, 1) if !triple(a[0].ty) => {
                (format!("vec4<f32>({}, 0.0, 0.0, 0.0)", a[0].code), None, 1)
            }
            (false, 1) => (format!("vec4<f32>({}, 0.0)", a[0].code), None, 3),
            (false, 2) if !triple(a[0].ty) => (
                format!("vec4<f32>({}, {}, 0.0, 0.0)", a[0].code, self.f(&a[1])),
                None,
                2,
            ),
            (false, _) => (
                format!("vec4<f32>({}, {})", a[0].code, self.f(&a[1])),
                None,
                4,
            ),
            (true, 2) if !triple(a[0].ty) => (
                format!("vec4<f32>({}, 0.0, 0.0, 0.0)", a[0].code),
                Some(format!("vec4<f32>({}, 0.0, 0.0, 0.0)", self.f(&a[1]))),
                1,
            ),
            (true, 2) => (
                format!("vec4<f32>({}, 0.0)", a[0].code),
                Some(format!("vec4<f32>({}, 0.0)", a[1].code)),
                3,
            ),
            (true, _) if !triple(a[0].ty) => (
                format!("vec4<f32>({}, {}, 0.0, 0.0)", a[0].code, self.f(&a[1])),
                Some(format!(
                    "vec4<f32>({}, {}, 0.0, 0.0)",
                    self.f(&a[2]),
                    self.f(&a[3])
                )),
                2,
            ),
            (true, _) => (
                format!("vec4<f32>({}, {})", a[0].code, self.f(&a[1])),
                Some(format!("vec4<f32>({}, {})", a[2].code, self.f(&a[3]))),
                4,
            ),
        };
        let suffix = if triple(ty) { "v" } else { "f" };
        let rt = if triple(ty) { ty } else { FLOAT };
        if name == "cellnoise" {
            return Val::new(format!("rsl_cellnoise_{suffix}({p})"), rt);
        }
        let per = per.unwrap_or_else(|| "vec4<f32>(0.0)".into());
        Val::new(format!("rsl_noise_{suffix}({p}, {per}, {dims}u)"), rt)
    }

    pub(super) fn spline(&mut self, args: &[Expr], a: &[Val], ty: Type, span: Span) -> Val {
        let mut i = 0;
        let mut basis = 0u32;
        if a.first().is_some_and(|v| v.ty.base == Base::String) {
            basis = match self.const_str(&args[0]).as_deref() {
                Some("catmull-rom") | Some("catmullrom") => 0,
                Some("bezier") => 1,
                Some("bspline") | Some("b-spline") => 2,
                Some("linear") => 3,
                Some(other) => {
                    self.error(
                        args[0].span,
                        format!("unsupported spline basis \"{other}\""),
                    );
                    0
                }
                None => {
                    self.error(args[0].span, "the spline basis must be a constant string");
                    0
                }
            };
            i = 1;
        }
        let Some(x) = a.get(i) else {
            self.error(span, "spline needs a parameter value");
            return Val::new(zero(ty), ty);
        };
        let x = self.f(x);
        let knots = &a[i + 1..];
        let et = if ty.base.is_triple() { ty } else { FLOAT };
        let (arr, n) = if knots.len() == 1 && knots[0].ty.array.is_some() {
            (knots[0].code.clone(), knots[0].ty.array.unwrap_or(0))
        } else {
            let parts: Vec<String> = knots.iter().map(|k| self.coerce(k, et)).collect();
            let kn = self.fresh("knots");
            self.line(format!(
                "var {kn} = array<{}, {}>({});",
                wgsl_type(et),
                parts.len(),
                parts.join(", ")
            ));
            (kn, parts.len() as u32)
        };
        if n < 4 {
            self.error(span, "a spline needs at least four values");
            return Val::new(zero(ty), ty);
        }
        let at = self.fresh("sp");
        let w = self.fresh("w");
        self.line(format!("let {at} = rsl_spline_at({basis}u, {x}, {n}u);"));
        self.line(format!("let {w} = rsl_spline_weights({basis}u, {at}.t);"));
        let k = |j: u32| format!("{arr}[min({at}.first + {j}u, {}u)]", n - 1);
        Val::new(
            format!(
                "({w}.x * {} + {w}.y * {} + {w}.z * {} + {w}.w * {})",
                k(0),
                k(1),
                k(2),
                k(3)
            ),
            et,
        )
    }
}
