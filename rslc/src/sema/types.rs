//! The RSL type system: base types, arrays, storage class, and the
//! implicit conversions the language allows.

pub use crate::ast::{Base, Var};
use std::fmt;

/// A full type: base plus array-ness (`Some(0)` is an unsized array
/// parameter, `Some(n)` a fixed array).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Type {
    pub base: Base,
    pub array: Option<u32>,
}

impl Type {
    pub const fn scalar(base: Base) -> Type {
        Type { base, array: None }
    }

    pub const ERROR: Type = Type::scalar(Base::Error);

    pub fn is_error(self) -> bool {
        self.base == Base::Error
    }

    pub fn element(self) -> Type {
        Type {
            base: self.base,
            array: None,
        }
    }
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.array {
            None => f.write_str(self.base.name()),
            Some(0) => write!(f, "{}[]", self.base.name()),
            Some(n) => write!(f, "{}[{n}]", self.base.name()),
        }
    }
}

/// The cost of converting a value of type `from` to `to`, or `None` when
/// RSL forbids it. 0 is an exact match; promotions cost 1 so overload
/// resolution prefers exact matches.
pub fn conversion_cost(from: Type, to: Type) -> Option<u32> {
    if from.is_error() || to.is_error() {
        return Some(0);
    }
    if from.array != to.array {
        // An unsized array parameter takes any array of the element type.
        return match (from.array, to.array) {
            (Some(_), Some(0)) if from.base == to.base => Some(1),
            _ => None,
        };
    }
    let (f, t) = (from.base, to.base);
    if f == t {
        return Some(0);
    }
    match (f, t) {
        // A float promotes to every triple (all components) and to a
        // matrix (times the identity).
        (Base::Float, t) if t.is_triple() || t == Base::Matrix => Some(1),
        (f, t) if f.is_spatial() && t.is_spatial() => Some(1),
        // A relation is a float, 1 or 0, where a float is wanted (as aqsl
        // and prman take it: `sopacity * (sbias != -1)`; COMPAT.md).
        (Base::Bool, Base::Float) => Some(1),
        _ => None,
    }
}

pub fn convertible(from: Type, to: Type) -> bool {
    conversion_cost(from, to).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    const F: Type = Type::scalar(Base::Float);
    const C: Type = Type::scalar(Base::Color);
    const P: Type = Type::scalar(Base::Point);
    const N: Type = Type::scalar(Base::Normal);
    const S: Type = Type::scalar(Base::String);

    #[test]
    fn conversions() {
        assert_eq!(conversion_cost(F, F), Some(0));
        assert_eq!(conversion_cost(F, C), Some(1));
        assert_eq!(conversion_cost(P, N), Some(1));
        assert_eq!(conversion_cost(C, P), None);
        assert_eq!(conversion_cost(C, F), None);
        assert_eq!(conversion_cost(S, F), None);
        // a relation is a float (COMPAT.md), not a colour
        let r = Type::scalar(Base::Bool);
        assert_eq!(conversion_cost(r, F), Some(1));
        assert_eq!(conversion_cost(r, C), None);
        let arr3 = Type {
            base: Base::Float,
            array: Some(3),
        };
        let unsized_arr = Type {
            base: Base::Float,
            array: Some(0),
        };
        assert_eq!(conversion_cost(arr3, unsized_arr), Some(1));
        assert_eq!(conversion_cost(arr3, F), None);
        assert_eq!(conversion_cost(Type::ERROR, S), Some(0));
    }

    #[test]
    fn storage_join() {
        assert_eq!(Var::Uniform.join(Var::Varying), Var::Varying);
        assert_eq!(Var::Uniform.join(Var::Uniform), Var::Uniform);
    }
}
