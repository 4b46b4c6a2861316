//! Typed parameter lists: declarations (`Declare`, inline `"uniform color Cs"`
//! and the RISpec's predeclared names) and the values that go with them.

use crate::diag::Location;
use std::collections::HashMap;
use std::fmt;

/// Storage class: how many values a primitive variable has (RISpec §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    Constant,
    Uniform,
    Varying,
    Vertex,
    FaceVarying,
    FaceVertex,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Float,
    Integer,
    String,
    Color,
    Point,
    Vector,
    Normal,
    HPoint,
    Matrix,
}

impl Type {
    /// The type's name as RIB declarations write it.
    pub fn name(self) -> &'static str {
        match self {
            Type::Float => "float",
            Type::Integer => "integer",
            Type::String => "string",
            Type::Color => "color",
            Type::Point => "point",
            Type::Vector => "vector",
            Type::Normal => "normal",
            Type::HPoint => "hpoint",
            Type::Matrix => "matrix",
        }
    }

    /// Numbers per element (strings count one per string).
    pub fn components(self) -> usize {
        match self {
            Type::Float | Type::Integer | Type::String => 1,
            Type::Color | Type::Point | Type::Vector | Type::Normal => 3,
            Type::HPoint => 4,
            Type::Matrix => 16,
        }
    }

    pub fn is_numeric(self) -> bool {
        self != Type::String
    }
}

/// A parameter's declaration: `[class] type ['[' n ']']`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decl {
    pub class: Class,
    pub ty: Type,
    /// The array size, 1 when not an array.
    pub array: usize,
}

impl Decl {
    pub const fn new(class: Class, ty: Type) -> Decl {
        Decl {
            class,
            ty,
            array: 1,
        }
    }

    /// Values (numbers or strings) per element: components times array size.
    pub fn stride(&self) -> usize {
        self.ty.components() * self.array
    }

    /// Parses `"uniform float"`, `"color"`, `"varying float[2]"`,
    /// `"constant float [4]"`. The class defaults to uniform (RISpec).
    pub fn parse(text: &str) -> Result<Decl, String> {
        let spaced = text.replace('[', " [ ").replace(']', " ] ");
        let words: Vec<&str> = spaced.split_whitespace().collect();
        let (decl, used) = parse_words(&words)?;
        if used != words.len() {
            return Err(format!(
                "unexpected `{}` in declaration {text:?}",
                words[used]
            ));
        }
        Ok(decl)
    }
}

/// Reads a declaration from the front of `words`; returns how many it used.
fn parse_words(words: &[&str]) -> Result<(Decl, usize), String> {
    let mut i = 0;
    let class = match words.first().copied() {
        Some("constant") => Some(Class::Constant),
        Some("uniform") => Some(Class::Uniform),
        Some("varying") => Some(Class::Varying),
        Some("vertex") => Some(Class::Vertex),
        Some("facevarying") => Some(Class::FaceVarying),
        Some("facevertex") => Some(Class::FaceVertex),
        _ => None,
    };
    if class.is_some() {
        i += 1;
    }
    let ty = match words.get(i).copied() {
        Some("float") => Type::Float,
        Some("integer" | "int") => Type::Integer,
        Some("string") => Type::String,
        Some("color") => Type::Color,
        Some("point") => Type::Point,
        Some("vector") => Type::Vector,
        Some("normal") => Type::Normal,
        Some("hpoint") => Type::HPoint,
        Some("matrix") => Type::Matrix,
        Some(other) => return Err(format!("unknown type `{other}` in declaration")),
        None => return Err("declaration has no type".to_string()),
    };
    i += 1;
    let mut array = 1;
    if words.get(i) == Some(&"[") {
        let n = words
            .get(i + 1)
            .and_then(|w| w.parse::<usize>().ok())
            .filter(|n| (1..=1 << 20).contains(n));
        match (n, words.get(i + 2)) {
            (Some(n), Some(&"]")) => array = n,
            _ => return Err("bad array size in declaration (expected `[n]`, n >= 1)".into()),
        }
        i += 3;
    }
    let decl = Decl {
        class: class.unwrap_or(Class::Uniform),
        ty,
        array,
    };
    Ok((decl, i))
}

impl fmt::Display for Decl {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let class = match self.class {
            Class::Constant => "constant",
            Class::Uniform => "uniform",
            Class::Varying => "varying",
            Class::Vertex => "vertex",
            Class::FaceVarying => "facevarying",
            Class::FaceVertex => "facevertex",
        };
        let ty = self.ty.name();
        write!(f, "{class} {ty}")?;
        if self.array != 1 {
            write!(f, "[{}]", self.array)?;
        }
        Ok(())
    }
}

/// Splits an inline declaration `"uniform color specularcolor"` into the
/// declaration and the name; `Ok(None)` for a plain name.
pub fn parse_inline(text: &str) -> Result<Option<(Decl, &str)>, String> {
    let trimmed = text.trim();
    let Some(split) = trimmed.rfind(char::is_whitespace) else {
        return Ok(None);
    };
    let name = &trimmed[split + 1..];
    let decl = Decl::parse(&trimmed[..split])?;
    Ok(Some((decl, name)))
}

