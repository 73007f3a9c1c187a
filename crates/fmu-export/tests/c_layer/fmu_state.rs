//! FMU states through the C bodies: get/set and serialize/de-serialize restore an instance bit
//! for bit; bytes that are not an intact state of this FMU, and pointers that are not its states,
//! are refused with a message and never a panic (core/snapshot.rs has the byte format).

use crate::harness::CInstance;
use fmu_export::example::{self as osc, Oscillator};
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::tooling::InstanceData;
use fmu_export::tooling::State;
use fmu_export::tooling::{FORMAT_VERSION, MAGIC};
use fmu_export::VarType;
use serde::{Deserialize, Serialize};
use std::ptr::null_mut;

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERROR: fmi2Status = fmi2Status::fmi2Error;
const H: f64 = 0.05;

/// Every value an importer can read, as bits: all Reals, all Integers and Booleans.
fn observe(inst: &CInstance<Oscillator>) -> Vec<u64> {
    let by_type = |ty| {
        (0..osc::VARS.len())
            .filter(|&i| osc::VARS[i].ty == ty)
            .collect::<Vec<_>>()
    };
    let (s, r) = inst.get_reals(&by_type(VarType::Real));
    assert_eq!(s, OK, "{:?}", inst.logs());
    let (s, i) = inst.get_integers(&by_type(VarType::Integer));
    assert_eq!(s, OK);
    let (s, b) = inst.get_booleans(&by_type(VarType::Boolean));
    assert_eq!(s, OK);
    let (s, t) = inst.last_successful_time();
    assert_eq!(s, OK);
    r.iter()
        .map(|x| x.to_bits())
        .chain(i.iter().map(|&x| x as u64))
        .chain(b.iter().map(|&x| x as u64))
        .chain([t.to_bits()])
        .collect()
}

/// `n` steps of H from `t`, with the input changing on the way; what is observed after each.
fn run(inst: &CInstance<Oscillator>, t: f64, n: usize) -> Vec<Vec<u64>> {
    (0..n)
        .map(|k| {
            let tk = t + k as f64 * H;
            assert_eq!(inst.set_reals(&[osc::U], &[(3.0 * tk).sin()]), OK);
            assert_eq!(inst.do_step(tk, H), OK, "{:?}", inst.logs());
            observe(inst)
        })
        .collect()
}

/// A CS instance initialized with non-default parameters and stepped 10 times (t = 0.5).
fn stepped_cs() -> CInstance<Oscillator> {
    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(
        inst.set_reals(&[osc::K, osc::SAMPLE_PERIOD], &[7.0, 0.07]),
        OK
    );
    inst.init(0.0);
    run(&inst, 0.0, 10);
    inst
}

#[test]
fn get_and_set_restore_the_instance_exactly() {
    let inst = stepped_cs();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_state(&mut s), OK);
    assert!(!s.is_null());
    let at_state = observe(&inst);
    let first = run(&inst, 0.5, 10);
    assert_eq!(inst.set_state(s), OK, "{:?}", inst.logs());
    assert_eq!(observe(&inst), at_state);
    assert_eq!(
        run(&inst, 0.5, 10),
        first,
        "the run from a restored state differs"
    );

    // fmi2GetFMUstate over an existing state overwrites it in place.
    let kept = s;
    assert_eq!(inst.get_state(&mut s), OK);
    assert_eq!(s, kept);
    let at_one = observe(&inst);
    run(&inst, 1.0, 3);
    assert_eq!(inst.set_state(s), OK);
    assert_eq!(observe(&inst), at_one);

    assert_eq!(inst.free_state(&mut s), OK);
    assert!(s.is_null(), "fmi2FreeFMUstate clears the pointer");
    assert_eq!(inst.free_state(&mut s), OK, "freeing NULL is a no-op");
    assert!(inst.messages(ERROR).is_empty());
}

