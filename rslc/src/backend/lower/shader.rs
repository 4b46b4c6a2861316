//! One shader: its parameter block and accessors, the body under the
//! entry function, what the manifest says of it.

use super::*;

/// Lowers one shader. `file_fns` are the file's top-level functions.
pub fn lower_shader<'a>(
    sh: &'a Shader,
    file_fns: &'a HashMap<Sym, Vec<&'a Function>>,
    checked: &'a Checked,
) -> Result<(ShaderOut, Vec<Diagnostic>), Vec<Diagnostic>> {
    let entry = format!("{NAMESPACE}_{}", sh.name.name);
    let mut l = Lower {
        checked,
        kind: sh.kind,
        file_fns,
        out: String::new(),
        indent: 1,
        names: HashMap::new(),
        scopes: Vec::new(),
        masks: Vec::new(),
        frames: Vec::new(),
        light_loops: Vec::new(),
        inlining: Vec::new(),
        barriers: 0,
        barriers_allowed: sh.kind != ShaderKind::Light,
        diags: Vec::new(),
        info: ShaderInfo::default(),
        span: sh.name.span,
        assigned: assigned_names(sh, file_fns),
        depth: 0,
        too_deep: false,
        fallbacks_warned: Default::default(),
    };
    // Parameter block layout and accessors.
    let mut accessors = String::new();
    let mut offset = 0u32;
    let mut outputs: Vec<(String, String)> = Vec::new();
    // parameters offered to message passing: (name, local, RSL_MSG_* type)
    let mut offered: Vec<(String, String, u32)> = Vec::new();
    l.push_scope(true);
    for p in &sh.params {
        let ty = Type {
            base: p.ty.base,
            array: p.array.as_ref().map(|a| a.len.unwrap_or(0)),
        };
        if ty.array == Some(0) {
            l.error(
                p.name.span,
                "shader parameters must have a fixed array size",
            );
            continue;
        }
        let default = match p.default.as_ref().and_then(consts::eval) {
            Some(c) => normalize_default(c, ty),
            None => None,
        };
        // A default that is not a constant (`float b = a * 2`, `point p =
        // P`) is evaluated at shader start, in parameter order, where the
        // RIB did not give the parameter: the hidden float parameter
        // `__given_<name>`, 1 when it did, says which (COMPAT.md).
        let expression_default = match (&default, &p.default) {
            (None, Some(e)) if ty.array.is_none() => Some(e),
            _ => None,
        };
        let default = default.unwrap_or_else(|| {
            if expression_default.is_none() {
                let span = p.default.as_ref().map_or(p.name.span, |d| d.span);
                l.error(
                    span,
                    format!(
                        "the default value of array parameter '{}' must be a constant expression",
                        p.name.name
                    ),
                );
            }
            // the block holds zeros; the expression fills the value
            consts::Const {
                value: match ty.base {
                    Base::String => consts::Value::Str(String::new()),
                    Base::Float => consts::Value::Float(0.0),
                    Base::Matrix => consts::Value::Matrix([0.0; 16]),
                    _ => consts::Value::Triple([0.0; 3]),
                },
                space: None,
            }
        });
        let w = words(ty);
        let acc = format!("{entry}__p_{}", p.name.name);
        let et = ty.element();
        let read = |at: &str| match et.base {
            Base::Float => format!("rsl_param_f32({at})"),
            Base::String => format!("rsl_params[{at}]"),
            Base::Matrix => format!("rsl_param_mat4({at})"),
            _ => format!("rsl_param_vec3({at})"),
        };
        let local = l.fresh(&format!("p_{}", p.name.name));
        // output parameters the frame may record as output variables
        let exported =
            p.output && ty.array.is_none() && !matches!(ty.base, Base::String | Base::Matrix);
        if exported {
            outputs.push((p.name.name.to_string(), local.clone()));
        }
        if let (None, Some(code)) = (ty.array, message_type(ty.base)) {
            offered.push((p.name.name.to_string(), local.clone(), code));
        }
        match ty.array {
            Some(n) => {
                let ew = words(et);
                accessors.push_str(&format!(
                    "fn {acc}(params: u32, i: u32) -> {} {{\n    return {};\n}}\n\n",
                    wgsl_type(et),
                    read(&format!("params + {offset}u + i * {ew}u"))
                ));
                let items: Vec<String> = (0..n).map(|i| format!("{acc}(params, {i}u)")).collect();
                l.line(format!(
                    "var {local}: {} = {}({});",
                    wgsl_type(ty),
                    wgsl_type(ty),
                    items.join(", ")
                ));
            }
            None => {
                accessors.push_str(&format!(
                    "fn {acc}(params: u32) -> {} {{\n    return {};\n}}\n\n",
                    wgsl_type(ty),
                    read(&format!("params + {offset}u"))
                ));
                l.line(format!("var {local}: {} = {acc}(params);", wgsl_type(ty)));
            }
        }
        let mut given = None;
        if let Some(e) = expression_default {
            let flag_offset = offset + w;
            let flag_acc = format!("{entry}__p___given_{}", p.name.name);
            accessors.push_str(&format!(
                "fn {flag_acc}(params: u32) -> f32 {{\n    return rsl_param_f32(params + {flag_offset}u);\n}}\n\n"
            ));
            let x = l.expr(e);
            let value = l.coerce(&x, ty);
            // a primitive variable bound to the parameter gives it too: a
            // bound word reads the same whatever the block holds
            let bound = match ty.base {
                Base::String | Base::Matrix => "false".to_string(),
                _ => format!(
                    "rsl_primvar(params + {offset}u, 0.0) == rsl_primvar(params + {offset}u, 1.0)"
                ),
            };
            l.line(format!("if {flag_acc}(params) == 0.0 && !({bound}) {{"));
            l.line(format!("    {local} = {value};"));
            l.line("}");
            given = Some(ParamInfo {
                name: format!("__given_{}", p.name.name),
                ty: Type::scalar(Base::Float),
                storage: "uniform",
                default: consts::Const {
                    value: consts::Value::Float(0.0),
                    space: None,
                },
                output: false,
                offset: flag_offset,
                words: 1,
                accessor: flag_acc,
            });
        }
        if p.name.name.as_ref() == "__category" {
            if let consts::Value::Str(s) = &default.value {
                l.info.light_categories = s
                    .split(',')
                    .map(|c| c.trim().to_string())
                    .filter(|c| !c.is_empty())
                    .collect();
            }
        }
        l.info.params.push(ParamInfo {
            name: p.name.name.to_string(),
            ty,
            storage: match p.ty.detail {
                Some(Var::Varying) => "varying",
                _ => "uniform",
            },
            default,
            output: p.output,
            offset,
            words: w,
            accessor: acc,
        });
        l.bind(
            &p.name.name,
            Binding {
                code: local,
                ty,
                param: Some(p.name.name.to_string()),
                konst: None,
            },
        );
        offset += w;
        if let Some(g) = given {
            l.info.params.push(g);
            offset += 1;
        }
    }
    l.info.param_words = offset;
    if sh.kind == ShaderKind::Light {
        let mut found = (false, false);
        light_constructs(&sh.body, &mut found);
        l.info.light_type = Some(match found {
            (false, false) => "ambient",
            (true, false) => "illuminate",
            (false, true) => "solar",
            (true, true) => "mixed",
        });
    }
    // Message passing (ABI.md): every parameter is offered as the body
    // starts (a light's surface() sees the surface's values), and again at
    // the end where the body may have changed it (a surface's
    // displacement() sees the displacement's outputs).
    let kind_word = message_kind(sh.kind);
    if sh.kind == ShaderKind::Imager {
        // no shader reads an imager's values
        offered.clear();
    }
    for (name, local, code) in &offered {
        l.line(message_out(kind_word, name, local, *code));
    }
    let needs_live = has_nonfinal_return(&sh.body);
    if needs_live {
        let live = l.fresh("live");
        l.line(format!("var {live} = (*ctx).is_active;"));
        l.masks.push(Mask {
            var: live,
            kind: MaskKind::Live,
        });
    }
    l.frames.push(FnFrame {
        ret: None,
        needs_live,
    });
    for s in &sh.body.stmts {
        l.stmt(s);
    }
    for (name, local, code) in &offered {
        if l.assigned.contains(name.as_str()) {
            l.line(message_out(kind_word, name, local, *code));
        }
    }
    // the output variable the frame asks for, if it is one of ours (ABI.md)
    for (name, local) in &outputs {
        let h = fnv1a32(name.as_bytes());
        l.line(format!(
            "if (*ctx).aov_name == {h}u {{ (*ctx).aov = vec3<f32>({local}); }}"
        ));
    }
    let _ = l.span;
    if l.diags
        .iter()
        .any(|d| d.severity == crate::diag::Severity::Error)
    {
        return Err(l.diags);
    }
    let mut wgsl = String::new();
    wgsl.push_str(&format!(
        "// {} shader '{}'\n\n",
        sh.kind.name(),
        sh.name.name
    ));
    wgsl.push_str(&accessors);
    wgsl.push_str(&format!(
        "fn {entry}(ctx: ptr<function, ShadingContext>, params: u32) {{\n"
    ));
    wgsl.push_str(&l.out);
    wgsl.push_str("}\n");
    let out = ShaderOut {
        name: sh.name.name.to_string(),
        kind: sh.kind,
        entry,
        wgsl,
        info: l.info,
    };
    Ok((out, l.diags))
}

