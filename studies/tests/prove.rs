//! The `prove` binary from the workspace root, as a user runs it. The full proof at
//! `T/Ta = 14.45` takes minutes (its oracles are in `crates/proof/tests/rotor.rs`); this
//! smoke test runs a cheap case: a wrong candidate, the box of radius `1e-1` shifted by
//! 100 radii from the orbit `branches` converges to, which must not be proved, with the
//! file's datasets and its verdict (refused in about a second, at its centre's return; a
//! box of radius `1e-2` takes over a minute to be refused at its first crossing, and the
//! shifted boxes of radius `1e-6` and `1e-9` are `crates/proof/tests/rotor.rs`'s ignored
//! tests).

mod common;

#[test]
fn a_shifted_box_is_not_proved_and_the_file_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("prove.h5");
    let o = common::run_ok(
        common::study(env!("CARGO_BIN_EXE_prove"))
            .args([
                "--set",
                "torque_ratio=14.45",
                "--radius",
                "1e-1",
                "--shift",
                "100",
            ])
            .arg("--out")
            .arg(&out),
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("modes: free -> pin"),
        "no mode sequence printed: {stdout}"
    );
    let verdict_line = stdout
        .lines()
        .find(|l| l.starts_with("verdict: "))
        .unwrap_or_else(|| panic!("no verdict printed: {stdout}"));
    assert!(
        verdict_line.starts_with("verdict: not proved: "),
        "{verdict_line}"
    );
    // A refused candidate has no Krawczyk operator if its return could not be enclosed.
    common::assert_schema(
        "prove",
        &out,
        &[
            "/krawczyk/lower",
            "/krawczyk/upper",
            "/period",
            "/period_box",
            "/multipliers/spectral_radius_bound",
            "/switch_times/lower",
            "/switch_times/upper",
        ],
    );
    let f = store::FileReader::open(&out).expect("reading the output");
    let verdict = f.attr_str("/", "verdict").unwrap();
    assert!(verdict.starts_with("not proved: "), "{verdict}");
    let lo = f.read_f64("/box/lower").unwrap();
    let hi = f.read_f64("/box/upper").unwrap();
    let centre = f.read_f64("/box/centre").unwrap();
    let radius = f.read_f64("/box/radius").unwrap();
    let x = f.read_f64("/numerical/x").unwrap();
    assert_eq!(lo.shape, vec![5]);
    for k in 0..5 {
        assert!(lo.data[k] < centre.data[k] && centre.data[k] < hi.data[k]);
        assert_eq!(radius.data[k], 1e-1);
    }
    // The candidate is 100 radii away from the numerical orbit in every coordinate.
    let coords = [0, 1, 2, 3, 5];
    for (k, &i) in coords.iter().enumerate() {
        let d = centre.data[k] - x.data[i];
        assert!((d - 10.0).abs() < 1e-12, "coordinate {i}: shift {d}");
    }
    let modes = f.read_i64("/modes").unwrap();
    assert_eq!(modes.shape, vec![5, 2], "free, pin, free, pin, free");
    let mut pins: Vec<i64> = modes
        .data
        .chunks(2)
        .map(|r| r[0])
        .filter(|&p| p >= 0)
        .collect();
    pins.sort_unstable();
    assert_eq!(pins, vec![0, 2], "a lemon on pins 0 and 2");
}
