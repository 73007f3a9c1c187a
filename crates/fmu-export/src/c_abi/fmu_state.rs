//! FMU states behind the importer's pointers (`fmi2FMUstate`, `fmi3FMUState`): each is a boxed
//! [`StateBox`] whose first field is a tag of the FMU's GUID, so a pointer another FMU of this
//! layer handed out is refused instead of read as ours.

use crate::core::instance::Instance;
use crate::core::snapshot::StateBox;
use crate::core::status::{error, FmiResult};
use crate::model::FmuModel;
use std::ffi::c_void;

/// The FMU state behind a pointer, if it is one of ours (checked by its tag). `what` is the
/// version's name of the argument ("FMUstate", "FMUState").
///
/// # Safety
/// `s` must be NULL or a pointer from a get or deserialize function of some FMU of this layer.
pub(crate) unsafe fn state_ref<'a, M: FmuModel>(
    inst: &Instance<M>,
    s: *mut c_void,
    what: &str,
) -> FmiResult<&'a mut StateBox<M>> {
    if s.is_null() {
        return Err(error(format!("{what} is NULL")));
    }
    // SAFETY: every FMU state handed out is a Box<StateBox<_>> whose first field is a u64 tag
    // (repr(C)), so reading the tag is valid for our states; a state of another FMU of this
    // layer has the same layout prefix and a different tag.
    let tag = unsafe { *(s as *const u64) };
    if tag != inst.state_tag() {
        return Err(error(format!("{what} was not created by this FMU")));
    }
    // SAFETY: the tag matches, so this is a live StateBox<M> of this FMU.
    Ok(unsafe { &mut *(s as *mut StateBox<M>) })
}

/// Store `snap` in `*slot`: a new box for NULL, else overwrite the state there (the standards: a
/// non-NULL state is a previous one to overwrite).
///
/// # Safety
/// `*slot` must be NULL or a state of this layer.
pub(crate) unsafe fn store<M: FmuModel>(
    inst: &Instance<M>,
    slot: &mut *mut c_void,
    snap: StateBox<M>,
    what: &str,
) -> FmiResult {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(snap)) as *mut c_void;
    } else {
        // SAFETY: by this function's contract; the tag check rejects foreign states.
        *unsafe { state_ref::<M>(inst, *slot, what) }? = snap;
    }
    Ok(())
}

/// Free the state in `*slot` (nothing for NULL) and clear the slot.
///
/// # Safety
/// `*slot` must be NULL or a state of this layer, not used after this call.
pub(crate) unsafe fn free<M: FmuModel>(
    inst: &Instance<M>,
    slot: &mut *mut c_void,
    what: &str,
) -> FmiResult {
    if slot.is_null() {
        return Ok(());
    }
    // SAFETY: checked by tag to be one of our StateBox<M>.
    let s = unsafe { state_ref::<M>(inst, *slot, what) }? as *mut StateBox<M>;
    // SAFETY: it was created by Box::into_raw and is freed once; the slot is cleared.
    drop(unsafe { Box::from_raw(s) });
    *slot = std::ptr::null_mut();
    Ok(())
}
