//! Lookups (`attribute`, `option`, `lightsource`, ...) and texture calls
//! (`texture`, `environment`, `shadow`, their channels and parameter
//! lists).

use super::*;

impl<'a> Lower<'a> {
    /// attribute(), option(), lightsource(), ...: the pipeline's rsl_lookup
    /// fills up to 16 floats; the output argument is written when found.
    pub(super) fn lookup_call(&mut self, name: &str, args: &[Expr], a: &[Val], span: Span) -> Val {
        use reyes_shaderlibs::abi;
        let what = match name {
            "attribute" => abi::LOOKUP_ATTRIBUTE,
            "option" => abi::LOOKUP_OPTION,
            "rendererinfo" => abi::LOOKUP_RENDERERINFO,
            "textureinfo" => abi::LOOKUP_TEXTUREINFO,
            "lightsource" => abi::LOOKUP_LIGHTSOURCE,
            "surface" => abi::LOOKUP_SURFACE,
            "displacement" => abi::LOOKUP_DISPLACEMENT,
            "atmosphere" => abi::LOOKUP_ATMOSPHERE,
            "incident" => abi::LOOKUP_INCIDENT,
            _ => abi::LOOKUP_OPPOSITE,
        };
        let (name1, name2, out) = if name == "textureinfo" {
            if a.len() < 3 {
                return Val::new("0.0", FLOAT);
            }
            // the texture it asks about is loaded like a lookup's, but a
            // missing one is what the probe finds out, not a fault
            match self.const_str(&args[0]) {
                Some(s) => {
                    self.info.textures.insert(("textureinfo".to_string(), s));
                }
                None => {
                    if let ExprKind::Ident(n) = &args[0].kind {
                        if let Some(Binding { param: Some(p), .. }) = self.lookup(n) {
                            self.info.probed_params.insert(p);
                        }
                    }
                }
            }
            (&a[0], Some(&a[1]), 2)
        } else {
            if a.len() < 2 {
                return Val::new("0.0", FLOAT);
            }
            (&a[0], None, 1)
        };
        // message passing: the parameter name must be known when the scene
        // is linked (the pipeline keeps only the values some shader asks
        // for), and the type the output variable asks for goes in name2
        let mut type_word = None;
        if (abi::LOOKUP_LIGHTSOURCE..=abi::LOOKUP_ATMOSPHERE).contains(&what) {
            let Some(param) = self.const_str(&args[0]) else {
                self.warn(
                    args[0].span,
                    format!("{name}() with a name that is not a constant string always fails"),
                );
                return Val::new("0.0", FLOAT);
            };
            self.info.messages.insert((name.to_string(), param));
            let t = self.ty(&args[1]);
            let code = match t.array {
                None => shader::message_type(t.base).unwrap_or(0),
                Some(_) => 0,
            };
            type_word = Some(format!("{code}u"));
        } else if what == abi::LOOKUP_ATTRIBUTE {
            // attribute(): the host publishes the names some shader asks
            // for, each with its type (a float array's is float's)
            match self.const_str(&args[0]) {
                Some(attr) => {
                    self.info.attributes.insert(attr);
                }
                None => {
                    self.warn(
                        args[0].span,
                        "attribute() with a name that is not a constant string always fails",
                    );
                    return Val::new("0.0", FLOAT);
                }
            }
            let t = self.ty(&args[1]);
            let code = match (t.base, t.array) {
                (Base::Matrix, None) => abi::MSG_MATRIX,
                (Base::Float, _) => abi::MSG_FLOAT,
                (b, None) => shader::message_type(b).unwrap_or(0),
                _ => 0,
            };
            type_word = Some(format!("{code}u"));
        } else if what >= abi::LOOKUP_INCIDENT {
            self.warn(
                span,
                format!("{name}() always fails: interior and exterior volume shaders are not run (they need ray tracing)"),
            );
            return Val::new("0.0", FLOAT);
        }
        let k = if name == "lightsource" {
            match self.light_loops.last() {
                Some(k) => k.clone(),
                None => {
                    self.warn(span, "lightsource() outside illuminance always fails");
                    return Val::new("0.0", FLOAT);
                }
            }
        } else {
            "0u".into()
        };
        let buf = self.fresh("lk");
        let found = self.fresh("found");
        self.line(format!("var {buf}: array<f32, 16>;"));
        self.line(format!(
            "let {found} = rsl_lookup(ctx, {what}u, {k}, {}, {}, &{buf});",
            name1.code,
            type_word.unwrap_or_else(|| name2.map_or("0u".to_string(), |v| v.code.clone()))
        ));
        if let Some((lv, lt)) = self.lvalue(&args[out]) {
            let value = match lt.base {
                // a float array of up to 16: the first floats
                Base::Float if lt.array.is_some_and(|n| (1..=16).contains(&n)) => {
                    let n = lt.array.unwrap_or(1);
                    format!(
                        "array<f32, {n}>({})",
                        (0..n)
                            .map(|i| format!("{buf}[{i}]"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
                _ if lt.array.is_some() => {
                    self.error(
                        args[out].span,
                        format!(
                            "{name}() into an array other than of up to 16 floats is not supported"
                        ),
                    );
                    return Val::new(found, FLOAT);
                }
                Base::Float => format!("{buf}[0]"),
                Base::String => format!("bitcast<u32>({buf}[0])"),
                Base::Matrix => format!(
                    "mat4x4<f32>({})",
                    (0..16)
                        .map(|i| format!("{buf}[{i}]"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                _ => format!("vec3<f32>({buf}[0], {buf}[1], {buf}[2])"),
            };
            let m = match self.mask() {
                Some(m) => format!("{m} & ({found} != 0.0)"),
                None => format!("{found} != 0.0"),
            };
            self.store_masked(&lv, lt, &value, Some(&m));
        }
        Val::new(found, FLOAT)
    }

    pub(super) fn texture(
        &mut self,
        kind: TextureKind,
        name: &Expr,
        channel: Option<&Expr>,
        args: &[Expr],
        ty: Type,
        span: Span,
    ) -> Val {
        let nv = self.expr(name);
        match self.const_str(name) {
            Some(s) => {
                self.info.textures.insert((kind.name().to_string(), s));
            }
            None => {
                if let ExprKind::Ident(n) = &name.kind {
                    if let Some(Binding { param: Some(p), .. }) = self.lookup(n) {
                        if kind == TextureKind::Shadow {
                            self.info.shadow_params.insert(p.clone());
                        }
                        self.info.texture_params.insert(p);
                    }
                }
            }
        }
        let ch = match channel {
            Some(c) => {
                let v = self.expr(c);
                format!("u32(max({}, 0.0))", self.f(&v))
            }
            None => "0u".into(),
        };
        let npos = args
            .iter()
            .position(|a| self.ty(a).base == Base::String)
            .unwrap_or(args.len());
        let pos = self.args(&args[..npos]);
        let opts = self.fresh("opts");
        self.line(format!("var {opts} = rsl_tex_opts();"));
        for pair in args[npos..].chunks(2) {
            let Some(value) = pair.get(1) else { break };
            let v = self.expr(value);
            let field = match self.const_str(&pair[0]).as_deref() {
                Some("blur") => Some(("blur", format!("vec2<f32>({})", self.f(&v)))),
                Some("sblur") => Some(("blur.x", self.f(&v))),
                Some("tblur") => Some(("blur.y", self.f(&v))),
                Some("width") => Some(("width", format!("vec2<f32>({})", self.f(&v)))),
                Some("swidth") => Some(("width.x", self.f(&v))),
                Some("twidth") => Some(("width.y", self.f(&v))),
                Some("samples") => Some(("samples", self.f(&v))),
                Some("bias") => Some(("bias", self.f(&v))),
                Some("fill") => Some(("fill", self.f(&v))),
                Some("filter") => Some(("filter_name", v.code.clone())),
                Some(other) => {
                    self.warn(
                        pair[0].span,
                        format!("unknown {} parameter \"{other}\" ignored", kind.name()),
                    );
                    None
                }
                None => {
                    self.error(
                        pair[0].span,
                        "texture parameter names must be constant strings",
                    );
                    None
                }
            };
            if let Some((f, code)) = field {
                self.line(format!("{opts}.{f} = {code};"));
            }
        }
        let deriv = |s: &mut Self| s.barriers_allowed && s.deriv(span, kind.name());
        let (func, footprint) = match kind {
            TextureKind::Texture => {
                let q = match pos.len() {
                    8 => format!(
                        "RslQuad(vec4<f32>({}, {}, {}, {}), vec4<f32>({}, {}, {}, {}))",
                        self.f(&pos[0]),
                        self.f(&pos[2]),
                        self.f(&pos[4]),
                        self.f(&pos[6]),
                        self.f(&pos[1]),
                        self.f(&pos[3]),
                        self.f(&pos[5]),
                        self.f(&pos[7])
                    ),
                    n => {
                        let (s, t) = if n >= 2 {
                            (self.f(&pos[0]), self.f(&pos[1]))
                        } else {
                            self.info.globals_read.insert("s".into());
                            self.info.globals_read.insert("t".into());
                            ("(*ctx).s".to_string(), "(*ctx).t".to_string())
                        };
                        if deriv(self) {
                            format!("rsl_st_quad(ctx, {s}, {t})")
                        } else {
                            format!("RslQuad(vec4<f32>({s}), vec4<f32>({t}))")
                        }
                    }
                };
                ("rsl_texture", q)
            }
            TextureKind::Environment | TextureKind::Shadow => {
                let q = if pos.len() >= 4 {
                    format!(
                        "RslDirQuad({}, {}, {}, {})",
                        pos[0].code, pos[1].code, pos[2].code, pos[3].code
                    )
                } else {
                    let Some(d) = pos.first() else {
                        self.error(span, format!("{} needs a direction or point", kind.name()));
                        return Val::new(zero(ty), ty);
                    };
                    let d = self.v3(d);
                    if deriv(self) {
                        format!("rsl_dir_quad(ctx, {d})")
                    } else {
                        format!("RslDirQuad({d}, {d}, {d}, {d})")
                    }
                };
                if kind == TextureKind::Shadow {
                    ("rsl_shadow", q)
                } else {
                    ("rsl_environment", q)
                }
            }
        };
        let call = format!("{func}(ctx, {}, {ch}, {footprint}, {opts})", nv.code);
        if kind == TextureKind::Shadow {
            Val::new(call, FLOAT)
        } else if ty.base.is_triple() {
            Val::new(format!("{call}.xyz"), COLOR)
        } else {
            Val::new(format!("{call}.x"), FLOAT)
        }
    }

    // ---- statements --------------------------------------------------------
}
