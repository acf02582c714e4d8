//! The `ta` binary from the workspace root, as a user runs it: one case. The oracles of
//! the thresholds (the paper's Eq. 7, its `kappa -> 0` limit, the collapse on `zeta_hat`)
//! are tested in `crates/rotor/tests/ta.rs`.

mod common;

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
