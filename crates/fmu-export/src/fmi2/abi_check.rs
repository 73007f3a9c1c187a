//! Compile-time check of every exported C signature against the standard's own headers (the
//! bindings fmi-sys generates from fmi2FunctionTypes.h): the rows of `fmi2_function_table!` must
//! match `Fmi2Binding`'s function types argument by argument, or this crate's tests do not
//! compile. Types are compared by ABI: our `fmi2Status` is a Rust enum where the bindings have a
//! C enum's integer, our callbacks are `Option<fn>` like theirs.

#![allow(non_snake_case)]

use super::ffi;
use fmi_sys::fmi2 as sys;
use std::ffi::{c_char, c_int, c_uint, c_void};
use std::mem::{align_of, size_of};

/// `Self` is passed and returned exactly like `Theirs` in the C ABI.
trait SameAbi<Theirs> {}

macro_rules! identical {
    ($($t:ty),*) => { $(impl SameAbi<$t> for $t {})* };
}
identical!(f64, c_int, c_uint, c_char, c_void, usize, ());

// C leaves an enum's integer type to the compiler; ours are declared `int`, the bindings `unsigned`:
// the same size and passing on every platform FMI supports.
impl SameAbi<c_uint> for c_int {}
impl SameAbi<c_uint> for ffi::fmi2Status {}
const _: () = assert!(size_of::<ffi::fmi2Status>() == size_of::<c_uint>());

impl<A: SameAbi<B>, B> SameAbi<*const B> for *const A {}
impl<A: SameAbi<B>, B> SameAbi<*mut B> for *mut A {}
impl<A: SameAbi<B>, B> SameAbi<Option<B>> for Option<A> {}

macro_rules! fn_pointers {
    ($(($($a:ident $b:ident),*)),*) => {$(
        impl<R: SameAbi<S>, S, $($a: SameAbi<$b>, $b),*>
            SameAbi<unsafe extern "C" fn($($b),*) -> S> for unsafe extern "C" fn($($a),*) -> R {}
    )*};
}
fn_pointers!(
    (),
    (A1 B1),
    (A1 B1, A2 B2),
    (A1 B1, A2 B2, A3 B3),
    (A1 B1, A2 B2, A3 B3, A4 B4),
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5),
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6),
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7)
);
// The variadic logger.
impl<A1, B1, A2, B2, A3, B3, A4, B4, A5, B5> SameAbi<unsafe extern "C" fn(B1, B2, B3, B4, B5, ...)>
    for unsafe extern "C" fn(A1, A2, A3, A4, A5, ...)
where
    A1: SameAbi<B1>,
    A2: SameAbi<B2>,
    A3: SameAbi<B3>,
    A4: SameAbi<B4>,
    A5: SameAbi<B5>,
{
}

/// Structs: same size and alignment, and field by field the same ABI (checked in `fields`).
impl SameAbi<sys::fmi2CallbackFunctions> for ffi::fmi2CallbackFunctions {}
impl SameAbi<sys::fmi2EventInfo> for ffi::fmi2EventInfo {}
const _: () = {
    assert!(size_of::<ffi::fmi2CallbackFunctions>() == size_of::<sys::fmi2CallbackFunctions>());
    assert!(align_of::<ffi::fmi2CallbackFunctions>() == align_of::<sys::fmi2CallbackFunctions>());
    assert!(size_of::<ffi::fmi2EventInfo>() == size_of::<sys::fmi2EventInfo>());
    assert!(align_of::<ffi::fmi2EventInfo>() == align_of::<sys::fmi2EventInfo>());
};

fn same<A: SameAbi<B>, B>(_: &A, _: &B) {}

/// Field order is checked by pairing the fields in declaration order.
#[allow(dead_code)]
fn fields(
    o: &ffi::fmi2CallbackFunctions,
    t: &sys::fmi2CallbackFunctions,
    e: &ffi::fmi2EventInfo,
    u: &sys::fmi2EventInfo,
) {
    same(&o.logger, &t.logger);
    same(&o.allocateMemory, &t.allocateMemory);
    same(&o.freeMemory, &t.freeMemory);
    same(&o.stepFinished, &t.stepFinished);
    same(&o.componentEnvironment, &t.componentEnvironment);
    same(&e.newDiscreteStatesNeeded, &u.newDiscreteStatesNeeded);
    same(&e.terminateSimulation, &u.terminateSimulation);
    same(
        &e.nominalsOfContinuousStatesChanged,
        &u.nominalsOfContinuousStatesChanged,
    );
    same(
        &e.valuesOfContinuousStatesChanged,
        &u.valuesOfContinuousStatesChanged,
    );
    same(&e.nextEventTimeDefined, &u.nextEventTimeDefined);
    same(&e.nextEventTime, &u.nextEventTime);
}

fn function<Ours: SameAbi<Theirs>, Theirs, E>(_: &Result<Theirs, E>) {}

/// One line per row of the table: our signature against the binding's field of the same name.
macro_rules! check_rows {
    ({} $(
        $variant:ident = $cname:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty,
        $interface:ident, [$($state:ident),* $(,)?] => $body:ident;
    )*) => {
        #[allow(dead_code)]
        fn signatures(b: &sys::Fmi2Binding) {
            use super::ffi::*;
            $(function::<unsafe extern "C" fn($($ty),*) -> $ret, _, _>(&b.$cname);)*
        }
    };
}
crate::fmi2_function_table!(check_rows, {});
