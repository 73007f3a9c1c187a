//! `export_fmu!(Type)`: the `#[no_mangle]` C functions of FMI 2.0 for one model type, generated
//! from the table of functions.rs (the wrappers: c_abi/export.rs), and [`check_model`], the test
//! it adds to the crate that uses it.

use crate::core::access::check_declaration;
use crate::core::errors::XmlError;
use crate::model::FmuModel;

/// Export `$model` (an [`FmuModel`](crate::FmuModel)) as an FMI 2.0 FMU. Use it once, in the
/// model's `cdylib` crate: `fmu_export::export_fmu!(my_crate::MyModel);`
///
/// Besides the C functions it adds, under `cfg(test)`, a test `declaration_is_valid` that checks
/// the declaration and renders the modelDescription.xml, so a broken declaration fails
/// `cargo test` of the FMU's crate instead of an importer's fmi2Instantiate.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::fmi2_function_table!($crate::__export_wrappers, {
            $model;
            fmi2
        });

        #[cfg(test)]
        mod fmu_export_declaration {
            #[test]
            fn declaration_is_valid() {
                if let Err(e) = $crate::__private::fmi2::check_model::<$model>() {
                    panic!("{e}");
                }
            }
        }
    };
}

/// The declaration checks and the XML rendering of `M`, as fmi2Instantiate and fmu-build need
/// them: what `export_fmu!`'s generated test runs.
pub fn check_model<M: FmuModel>() -> Result<(), XmlError> {
    check_declaration(&M::INFO)?;
    super::xml::model_description(&M::INFO).map(|_| ())
}
