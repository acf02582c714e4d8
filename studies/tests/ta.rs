//! Oracles of the `ta` study: the paper's `Ta = 1.3 kappa^(4/3)` (Eq. 7), its `kappa -> 0`
//! limit, the effect of damping and the collapse on `zeta_hat = zeta kappa^(-2/3)`.

use studies::ta::{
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

#[test]
fn single_case_mode_writes_the_attributes() {
    let dir = std::env::temp_dir().join(format!("ta-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("single.h5");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ta"))
        .args(["--set", "kappa=0.01", "--set", "zeta=0", "--out"])
        .arg(&out)
        .output()
        .expect("running the ta binary");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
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
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_values_are_named() {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ta"))
        .args(["--set", "kappa=-1", "--out"])
        .arg(std::env::temp_dir().join("ta-bad.h5"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("kappa"));
}
