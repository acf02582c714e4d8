//! The ball bearing (`bearing = "ball"`, `data/params/ball-bearing.toml`) through every
//! study that runs the rotor: orbit, fig3, fig6, fig9, basins, regimes, branches,
//! lyapunov, each on a tiny grid or a short run.
//!
//! Oracles: each file is the one the registry documents (`common::assert_schema`) and
//! names the bearing; every state dataset has the system's columns (the rotor's six,
//! then the race's `psi, dpsi` and, with `race_translation`, `xr, dxr, yr, dyr`) and a
//! `columns` attribute naming them; a locked race neither turns nor moves; friction at
//! the bore turns the race the way the rotor turns; in fig6 and fig9 the ball bearing
//! takes the pins' place and the ring alone and the free rotor are not the ball bearing.
//! Bad ball-bearing parameters are refused through the studies with the key, the value
//! and why, no backtrace, and nothing written.

mod common;

use std::path::Path;

use common::{assert_nothing_written, assert_refused, run_ok, study, with_backtraces};
use store::FileReader;

const BALL: &str = "data/params/ball-bearing.toml";
/// The state's columns with race translation (12 states).
const TWELVE: &str = "u,du,v,dv,phi,dphi,psi,dpsi,xr,dxr,yr,dyr";

/// The state dataset `name` of `f`: its rows, after checking that its `columns`
/// attribute is `columns` and its last dimension their number.
fn state_rows(f: &FileReader, name: &str, columns: &str) -> Vec<Vec<f64>> {
    let dim = columns.split(',').count();
    assert_eq!(f.attr_str(name, "columns").unwrap(), columns, "{name}");
    let a = f.read_f64(name).unwrap();
    assert_eq!(*a.shape.last().unwrap(), dim, "{name}: shape {:?}", a.shape);
    a.data.chunks(dim).map(|r| r.to_vec()).collect()
}

/// Runs `name` with `args` (words separated by spaces) and `--out <dir>/<name>.h5`,
/// checks the file against the registry (`optional`: prefixes of datasets it may lack)
/// and that it names the ball bearing; returns its reader.
fn run_study(dir: &Path, name: &str, args: &str, optional: &[&str]) -> FileReader {
    let out = dir.join(format!("{name}.h5"));
    run_ok(
        study(common::bin(name))
            .args(args.split_whitespace())
            .arg("--out")
            .arg(&out),
    );
    common::assert_schema(name, &out, optional);
    let f = FileReader::open(&out).unwrap();
    let bearing = f.attr_str(store::schema::MODEL_PARAMETERS_GROUP, "bearing");
    assert_eq!(bearing.unwrap(), "ball", "{name}");
    f
}

/// One study on the ball bearing: its arguments, the registry's datasets it may lack,
/// and its state datasets with their columns (`tau,` first where a row starts with its
/// time).
struct Case {
    study: &'static str,
    args: &'static str,
    optional: &'static [&'static str],
    states: &'static [(&'static str, &'static str)],
}

