//! `export_fmi3!(Type)`: the `#[no_mangle]` C functions of FMI 3.0 for one model type, generated
//! from the table of functions.rs (all 75, so that every symbol an importer may look up exists;
//! the wrappers: c_abi/export.rs). The fmi3* names never clash with the fmi2* ones of
//! `export_fmu!`, so one library can carry both.

/// Export `$model` (an [`FmuModel`](crate::FmuModel)) as an FMI 3.0 FMU too. Use it once, in the
/// model's `cdylib` crate, beside `export_fmu!`: `fmu_export::export_fmi3!(my_crate::MyModel);`
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::fmi3_function_table!($crate::__export_wrappers, {
            $model;
            fmi3
        });
    };
}
