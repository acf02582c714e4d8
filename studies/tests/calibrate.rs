//! The calibration: thresholds at the baseline, penalties instead of crashes, and the
//! same seed giving the same result file and the same calibrated parameters.

mod common;

use std::path::{Path, PathBuf};

use integrator::{Method, Settings};
use model::Params;
use rotor::calibrate::{
    self, Bracket, Calibration, FreeParam, Outcome, ThresholdOptions, TouchOptions,
};
use store::FileReader;

fn settings() -> Settings {
    Settings::with_tolerances(calibrate::DEFAULT_RTOL, calibrate::DEFAULT_RTOL * 1e-2)
}

fn free() -> Vec<FreeParam> {
    ["kappa", "cq_hat"]
        .iter()
        .map(|k| FreeParam::default_for(k).unwrap())
        .collect()
}

#[test]
fn baseline_thresholds_match_the_fig3_sweep() {
    // A full fig3 sweep at the baseline: first steady impacts at 1.885, last contact at
    // 28.52 (grid spacing 0.0145).
    let p = Params::baseline();
    let o = ThresholdOptions::quick();
    let up = calibrate::upper_threshold(&p, Method::Dop853, &settings(), &o);
    let lo = calibrate::lower_threshold(&p, Method::Dop853, &settings(), &o);
    assert_eq!(up.status, Bracket::Found);
    assert_eq!(lo.status, Bracket::Found);
    assert!(up.value > 27.5 && up.value < 29.5, "upper {}", up.value);
    assert!(lo.value > 1.7 && lo.value < 1.95, "lower {}", lo.value);
    assert!(up.runs.iter().all(|r| r.outcome != Outcome::Failed));
}

#[test]
fn touch_run_outcomes() {
    let mut p = Params::baseline();
    let o = TouchOptions::default();
    p.torque_ratio = 1.0;
    let slow = calibrate::touch_run(&p, Method::Dop853, &settings(), &o);
    assert!(slow.quiet(), "{slow:?}");
    p.torque_ratio = 10.0;
    let hit = calibrate::touch_run(&p, Method::Dop853, &settings(), &o);
    assert_eq!(hit.outcome, Outcome::PinTouch, "{hit:?}");
    p.torque_ratio = 60.0;
    let pass = calibrate::touch_run(&p, Method::Dop853, &settings(), &o);
    assert_eq!(pass.outcome, Outcome::Passed, "{pass:?}");
    assert!(pass.mean_speed > 1.0);
}

#[test]
fn bad_candidates_are_penalised_with_a_reason() {
    let cal = Calibration::new(
        Params::baseline(),
        free(),
        Method::Dop853,
        settings(),
        ThresholdOptions::quick(),
    );
    let e = cal.evaluate(&[f64::NAN, 2.5]);
    assert!(e.penalised && e.objective >= calibrate::PENALTY);
    assert!(e.reason.contains("not finite"), "{}", e.reason);
    let e = cal.evaluate(&[0.5, 2.5]);
    assert!(e.penalised && e.objective > calibrate::PENALTY);
    assert!(e.reason.contains("outside"), "{}", e.reason);
    // Farther out is worse, so the simplex is pushed back into the box.
    let far = cal.evaluate(&[0.9, 2.5]);
    assert!(far.objective > e.objective);

    // Parameters the model rejects.
    let mut bad = Params::baseline();
    bad.lp = 5.0;
    let cal = Calibration::new(
        bad,
        free(),
        Method::Dop853,
        settings(),
        ThresholdOptions::quick(),
    );
    let e = cal.evaluate(&[0.035, 2.5]);
    assert!(e.penalised, "{e:?}");
    assert!(e.reason.contains("rejected by the model"), "{}", e.reason);

    // A run that fails.
    let mut o = ThresholdOptions::quick();
    o.touch.chunk = -1.0;
    let cal = Calibration::new(Params::baseline(), free(), Method::Dop853, settings(), o);
    let e = cal.evaluate(&[0.035, 2.5]);
    assert!(e.penalised && e.objective == calibrate::PENALTY, "{e:?}");
    assert!(e.reason.contains("a run failed"), "{}", e.reason);
    assert_eq!(cal.evaluations().len(), 1);
}

fn run_quick(dir: &Path, tag: &str, threads: &str) -> (PathBuf, String) {
    let out = dir.join(format!("{tag}.h5"));
    let toml = dir.join(format!("{tag}.toml"));
    common::run_ok(
        common::study(env!("CARGO_BIN_EXE_calibrate"))
            .args(["--quick", "--seed", "7", "--no-plot", "--threads", threads])
            .arg("--out")
            .arg(&out)
            .arg("--write-params")
            .arg(&toml),
    );
    let text = std::fs::read_to_string(&toml).unwrap();
    (out, text)
}

#[test]
fn same_seed_same_file_and_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let (a, ta) = run_quick(dir.path(), "a", "1");
    let (b, tb) = run_quick(dir.path(), "b", "2");
    assert_eq!(ta, tb, "calibrated files differ");
    Params::from_toml_str(&ta, "calibrated").unwrap();
    let (ra, rb) = (FileReader::open(&a).unwrap(), FileReader::open(&b).unwrap());
    let (da, db) = (ra.datasets().unwrap(), rb.datasets().unwrap());
    assert_eq!(da, db);
    assert!(da.iter().any(|d| d == "/evaluations/objective"), "{da:?}");
    assert_eq!(ra.dataset_difference(&rb).unwrap(), None);
}
