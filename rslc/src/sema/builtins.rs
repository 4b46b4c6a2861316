//! The built-in function table (RISpec 3.2, chapter 15), written in a
//! compact notation parsed once at start-up.
//!
//! Each line is `RET name(ARGS)`. Type letters: `f` float, `c` color,
//! `p` point, `v` vector, `n` normal, `m` matrix, `s` string, `x` void.
//! Several return letters (`fcpv noise(p)`) declare one overload per return
//! type, in the order the language prefers when the context says nothing
//! (float first). `T` stands for each of float, color, point, vector and
//! normal in turn, in both the return type and the arguments. A final `*`
//! accepts any further arguments (name/value lists, printf arguments). An
//! argument letter after `&` is an output: the call writes it, so it takes
//! a variable of that type and no promotion (`fresnel`'s Kr, Kt, R, T).

use super::types::{Base, Type};
use std::collections::HashMap;
use std::sync::OnceLock;

const TABLE: &str = "
f sin(f)
f cos(f)
f tan(f)
f asin(f)
f acos(f)
f atan(f)
f atan(f,f)
f radians(f)
f degrees(f)
f sqrt(f)
f inversesqrt(f)
f exp(f)
f log(f)
f log(f,f)
f pow(f,f)
f mod(f,f)
f abs(f)
f sign(f)
f floor(f)
f ceil(f)
f round(f)
T min(T,T)
T max(T,T)
T clamp(T,T,T)
T mix(T,T,f)
f step(f,f)
f smoothstep(f,f,f)
f filterstep(f,f,*)
f xcomp(p)
f ycomp(p)
f zcomp(p)
x setxcomp(&p,f)
x setycomp(&p,f)
x setzcomp(&p,f)
f length(v)
v normalize(v)
n normalize(n)
f distance(p,p)
f ptlined(p,p,p)
v faceforward(v,v)
n faceforward(n,v)
v faceforward(v,v,v)
n faceforward(n,v,v)
v reflect(v,v)
v refract(v,v,f)
x fresnel(v,v,f,&f,&f)
x fresnel(v,v,f,&f,&f,&v,&v)
p transform(s,p)
p transform(s,s,p)
p transform(m,p)
p transform(s,m,p)
v vtransform(s,v)
v vtransform(s,s,v)
v vtransform(m,v)
v vtransform(s,m,v)
n ntransform(s,n)
n ntransform(s,s,n)
n ntransform(m,n)
n ntransform(s,m,n)
f depth(p)
f raylevel()
f isshadowray()
n calculatenormal(p)
f area(p)
p rotate(p,f,p,p)
f comp(c,f)
x setcomp(&c,f,f)
c ctransform(s,c)
c ctransform(s,s,c)
f comp(m,f,f)
x setcomp(&m,f,f,f)
f determinant(m)
m translate(m,v)
m rotate(m,f,v)
m scale(m,p)
f Du(f)
c Du(c)
v Du(p)
f Dv(f)
c Dv(c)
v Dv(p)
f Deriv(f,f)
c Deriv(c,f)
v Deriv(p,f)
fcpv noise(f)
fcpv noise(f,f)
fcpv noise(p)
fcpv noise(p,f)
fcpv pnoise(f,f)
fcpv pnoise(f,f,f,f)
fcpv pnoise(p,p)
fcpv pnoise(p,f,p,f)
fcpv cellnoise(f)
fcpv cellnoise(f,f)
fcpv cellnoise(p)
fcpv cellnoise(p,f)
fcpv random()
fcpv spline(f,*)
fcpv spline(s,f,*)
c ambient()
c diffuse(n)
c specular(n,v,f)
c specularbrdf(v,n,v,f)
c phong(n,v,f)
c trace(p,v)
f occlusion(p,n,*)
f occlusion(s,p,n,*)
c indirectdiffuse(p,n,*)
c transmission(p,p,*)
f bake3d(s,s,p,n,*)
x bake(s,f,f,*)
f texture3d(s,p,n,*)
f lightsource(s,*)
f surface(s,*)
f displacement(s,*)
f atmosphere(s,*)
f incident(s,*)
f opposite(s,*)
f attribute(s,*)
f option(s,*)
f rendererinfo(s,*)
f textureinfo(s,s,*)
s concat(s,*)
x printf(s,*)
s format(s,*)
f match(s,s)
f filterwidth(f)
";

