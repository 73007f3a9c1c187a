//! Systems in one process share a loaded FMU while the file is unchanged and one of them lives
//! (crates/ballbot-master/src/fmu_cache.rs), and each still gets its own instances.

use crate::common;

use std::sync::Arc;

use ballbot_fmu::master::fmu_cache::{shared, shared_all};
use common::packaged;

#[test]
fn a_loaded_fmu_is_shared_while_in_use_and_reloaded_after() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("BallbotPlant.fmu");
    std::fs::copy(packaged("BallbotPlant"), &path).unwrap();

    let a = shared(&path).unwrap();
    let b = shared(&path).unwrap();
    assert!(
        Arc::ptr_eq(&a, &b),
        "the same unchanged file is loaded once"
    );
    // Two instances of the shared library are independent.
    let mut i = a.instantiate("one", false).unwrap();
    let mut j = b.instantiate("two", false).unwrap();
    i.enter_initialization(0.0, 1.0).unwrap();
    j.enter_initialization(0.0, 1.0).unwrap();
    let vr = a.var("theta_x_0").unwrap().vr;
    i.set_real(&[vr], &[0.1]).unwrap();
    i.exit_initialization().unwrap();
    j.exit_initialization().unwrap();
    let th = a.var("theta_x").unwrap().vr;
    let (mut x, mut y) = ([0.0], [0.0]);
    i.get_real(&[th], &mut x).unwrap();
    j.get_real(&[th], &mut y).unwrap();
    assert_eq!((x[0], y[0]), (0.1, 0.0));
    drop((i, j));

    // A changed file is loaded afresh, even while the old one is in use.
    let unpacked = a.import_dir().to_path_buf();
    let later =
        std::fs::metadata(&path).unwrap().modified().unwrap() + std::time::Duration::from_secs(5);
    std::fs::File::options()
        .write(true)
        .open(&path)
        .unwrap()
        .set_modified(later)
        .unwrap();
    let c = shared(&path).unwrap();
    assert!(!Arc::ptr_eq(&a, &c), "a changed file is not the cached one");

    // When the last user lets go, the FMU is unloaded and its directory removed.
    drop((a, b));
    assert!(!unpacked.exists(), "{} left behind", unpacked.display());
    let d = shared(&path).unwrap();
    assert!(Arc::ptr_eq(&c, &d));
}

#[test]
fn several_fmus_load_at_once_in_order_and_the_same_file_once() {
    let dir = tempfile::tempdir().unwrap();
    let plant = dir.path().join("BallbotPlant.fmu");
    let speed = dir.path().join("SpeedLoops.fmu");
    std::fs::copy(packaged("BallbotPlant"), &plant).unwrap();
    std::fs::copy(packaged("SpeedLoops"), &speed).unwrap();
    let missing = dir.path().join("Missing.fmu");
    let paths = [
        plant.as_path(),
        speed.as_path(),
        missing.as_path(),
        plant.as_path(),
    ];
    let got = shared_all(&paths);
    assert_eq!(got.len(), 4);
    let names: Vec<String> = got
        .iter()
        .take(2)
        .map(|r| {
            r.as_ref()
                .map_or_else(|e| e.to_string(), |f| f.model_name.clone())
        })
        .collect();
    assert_eq!(names, ["BallbotPlant", "SpeedLoops"]);
    match &got[2] {
        // A file that does not load is the loader's error.
        Err(e) => assert!(
            matches!(e, ballbot_fmu::master::MasterError::Fmu(m) if m.contains("Missing.fmu")),
            "{e:?}"
        ),
        Ok(_) => panic!("a missing file loaded"),
    }
    let (Ok(a), Ok(b)) = (&got[0], &got[3]) else {
        panic!("the plant did not load")
    };
    assert!(Arc::ptr_eq(a, b), "a file named twice is loaded once");
}
