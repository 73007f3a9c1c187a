//! `export_fmu!(Type)`: the `#[no_mangle]` C functions of FMI 2.0 for one model type, generated
//! from the table of functions.rs. Each wrapper only forwards to its generic body in
//! [`crate::entry`].

/// Export `$model` (an [`FmuModel`](crate::FmuModel)) as an FMI 2.0 FMU. Use it once, in the
/// model's `cdylib` crate: `fmu_export::export_fmu!(my_crate::MyModel);`
///
/// Besides the C functions it adds, under `cfg(test)`, a test `declaration_is_valid` that checks
/// the declaration and renders the modelDescription.xml, so a broken declaration fails
/// `cargo test` of the FMU's crate instead of an importer's fmi2Instantiate.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::fmi2_function_table!($crate::__export_wrappers, { $model });

        #[cfg(test)]
        mod fmu_export_declaration {
            #[test]
            fn declaration_is_valid() {
                if let Err(e) = $crate::metadata::check_model::<$model>() {
                    panic!("{e}");
                }
            }
        }
    };
}

/// The wrappers, from the rows of `fmi2_function_table!`.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_wrappers {
    ({ $model:ty } $(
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
            use $crate::ffi::*;
            $(
                #[no_mangle]
                pub unsafe extern "C" fn $cname($($arg: $ty),*) -> $ret {
                    // SAFETY: the importer's arguments go unchanged to the body, which has the
                    // same contract as this C function (the FMI standard's).
                    unsafe { $crate::entry::$body::<$model>($($arg),*) }
                }
            )*
        };
    };
}
