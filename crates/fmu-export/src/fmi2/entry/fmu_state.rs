//! FMU states: get, set, free, serialize and de-serialize, each checked by its tag.

use super::call;
use super::pointers::*;
use crate::ffi::*;
use crate::fsm::Func;
use crate::instance::Instance;
use crate::instance::{error, FmiResult};
use crate::model::FmuModel;
use crate::snapshot::StateBox;

/// The FMU state behind a pointer, if it is one of ours (checked by its tag).
///
/// # Safety
/// `s` must be NULL or a pointer from fmi2GetFMUstate/fmi2DeSerializeFMUstate of some FMU.
unsafe fn state_ref<'a, M: FmuModel>(
    inst: &Instance<M>,
    s: fmi2FMUstate,
) -> FmiResult<&'a mut StateBox<M>> {
    if s.is_null() {
        return Err(error("FMUstate is NULL"));
    }
    // SAFETY: every FMU state handed out is a Box whose first field is a u64 tag (repr(C)), so
    // reading the tag is valid for our states; a state of another FMU of this layer has the
    // same layout prefix and a different tag.
    let tag = unsafe { *(s as *const u64) };
    if tag != inst.state_tag() {
        return Err(error("FMUstate was not created by this FMU"));
    }
    // SAFETY: the tag matches, so this is a live StateBox<M> of this FMU.
    Ok(unsafe { &mut *(s as *mut StateBox<M>) })
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, Func::GetFMUstate, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2FMUstate variable.
        let slot = unsafe { out_ref(state, "FMUstate") }?;
        let snap = inst.snapshot();
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
        } else {
            // The standard: a non-NULL *FMUstate is a previous state to overwrite.
            // SAFETY: a non-NULL value must be a state from this FMU; the tag check rejects others.
            let old = unsafe { state_ref::<M>(inst, *slot) }?;
            *old = snap;
        }
        Ok(())
    })
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call::<M>(c, Func::SetFMUstate, |inst| {
        // SAFETY: the importer passes a state from fmi2GetFMUstate/fmi2DeSerializeFMUstate.
        let s = unsafe { state_ref::<M>(inst, state) }?;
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
        if slot.is_null() {
            return Ok(());
        }
        // SAFETY: checked by tag to be one of our StateBox<M>.
        let s = unsafe { state_ref::<M>(inst, *slot) }? as *mut StateBox<M>;
        // SAFETY: it was created by Box::into_raw and is freed once; the slot is cleared.
        drop(unsafe { Box::from_raw(s) });
        *slot = std::ptr::null_mut();
        Ok(())
    })
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call::<M>(c, Func::SerializedFMUstateSize, |inst| {
        // SAFETY: the importer passes a state of this FMU and a pointer to a size_t.
        let s = unsafe { state_ref::<M>(inst, state) }?;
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
        let s = unsafe { state_ref::<M>(inst, state) }?;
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
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(decoded)) as fmi2FMUstate;
        } else {
            // SAFETY: a non-NULL value must be a state from this FMU; the tag check rejects others.
            let old = unsafe { state_ref::<M>(inst, *slot) }?;
            *old = decoded;
        }
        Ok(())
    })
}
