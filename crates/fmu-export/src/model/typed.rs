//! Typed access to a model's [`Values`]: Integer and Boolean handles, groups of Real variables
//! read and written as arrays, and structs read from the named values of a group.
//!
//! The layer stores every value as an `f64` (Integer and Boolean as exact small integers, which
//! fmi2Set*, restored states and start-value files are checked to be, access.rs). The handles hide
//! that: `MODE.get(v)` is an `i32`, `FLAG.get(v)` a `bool`, `PSI.get(v)` a `[f64; 3]`. The
//! `declare_variables!` macro makes them and checks at compile time that a handle's variables are
//! of its type (`Int::declared` and the others panic in const evaluation otherwise).

use crate::{ModelResult, Values, Var, VarType};
use serde::de::value::{Error as ValueError, MapDeserializer};
use serde::de::DeserializeOwned;

/// An Integer variable.
///
/// ```
/// use fmu_export::{Int, Var};
/// const VARS: &[Var] = &[Var::int_parameter("n", 3, "")];
/// const N: Int = Int::declared(VARS, 0);
/// assert_eq!(N.get(&[3.0]), 3);
/// ```
///
/// A handle of the wrong type does not compile:
///
/// ```compile_fail
/// use fmu_export::{Int, Var};
/// const VARS: &[Var] = &[Var::parameter("x", 1.0, "m", "")];
/// const X: Int = Int::declared(VARS, 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Int(usize);

/// A Boolean variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bool(usize);

/// `N` Real variables declared one after the other (value references `first..first + N`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group<const N: usize> {
    first: usize,
}

const fn type_is(vars: &[Var], vr: usize, ty: VarType) -> bool {
    // `==` on enums is not const; a match is.
    matches!(
        (vars[vr].ty, ty),
        (VarType::Real, VarType::Real)
            | (VarType::Integer, VarType::Integer)
            | (VarType::Boolean, VarType::Boolean)
    )
}

impl Int {
    /// The handle of `vars[vr]`; refuses (at compile time in a `const`) a variable of another type.
    pub const fn declared(vars: &[Var], vr: usize) -> Int {
        assert!(
            type_is(vars, vr, VarType::Integer),
            "an Int handle needs an Integer variable"
        );
        Int(vr)
    }
    pub const fn vr(self) -> usize {
        self.0
    }
    pub fn get(self, v: &Values) -> i32 {
        v[self.0] as i32
    }
    pub fn set(self, v: &mut Values, x: i32) {
        v[self.0] = f64::from(x);
    }
}

impl Bool {
    /// The handle of `vars[vr]`; refuses (at compile time in a `const`) a variable of another type.
    pub const fn declared(vars: &[Var], vr: usize) -> Bool {
        assert!(
            type_is(vars, vr, VarType::Boolean),
            "a Bool handle needs a Boolean variable"
        );
        Bool(vr)
    }
    pub const fn vr(self) -> usize {
        self.0
    }
    pub fn get(self, v: &Values) -> bool {
        v[self.0] != 0.0
    }
    pub fn set(self, v: &mut Values, x: bool) {
        v[self.0] = if x { 1.0 } else { 0.0 };
    }
}

impl<const N: usize> Group<N> {
    /// The group `vars[first..first + N]`; refuses (at compile time in a `const`) a group that
    /// runs past the declaration or holds a variable that is not Real.
    pub const fn declared(vars: &[Var], first: usize) -> Group<N> {
        assert!(
            N > 0 && first + N <= vars.len(),
            "a group lies inside the declaration"
        );
        let mut i = 0;
        while i < N {
            assert!(
                type_is(vars, first + i, VarType::Real),
                "a group holds Real variables"
            );
            i += 1;
        }
        Group { first }
    }

    /// Value reference of the `i`-th member.
    pub const fn vr(self, i: usize) -> usize {
        assert!(i < N);
        self.first + i
    }

    /// Which member `vr` is, if it is one.
    pub fn position(self, vr: usize) -> Option<usize> {
        (self.first..self.first + N)
            .contains(&vr)
            .then(|| vr - self.first)
    }

    #[inline]
    pub fn get(self, v: &Values) -> [f64; N] {
        // One bounds check for the block instead of one per member.
        let block: &[f64; N] = v[self.first..self.first + N]
            .try_into()
            .expect("a range of N values converts to [f64; N]");
        *block
    }

    #[inline]
    pub fn set(self, v: &mut Values, x: [f64; N]) {
        v[self.first..self.first + N].copy_from_slice(&x);
    }

    /// A struct whose serde field names are the members' variable names in `vars`, read from
    /// the values (fields it has and the group lacks keep their serde default). The group and
    /// the struct need no list of field names kept by hand: a name the struct does not know is
    /// an error that names it.
    pub fn read<T: DeserializeOwned>(self, vars: &'static [Var], v: &Values) -> ModelResult<T> {
        let named = (0..N).map(|i| (vars[self.first + i].name, v[self.first + i]));
        T::deserialize(MapDeserializer::<_, ValueError>::new(named)).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    static VARS: &[Var] = &[
        Var::int_parameter("n", 3, ""),
        Var::bool_parameter("on", true, ""),
        Var::parameter("a", 1.0, "", ""),
        Var::parameter("b", 2.0, "", ""),
    ];
    const N: Int = Int::declared(VARS, 0);
    const ON: Bool = Bool::declared(VARS, 1);
    const AB: Group<2> = Group::declared(VARS, 2);

    #[derive(Debug, PartialEq, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Ab {
        a: f64,
        b: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct OnlyA {
        a: f64,
    }

    #[test]
    fn handles_read_and_write_their_type() {
        let mut v = vec![3.0, 1.0, 1.0, 2.0];
        assert_eq!((N.get(&v), ON.get(&v), AB.get(&v)), (3, true, [1.0, 2.0]));
        N.set(&mut v, -7);
        ON.set(&mut v, false);
        AB.set(&mut v, [5.0, 6.0]);
        assert_eq!(v, [-7.0, 0.0, 5.0, 6.0]);
        assert_eq!(
            (AB.position(3), AB.position(1), AB.vr(1)),
            (Some(1), None, 3)
        );
    }

    #[test]
    fn a_group_reads_a_struct_by_the_variable_names() {
        let v = [0.0, 0.0, 1.5, -2.5];
        assert_eq!(AB.read::<Ab>(VARS, &v).unwrap(), Ab { a: 1.5, b: -2.5 });
        let e = AB.read::<OnlyA>(VARS, &v).unwrap_err();
        assert!(e.contains("`b`"), "{e}");
    }
}
