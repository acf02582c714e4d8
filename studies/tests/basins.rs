//! The basins study as a user runs it: identical for any thread count, each labelled
//! attractor reproduced by an independent long run. (The computation's own tests are
//! the `rotor` crate's.)

mod common;

use rotor::basins;
use rotor::signature::{OrbitKind, SignatureSettings, of_steady};
use rotor::steady::{SteadyCriteria, steady_run};

use common::workspace_root;

const ARGS: &str = "--quick --no-plot --no-progress";

#[test]
fn labels_are_the_same_for_one_and_two_threads_and_each_attractor_is_reproduced() {
    let dir = tempfile::tempdir().unwrap();
    let (ra, rb) = common::one_and_two_threads("basins", ARGS, dir.path());
    for attr in ["entropy", "boundary_entropy"] {
        assert_eq!(
            ra.attr_f64("/basins", attr).unwrap().to_bits(),
            rb.attr_f64("/basins", attr).unwrap().to_bits()
        );
    }
    // Fractions are the label counts over the grid.
    let labels = ra.read_i64("/basins/labels").unwrap();
    let fractions = ra.read_f64("/basins/fractions").unwrap().data;
    let cells = ra.read_i64("/basins/signature").unwrap();
    assert_eq!(cells.shape, labels.shape);
    assert_eq!(
        ra.attr_str("/basins/signature", "kinds").unwrap(),
        OrbitKind::mapping()
    );
    let n = labels.data.len() as f64;
    for (i, f) in fractions.iter().enumerate() {
        let c = labels.data.iter().filter(|&&l| l == i as i64).count() as f64;
        assert_eq!(*f, c / n);
    }

    // The oracle: from the first cell of every attractor, an independent run (the
    // steady-run machinery, no early stop) three times as long reaches the same regime.
    let loaded = studies::cli::CommonArgs {
        params: Some(workspace_root().join("data/params/calibrated.toml")),
        set: vec![format!("torque_ratio={}", basins::DEFAULT_TORQUE_RATIO)],
        threads: None,
        no_progress: true,
        ..Default::default()
    }
    .load_params()
    .unwrap();
    let g = loaded.params.pin_gap();
    let grid = basins::GridSpec::clearance_square(&loaded.params, labels.shape[1]);
    assert_eq!(grid.x, (-g, g));
    let settings = integrator::Settings::with_tolerances(rotor::DEFAULT_RTOL, 1e-11);
    for (i, _) in fractions.iter().enumerate() {
        let k = labels.data.iter().position(|&l| l == i as i64).unwrap();
        let p = grid.params_at(&loaded.params, k);
        let c = SteadyCriteria {
            min_time: 6000.0,
            max_time: 9000.0,
            ..SteadyCriteria::default()
        };
        let r = steady_run(&p, integrator::Method::Dop853, &settings, &c).unwrap();
        assert!(r.settled, "cell {k}: the long run did not settle");
        let g = format!("/attractors/{i}");
        let speed = ra.attr_f64(&g, "mean_speed").unwrap();
        let ipr = ra.attr_f64(&g, "impacts_per_revolution").unwrap();
        assert!(
            (r.mean_speed - speed).abs() <= 2e-3 * speed.abs().max(0.1),
            "cell {k}: long run speed {}, attractor {i} speed {speed}",
            r.mean_speed
        );
        assert_eq!(
            r.impacts.is_empty(),
            ipr == 0.0,
            "cell {k}: contact differs"
        );
        // The attractor's signature is that of the long run, and every cell of its
        // basin has it.
        let sig = of_steady(&r, &p, &SignatureSettings::default());
        assert_eq!(
            ra.attr_str(&g, "signature").unwrap(),
            sig.kind.name(),
            "cell {k}: long run {}",
            sig.label()
        );
        for (l, c) in labels.data.iter().zip(&cells.data) {
            if *l == i as i64 {
                assert_eq!(*c, sig.kind.code(), "attractor {i}");
            }
        }
    }
    for (l, c) in labels.data.iter().zip(&cells.data) {
        if *l < 0 {
            assert_eq!(*c, -1, "an unresolved cell has no signature");
        }
    }
}