#[test]
fn model_exchange_states_restore_mode_time_and_states() {
    let inst = CInstance::<Oscillator>::me();
    inst.init(0.0);
    assert_eq!(inst.new_discrete_states().0, OK);
    assert_eq!(inst.enter_continuous_time_mode(), OK);
    assert_eq!(inst.set_time(0.03), OK);
    assert_eq!(inst.set_states(&[0.4, -0.2]), OK);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_state(&mut s), OK);
    let dx = inst.get_derivatives(2);
    assert_eq!(inst.enter_event_mode(), OK);
    assert_eq!(inst.set_reals(&[osc::U], &[2.0]), OK);
    assert_eq!(inst.set_state(s), OK, "{:?}", inst.logs());
    // Back in Continuous-Time Mode (SetContinuousStates is legal only there) with its values.
    assert_eq!(inst.get_derivatives(2), dx);
    assert_eq!(inst.get_states(2), (OK, vec![0.4, -0.2]));
    assert_eq!(inst.set_states(&[0.5, 0.0]), OK);
    assert_eq!(inst.free_state(&mut s), OK);
}

#[test]
fn serialized_states_restore_another_instance_exactly() {
    let a = stepped_cs();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(a.get_state(&mut s), OK);
    let (st, bytes) = a.serialize(s);
    assert_eq!(st, OK, "{:?}", a.logs());
    assert_eq!(&bytes[..8], MAGIC);
    let at_state = observe(&a);
    let first = run(&a, 0.5, 10);

    // A fresh instance, not even initialized, takes the state over.
    let b = CInstance::<Oscillator>::cs();
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(b.deserialize(&bytes, &mut t), OK, "{:?}", b.logs());
    assert_eq!(b.set_state(t), OK, "{:?}", b.logs());
    assert_eq!(observe(&b), at_state);
    assert_eq!(run(&b, 0.5, 10), first);
    // De-serializing then serializing gives the same bytes.
    assert_eq!(b.serialize(t), (OK, bytes.clone()));
    // De-serializing over an existing state replaces it.
    let kept = t;
    assert_eq!(b.deserialize(&bytes, &mut t), OK);
    assert_eq!(t, kept);
    assert_eq!(b.free_state(&mut t), OK);
    assert_eq!(a.free_state(&mut s), OK);
}

#[test]
fn a_state_before_initialization_round_trips() {
    let a = CInstance::<Oscillator>::cs();
    assert_eq!(a.set_reals(&[osc::X], &[0.3]), OK);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(a.get_state(&mut s), OK);
    let (st, bytes) = a.serialize(s);
    assert_eq!(st, OK);
    let b = CInstance::<Oscillator>::cs();
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(b.deserialize(&bytes, &mut t), OK, "{:?}", b.logs());
    assert_eq!(b.set_state(t), OK);
    // Still Instantiated: initialization is legal and starts from the restored x.
    b.init(0.0);
    assert_eq!(b.real(osc::X), 0.3);
    assert_eq!(a.free_state(&mut s), OK);
    assert_eq!(b.free_state(&mut t), OK);
}

/// Asserts that `bytes` are refused with one fmi2Error message containing `part`, leaving the
/// state pointer NULL.
fn assert_refused(inst: &CInstance<Oscillator>, bytes: &[u8], part: &str, what: &str) {
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(
        inst.deserialize(bytes, &mut t),
        ERROR,
        "{what} was accepted"
    );
    assert!(t.is_null(), "{what}: a state was created");
    let msgs = inst.messages(ERROR);
    assert_eq!(msgs.len(), 1, "{what}: {msgs:?}");
    assert!(
        msgs[0].starts_with("fmi2DeSerializeFMUstate: "),
        "{what}: {}",
        msgs[0]
    );
    assert!(
        msgs[0].contains(part),
        "{what}: {:?} lacks {part:?}",
        msgs[0]
    );
    assert!(!msgs[0].contains("panic"), "{what}: {}", msgs[0]);
}

#[test]
fn corrupted_bytes_are_refused_and_the_intact_state_still_restores() {
    let inst = stepped_cs();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_state(&mut s), OK);
    let (_, bytes) = inst.serialize(s);
    let at_state = observe(&inst);
    assert_eq!(inst.free_state(&mut s), OK);
    run(&inst, 0.5, 2);

    // Every single flipped byte: the header checks or the checksum catch it.
    for k in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[k] ^= 0x5a;
        assert_refused(&inst, &bad, "FMU state", &format!("byte {k} flipped"));
    }
    // Every truncation, down to nothing.
    for n in 0..bytes.len() {
        assert_refused(
            &inst,
            &bytes[..n],
            "serialized FMU state",
            &format!("first {n} bytes"),
        );
    }
    let mut long = bytes.clone();
    long.push(0);
    assert_refused(&inst, &long, "wrong size", "one byte too many");
    let mut wrong_magic = bytes.clone();
    wrong_magic[..8].copy_from_slice(b"NOTASTAT");
    assert_refused(&inst, &wrong_magic, "bad magic", "another magic");

    // The instance is in Error now; the intact state brings it back (FMI 2.0 section 2.1.3).
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(inst.deserialize(&bytes, &mut t), OK, "{:?}", inst.logs());
    assert_eq!(inst.set_state(t), OK, "{:?}", inst.logs());
    assert_eq!(observe(&inst), at_state);
    assert_eq!(inst.do_step(0.5, H), OK, "{:?}", inst.logs());
    assert_eq!(inst.free_state(&mut t), OK);
}

