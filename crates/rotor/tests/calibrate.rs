//! The calibration: thresholds at the baseline, the clipped thresholds of a scan that
//! misses the boundary, penalties instead of crashes, the three phases of a run, and the
//! same seed giving the same result and the same calibrated parameters on any number of
//! threads.

use integrator::{Method, Settings};
use model::Params;
use rotor::calibrate::{
    self, Bracket, Calibration, CalibrationResult, FreeParam, Outcome, Phase, Plan,
    SENSITIVITY_FACTORS, SENSITIVITY_KEYS, ThresholdOptions, TouchOptions,
};

fn settings() -> Settings {
    Settings::with_tolerances(calibrate::DEFAULT_RTOL, calibrate::DEFAULT_RTOL * 1e-2)
}

fn free() -> Vec<FreeParam> {
    ["kappa", "cq_hat"]
        .iter()
        .map(|k| FreeParam::default_for(k).unwrap())
        .collect()
}

/// The calibration of `kappa` and `cq_hat` from `base` with the thresholds of `o`.
fn quick(base: Params, o: ThresholdOptions) -> Calibration {
    Calibration::new(base, free(), Method::Dop853, settings(), o)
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
    let cal = quick(Params::baseline(), ThresholdOptions::quick());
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
    let cal = quick(bad, ThresholdOptions::quick());
    let e = cal.evaluate(&[0.035, 2.5]);
    assert!(e.penalised, "{e:?}");
    assert!(e.reason.contains("rejected by the model"), "{}", e.reason);

    // A run that fails.
    let mut o = ThresholdOptions::quick();
    o.touch.chunk = -1.0;
    let cal = quick(Params::baseline(), o);
    let e = cal.evaluate(&[0.035, 2.5]);
    assert!(e.penalised && e.objective == calibrate::PENALTY, "{e:?}");
    assert!(e.reason.contains("a run failed"), "{}", e.reason);
    assert_eq!(cal.evaluations().len(), 1);
}

#[test]
fn a_scan_that_misses_the_boundary_clips_to_its_end() {
    // The baseline's thresholds are 28.5 (upper) and 1.88 (lower; fig3's sweep): a scan
    // entirely on one side of one clips to the end nearest it, the bracket open there.
    let p = Params::baseline();
    let s = settings();
    let scan = |upper_range, lower_range| ThresholdOptions {
        upper_range,
        lower_range,
        bisections: 2,
        ..ThresholdOptions::quick()
    };
    let (above, below) = (Bracket::AboveRange, Bracket::BelowRange);
    // (upper?, scan, status, clipped end): every run touches (the boundary is above the
    // scan), no run touches (below), every run quiet (the lower boundary is above), no
    // run quiet (below).
    for (upper, range, status, end) in [
        (true, (3.0, 6.0), above, 6.0),
        (true, (40.0, 80.0), below, 40.0),
        (false, (0.5, 1.2), above, 1.2),
        (false, (3.0, 6.0), below, 3.0),
    ] {
        let t = if upper {
            calibrate::upper_threshold(&p, Method::Dop853, &s, &scan(range, (0.5, 6.0)))
        } else {
            calibrate::lower_threshold(&p, Method::Dop853, &s, &scan((8.0, 80.0), range))
        };
        assert_eq!((t.status, t.value), (status, end), "{range:?}");
        // Open on the side the boundary lies.
        let (closed, open) = if status == above {
            t.bracket
        } else {
            (t.bracket.1, t.bracket.0)
        };
        assert!(closed == end && open.is_nan(), "{range:?}: {:?}", t.bracket);
        // No bisection when clipped: one run per grid point.
        assert_eq!(t.runs.len(), 6);
    }
}

const PLAN: Plan = Plan {
    landscape: 3,
    step: 0.1,
    seed: 7,
    max_iters: 4,
    sd_tol: 1e-10,
    sensitivity: true,
};

/// `calibrate --quick --seed 7` at the baseline, on `threads` threads.
fn run_quick(threads: usize) -> (CalibrationResult, String) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let cal = quick(Params::baseline(), ThresholdOptions::quick());
        let r = cal.run(&PLAN, &()).unwrap();
        let toml = cal.params_toml(&r, 7, true, &[]).unwrap();
        (r, toml)
    })
}

