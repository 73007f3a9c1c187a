//! FMU states through the FMI 3.0 bodies: get, continue, set back, and the serialized round
//! trip; a pointer that is not one of this FMU's states is refused.

use crate::harness::*;
use fmu_export::tooling::fmi3::ffi::fmi3FMUState;
use fmu_export::tooling::fmi3::ffi::fmi3Status::*;

#[test]
fn a_state_taken_mid_run_replays_the_same_steps() {
    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    let h = 0.05;
    for k in 0..10 {
        assert_eq!(f.do_step(k as f64 * h, h).0, fmi3OK);
    }
    let mut s: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi3OK);
    assert!(!s.is_null());
    let outs = [vr("x"), vr("v"), vr("x_sampled")];
    let run = |f: &Fmi3| {
        for k in 10..20 {
            assert_eq!(f.do_step(k as f64 * h, h).0, fmi3OK, "{:?}", f.log());
        }
        f.get_f64(&outs).1
    };
    let first = run(&f);
    assert_eq!(f.set_state(s), fmi3OK);
    assert_eq!(
        f.get_f64(&[fmu_export::tooling::fmi3::xml::TIME_VR]).1,
        vec![10.0 * h]
    );
    assert_eq!(run(&f), first, "replay from the state");

    // Serialized, deserialized into a second instance, replayed there.
    let (st, bytes) = f.serialize(s);
    assert_eq!(st, fmi3OK);
    assert!(!bytes.is_empty());
    let g = Fmi3::cs();
    let mut s2: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(g.deserialize(&bytes, &mut s2), fmi3OK, "{:?}", g.log());
    assert_eq!(g.set_state(s2), fmi3OK, "{:?}", g.log());
    assert_eq!(run(&g), first, "replay in another instance");
    assert_eq!(g.free_state(&mut s2), fmi3OK);
    assert!(s2.is_null());
    assert_eq!(f.free_state(&mut s), fmi3OK);
}

#[test]
fn a_foreign_or_garbled_state_is_refused() {
    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    let mut fake = Box::new([0xdead_beef_u64; 4]);
    assert_eq!(f.set_state(fake.as_mut_ptr().cast()), fmi3Error);
    assert!(f
        .log()
        .iter()
        .any(|m| m.contains("fmi3SetFMUState") && m.contains("not created by this FMU")));

    let g = Fmi3::cs();
    let mut s: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(g.deserialize(b"not a state", &mut s), fmi3Error);
    assert!(s.is_null());
    assert!(g
        .log()
        .iter()
        .any(|m| m.contains("fmi3DeserializeFMUState")));
}