/// The RISpec 3.2 predeclared parameters (Appendix "standard variables" and
/// the standard shaders' and requests' parameters).
fn predeclared(name: &str) -> Option<Decl> {
    use Class::*;
    use Type::*;
    let d = |class, ty| Some(Decl::new(class, ty));
    match name {
        "P" => d(Vertex, Point),
        "Pz" => d(Vertex, Float),
        "Pw" => d(Vertex, HPoint),
        "N" => d(Varying, Normal),
        "Np" => d(Uniform, Normal),
        "Cs" | "Os" => d(Varying, Color),
        "s" | "t" => d(Varying, Float),
        "st" => Some(Decl {
            class: Varying,
            ty: Float,
            array: 2,
        }),
        "width" => d(Varying, Float),
        "constantwidth" => d(Constant, Float),
        "Ka" | "Kd" | "Ks" | "Kr" | "roughness" | "intensity" | "coneangle" | "conedeltaangle"
        | "beamdistribution" | "mindistance" | "maxdistance" | "distance" | "amplitude" | "fov" => {
            d(Uniform, Float)
        }
        "specularcolor" | "lightcolor" | "background" => d(Uniform, Color),
        "from" | "to" => d(Uniform, Point),
        "texturename" | "shadowname" => d(Uniform, String),
        "origin" => Some(Decl {
            class: Uniform,
            ty: Integer,
            array: 2,
        }),
        _ => None,
    }
}

/// Names declared with `Declare`, which override the predeclared ones.
#[derive(Clone, Debug, Default)]
pub struct Declarations {
    user: HashMap<String, Decl>,
}

impl Declarations {
    pub fn declare(&mut self, name: &str, decl: Decl) {
        self.user.insert(name.to_string(), decl);
    }

    pub fn lookup(&self, name: &str) -> Option<Decl> {
        self.user.get(name).copied().or_else(|| predeclared(name))
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    Floats(Vec<f64>),
    Integers(Vec<i32>),
    Strings(Vec<String>),
}

impl Values {
    pub fn len(&self) -> usize {
        match self {
            Values::Floats(v) => v.len(),
            Values::Integers(v) => v.len(),
            Values::Strings(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// How the parameter got its type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeclSource {
    /// Predeclared by the RISpec or declared with `Declare`.
    Declared,
    /// Written inline in the parameter name.
    Inline,
    /// Not declared anywhere: float or string, from the values. Shaders we
    /// do not know (yet) take such parameters; the target decides.
    Inferred,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The bare name (without an inline declaration).
    pub name: String,
    pub decl: Decl,
    pub source: DeclSource,
    pub values: Values,
    /// Where the parameter's name string starts.
    pub loc: Location,
}

impl Param {
    /// The values as floats (integers widen); `None` for strings.
    pub fn floats(&self) -> Option<Vec<f64>> {
        match &self.values {
            Values::Floats(v) => Some(v.clone()),
            Values::Integers(v) => Some(v.iter().map(|&i| f64::from(i)).collect()),
            Values::Strings(_) => None,
        }
    }

    /// Number of elements (values divided by the declaration's stride).
    pub fn elements(&self) -> usize {
        self.values.len() / self.decl.stride()
    }
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct ParamList {
    pub params: Vec<Param>,
}

impl ParamList {
    /// The parameter called `name`; the last one wins if it is repeated.
    pub fn get(&self, name: &str) -> Option<&Param> {
        self.params.iter().rev().find(|p| p.name == name)
    }

    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }
}

impl fmt::Display for ParamList {
    /// `"name" (decl) [values]` pairs, as the request traces print them.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.params.iter().enumerate() {
            if i > 0 {
                f.write_str(" ")?;
            }
            write!(f, "{:?} ({}", p.name, p.decl)?;
            if p.source == DeclSource::Inferred {
                f.write_str(", inferred")?;
            }
            f.write_str(") [")?;
            match &p.values {
                Values::Floats(v) => write_list(f, v.iter().map(|x| format!("{x}")))?,
                Values::Integers(v) => write_list(f, v.iter().map(|x| x.to_string()))?,
                Values::Strings(v) => write_list(f, v.iter().map(|x| format!("{x:?}")))?,
            }
            f.write_str("]")?;
        }
        Ok(())
    }
}

fn write_list(f: &mut fmt::Formatter<'_>, items: impl Iterator<Item = String>) -> fmt::Result {
    for (i, s) in items.enumerate() {
        if i > 0 {
            f.write_str(" ")?;
        }
        f.write_str(&s)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations() {
        assert_eq!(
            Decl::parse("uniform float").unwrap(),
            Decl::new(Class::Uniform, Type::Float)
        );
        assert_eq!(
            Decl::parse("color").unwrap(),
            Decl::new(Class::Uniform, Type::Color)
        );
        let d = Decl::parse("varying float[2]").unwrap();
        assert_eq!(
            (d.class, d.ty, d.array, d.stride()),
            (Class::Varying, Type::Float, 2, 2)
        );
        assert_eq!(Decl::parse("constant point [ 4 ]").unwrap().stride(), 12);
        assert!(Decl::parse("uniform").is_err());
        assert!(Decl::parse("uniform flaot").is_err());
        assert!(Decl::parse("float[0]").is_err());
        assert!(Decl::parse("float x").is_err());
    }

    #[test]
    fn inline_declarations() {
        let (d, name) = parse_inline("uniform color specularcolor")
            .unwrap()
            .unwrap();
        assert_eq!(
            (d, name),
            (Decl::new(Class::Uniform, Type::Color), "specularcolor")
        );
        let (d, name) = parse_inline("float Kd").unwrap().unwrap();
        assert_eq!((d.ty, name), (Type::Float, "Kd"));
        assert_eq!(parse_inline("Kd").unwrap(), None);
        assert!(parse_inline("bogus Kd").is_err());
    }

    #[test]
    fn declare_overrides_predeclared() {
        let mut decls = Declarations::default();
        assert_eq!(decls.lookup("from").unwrap().ty, Type::Point);
        assert_eq!(decls.lookup("txtscale"), None);
        decls.declare("from", Decl::new(Class::Uniform, Type::String));
        assert_eq!(decls.lookup("from").unwrap().ty, Type::String);
    }
}