/// The Oscillator's internal state as serde sees it (postcard is positional, so the field names
/// need not match, only the order and types): lets a test write model internals it cannot reach.
#[derive(Serialize, Deserialize, Clone)]
struct ForgedModel {
    t0: f64,
    samples: u64,
    positive: bool,
}

/// Frame a payload as the layer does, with the right checksum: only the content is wrong.
fn frame(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

fn payload(guid: &str, bytes: &[u8]) -> InstanceData<ForgedModel> {
    let head = 8 + 2 + 2 + guid.len() + 8;
    postcard::from_bytes(&bytes[head..bytes.len() - 4]).expect("a payload of this layer")
}

#[test]
fn forged_states_with_a_valid_checksum_are_refused_naming_the_culprit() {
    let inst = stepped_cs();
    let guid = fmu_export::tooling::guid::<Oscillator>().unwrap();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_state(&mut s), OK);
    let (_, bytes) = inst.serialize(s);
    assert_eq!(inst.free_state(&mut s), OK);
    let good = payload(guid, &bytes);
    // The forged payload encodes back to exactly the original bytes.
    assert_eq!(frame(guid, &postcard::to_allocvec(&good).unwrap()), bytes);

    type Forge = fn(&mut InstanceData<ForgedModel>);
    let cases: [(Forge, &str); 10] = [
        (|d| d.values[osc::M] = -1.0, "\"m\" = -1"),
        (|d| d.values[osc::X] = f64::NAN, "\"x\" = NaN"),
        (
            |d| d.values[osc::CROSSINGS.vr()] = 0.5,
            "\"crossings\" = 0.5 is not an integer",
        ),
        (
            |d| d.values[osc::DAMPED.vr()] = 2.0,
            "\"damped\" = 2 is not 0 or 1",
        ),
        (|d| d.values.truncate(3), "holds 3 values"),
        (|d| d.time = f64::INFINITY, "time is inf"),
        (|d| d.state = State::EventMode, "state EventMode"),
        (|d| d.model = None, "holds no model"),
        (|d| d.model.as_mut().unwrap().t0 = f64::NAN, "internal"),
        (|d| d.model.as_mut().unwrap().samples = 1000, "next sample"),
    ];
    for (forge, part) in cases {
        let mut d = good.clone();
        forge(&mut d);
        let bad = frame(guid, &postcard::to_allocvec(&d).unwrap());
        assert_refused(&inst, &bad, part, part);
    }
    // A state of another FMU (another GUID) is refused by its GUID.
    let other = "{11111111-2222-3333-4444-555555555555}";
    assert_refused(
        &inst,
        &frame(other, &postcard::to_allocvec(&good).unwrap()),
        "belongs to another FMU",
        "other GUID",
    );
}

#[test]
fn a_model_exchange_state_is_refused_by_a_co_simulation_instance() {
    let me = CInstance::<Oscillator>::me();
    me.init(0.0);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(me.get_state(&mut s), OK);
    let (_, bytes) = me.serialize(s);
    let cs = CInstance::<Oscillator>::cs();
    // Both FMUs of one GUID tag their states alike, so the pointer passes the tag check and is
    // refused by its state-machine state.
    assert_eq!(cs.set_state(s), ERROR);
    cs.assert_logged(
        ERROR,
        &[
            "fmi2SetFMUstate",
            "EventMode",
            "Co-Simulation instance cannot take",
        ],
    );
    assert_refused(&cs, &bytes, "EventMode", "ME bytes in CS");
    assert_eq!(me.free_state(&mut s), OK);
}

