//! FMU states: get, set, free, serialize and deserialize, through the core's snapshots (tagged
//! by the FMU's GUID, so a state of another FMU is refused; c_abi/fmu_state.rs).

use super::call;
use crate::c_abi::arrays::{input, out_ref, output};
use crate::c_abi::fmu_state::{free, state_ref, store};
use crate::core::status::error;
use crate::fmi3::ffi::*;
use crate::fmi3::fsm::Fmi3Func;
use crate::model::FmuModel;

/// FMI 3.0's name of an FMU state argument.
const WHAT: &str = "FMUState";

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetFMUState, |inst| {
        // SAFETY: the importer passes a pointer to an fmi3FMUState variable.
        let slot = unsafe { out_ref(state, "FMUState") }?;
        let snap = inst.snapshot();
        // SAFETY: a non-NULL *FMUState is a previous state to overwrite (the standard).
        unsafe { store(inst, slot, snap, WHAT) }
    })
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    call::<M>(c, Fmi3Func::SetFMUState, |inst| {
        // SAFETY: the importer passes a state from fmi3GetFMUState/fmi3DeserializeFMUState.
        let s = unsafe { state_ref::<M>(inst, state, WHAT) }?;
        inst.restore(s)
    })
}

pub unsafe fn free_fmu_state<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    call::<M>(c, Fmi3Func::FreeFMUState, |inst| {
        // SAFETY: the importer passes a pointer to an fmi3FMUState variable.
        let slot = unsafe { out_ref(state, "FMUState") }?;
        // SAFETY: *FMUState is NULL or a state from this FMU; the tag check rejects others.
        unsafe { free(inst, slot, WHAT) }
    })
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::SerializedFMUStateSize, |inst| {
        // SAFETY: the importer passes a state of this FMU and a pointer to a size_t.
        let (s, out) = unsafe { (state_ref::<M>(inst, state, WHAT)?, out_ref(size, "size")?) };
        *out = inst.serialize_state(s)?.len();
        Ok(())
    })
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::SerializeFMUState, |inst| {
        // SAFETY: the importer passes a state of this FMU.
        let s = unsafe { state_ref::<M>(inst, state, WHAT) }?;
        let data = inst.serialize_state(s)?;
        if size < data.len() {
            return Err(error(format!(
                "size = {size}, but the serialized state needs {} bytes (see fmi3SerializedFMUStateSize)",
                data.len()
            )));
        }
        // SAFETY: the importer passes a buffer of `size` bytes.
        let out = unsafe { output(bytes, size, "serializedState") }?;
        out[..data.len()].copy_from_slice(&data);
        Ok(())
    })
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::DeserializeFMUState, |inst| {
        // SAFETY: the importer passes `size` bytes and a pointer to an fmi3FMUState variable.
        let (data, slot) = unsafe {
            (
                input(bytes, size, "serializedState")?,
                out_ref(state, "FMUState")?,
            )
        };
        let decoded = inst.deserialize_state(data)?;
        // SAFETY: a non-NULL *FMUState is a previous state to overwrite (the standard).
        unsafe { store(inst, slot, decoded, WHAT) }
    })
}
