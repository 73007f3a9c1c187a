//! Finds the first non-finite number anywhere inside a serializable value, by walking it with a
//! serde serializer that writes nothing. The layer uses it on a model's internal state when an FMU
//! state is restored from outside, so no NaN or infinity hidden in a tampered state gets in.

use serde::ser::{self, Serialize};
use std::fmt;

/// The path (struct fields and sequence indices) of the first non-finite number in `value`, and
/// the number; `None` when every number is finite. A value whose serialization fails counts as
/// non-finite (NaN) at the path where it failed, since it cannot be checked.
pub fn non_finite_in<T: Serialize + ?Sized>(value: &T) -> Option<(String, f64)> {
    let mut walker = Walker::default();
    match value.serialize(&mut walker) {
        Ok(()) => None,
        Err(Found(x)) => Some((walker.path.join("."), x)),
    }
}

/// The "error" that stops the walk: the number found.
#[derive(Debug)]
struct Found(f64);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "non-finite number {}", self.0)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(_: T) -> Self {
        // Only reached if a Serialize impl fails on its own: what cannot be walked cannot be
        // trusted either.
        Found(f64::NAN)
    }
}

#[derive(Default)]
struct Walker {
    path: Vec<String>,
}

impl Walker {
    fn number(&mut self, x: f64) -> Result<(), Found> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(Found(x))
        }
    }

    /// Serialize one element under the name `segment`, keeping the path on failure.
    fn under<T: Serialize + ?Sized>(&mut self, segment: String, v: &T) -> Result<(), Found> {
        self.path.push(segment);
        v.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

/// A compound value (sequence, tuple, map, struct): counts its elements for the path.
struct Compound<'a> {
    walker: &'a mut Walker,
    index: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
        let i = self.index;
        self.index += 1;
        self.walker.under(i.to_string(), v)
    }
}

macro_rules! integers {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, _: $ty) -> Result<(), Found> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    integers!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_i128: i128, serialize_u128: u128, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, x: f32) -> Result<(), Found> {
        self.number(x as f64)
    }
    fn serialize_f64(self, x: f64) -> Result<(), Found> {
        self.number(x)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        self.under(variant.to_string(), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
}

/// The compound traits whose elements are numbered (sequences, tuples): `$method` is the trait's
/// name for "one more element".
macro_rules! numbered {
    ($($trait:ident :: $method:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
                self.element(v)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}

/// The compound traits whose elements are named fields (structs).
macro_rules! named {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                name: &'static str,
                v: &T,
            ) -> Result<(), Found> {
                self.walker.under(name.to_string(), v)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}

numbered!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);
named!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Found> {
        self.element(k)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
        self.element(v)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::non_finite_in;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        gains: [f64; 3],
    }

    #[derive(Serialize)]
    struct Outer {
        n: u64,
        inner: Option<Inner>,
        list: Vec<(bool, f64)>,
    }

    #[test]
    fn finds_the_path_of_the_first_non_finite_number() {
        let mut o = Outer {
            n: 3,
            inner: Some(Inner {
                gains: [1.0, 2.0, 3.0],
            }),
            list: vec![(true, 0.5)],
        };
        assert_eq!(non_finite_in(&o), None);
        o.list.push((false, f64::INFINITY));
        assert_eq!(
            non_finite_in(&o),
            Some(("list.1.1".to_string(), f64::INFINITY))
        );
        o.inner = Some(Inner {
            gains: [1.0, f64::NAN, 3.0],
        });
        let (path, x) = non_finite_in(&o).unwrap();
        assert_eq!(path, "inner.gains.1");
        assert!(x.is_nan());
    }

    #[test]
    fn wide_integers_are_not_mistaken_for_errors() {
        #[derive(Serialize)]
        struct Counter {
            pos: u128,
            neg: i128,
        }
        let c = Counter {
            pos: u128::MAX,
            neg: i128::MIN,
        };
        assert_eq!(non_finite_in(&c), None);
    }

    #[test]
    fn nalgebra_matrices_are_walked() {
        let mut m = nalgebra::Matrix3::<f64>::identity();
        assert_eq!(non_finite_in(&m), None);
        m[(2, 1)] = f64::NEG_INFINITY;
        assert!(non_finite_in(&m).is_some());
    }
}