#[test]
fn pointers_that_are_not_states_of_this_fmu_are_refused() {
    let inst = stepped_cs();
    assert_eq!(inst.set_state(null_mut()), ERROR);
    inst.assert_logged(ERROR, &["fmi2SetFMUstate", "FMUstate is NULL"]);

    let inst = stepped_cs();
    // Readable and 8-byte aligned, but its first word is no state tag.
    let mut foreign = Box::new([0u64; 8]);
    let p = foreign.as_mut_ptr() as fmi2FMUstate;
    assert_eq!(inst.set_state(p), ERROR);
    inst.assert_logged(ERROR, &["fmi2SetFMUstate", "not created by this FMU"]);
    let mut q = p;
    assert_eq!(inst.free_state(&mut q), ERROR);
    inst.assert_logged(ERROR, &["fmi2FreeFMUstate", "not created by this FMU"]);
    assert_eq!(q, p, "a refused free leaves the pointer");
    assert_eq!(inst.get_state(&mut q), ERROR);
    inst.assert_logged(ERROR, &["fmi2GetFMUstate", "not created by this FMU"]);
    assert_eq!(
        *foreign, [0u64; 8],
        "a refused call wrote into foreign memory"
    );
}

#[test]
fn serializing_into_a_short_buffer_is_refused_naming_the_size() {
    let inst = stepped_cs();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_state(&mut s), OK);
    let (_, bytes) = inst.serialize(s);
    let mut buf = vec![0u8; 10];
    // SAFETY: a buffer of 10 bytes, as passed.
    let st = unsafe {
        fmu_export::tooling::fmi2::entry::serialize_fmu_state::<Oscillator>(
            inst.raw(),
            s,
            buf.as_mut_ptr() as *mut fmi2Byte,
            buf.len(),
        )
    };
    assert_eq!(st, ERROR);
    inst.assert_logged(
        ERROR,
        &[
            "fmi2SerializeFMUstate",
            "size = 10",
            &format!("needs {} bytes", bytes.len()),
        ],
    );
    assert_eq!(buf, vec![0u8; 10], "nothing written");
    assert_eq!(inst.free_state(&mut s), OK);
}

#[test]
fn a_state_of_another_model_is_refused_by_its_tag() {
    let boom = CInstance::<crate::boom::Boom>::cs();
    let osc = CInstance::<Oscillator>::cs();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(boom.get_state(&mut s), OK);
    assert_eq!(osc.set_state(s), ERROR);
    osc.assert_logged(ERROR, &["fmi2SetFMUstate", "not created by this FMU"]);
    assert_eq!(boom.free_state(&mut s), OK);
}

/// The bytes of the stepped instance's state, forged by `forge` and framed with a valid checksum.
fn forged_bytes(
    inst: &CInstance<Oscillator>,
    forge: impl FnOnce(&mut InstanceData<ForgedModel>),
) -> Vec<u8> {
    let guid = fmu_export::tooling::guid::<Oscillator>().unwrap();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_state(&mut s), OK);
    let (_, bytes) = inst.serialize(s);
    assert_eq!(inst.free_state(&mut s), OK);
    let mut d = payload(guid, &bytes);
    forge(&mut d);
    frame(guid, &postcard::to_allocvec(&d).unwrap())
}

/// Steps here are synchronous, so no instance of this layer is ever in StepInProgress; a state
/// that claims it would leave the instance where fmi2FreeInstance, fmi2Reset and
/// fmi2SetFMUstate are all illegal (fmi2/functions.rs), so the importer could not even free it.
#[test]
fn a_forged_state_in_step_in_progress_is_refused() {
    let inst = stepped_cs();
    let bad = forged_bytes(&inst, |d| d.state = State::StepInProgress);
    assert_refused(&inst, &bad, "StepInProgress", "a state in StepInProgress");
}

/// fmi2Integer is a C int: a restored Integer outside its range cannot be handed out by
/// fmi2GetInteger (the cast saturates) and overflows the model's own arithmetic on it.
#[test]
fn a_forged_integer_outside_the_c_int_range_is_refused() {
    let inst = stepped_cs();
    let bad = forged_bytes(&inst, |d| d.values[osc::CROSSINGS.vr()] = 1e10);
    assert_refused(&inst, &bad, "\"crossings\"", "crossings = 1e10");
}
