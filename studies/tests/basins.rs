//! The basins study as a user runs it: identical for any thread count, each labelled
//! attractor reproduced by an independent long run, the entropy on grids whose value is
//! known.

mod common;

use std::path::Path;

use rotor::steady::{SteadyCriteria, steady_run};
use store::FileReader;
use studies::basins::{self, basin_entropy};

use common::workspace_root;

fn quick(out: &Path, threads: &str) {
    common::run_ok(
        common::study(env!("CARGO_BIN_EXE_basins"))
            .args([
                "--quick",
                "--no-plot",
                "--no-progress",
                "--threads",
                threads,
                "--out",
            ])
            .arg(out),
    );
}

#[test]
fn labels_are_the_same_for_one_and_two_threads_and_each_attractor_is_reproduced() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("one.h5"), dir.path().join("two.h5"));
    quick(&a, "1");
    quick(&b, "2");
    let (ra, rb) = (FileReader::open(&a).unwrap(), FileReader::open(&b).unwrap());
    assert_eq!(ra.dataset_difference(&rb).unwrap(), None);
    for attr in ["entropy", "boundary_entropy"] {
        assert_eq!(
            ra.attr_f64("/basins", attr).unwrap().to_bits(),
            rb.attr_f64("/basins", attr).unwrap().to_bits()
        );
    }
    // Fractions are the label counts over the grid.
    let labels = ra.read_i64("/basins/labels").unwrap();
    let fractions = ra.read_f64("/basins/fractions").unwrap().data;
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
    }
    .load_params()
    .unwrap();
    let g = loaded.params.pin_gap();
    let grid = basins::GridSpec::clearance_square(&loaded.params, labels.shape[1]);
    assert_eq!(grid.x, (-g, g));
    let settings = integrator::Settings::with_tolerances(basins::DEFAULT_RTOL, 1e-11);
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
    }
}

#[test]
fn basin_entropy_of_known_grids() {
    // One label: no uncertainty.
    assert_eq!(basin_entropy(&[3; 100], 10, 10, 5), (0.0, 0.0));
    // A checkerboard in boxes of 2 x 2: every box holds two labels half and half.
    let cb: Vec<i64> = (0..64).map(|k| ((k / 8 + k % 8) % 2) as i64).collect();
    let (s, sb) = basin_entropy(&cb, 8, 8, 2);
    assert!((s - 2f64.ln()).abs() < 1e-15 && (sb - 2f64.ln()).abs() < 1e-15);
    // Two halves split between box columns: no box on the boundary.
    let halves: Vec<i64> = (0..100).map(|k| i64::from(k % 10 >= 5)).collect();
    assert_eq!(basin_entropy(&halves, 10, 10, 5), (0.0, 0.0));
    // Unresolved cells are one more label: a box with 1/4 of each of four labels.
    let four: Vec<i64> = (0..16)
        .map(|k| [-1, 0, 1, 2][(k / 4 / 2) * 2 + (k % 4) / 2])
        .collect();
    let (s, sb) = basin_entropy(&four, 4, 4, 4);
    assert!((s - 4f64.ln()).abs() < 1e-15 && (sb - 4f64.ln()).abs() < 1e-15);
}

/// Runs from the grid cells of T/Ta = 14.45 (calibrated) that end on the two-revolution
/// lemon orbit soon after their transient: the orbit hits one pin per half revolution
/// (four contact intervals per period of two revolutions, as its branch shows), so the
/// endpoint counts exactly 2 impacts per revolution, however early in the record the
/// cycle is found.
#[test]
fn a_cycle_found_right_after_the_transient_counts_all_its_impacts() {
    let mut p =
        model::Params::from_toml_file(&workspace_root().join("data/params/calibrated.toml"))
            .unwrap();
    p.torque_ratio = 14.45;
    let settings =
        integrator::Settings::with_tolerances(basins::DEFAULT_RTOL, basins::DEFAULT_RTOL * 1e-2);
    let c = basins::AttractorCriteria::default();
    // Cells (row, column) of an 80 x 80 grid over the clearance square whose cycle was
    // found at tau = 410 or 510, one window after the settle time.
    let grid = basins::GridSpec::clearance_square(&p, 80);
    for (row, col) in [(29, 9), (34, 13), (35, 52)] {
        let q = grid.params_at(&p, row * grid.nx + col);
        let (u0, v0) = grid.point(row * grid.nx + col);
        let e = basins::endpoint(&q, integrator::Method::Dop853, &settings, &c).unwrap();
        assert_eq!(e.period, 2, "({u0}, {v0})");
        assert_eq!(
            e.impacts_per_revolution, 2.0,
            "({u0}, {v0}): t_end {}",
            e.t_end
        );
    }
}
