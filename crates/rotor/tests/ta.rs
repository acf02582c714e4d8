//! Oracles of the `ta` study: the paper's `Ta = 1.3 kappa^(4/3)` (Eq. 7), its `kappa -> 0`
//! limit, the effect of damping and the collapse on `zeta_hat = zeta kappa^(-2/3)`.

use model::Params;
use rotor::ta::{
    Bisection, Criterion, DAMPING_KAPPAS, KAPPAS, Survey, Threshold, Verdict, ZETA_HAT_MAX,
    find_threshold, reduced_threshold, study_rotor, zeta_from_hat, zeta_hat,
};

fn threshold(kappa: f64, zeta_hat: f64) -> Threshold {
    let zeta = zeta_from_hat(kappa, zeta_hat);
    let guess = reduced_threshold(zeta_hat, 1e-6).expect("reduced system") / 1.3;
    let th = find_threshold(
        kappa,
        zeta,
        guess,
        &Criterion::default(),
        &Bisection::default(),
    )
    .expect("threshold");
    // The bracket is narrower than the tolerance, and its ends are what they claim.
    assert!(th.r_hi - th.r_lo < Bisection::default().rel_tol * th.r_hi);
    assert_eq!(th.passed.verdict, Verdict::Passed);
    assert_eq!(th.captured.verdict, Verdict::Captured);
    assert_eq!(th.recheck.verdict, Verdict::Captured);
    assert!(th.runs.iter().all(|r| r.verdict != Verdict::Undetermined));
    th
}

#[test]
fn paper_eq7_coefficient_at_kappa_0_01() {
    let th = threshold(0.01, 0.0);
    let c = th.coefficient();
    assert!((c - 1.300).abs() <= 0.005, "coefficient {c}");
}

#[test]
fn coefficient_tends_to_a_constant_as_kappa_goes_to_zero() {
    let a = threshold(0.003, 0.0).coefficient();
    let b = threshold(0.01, 0.0).coefficient();
    assert!(
        (a - b).abs() <= 0.002 * b,
        "kappa 0.003: {a}, kappa 0.01: {b}"
    );
    // The parameter-free slow system gives the limit.
    let limit = reduced_threshold(0.0, 1e-6).unwrap();
    assert!((a - limit).abs() <= 0.002 * limit, "{a} vs limit {limit}");
}

#[test]
fn damping_lowers_the_threshold_and_collapses_on_zeta_hat() {
    let undamped = threshold(0.01, 0.0).coefficient();
    for zh in [0.3, 0.6] {
        let a = threshold(0.003, zh).coefficient();
        let b = threshold(0.01, zh).coefficient();
        assert!(b < undamped && a < undamped, "zeta_hat {zh}: {a}, {b}");
        assert!(
            (a - b).abs() <= 0.01 * a,
            "zeta_hat {zh}: kappa 0.003 {a}, kappa 0.01 {b}"
        );
    }
}

/// The survey's cases: the undamped sweep, then each damped `kappa` at every `zeta_hat`
/// of the grid but 0 (that case is the sweep's).
#[test]
fn the_survey_runs_every_case_once() {
    let (zh, cases) = Survey::cases(0.25);
    assert_eq!(zh.len(), 7);
    assert_eq!((zh[0], zh[6]), (0.0, ZETA_HAT_MAX));
    assert!(zh.windows(2).all(|w| (w[1] - w[0] - 0.25).abs() < 1e-15));
    assert_eq!(cases.len(), KAPPAS.len() + DAMPING_KAPPAS.len() * 6);
    let undamped: Vec<(f64, f64)> = KAPPAS.iter().map(|&k| (k, 0.0)).collect();
    assert_eq!(cases[..KAPPAS.len()], undamped[..]);
    for (i, &(k, z)) in cases[KAPPAS.len()..].iter().enumerate() {
        assert_eq!(k, DAMPING_KAPPAS[i / 6]);
        assert!((zeta_hat(k, z) - zh[1 + i % 6]).abs() < 1e-12, "{k} {z}");
    }
    // Every case once, and every damping-sweep point is a case.
    for (i, a) in cases.iter().enumerate() {
        assert!(!cases[..i].contains(a), "{a:?} twice");
    }
}

/// The study's rotor: no drag, from rest, no bearing; a bad value is named with why.
#[test]
fn the_study_rotor_is_contact_free_from_rest() {
    let p = Params {
        zeta: 0.0,
        cq_hat: 0.0,
        ..Params::baseline()
    };
    let q = study_rotor(&p).unwrap();
    assert_eq!(
        (q.kappa, q.zeta, q.cq_hat, q.torque_ratio),
        (p.kappa, 0.0, 0.0, 1.0)
    );
    assert_eq!((q.n_pins, q.ring, q.initial), (0, false, [0.0; 6]));
    let err = |p: Params| study_rotor(&p).unwrap_err().to_string();
    let drag = err(Params {
        cq_hat: 1.0,
        ..p.clone()
    });
    assert!(drag.contains("cq_hat must be 0, got 1"), "{drag}");
    let mut moving = p.clone();
    moving.initial[5] = 0.5;
    let moving = err(moving);
    assert!(moving.contains("dphi must be 0, got 0.5"), "{moving}");
    let bad = err(Params { kappa: -1.0, ..p });
    assert!(
        bad.contains("kappa = -1: must be a finite number in (0, 1)"),
        "{bad}"
    );
}
