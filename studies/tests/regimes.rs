//! The regimes map as a user runs it: identical for any thread count, and a cell's
//! impacts per revolution those of an independent steady run at its parameters.

mod common;

use rotor::steady::{SteadyCriteria, steady_run};

use common::workspace_root;

/// Two torques (one of them impacting) at one pin length.
const ARGS: &str =
    "--torque-range 6.8:30 --n-torque 2 --gap-range 1:2 --n-gap 1 --no-plot --no-progress";

#[test]
fn map_is_the_same_for_one_and_two_threads_and_agrees_with_independent_runs() {
    let dir = tempfile::tempdir().unwrap();
    let (ra, rb) = common::one_and_two_threads("regimes", ARGS, dir.path());
    let names = ra.datasets().unwrap();
    assert_eq!(names, rb.datasets().unwrap());
    assert!(names.len() >= 12, "{names:?}");
    // Each cell against an independent steady run at its parameters.
    let torques = ra.read_f64("/regimes/torque_ratio").unwrap().data;
    let gaps = ra.read_f64("/regimes/gap").unwrap().data;
    let ipr = ra.read_f64("/regimes/impacts_per_revolution").unwrap().data;
    let speed = ra.read_f64("/regimes/mean_speed").unwrap().data;
    assert_eq!((torques.len(), gaps.len(), ipr.len()), (2, 1, 2));
    // The study's default tolerances: rtol 1e-9, atol rtol / 100 (computed, as the
    // command line does: a chaotic run follows the last bit of atol).
    let rtol = rotor::DEFAULT_RTOL;
    let settings = integrator::Settings::with_tolerances(rtol, rtol * 1e-2);
    for (i, r) in torques.iter().enumerate() {
        // The parameters as a user sets them for one run.
        let p = studies::cli::CommonArgs {
            params: Some(workspace_root().join("data/params/calibrated.toml")),
            set: vec![format!("torque_ratio={r}"), format!("lp={}", gaps[0])],
            threads: None,
            no_progress: true,
            ..Default::default()
        }
        .load_params()
        .unwrap()
        .params;
        let s = steady_run(
            &p,
            integrator::Method::Dop853,
            &settings,
            &SteadyCriteria::default(),
        )
        .unwrap();
        let revs = s.mean_speed * s.duration / (2.0 * std::f64::consts::PI);
        assert_eq!(ipr[i], s.impacts.len() as f64 / revs, "T/Ta = {r}");
        assert_eq!(speed[i], s.mean_speed, "T/Ta = {r}");
    }
    assert!(ipr.iter().any(|&n| n > 0.0), "no impacting cell: {ipr:?}");
}
