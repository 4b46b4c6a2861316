//! Compile-time evaluation: parameter defaults (which the manifest
//! carries) and the string functions (`concat`, `format`, `match`), which
//! can only run on constants because strings are hashes at run time.

use crate::ast::{Base, BinaryOp, Expr, ExprKind, UnaryOp};

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float(f64),
    Triple([f64; 3]),
    Matrix([f64; 16]),
    Str(String),
    Array(Vec<Value>),
}

impl Value {
    /// The value as a triple (floats promote).
    pub fn triple(&self) -> Option<[f64; 3]> {
        match self {
            Value::Float(f) => Some([*f; 3]),
            Value::Triple(t) => Some(*t),
            _ => None,
        }
    }

    pub fn float(&self) -> Option<f64> {
        match self {
            Value::Float(f) => Some(*f),
            _ => None,
        }
    }

    pub fn str(&self) -> Option<&str> {
        match self {
            Value::Str(s) => Some(s),
            _ => None,
        }
    }
}

/// A constant with the coordinate system or colour space it was written
/// in (`point "shader" (0, 0, 0)`), for the manifest.
#[derive(Clone, Debug, PartialEq)]
pub struct Const {
    pub value: Value,
    pub space: Option<String>,
}

/// Evaluates `e` when it is a constant expression.
pub fn eval(e: &Expr) -> Option<Const> {
    match &e.kind {
        ExprKind::Cast { ty, space, expr } => {
            let inner = eval(expr)?;
            let value = convert(inner.value, *ty)?;
            let space = match space {
                Some((s, _)) => {
                    let s = s.to_string();
                    if *ty == Base::Color {
                        // Colour spaces are folded here; coordinate systems
                        // are left to whoever knows the matrices.
                        return Some(Const {
                            value: Value::Triple(color_to_rgb(&s, value.triple()?)?),
                            space: None,
                        });
                    }
                    (s != "current" && s != "camera").then_some(s)
                }
                None => inner.space,
            };
            Some(Const { value, space })
        }
        _ => Some(Const {
            value: value(e)?,
            space: None,
        }),
    }
}

fn convert(v: Value, to: Base) -> Option<Value> {
    Some(match (to, v) {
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
        (Base::Color | Base::Point | Base::Vector | Base::Normal, v) => Value::Triple(v.triple()?),
        _ => return None,
    })
}

/// Evaluates a constant expression without spaces.
pub fn value(e: &Expr) -> Option<Value> {
    value_in(e, &|_| None)
}

/// Names a constant environment may resolve (constant string locals).
pub type Env<'a> = &'a dyn Fn(&str) -> Option<Value>;

/// [`value`] with names resolved by `env`.
pub fn value_in(e: &Expr, env: Env) -> Option<Value> {
    let value = |e: &Expr| value_in(e, env);
    Some(match &e.kind {
        ExprKind::Ident(n) if &**n != "PI" => env(n)?,
        ExprKind::Number(n) => Value::Float(*n),
        ExprKind::Str(s) => Value::Str(s.to_string()),
        ExprKind::Ident(n) if &**n == "PI" => Value::Float(std::f64::consts::PI),
        ExprKind::Tuple(items) => {
            let fs: Option<Vec<f64>> = items.iter().map(|i| value(i)?.float()).collect();
            let fs = fs?;
            match fs.len() {
                3 => Value::Triple([fs[0], fs[1], fs[2]]),
                16 => {
                    let mut m = [0.0; 16];
                    m.copy_from_slice(&fs);
                    Value::Matrix(m)
                }
                _ => return None,
            }
        }
        ExprKind::Array(items) => Value::Array(items.iter().map(&value).collect::<Option<_>>()?),
        ExprKind::Cast {
            ty, space, expr, ..
        } => {
            let c = eval(e)?;
            if space.is_some() && c.space.is_some() {
                return None;
            }
            let _ = (ty, expr);
            c.value
        }
        ExprKind::Unary {
            op: UnaryOp::Neg,
            expr,
        } => match value(expr)? {
            Value::Float(f) => Value::Float(-f),
            Value::Triple(t) => Value::Triple(t.map(|x| -x)),
            _ => return None,
        },
        ExprKind::Binary { op, lhs, rhs } => {
            let (a, b) = (value(lhs)?, value(rhs)?);
            let f = match op {
                BinaryOp::Add => |x: f64, y: f64| x + y,
                BinaryOp::Sub => |x, y| x - y,
                BinaryOp::Mul => |x, y| x * y,
                BinaryOp::Div => |x, y| if y == 0.0 { 0.0 } else { x / y },
                _ => return None,
            };
            match (a, b) {
                (Value::Float(x), Value::Float(y)) => Value::Float(f(x, y)),
                (a, b) => {
                    let (x, y) = (a.triple()?, b.triple()?);
                    Value::Triple([f(x[0], y[0]), f(x[1], y[1]), f(x[2], y[2])])
                }
            }
        }
        ExprKind::Call { name, args } => call(&name.name, args, env)?,
        _ => return None,
    })
}