/// Functions whose result varies over the grid whatever their arguments.
const ALWAYS_VARYING: &[&str] = &[
    "ambient",
    "diffuse",
    "specular",
    "specularbrdf",
    "phong",
    "trace",
    "occlusion",
    "indirectdiffuse",
    "transmission",
    "random",
    "calculatenormal",
    "area",
    "Du",
    "Dv",
    "Deriv",
    "filterstep",
    "filterwidth",
    "depth",
];

#[derive(Clone, Debug, PartialEq)]
pub struct Builtin {
    pub ret: Type,
    pub params: Vec<Type>,
    /// Which parameters are outputs (`&` in the table).
    pub outputs: Vec<bool>,
    /// Accepts extra arguments of any type after `params`.
    pub variadic: bool,
    pub always_varying: bool,
}

fn letter(c: char, t: Base) -> Option<Base> {
    Some(match c {
        'f' => Base::Float,
        'c' => Base::Color,
        'p' => Base::Point,
        'v' => Base::Vector,
        'n' => Base::Normal,
        'm' => Base::Matrix,
        's' => Base::String,
        'x' => Base::Void,
        'T' => t,
        _ => return None,
    })
}

fn parse_table() -> HashMap<&'static str, Vec<Builtin>> {
    let mut map: HashMap<&'static str, Vec<Builtin>> = HashMap::new();
    for line in TABLE.lines().map(str::trim).filter(|l| !l.is_empty()) {
        // The table is a constant checked by the tests below; a malformed
        // line is skipped rather than taking the compiler down.
        let Some((rets, rest)) = line.split_once(' ') else {
            continue;
        };
        let Some((name, args)) = rest.split_once('(') else {
            continue;
        };
        let args = args.trim_end_matches(')');
        let variadic = args.ends_with('*');
        let generic = line.contains('T');
        let subst: &[Base] = if generic {
            &[
                Base::Float,
                Base::Color,
                Base::Point,
                Base::Vector,
                Base::Normal,
            ]
        } else {
            &[Base::Error]
        };
        for &t in subst {
            for r in rets.chars() {
                let Some(ret) = letter(r, t) else { continue };
                let listed: Vec<&str> = args
                    .split(',')
                    .map(str::trim)
                    .filter(|a| !a.is_empty() && *a != "*")
                    .collect();
                let outputs: Vec<bool> = listed.iter().map(|a| a.starts_with('&')).collect();
                let params: Option<Vec<Type>> = listed
                    .iter()
                    .map(|a| {
                        a.trim_start_matches('&')
                            .chars()
                            .next()
                            .and_then(|c| letter(c, t))
                            .map(Type::scalar)
                    })
                    .collect();
                let Some(params) = params else { continue };
                map.entry(name).or_default().push(Builtin {
                    ret: Type::scalar(ret),
                    params,
                    outputs,
                    variadic,
                    always_varying: ALWAYS_VARYING.contains(&name),
                });
            }
        }
    }
    map
}

fn table_map() -> &'static HashMap<&'static str, Vec<Builtin>> {
    static TABLE_MAP: OnceLock<HashMap<&'static str, Vec<Builtin>>> = OnceLock::new();
    TABLE_MAP.get_or_init(parse_table)
}

/// Overloads of a built-in function, in preference order.
pub fn lookup(name: &str) -> &'static [Builtin] {
    table_map().get(name).map_or(&[], Vec::as_slice)
}

/// Every built-in function's name, sorted (for exhaustive tests).
#[cfg(test)]
pub fn names() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = table_map().keys().copied().collect();
    v.sort_unstable();
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_parses() {
        let lines = TABLE.lines().filter(|l| !l.trim().is_empty()).count();
        let map = parse_table();
        let generic = TABLE.lines().filter(|l| l.contains('T')).count();
        let multi: usize = TABLE
            .lines()
            .filter_map(|l| l.trim().split_once(' '))
            .map(|(r, _)| if r.contains('T') { 0 } else { r.len() - 1 })
            .sum();
        let total: usize = map.values().map(Vec::len).sum();
        assert_eq!(total, lines + generic * 4 + multi);
    }

    #[test]
    fn return_type_polymorphism_order() {
        let n = lookup("noise");
        assert_eq!(n[0].ret.base, Base::Float);
        assert!(n
            .iter()
            .any(|b| b.ret.base == Base::Color && b.params == vec![Type::scalar(Base::Point)]));
        assert!(lookup("ambient")[0].always_varying);
        assert!(lookup("printf")[0].variadic);
        assert!(lookup("no_such_function").is_empty());
        assert_eq!(lookup("mix").len(), 5);
    }
}