#[test]
fn same_seed_same_result_and_parameters_on_any_thread_count() {
    let (a, ta) = run_quick(1);
    let (b, tb) = run_quick(2);
    // Bit for bit (NaN = NaN): compare the debug text of every value.
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(ta, tb, "calibrated files differ");
    assert_eq!(
        Params::from_toml_str(&ta, "calibrated").unwrap(),
        a.best_params
    );
}

#[test]
fn a_run_is_landscape_then_search_from_its_best_point_then_sensitivity() {
    let (r, toml) = run_quick(2);
    let n = PLAN.landscape;
    let f = free();
    // The landscape: log spaced over the bounds, its ends inside them to rounding,
    // kappa major.
    let (ka, ca) = &r.axes;
    for (axis, fp) in [(ka, &f[0]), (ca, &f[1])] {
        let (a, b) = (axis[0], axis[n - 1]);
        assert!(
            fp.lo <= a && b <= fp.hi,
            "{axis:?} outside [{}, {}]",
            fp.lo,
            fp.hi
        );
        assert!((a / fp.lo - 1.0).abs() < 1e-14 && (b / fp.hi - 1.0).abs() < 1e-14);
    }
    let ratio = |a: &[f64]| (a[1] / a[0], a[2] / a[1]);
    for (q0, q1) in [ratio(ka), ratio(ca)] {
        assert!((q0 / q1 - 1.0).abs() < 1e-12, "{q0} {q1}");
    }
    assert_eq!(r.landscape.len(), n * n);
    for (i, e) in r.landscape.iter().enumerate() {
        assert_eq!(e.values, [ka[i / n], ca[i % n]]);
        assert_eq!(e.phase, Phase::Landscape);
    }
    // The log: the landscape, the search, then one row per sensitivity point.
    let phases: Vec<Phase> = r.evaluations.iter().map(|e| e.phase).collect();
    let m = SENSITIVITY_KEYS.len() * SENSITIVITY_FACTORS.len();
    let searched = phases.len() - n * n - m;
    assert!(searched > PLAN.max_iters as usize, "{phases:?}");
    assert!(phases[..n * n].iter().all(|p| *p == Phase::Landscape));
    assert!(
        phases[n * n..n * n + searched]
            .iter()
            .all(|p| *p == Phase::Search)
    );
    assert!(
        phases[n * n + searched..]
            .iter()
            .all(|p| *p == Phase::Sensitivity)
    );
    // The search starts at the best landscape point (through ln and exp).
    let best_land = r
        .landscape
        .iter()
        .filter(|e| !e.penalised)
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .unwrap();
    let first = &r.evaluations[n * n];
    for (x, y) in first.values.iter().zip(&best_land.values) {
        assert!(
            (x / y - 1.0).abs() < 1e-14,
            "{:?} vs {:?}",
            first.values,
            best_land.values
        );
    }
    // The best point is the least objective of the search, and the parameters are its.
    let search = &r.evaluations[n * n..n * n + searched];
    let least = search.iter().filter(|e| !e.penalised).map(|e| e.objective);
    assert_eq!(r.best.objective, least.fold(f64::INFINITY, f64::min));
    assert_eq!(
        [r.best_params.kappa, r.best_params.cq_hat],
        r.best.values[..]
    );
    // Sensitivity: each key moved by each factor, the others at the best point.
    let at_best: Vec<f64> = SENSITIVITY_KEYS
        .iter()
        .map(|k| r.best_params.get(k).unwrap())
        .collect();
    assert_eq!(r.sensitivity.len(), m);
    for (i, row) in r.sensitivity.iter().enumerate() {
        let (j, factor) = (i / 2, SENSITIVITY_FACTORS[i % 2]);
        assert_eq!(
            (row.key.as_str(), row.factor),
            (SENSITIVITY_KEYS[j], factor)
        );
        let mut expected = at_best.clone();
        expected[j] *= factor;
        assert_eq!(row.evaluation.model[..], expected[..], "{}", row.key);
        // Logged with this fit's columns (kappa, cq_hat).
        let logged = &r.evaluations[n * n + searched + i];
        assert_eq!(logged.values, expected[..2]);
    }
    // The fitted keys are marked in the parameter file.
    for (k, v) in [
        ("kappa", r.best_params.kappa),
        ("cq_hat", r.best_params.cq_hat),
    ] {
        assert!(
            toml.contains(&format!("\n{k} = {v:?}  # fitted\n")),
            "{toml}"
        );
    }
}
