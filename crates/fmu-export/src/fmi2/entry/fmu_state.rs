//! FMU states: get, set, free, serialize and de-serialize, each checked by its tag.

use super::call;
use crate::c_abi::arrays::{input, out_ref, output};
use crate::c_abi::fmu_state::{free, state_ref, store};
use crate::core::status::error;
use crate::fmi2::ffi::*;
use crate::fmi2::fsm::Func;
use crate::model::FmuModel;

/// FMI 2.0's name of an FMU state argument.
const WHAT: &str = "FMUstate";

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, Func::GetFMUstate, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2FMUstate variable.
        let slot = unsafe { out_ref(state, "FMUstate") }?;
        let snap = inst.snapshot();
        // SAFETY: a non-NULL *FMUstate is a previous state of this FMU to overwrite (the
        // standard); the tag check rejects others.
        unsafe { store(inst, slot, snap, WHAT) }
    })
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call::<M>(c, Func::SetFMUstate, |inst| {
        // SAFETY: the importer passes a state from fmi2GetFMUstate/fmi2DeSerializeFMUstate.
        let s = unsafe { state_ref::<M>(inst, state, WHAT) }?;
        inst.restore(s)
    })
}

pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(c, Func::FreeFMUstate, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2FMUstate variable.
        let slot = unsafe { out_ref(state, "FMUstate") }?;
        // SAFETY: *FMUstate is NULL or a state from this FMU; the tag check rejects others.
        unsafe { free(inst, slot, WHAT) }
    })
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call::<M>(c, Func::SerializedFMUstateSize, |inst| {
        // SAFETY: the importer passes a state of this FMU and a pointer to a size_t.
        let s = unsafe { state_ref::<M>(inst, state, WHAT) }?;
        // SAFETY: as above.
        let out = unsafe { out_ref(size, "size") }?;
        *out = inst.serialize_state(s)?.len();
        Ok(())
    })
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call::<M>(c, Func::SerializeFMUstate, |inst| {
        // SAFETY: the importer passes a state of this FMU.
        let s = unsafe { state_ref::<M>(inst, state, WHAT) }?;
        let data = inst.serialize_state(s)?;
        if size < data.len() {
            return Err(error(format!(
                "size = {size}, but the serialized state needs {} bytes (see fmi2SerializedFMUstateSize)",
                data.len()
            )));
        }
        // SAFETY: the importer passes a buffer of `size` bytes.
        let out = unsafe { output(bytes as *mut u8, size, "serializedState") }?;
        out[..data.len()].copy_from_slice(&data);
        Ok(())
    })
}

pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(c, Func::DeSerializeFMUstate, |inst| {
        // SAFETY: the importer passes `size` bytes.
        let data = unsafe { input(bytes as *const u8, size, "serializedState") }?;
        // SAFETY: the importer passes a pointer to an fmi2FMUstate variable.
        let slot = unsafe { out_ref(state, "FMUstate") }?;
        let decoded = inst.deserialize_state(data)?;
        // SAFETY: a non-NULL *FMUstate is a previous state of this FMU to overwrite (the
        // standard); the tag check rejects others.
        unsafe { store(inst, slot, decoded, WHAT) }
    })
}
