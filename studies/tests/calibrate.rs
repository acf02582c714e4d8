//! The `calibrate` binary from the workspace root, as a user runs it: `--quick --seed 7`
//! writes every dataset of its contract and a parameter file that reads back. The
//! calibration's logic is tested in `crates/rotor/tests/calibrate.rs`.

mod common;

use model::Params;
use store::FileReader;

/// The datasets of `calibrate.h5` (README, `store::schema`).
const DATASETS: [&str; 18] = [
    "/evaluations/bracket",
    "/evaluations/lower",
    "/evaluations/model",
    "/evaluations/objective",
    "/evaluations/penalised",
    "/evaluations/phase",
    "/evaluations/runs",
    "/evaluations/scan_changes",
    "/evaluations/upper",
    "/evaluations/values",
    "/landscape/cq_hat",
    "/landscape/kappa",
    "/landscape/lower",
    "/landscape/objective",
    "/landscape/upper",
    "/sensitivity/factor",
    "/sensitivity/lower",
    "/sensitivity/upper",
];

#[test]
fn quick_run_writes_the_contract_and_a_parameter_file_that_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let (out, toml) = (dir.path().join("c.h5"), dir.path().join("c.toml"));
    common::run_ok(
        common::study(env!("CARGO_BIN_EXE_calibrate"))
            .args(["--quick", "--seed", "7", "--no-plot", "--threads", "2"])
            .arg("--out")
            .arg(&out)
            .arg("--write-params")
            .arg(&toml),
    );
    let text = std::fs::read_to_string(&toml).unwrap();
    let p = Params::from_toml_str(&text, "calibrated").unwrap();
    let f = FileReader::open(&out).unwrap();
    let datasets = f.datasets().unwrap();
    for d in DATASETS {
        assert!(datasets.iter().any(|x| x == d), "no {d} in {datasets:?}");
    }
    // The file's best point is the parameter file's.
    let best = f.attr("/", "best_values").unwrap();
    assert_eq!(best, store::AttrValue::F64Array(vec![p.kappa, p.cq_hat]));
    assert_eq!(f.attr_i64("/", "seed").unwrap(), 7);
}
