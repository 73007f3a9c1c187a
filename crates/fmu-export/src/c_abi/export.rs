//! The `#[no_mangle] extern "C"` wrappers both export macros generate (`export_fmu!` in
//! fmi2/export.rs, `export_fmi3!` in fmi3/export.rs), written once: the version's function table
//! calls this macro with the model type, the version's module and every row; each wrapper only
//! forwards the importer's arguments to its generic body in that version's `entry`.

/// The wrappers, from the rows of a function table (`{ Model; fmi2 }` or `{ Model; fmi3 }`).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_wrappers {
    ({ $model:ty; $version:ident } $(
        $variant:ident = $cname:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty,
        $interface:ident, [$($state:ident),* $(,)?] => $body:ident;
    )*) => {
        #[allow(
            non_snake_case,
            clippy::missing_safety_doc,
            clippy::too_many_arguments,
            clippy::unused_unit
        )]
        const _: () = {
            use $crate::__private::$version::ffi::*;
            $(
                #[no_mangle]
                pub unsafe extern "C" fn $cname($($arg: $ty),*) -> $ret {
                    // SAFETY: the importer's arguments go unchanged to the body, which has the
                    // same contract as this C function (the FMI standard's).
                    unsafe { $crate::__private::$version::entry::$body::<$model>($($arg),*) }
                }
            )*
        };
    };
}