/// Short runs without race translation (8 states) from `ball-bearing.toml`, and with it
/// (12 states, slow) where a run is only a few time units; `--set bearing=ball` on the
/// calibrated rotor for the gap axis of `regimes` (`bb_clearance` left to `R0 - lp`).
const CASES: &[Case] = &[
    Case {
        study: "orbit",
        args: "--params data/params/ball-bearing.toml --t-end 20 --samples 20 --no-plot",
        optional: &[],
        states: &[
            ("/events/state", TWELVE),
            ("/final_state", TWELVE),
            ("/samples", "tau,u,du,v,dv,phi,dphi,psi,dpsi,xr,dxr,yr,dyr"),
        ],
    },
    Case {
        study: "fig3",
        args: "--params data/params/ball-bearing.toml --set race_translation=false --n 2 --range 2:3 --no-plot --no-progress",
        optional: &[
            "/sweep/regime",
            "/sweep/period",
            "/sweep/largest_exponent",
            "/sweep/zero_one_k",
            "/sweep/whirl",
        ],
        states: &[],
    },
    Case {
        study: "fig6",
        args: "--params data/params/ball-bearing.toml --set race_translation=false --n 2 --range 2:3 --no-plot --no-progress",
        optional: &["/pinned/"],
        states: &[],
    },
    Case {
        study: "fig9",
        args: "--params data/params/ball-bearing.toml --t-end 60 --samples 10 --no-plot",
        optional: &["/pinned/"],
        states: &[
            (
                "/ball/samples",
                "tau,u,du,v,dv,phi,dphi,psi,dpsi,xr,dxr,yr,dyr",
            ),
            ("/ball/final_state", TWELVE),
            ("/ring_only/final_state", "u,du,v,dv,phi,dphi"),
            ("/free/final_state", "u,du,v,dv,phi,dphi"),
        ],
    },
    Case {
        study: "basins",
        args: "--params data/params/ball-bearing.toml --set race_translation=false --n 2 --no-plot --no-progress",
        optional: &["/continued/"],
        states: &[("/attractors/0/section_points", "u,du,v,dv,dphi,dpsi")],
    },
    Case {
        study: "regimes",
        args: "--set bearing=ball --set race_translation=false --n-torque 2 --n-gap 1 --no-grazing-curve --no-plot --no-progress",
        optional: &["/regimes/whirl_grazing/"],
        states: &[],
    },
    Case {
        study: "branches",
        args: "--params data/params/ball-bearing.toml --set race_translation=false --seeds 2 --range 1.9:2.1 --max-points 4 --threads 1 --no-plot",
        optional: &["/branches/"],
        states: &[],
    },
    Case {
        study: "lyapunov",
        args: "--params data/params/ball-bearing.toml --set race_translation=false --t-total 100 --t-renorm 1 --t-align 20 --transient 50",
        optional: &[],
        states: &[("/section/points", "tau,u,du,v,dv,phi,dphi,psi,dpsi")],
    },
];

#[test]
fn every_study_runs_on_the_ball_bearing_and_names_the_race_columns() {
    let dir = tempfile::tempdir().unwrap();
    for c in CASES {
        let f = run_study(dir.path(), c.study, c.args, c.optional);
        for (name, columns) in c.states {
            let rows = state_rows(&f, name, columns);
            assert!(!rows.is_empty(), "{}: {name} is empty", c.study);
        }
        match c.study {
            "lyapunov" => {
                let sp = f.read_f64("/lyapunov/spectrum").unwrap();
                assert_eq!(sp.shape, vec![8], "one exponent per state");
            }
            "fig6" => {
                // The ball bearing in the pins' place; the ring alone and the free rotor
                // are other bearings: the free rotor never touches anything.
                for g in ["/ball", "/ring_only", "/free"] {
                    let s = f.read_f64(&format!("{g}/mean_speed")).unwrap().data;
                    assert_eq!(s.len(), 2, "{g}");
                }
                assert!(f.read_f64("/pinned/mean_speed").is_err());
                let touched = f.read_i64("/free/touched").unwrap().data;
                assert_eq!(touched, vec![0, 0], "the free rotor touched a bearing");
            }
            "fig9" => {
                let onsets = |g: &str| f.read_f64(&format!("{g}/onsets")).unwrap().data;
                assert!(onsets("/free").is_empty(), "the free rotor hit something");
                assert!(!onsets("/ball").is_empty(), "no impact in the ball bearing");
                // The ring alone is another bearing: its clearance R0 is wider.
                assert_ne!(onsets("/ball"), onsets("/ring_only"));
            }
            "branches" => {
                assert_eq!(f.read_f64("/seeds").unwrap().data, vec![2.0]);
            }
            _ => {}
        }
    }
}

