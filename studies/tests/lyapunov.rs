//! The `lyapunov` binary as a user runs it: the contract datasets and the regime label
//! the physics gives (the library's acceptance tests of the same machinery are in
//! `crates/rotor/tests/lyapunov.rs`).

mod common;

use model::Params;

/// One run of the `lyapunov` binary from the workspace root, on the baseline parameters
/// (whose regimes the tests above establish), with `args`; the file it wrote.
fn lyapunov_binary(dir: &std::path::Path, name: &str, args: &[&str]) -> store::FileReader {
    let out = dir.join(name);
    common::run_ok(
        common::study(env!("CARGO_BIN_EXE_lyapunov"))
            .args(["--params", "data/params/baseline.toml"])
            .args(args)
            .arg("--out")
            .arg(&out),
    );
    common::assert_schema("lyapunov", &out, &[]);
    store::FileReader::open(&out).expect("opens")
}

/// The `lyapunov` binary writes the contract names (`/lyapunov/spectrum`,
/// `/lyapunov/clone_max`, `/lyapunov/history`, `/zero_one_k`, `/section/points`,
/// `/period`, root `regime`), and its regime label is the one the physics gives, checked
/// by criteria independent of the classifier:
///
/// * baseline `T/Ta = 3` (the rubbing chaotic regime of `chaotic_spectrum_and_clone_agree`):
///   `chaotic`, with a largest exponent more than three standard errors above 0, the
///   clone (no Jacobian, no saltation) agreeing with it within their errors, the 0-1 test's
///   `K > 0.8` and no period on the section;
/// * baseline `T/Ta = 10` after a transient of 2500 (the contact-free whirl of
///   `circular_whirl_has_zero_flow_exponent`, in the library tests): `periodic(1)`, with no event, every section
///   point the closed-form whirl's state ([`rotor::curves::whirl_at`]) within `1e-6` (the
///   free vibration left by the last impact near `tau = 880` decays as
///   `exp(-zeta (tau - 880))`, `e^-16 ~ 1e-7` times an amplitude below `R0 = 4.47` by
///   `tau = 2500`), a flow exponent 0 and the others negative.
#[test]
fn lyapunov_binary_writes_the_contract_and_the_physical_regime() {
    let dir = tempfile::tempdir().expect("tempdir");
    let r = lyapunov_binary(
        dir.path(),
        "chaotic.h5",
        &[
            "--set",
            "torque_ratio=3",
            "--t-total",
            "800",
            "--t-align",
            "50",
        ],
    );
    let sp = r.read_f64("/lyapunov/spectrum").expect("spectrum");
    assert_eq!(sp.shape, vec![6]);
    let se = r.read_f64("/lyapunov/std_error").expect("std_error").data;
    let clone = r.read_f64("/lyapunov/clone_max").expect("clone");
    assert_eq!(clone.shape, vec![1]);
    let clone_se = r
        .attr_f64("/lyapunov/clone_max", "std_error")
        .expect("clone error");
    let h = r.read_f64("/lyapunov/history").expect("history");
    assert_eq!(h.shape[1], 7);
    let k = r.read_f64("/zero_one_k").expect("K");
    assert_eq!(k.shape, vec![1]);
    let period = r.read_i64("/period").expect("period").data[0];
    let regime = r.attr_str("/", "regime").expect("regime");
    let (l1, c1, k) = (sp.data[0], clone.data[0], k.data[0]);
    println!(
        "lyapunov binary at T/Ta = 3: regime {regime}, spectrum {:?} +- {se:?}, clone {c1} +- {clone_se}, K {k}, period {period}",
        sp.data
    );
    assert!(
        l1 > 3.0 * se[0] && l1 > 0.01,
        "lambda_1 = {l1} +- {} is not positive",
        se[0]
    );
    assert!(
        (l1 - c1).abs() <= 3.0 * (se[0] + clone_se),
        "spectrum {l1} +- {} and clone {c1} +- {clone_se} disagree",
        se[0]
    );
    assert!(k > 0.8, "0-1 test K = {k}");
    assert_eq!(period, 0, "a chaotic run has no period on the section");
    assert_eq!(regime, "chaotic");

    let r = lyapunov_binary(
        dir.path(),
        "whirl.h5",
        &[
            "--set",
            "torque_ratio=10",
            "--transient",
            "2500",
            "--t-total",
            "1000",
            "--t-align",
            "500",
        ],
    );
    let sp = r.read_f64("/lyapunov/spectrum").expect("spectrum").data;
    let flow = r.attr_i64("/lyapunov", "flow_index").expect("flow index");
    let events = r.attr_i64("/lyapunov", "events").expect("events");
    let pts = r.read_f64("/section/points").expect("section points");
    let regime = r.attr_str("/", "regime").expect("regime");
    let mut p = Params::baseline();
    p.torque_ratio = 10.0;
    let whirl = rotor::curves::whirl_at(&p, 10.0).expect("a whirl clear of the pins");
    let off = pts
        .data
        .chunks(7)
        .flat_map(|row| [0, 1, 2, 3, 5].map(|j| (row[1 + j] - whirl[j]).abs()))
        .fold(0.0, f64::max);
    println!(
        "lyapunov binary at T/Ta = 10: regime {regime}, events {events}, spectrum {sp:?} (flow {flow}), {} section points at most {off:.1e} from the closed-form whirl {whirl:?}",
        pts.shape[0]
    );
    assert_eq!(events, 0, "the whirl is contact-free");
    assert!(pts.shape[0] > 100, "{} section points", pts.shape[0]);
    assert!(
        off < 1e-6,
        "section points {off:e} from the closed-form whirl"
    );
    let flow = usize::try_from(flow).expect("a flow direction");
    assert!(sp[flow].abs() < 1e-3, "flow exponent {}", sp[flow]);
    for (i, e) in sp.iter().enumerate() {
        if i != flow {
            assert!(*e < -1e-3, "exponent {i} = {e} is not negative");
        }
    }
    assert_eq!(regime, "periodic(1)");
}
