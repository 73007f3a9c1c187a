//! The variable table the master keeps of an FMU, whichever its FMI version: FMI 3.0 Float64,
//! Int32 and Boolean scalars as FMI 2.0's Real, Integer and Boolean, other types as
//! [`Kind::Other`].

use fmi::schema::fmi2::Causality;
use fmi::schema::fmi3::{
    AbstractVariableTrait, Causality as Causality3, InitializableVariableTrait, Variable,
};

/// Scalar type of a variable as the master needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Other,
}

impl Kind {
    /// The type's name in messages (FMI 2.0's; FMI 3.0 Float64 and Int32 are Real and Integer).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::Other => "of another type (not Real, Integer or Boolean)",
        }
    }
}

/// Boolean values as the master keeps them (C booleans, 0 or 1, FMI 2.0's fmi2Boolean), with the
/// buffer FMI 3.0's `bool` arrays need, so that reading and setting them allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct Booleans {
    pub values: Vec<i32>,
    pub(super) flags: Vec<bool>,
}

impl Booleans {
    pub fn new(n: usize) -> Booleans {
        Booleans {
            values: vec![0; n],
            flags: vec![false; n],
        }
    }
}

/// What the master knows of one model variable.
#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub causality: Causality,
    pub kind: Kind,
    pub start: Option<f64>,
}

/// The FMI 2.0 causality the master's tables use for an FMI 3.0 one: a structural parameter is a
/// parameter to the master (it sets none in Configuration Mode), a dependent variable a local.
pub(super) fn causality_of(c: Causality3) -> Causality {
    match c {
        Causality3::Parameter | Causality3::StructuralParameter => Causality::Parameter,
        Causality3::CalculatedParameter => Causality::CalculatedParameter,
        Causality3::Input => Causality::Input,
        Causality3::Output => Causality::Output,
        Causality3::Independent => Causality::Independent,
        Causality3::Local | Causality3::Dependent => Causality::Local,
    }
}

/// The master's table of an FMI 3.0 variable: Float64, Int32 and Boolean scalars as Real,
/// Integer and Boolean; every other type (and an array's start beyond its first value) as
/// [`Kind::Other`], which the master neither sets nor records.
pub(super) fn var_info3(v: &Variable) -> Option<VarInfo> {
    fn info(v: &dyn AbstractVariableTrait, kind: Kind, start: Option<f64>) -> VarInfo {
        VarInfo {
            name: v.name().to_string(),
            vr: v.value_reference(),
            causality: causality_of(v.causality()),
            kind,
            start,
        }
    }
    let first = |s: Option<&[f64]>| s.and_then(|s| s.first().copied());
    Some(match v {
        Variable::Float64(f) => info(f, Kind::Real, first(f.start())),
        Variable::Int32(i) => info(
            i,
            Kind::Integer,
            i.start().and_then(|s| s.first()).map(|&x| f64::from(x)),
        ),
        Variable::Boolean(b) => info(
            b,
            Kind::Boolean,
            b.start()
                .and_then(|s| s.first())
                .map(|&x| if x { 1.0 } else { 0.0 }),
        ),
        Variable::Float32(x) => info(x, Kind::Other, None),
        Variable::Int8(x) => info(x, Kind::Other, None),
        Variable::UInt8(x) => info(x, Kind::Other, None),
        Variable::Int16(x) => info(x, Kind::Other, None),
        Variable::UInt16(x) => info(x, Kind::Other, None),
        Variable::UInt32(x) => info(x, Kind::Other, None),
        Variable::Int64(x) => info(x, Kind::Other, None),
        Variable::UInt64(x) => info(x, Kind::Other, None),
        Variable::String(x) => info(x, Kind::Other, None),
        Variable::Binary(x) => info(x, Kind::Other, None),
        Variable::Clock(x) => info(x, Kind::Other, None),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi3_causalities_map_onto_the_masters() {
        assert_eq!(
            causality_of(Causality3::StructuralParameter),
            Causality::Parameter
        );
        assert_eq!(causality_of(Causality3::Input), Causality::Input);
        assert_eq!(causality_of(Causality3::Output), Causality::Output);
        assert_eq!(causality_of(Causality3::Dependent), Causality::Local);
        assert_eq!(
            causality_of(Causality3::Independent),
            Causality::Independent
        );
    }
}
