//! The magnitude-softening check: a laboratory run (random seat vibration, H1 apparent mass from the
//! nonlinear time response) at two magnitudes. A body without a softening law shows no shift; a cubic
//! softening buttock spring lowers the resonance at the higher magnitude.

use seatdyn::validation::softening::{magnitude_softening, SofteningTest};

use crate::common::{edited_example, read, system, EXAMPLE};

fn quick() -> SofteningTest {
    SofteningTest {
        duration: 60.0,
        ..SofteningTest::default()
    }
}

#[test]
fn a_body_without_a_softening_law_does_not_soften_and_the_check_says_so() {
    let sys = system(EXAMPLE);
    let r = magnitude_softening(&sys, &quick());
    assert!(r.applicable);
    assert!(
        r.measured.abs() < 0.05,
        "shift {} Hz: {}",
        r.measured,
        r.note
    );
    assert!(!r.passed, "no softening must fail the check: {}", r.note);
}

#[test]
fn a_cubic_softening_seat_contact_lowers_the_resonance_at_high_magnitude() {
    // k3 = −k/(3 δ*²) puts the force maximum at δ* = 20 mm compression, far from the static compression,
    // so the body never collapses; the effective stiffness falls as the tissue deflection grows.
    let tmp = tempfile::tempdir().unwrap();
    let cubic = format!(
        "normal: {{ stiffness: 4.29e4, damping: 721.0, cubic: {} }}",
        -4.29e4 / (3.0 * 0.02f64.powi(2))
    );
    let path = edited_example(
        tmp.path(),
        "soft.yaml",
        &[("normal: { stiffness: 4.29e4, damping: 721.0 }", &cubic)],
    );
    assert_eq!(read(&path).matches("cubic").count(), 2);
    let sys = system(&path);
    let r = magnitude_softening(&sys, &quick());
    eprintln!(
        "cubic buttock spring: shift {:+.3} Hz; {}",
        r.measured, r.note
    );
    assert!(r.measured < -0.03, "shift {} Hz: {}", r.measured, r.note);
}
