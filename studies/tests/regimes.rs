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
    // The whirl of each cell: at T/Ta = 30 the disk clears the pins (lp = 1: gap 3.47)
    // in the unbalance whirl, synchronous and forward, w/W = 1.
    let whirl = ra.read_i64("/regimes/whirl").unwrap();
    let ratio = ra.read_f64("/regimes/whirl_ratio").unwrap();
    assert_eq!(
        (whirl.shape.clone(), ratio.shape.clone()),
        (vec![1, 2], vec![1, 2])
    );
    assert_eq!(
        ra.attr_str("/regimes/whirl", store::schema::ENUM_MAPPING_ATTR)
            .unwrap(),
        "-1=failed,0=none,1=forward,2=backward"
    );
    assert_eq!(torques[1], 30.0);
    assert_eq!(ipr[1], 0.0, "T/Ta = 30 should be contact-free");
    assert_eq!(whirl.data[1], 1, "T/Ta = 30: whirl {:?}", whirl.data);
    assert!(
        (ratio.data[1] - 1.0).abs() <= 1e-3,
        "T/Ta = 30: whirl ratio {}",
        ratio.data[1]
    );
    assert!(
        (0..=2).contains(&whirl.data[0]) && ratio.data[0].is_finite(),
        "T/Ta = 6.8: whirl {}, ratio {}",
        whirl.data[0],
        ratio.data[0]
    );
}
