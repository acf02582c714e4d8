//! The `bearings` study as a user runs it: the same file for one and two threads, its
//! datasets as the registry documents them, and against what must hold whatever the
//! bearing: the energy balance closes, a bearing not yet touched is not there (the
//! passage time is the free rotor's), the free rotor dissipates nothing, a ball bearing
//! whose race is locked is the ring alone, and a run past its step cap is flagged.

mod common;

use rotor::bearing::{BallKeys, Bearing};
use rotor::bearings::{RunSpec, run_from_rest};
use store::FileReader;

const ARGS: &str = "--quick --no-plot --no-progress";
const GROUPS: [&str; 4] = ["pinned", "ring", "ball", "free"];

#[test]
fn quick_file_is_deterministic_documented_and_balances_energy() {
    let dir = tempfile::tempdir().unwrap();
    let (ra, _) = common::one_and_two_threads("bearings", ARGS, dir.path());
    common::assert_schema("bearings", &dir.path().join("one.h5"), &[]);
    let r = ra.read_f64("/torque_ratio").unwrap().data;
    assert_eq!(r.len(), 4);
    let f = |g: &str, d: &str| ra.read_f64(&format!("/{g}/{d}")).unwrap().data;
    let i = |g: &str, d: &str| ra.read_i64(&format!("/{g}/{d}")).unwrap().data;
    let free_pass = f("free", "pass_time");
    for g in GROUPS {
        assert_eq!(i(g, "status"), vec![1; 4], "{g}: every quick run finishes");
        // The power balance integrated over the run closes the energy balance: E(t) - E(0)
        // is the integral of drive + shaft damping + friction + contact damping.
        for (k, e) in f(g, "energy_residual").iter().enumerate() {
            assert!(e.abs() < 1e-7, "{g} at T/Ta {}: energy residual {e}", r[k]);
        }
        // Until its first contact a bearing is not there: the rotor passes the critical
        // speed when the free rotor does.
        let (pass, first) = (f(g, "pass_time"), f(g, "first_contact"));
        for k in 0..r.len() {
            if free_pass[k].is_finite() && (first[k].is_nan() || first[k] > free_pass[k]) {
                let d = (pass[k] - free_pass[k]).abs();
                assert!(
                    d <= 1e-6,
                    "{g} at T/Ta {}: passes at {} not {}",
                    r[k],
                    pass[k],
                    free_pass[k]
                );
            }
        }
        // Passed and stays: the final mean speed is above the critical speed.
        for (k, (p, s)) in i(g, "passed").iter().zip(f(g, "final_speed")).enumerate() {
            if *p == 1 {
                assert!(s > 1.0, "{g} at T/Ta {}: passed at final speed {s}", r[k]);
            }
        }
    }
    // No bearing: no contact, no force, nothing dissipated.
    assert_eq!(i("free", "touched"), vec![0; 4]);
    assert!(f("free", "dissipated").iter().all(|&d| d == 0.0));
    assert!(f("free", "max_force").iter().all(|&d| d == 0.0));
    // The impacting bearings dissipate what they touch: positive, below the drive's work.
    for g in ["pinned", "ring", "ball"] {
        let (d, w, t) = (f(g, "dissipated"), f(g, "drive_work"), i(g, "touched"));
        for k in 0..r.len() {
            if t[k] == 1 {
                assert!(
                    d[k] > 0.0 && d[k] < w[k],
                    "{g} at T/Ta {}: {} of {}",
                    r[k],
                    d[k],
                    w[k]
                );
            }
        }
        assert!(t.contains(&1), "{g}: never touched");
    }
    // Only the ball bearing has a race.
    assert!(f("ball", "race_speed").iter().all(|s| s.is_finite()));
    assert!(f("pinned", "race_speed").iter().all(|s| s.is_nan()));
}

#[test]
fn ball_bearing_with_its_race_locked_is_the_ring_alone() {
    // BALL-BEARING.md, "Locked race = ring": the linear contact law with kc = kw, the
    // ring's friction, no damping, the race held: the ring of the same clearance.
    let p = studies::cli::CommonArgs {
        params: Some(common::workspace_root().join("data/params/calibrated.toml")),
        set: vec!["torque_ratio=10".into()],
        no_progress: true,
        ..Default::default()
    }
    .load_params()
    .unwrap()
    .params;
    let mut keys = BallKeys::defaults();
    for (k, v) in [
        ("race_locked", 1.0),
        ("race_translation", 0.0),
        ("kc", p.ring_stiffness()),
        ("kc_exponent", 1.0),
        ("alpha_c", 0.0),
        ("mu_c", p.ring_friction()),
    ] {
        keys.0.insert(k.into(), v);
    }
    let rtol = rotor::DEFAULT_RTOL;
    let spec = RunSpec {
        method: integrator::Method::Dop853,
        settings: integrator::Settings::with_tolerances(rtol, rtol * 1e-2),
        t_end: 60.0,
        window: 20.0,
        chunk: 50.0,
        max_steps: 10_000_000,
    };
    let ring = run_from_rest(&Bearing::Ring.apply(&p), &spec).unwrap();
    let ball = run_from_rest(&Bearing::Ball.apply_with(&p, &keys), &spec).unwrap();
    assert!(ring.touched && ring.first_contact < 40.0, "{ring:?}");
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(1.0),
            "{what}: ring {a}, locked ball {b}"
        );
    };
    close(ring.first_contact, ball.first_contact, "first contact");
    close(ring.pass_time, ball.pass_time, "pass time");
    close(ring.final_speed, ball.final_speed, "final speed");
    close(ring.max_force, ball.max_force, "largest force");
    close(ring.dissipated, ball.dissipated, "dissipated");
    close(ring.max_radius, ball.max_radius, "largest |B|");
    assert_eq!(ball.race_speed, 0.0, "a locked race does not turn");
}

#[test]
fn a_run_past_its_step_cap_is_flagged_not_hung() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("capped.h5");
    common::run_ok(
        common::study(common::bin("bearings"))
            .args(ARGS.split_whitespace())
            .args(["--threads", "1", "--max-steps", "3000", "--out"])
            .arg(&out),
    );
    let f = FileReader::open(&out).unwrap();
    let mut capped = 0;
    for g in GROUPS {
        let status = f.read_i64(&format!("/{g}/status")).unwrap().data;
        let t = f.read_f64(&format!("/{g}/t_reached")).unwrap().data;
        let speed = f.read_f64(&format!("/{g}/final_speed")).unwrap().data;
        for k in 0..status.len() {
            match status[k] {
                0 => {
                    capped += 1;
                    assert!(
                        t[k] < 400.0 && speed[k].is_nan(),
                        "{g}: {} {}",
                        t[k],
                        speed[k]
                    );
                }
                1 => assert_eq!(t[k], 400.0, "{g}"),
                s => panic!("{g}: status {s}"),
            }
        }
    }
    assert!(capped > 0, "no run reached the cap of 3000 steps");
}