/// The `RSL_MSG_*` type of a parameter message passing can read (none for
/// matrices).
pub(super) fn message_type(base: Base) -> Option<u32> {
    use reyes_shaderlibs::abi;
    match base {
        Base::Float => Some(abi::MSG_FLOAT),
        Base::Color => Some(abi::MSG_COLOR),
        Base::Point | Base::Vector | Base::Normal => Some(abi::MSG_POINT),
        Base::String => Some(abi::MSG_STRING),
        _ => None,
    }
}

/// The lookup that reads a shader's messages: `RSL_LOOKUP_LIGHTSOURCE`
/// for a light's, `_SURFACE`, `_DISPLACEMENT`, `_ATMOSPHERE`.
fn message_kind(kind: ShaderKind) -> u32 {
    use reyes_shaderlibs::abi;
    match kind {
        ShaderKind::Light => abi::LOOKUP_LIGHTSOURCE,
        ShaderKind::Surface => abi::LOOKUP_SURFACE,
        ShaderKind::Displacement => abi::LOOKUP_DISPLACEMENT,
        _ => abi::LOOKUP_ATMOSPHERE,
    }
}

fn message_out(kind: u32, name: &str, local: &str, ty: u32) -> String {
    let h = fnv1a32(name.as_bytes());
    let value = match ty {
        reyes_shaderlibs::abi::MSG_STRING => {
            format!("vec3<f32>(bitcast<f32>({local}), 0.0, 0.0)")
        }
        _ => format!("vec3<f32>({local})"),
    };
    format!("rsl_message_out(ctx, {kind}u, {h}u, {ty}u, {value});")
}

