//! Oracles of the `ta` study: the paper's `Ta = 1.3 kappa^(4/3)` (Eq. 7), its `kappa -> 0`
//! limit, the effect of damping and the collapse on `zeta_hat = zeta kappa^(-2/3)`.

mod common;

use rotor::ta::{
    Bisection, Criterion, Threshold, Verdict, find_threshold, reduced_threshold, zeta_from_hat,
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

/// One case from the workspace root, as a user runs it: the coefficient of Eq. 7 at
/// `kappa = 0.01`, `zeta = 0`, printed and in the file, which also holds the parameters
/// it ran with.
#[test]
fn single_case_mode_writes_the_attributes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("single.h5");
    let o = common::run_ok(
        common::study(env!("CARGO_BIN_EXE_ta"))
            .args(["--set", "kappa=0.01", "--set", "zeta=0", "--out"])
            .arg(&out),
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    let last = stdout.lines().last().unwrap_or("");
    let x: f64 = last
        .strip_prefix("threshold_coefficient = ")
        .unwrap_or_else(|| panic!("last line: {last}"))
        .parse()
        .unwrap();
    assert!((x - 1.3).abs() < 0.005, "{x}");
    let f = store::FileReader::open(&out).expect("reading the output");
    let c = f.attr_f64("/", "threshold_coefficient").unwrap();
    let r = f.attr_f64("/", "threshold_ratio").unwrap();
    assert!(
        (c - x).abs() < 1e-5 && (c - 1.3 * r).abs() < 1e-12,
        "{c} {r}"
    );
    // The parameters it ran with: the study's own rotor (Eq. 7 is for zeta = cq = 0,
    // whatever data/params holds), with the two overrides.
    let params = f.parameters("/parameters/model").unwrap();
    let get = |key: &str| {
        params
            .iter()
            .find(|p| p.key == key)
            .unwrap_or_else(|| panic!("no parameter {key}"))
            .value
            .clone()
    };
    let source = get("params_source");
    assert!(
        source
            .as_str()
            .is_some_and(|s| s.starts_with("ta study rotor")),
        "{source:?}"
    );
    assert_eq!(get("kappa").as_f64(), Some(0.01));
    assert_eq!(get("zeta").as_f64(), Some(0.0));
    assert_eq!(get("cq_hat").as_f64(), Some(0.0));
}

/// A bad value is named with why, the run fails and nothing is written.
#[test]
fn bad_values_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ta-bad.h5");
    let o = common::study(env!("CARGO_BIN_EXE_ta"))
        .args(["--set", "kappa=-1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = common::text(&o);
    assert!(
        err.contains("kappa = -1: must be a finite number in (0, 1)"),
        "{err}"
    );
    assert!(!out.exists(), "nothing may be written");
}