fn call(name: &str, args: &[Expr], env: Env) -> Option<Value> {
    let vals: Vec<Value> = args
        .iter()
        .map(|a| value_in(a, env))
        .collect::<Option<_>>()?;
    let f = |i: usize| vals.get(i).and_then(Value::float);
    let f1 = |g: fn(f64) -> f64| Some(Value::Float(g(f(0)?)));
    match (name, vals.len()) {
        ("radians", 1) => f1(f64::to_radians),
        ("degrees", 1) => f1(f64::to_degrees),
        ("sin", 1) => f1(f64::sin),
        ("cos", 1) => f1(f64::cos),
        ("tan", 1) => f1(f64::tan),
        ("sqrt", 1) => f1(f64::sqrt),
        ("exp", 1) => f1(f64::exp),
        ("log", 1) => f1(f64::ln),
        ("abs", 1) => f1(f64::abs),
        ("floor", 1) => f1(f64::floor),
        ("ceil", 1) => f1(f64::ceil),
        ("pow", 2) => Some(Value::Float(f(0)?.powf(f(1)?))),
        ("min", 2) => Some(Value::Float(f(0)?.min(f(1)?))),
        ("max", 2) => Some(Value::Float(f(0)?.max(f(1)?))),
        ("concat", _) => {
            let mut s = String::new();
            for v in &vals {
                s.push_str(v.str()?);
            }
            Some(Value::Str(s))
        }
        ("format", n) if n >= 1 => Some(Value::Str(format(vals[0].str()?, &vals[1..])?)),
        ("match", 2) => Some(Value::Float(
            if regex_match(vals[0].str()?, vals[1].str()?) {
                1.0
            } else {
                0.0
            },
        )),
        _ => None,
    }
}

/// printf-style formatting of constants: `%f %g %d %s %c %p %m %%`, with
/// optional precision (`%.3f`).
pub fn format(fmt: &str, args: &[Value]) -> Option<String> {
    let mut out = String::new();
    let mut args = args.iter();
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut prec = String::new();
        while let Some(&d) = chars.peek() {
            if d.is_ascii_digit() || d == '.' || d == '-' {
                prec.push(d);
                chars.next();
            } else {
                break;
            }
        }
        let p: Option<usize> = prec.split_once('.').and_then(|(_, p)| p.parse().ok());
        let num = |x: f64, conv: char| match (conv, p) {
            ('f', Some(p)) => format!("{x:.p$}"),
            ('f', None) => format!("{x:.6}"),
            ('d', _) => format!("{}", x.trunc() as i64),
            (_, _) => format!("{x}"),
        };
        match chars.next()? {
            '%' => out.push('%'),
            conv @ ('f' | 'g' | 'd' | 'e') => out.push_str(&num(args.next()?.float()?, conv)),
            's' => match args.next()? {
                Value::Str(s) => out.push_str(s),
                Value::Float(x) => out.push_str(&num(*x, 'g')),
                Value::Triple(t) => out.push_str(&format!("{} {} {}", t[0], t[1], t[2])),
                _ => return None,
            },
            'c' | 'p' | 'n' | 'v' => {
                let t = args.next()?.triple()?;
                out.push_str(&format!(
                    "{} {} {}",
                    num(t[0], 'f'),
                    num(t[1], 'f'),
                    num(t[2], 'f')
                ));
            }
            'm' => match args.next()? {
                Value::Matrix(m) => {
                    let s: Vec<String> = m.iter().map(|x| num(*x, 'f')).collect();
                    out.push_str(&s.join(" "));
                }
                _ => return None,
            },
            _ => return None,
        }
    }
    Some(out)
}