/// Every name assigned or passed to a function anywhere in the shader or
/// the file's functions (a conservative "may be written" set).
pub(super) fn assigned_names(
    sh: &Shader,
    file_fns: &HashMap<Sym, Vec<&Function>>,
) -> std::collections::HashSet<Sym> {
    /// The names assignments and calls (output arguments, conservatively
    /// every plain name passed to a call but the pure string functions)
    /// may write.
    struct Assigned(std::collections::HashSet<Sym>);
    impl Visit<'_> for Assigned {
        fn visit_expr(&mut self, e: &Expr) {
            grow(|| match &e.kind {
                ExprKind::Assign { target, value, .. } => {
                    let mut t: &Expr = target;
                    while let ExprKind::Index { base, index } = &t.kind {
                        self.visit_expr(index);
                        t = base;
                    }
                    if let ExprKind::Ident(n) = &t.kind {
                        self.0.insert(n.clone());
                    }
                    self.visit_expr(value);
                }
                ExprKind::Call { name, args } => {
                    let pure = matches!(&*name.name, "concat" | "format" | "match" | "printf");
                    for a in args {
                        if let (ExprKind::Ident(n), false) = (&a.kind, pure) {
                            self.0.insert(n.clone());
                        }
                        self.visit_expr(a);
                    }
                }
                _ => walk_expr(self, e),
            })
        }
        // A nested function's parameter defaults write nothing.
        fn visit_function(&mut self, f: &Function) {
            self.visit_block(&f.body);
        }
    }
    let mut out = Assigned(std::collections::HashSet::new());
    out.visit_block(&sh.body);
    for f in file_fns.values().flatten() {
        out.visit_block(&f.body);
    }
    out.0
}

/// Converts a folded default to the parameter's type (floats promote).
pub(super) fn normalize_default(c: consts::Const, ty: Type) -> Option<consts::Const> {
    use consts::Value;
    let conv = |v: Value, base: Base| -> Option<Value> {
        Some(match (base, v) {
            (Base::Float, v @ Value::Float(_)) => v,
            (Base::String, v @ Value::Str(_)) => v,
            (Base::Matrix, Value::Float(f)) => {
                let mut m = [0.0; 16];
                for i in 0..4 {
                    m[i * 5] = f;
                }
                Value::Matrix(m)
            }
            (Base::Matrix, v @ Value::Matrix(_)) => v,
            (b, v) if b.is_triple() => Value::Triple(v.triple()?),
            _ => return None,
        })
    };
    let value = match (ty.array, c.value) {
        (Some(n), Value::Array(items)) if items.len() as u32 == n => Value::Array(
            items
                .into_iter()
                .map(|v| conv(v, ty.base))
                .collect::<Option<_>>()?,
        ),
        (Some(_), _) => return None,
        (None, v) => conv(v, ty.base)?,
    };
    Some(consts::Const {
        value,
        space: c.space,
    })
}