/// `orbit` on the ball bearing without race translation: the race's columns `psi, dpsi`
/// of `/final_state`, from a run of `extra` (words separated by spaces).
fn race_at_the_end(dir: &Path, file: &str, extra: &str) -> Vec<f64> {
    let out = dir.join(file);
    run_ok(
        study(common::bin("orbit"))
            .args(["--params", BALL, "--t-end", "50", "--no-plot"])
            .args(extra.split_whitespace())
            .arg("--out")
            .arg(&out),
    );
    let f = FileReader::open(&out).unwrap();
    let events = state_rows(&f, "/events/state", TWELVE);
    let onsets = f.read_i64("/events/kind").unwrap().data;
    let onsets = onsets
        .iter()
        .filter(|&&k| k == model::EventKind::Onset.code());
    assert!(onsets.count() >= 1, "{extra}: the disk never hits the bore");
    if extra.contains("race_locked=true") {
        // A locked race neither turns nor moves: psi, dpsi, xr, dxr, yr, dyr stay 0 at
        // every event.
        for x in &events {
            assert!(
                x[6..].iter().all(|&v| v == 0.0),
                "{extra}: race state {x:?}"
            );
        }
    }
    state_rows(&f, "/final_state", TWELVE).concat()[6..].to_vec()
}

#[test]
fn a_locked_race_stays_at_rest_and_friction_turns_a_free_one() {
    let dir = tempfile::tempdir().unwrap();
    let locked = race_at_the_end(dir.path(), "locked.h5", "--set race_locked=true");
    assert!(locked.iter().all(|&v| v == 0.0), "locked race: {locked:?}");
    // From rest at T/Ta = 5 the disk reaches the bore and its friction (mu_c = 0.2)
    // turns the race the way the rotor turns, against the race's drag.
    let free = race_at_the_end(dir.path(), "free.h5", "");
    assert!(free[1] > 0.0, "race speed {} at the end", free[1]);
    assert!(free[0] > 0.0, "race angle {}", free[0]);
}

/// Bad ball-bearing parameters through the studies: `study` with `--params BALL` and
/// `args` (no word holds a space) is refused naming every needle.
const REFUSALS: &str = r#"
fig3     --set n_balls=0           => n_balls | 0 | whole number of balls
fig3     --set kc=-1               => kc | -1 | stiffness must be positive
fig3     --set kb=-1               => kb | -1 | must not be negative
fig3     --set ball_ratio=1        => ball_ratio | 1 | smaller than the pitch diameter
fig3     --set bb_clearance=-0.1   => bb_clearance | -0.1 | must be positive
orbit    --t-end 1 --set n_balls=0         => n_balls | 0 | whole number of balls
orbit    --t-end 1 --set kc=-1             => kc | -1 | stiffness must be positive
orbit    --t-end 1 --set kb=-1             => kb | -1 | must not be negative
orbit    --t-end 1 --set ball_ratio=1      => ball_ratio | 1 | smaller than the pitch diameter
orbit    --t-end 1 --set bb_clearance=-0.1 => bb_clearance | -0.1 | must be positive
basins   --n 2 --set n_balls=0     => n_balls | 0 | whole number of balls
basins   --n 2 --set kc=-1         => kc | -1 | stiffness must be positive
fig6     --n 2 --set ball_ratio=1  => ball_ratio | 1 | smaller than the pitch diameter
fig9     --set bb_clearance=-0.1   => bb_clearance | -0.1 | must be positive
lyapunov --set kb=-1               => kb | -1 | must not be negative
regimes  --quick                   => bb_clearance = 2.909 | is given | gap axis lp | R0 - lp
basins   --n 2 --gap-range 1:2     => bb_clearance = 2.909 | is given | gap axis lp | R0 - lp
"#;

#[test]
fn bad_ball_bearing_parameters_are_refused_through_the_studies() {
    for line in REFUSALS.lines().filter(|l| !l.trim().is_empty()) {
        let (call, expect) = line.split_once(" => ").unwrap();
        let mut words = call.split_whitespace();
        let name = words.next().unwrap();
        let args: Vec<&str> = words.collect();
        let needles: Vec<&str> = expect.split(" | ").map(str::trim).collect();
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("sub").join("out.h5");
        let what = format!("{name} --params {BALL} {}", args.join(" "));
        let o = with_backtraces(common::bin(name))
            .args(["--params", BALL])
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_refused(&what, &o, 1, &needles);
        assert_nothing_written(&what, dir.path());
    }
}