/// `match(pattern, subject)`: a regular expression subset (`^ $ . * +
/// ?` and literals) searched anywhere in the subject.
pub fn regex_match(pattern: &str, subject: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let s: Vec<char> = subject.chars().collect();
    if p.first() == Some(&'^') {
        return match_here(&p[1..], &s);
    }
    (0..=s.len()).any(|i| match_here(&p, &s[i..]))
}

fn match_here(p: &[char], s: &[char]) -> bool {
    match p {
        [] => true,
        ['$'] => s.is_empty(),
        [c, '*', rest @ ..] => {
            let mut i = 0;
            loop {
                if match_here(rest, &s[i..]) {
                    return true;
                }
                if i < s.len() && (*c == '.' || s[i] == *c) {
                    i += 1;
                } else {
                    return false;
                }
            }
        }
        [c, '+', rest @ ..] => {
            !s.is_empty()
                && (*c == '.' || s[0] == *c)
                && match_here(&[&[*c, '*'], rest].concat(), &s[1..])
        }
        [c, '?', rest @ ..] => {
            (!s.is_empty() && (*c == '.' || s[0] == *c) && match_here(rest, &s[1..]))
                || match_here(rest, s)
        }
        [c, rest @ ..] => !s.is_empty() && (*c == '.' || s[0] == *c) && match_here(rest, &s[1..]),
    }
}

/// Colour space names and their runtime codes (see math.wgsl).
pub fn color_space_code(name: &str) -> Option<u32> {
    Some(match name {
        "rgb" => 0,
        "hsv" => 1,
        "hsl" => 2,
        "xyz" | "XYZ" => 3,
        "xyY" => 4,
        "YIQ" => 5,
        _ => return None,
    })
}

fn color_to_rgb(space: &str, c: [f64; 3]) -> Option<[f64; 3]> {
    let hsv = |c: [f64; 3]| {
        let k = [1.0, 2.0 / 3.0, 1.0 / 3.0].map(|o| {
            let x = ((c[0] + o).fract() * 6.0 - 3.0).abs();
            (x - 1.0).clamp(0.0, 1.0)
        });
        k.map(|k| c[2] * (1.0 + (k - 1.0) * c[1]))
    };
    Some(match space {
        "rgb" => c,
        "hsv" => hsv(c),
        "hsl" => {
            let (l, s) = (c[2], c[1]);
            let v = if l <= 0.5 {
                l * (1.0 + s)
            } else {
                l + s - l * s
            };
            if v <= 0.0 {
                [0.0; 3]
            } else {
                hsv([c[0], (v - (2.0 * l - v)) / v, v])
            }
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats() {
        let a = [Value::Float(1.5), Value::Str("x".into())];
        assert_eq!(
            format(
                "%f %s %.2f%%",
                &[a[0].clone(), a[1].clone(), Value::Float(2.0)]
            )
            .as_deref(),
            Some("1.500000 x 2.00%")
        );
        assert_eq!(format("%d", &[Value::Float(3.7)]).as_deref(), Some("3"));
        assert_eq!(format("%f", &[]), None);
    }

    #[test]
    fn regexes() {
        assert!(regex_match("wood", "darkwood"));
        assert!(regex_match("^dark", "darkwood"));
        assert!(!regex_match("^wood", "darkwood"));
        assert!(regex_match("w.*d$", "darkwood"));
        assert!(regex_match("^a+b?c$", "aaac"));
        assert!(!regex_match("^a+$", ""));
    }

    #[test]
    fn hsv() {
        let r = color_to_rgb("hsv", [0.0, 1.0, 1.0]).unwrap();
        assert!(
            (r[0] - 1.0).abs() < 1e-9 && r[1].abs() < 1e-9 && r[2].abs() < 1e-9,
            "{r:?}"
        );
        let g = color_to_rgb("hsv", [1.0 / 3.0, 1.0, 0.5]).unwrap();
        assert!(g[0].abs() < 1e-9 && (g[1] - 0.5).abs() < 1e-9, "{g:?}");
    }
}
