//! A bearing with states of its own through the studies: the turning race
//! (`data/params/turning_race.toml`, states `psi, psi'` after the rotor's six) run by
//! `orbit`, `fig3 --quick`, `basins --n 10` and one `branches` seed.
//!
//! Oracles: every state dataset has the system's eight columns and a `columns`
//! attribute naming them; `/parameters/model` names the bearing; friction spins the
//! race the way the rotor turns; without drive and damping the angular momentum about
//! the bearing's axis,
//!
//! ```text
//!     L = G x G' + phi'/k + race_inertia psi'/k,     G = B + (cos phi, sin phi),
//! ```
//!
//! is the same at every logged event as in the initial state (the contact forces are
//! internal, the shaft force central); the race has no pins, so every steady impact of
//! `fig3` is on the ring (contact `-1`); the default bearing still writes the six
//! rotor columns.

mod common;

use std::path::Path;

use common::{run_ok, study};
use store::FileReader;

const RACE: &str = "data/params/turning_race.toml";
const EIGHT: &str = "u,du,v,dv,phi,dphi,psi,dpsi";
const SIX: &str = "u,du,v,dv,phi,dphi";

/// The state dataset `name` of `f`: its rows, after checking that it has `columns`
/// columns and names them in its `columns` attribute.
fn state_rows(f: &FileReader, name: &str, columns: &str) -> Vec<Vec<f64>> {
    let dim = columns.split(',').count();
    assert_eq!(f.attr_str(name, "columns").unwrap(), columns, "{name}");
    let a = f.read_f64(name).unwrap();
    assert_eq!(*a.shape.last().unwrap(), dim, "{name}: shape {:?}", a.shape);
    a.data.chunks(dim).map(|r| r.to_vec()).collect()
}

fn bearing(f: &FileReader) -> String {
    f.attr_str(store::schema::MODEL_PARAMETERS_GROUP, "bearing")
        .unwrap()
}

/// `L` of the disk and the race about the bearing's axis (`race_inertia` in `m Rg^2`).
fn angular_momentum(k: f64, race_inertia: f64, x: &[f64]) -> f64 {
    let (s, c) = x[4].sin_cos();
    let (gx, gy) = (x[0] + c, x[2] + s);
    let (dgx, dgy) = (x[1] - x[5] * s, x[3] + x[5] * c);
    gx * dgy - gy * dgx + x[5] / k + race_inertia * x[7] / k
}

/// Runs the study `name` with `args` (words separated by spaces), then `--no-plot --out
/// <dir>/<name>.h5`, from the workspace root; returns what it printed and its file.
fn run_study(dir: &Path, name: &str, args: &str) -> (String, FileReader) {
    let out = dir.join(format!("{name}.h5"));
    let mut cmd = study(common::bin(name));
    cmd.args(args.split_whitespace())
        .args(["--no-plot", "--out"])
        .arg(&out);
    let said = common::text(&run_ok(&mut cmd));
    (said, FileReader::open(&out).unwrap())
}

/// [`run_study`] on the turning race (`--params RACE` first), checking that the file
/// names the bearing.
fn on_the_race(dir: &Path, name: &str, args: &str) -> (String, FileReader) {
    let (said, f) = run_study(dir, name, &format!("--params {RACE} {args}"));
    assert_eq!(bearing(&f), "turning_race");
    (said, f)
}

#[test]
fn orbit_on_the_turning_race_conserves_the_angular_momentum_and_spins_the_race() {
    let dir = tempfile::tempdir().unwrap();
    // A spinning disk whirling out to the race's bore, the race at rest; no drive, no
    // damping.
    let set = "--set zeta=0 --set cq_hat=0 --set torque_ratio=0 --set mu=0.3 --set dphi0=3";
    let args = format!("--t-end 300 --samples 300 --rtol 1e-12 --atol 1e-14 {set} --set du0=1");
    let (_, f) = on_the_race(dir.path(), "orbit", &args);
    let get = |key: &str| {
        f.attr_f64(store::schema::MODEL_PARAMETERS_GROUP, key)
            .unwrap()
    };
    let (k, inertia) = (get("kappa").powi(2), get("race_inertia"));
    assert_eq!(inertia, 0.1, "the file's race inertia");
    let events = state_rows(&f, "/events/state", EIGHT);
    let last = state_rows(&f, "/final_state", EIGHT).concat();
    let samples = state_rows(&f, "/samples", &format!("tau,{EIGHT}"));
    assert_eq!(samples.len(), 301);
    let onsets = f
        .read_i64("/events/kind")
        .unwrap()
        .data
        .iter()
        .filter(|&&c| c == model::EventKind::Onset.code())
        .count();
    assert!(onsets >= 5, "the disk must hit the bore ({onsets} onsets)");
    // The initial state: dphi0 = 3, du0 = 1, the rest 0.
    let l0 = angular_momentum(k, inertia, &[0.0, 1.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0]);
    let worst = events
        .iter()
        .chain(std::iter::once(&last))
        .map(|x| (angular_momentum(k, inertia, x) - l0).abs())
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-8 * l0.abs().max(1.0), "|L - L0| up to {worst:e}");
    // Friction spins the race the way the disk turns, and the race has turned.
    assert!(last[5] > 0.0, "rotor speed {}", last[5]);
    assert!(last[7] > 1e-3, "race speed {} (rotor {})", last[7], last[5]);
    assert!(last[6] > 0.0, "race angle {}", last[6]);
    // The samples are the same trajectory: the last sample is the final state.
    let end = samples.last().unwrap();
    assert_eq!(end[0], 300.0);
    for (a, b) in end[1..].iter().zip(&last) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn the_default_bearing_still_writes_the_six_rotor_columns() {
    let dir = tempfile::tempdir().unwrap();
    let args = "--set torque_ratio=14.45 --t-end 100 --samples 10";
    let (_, f) = run_study(dir.path(), "orbit", args);
    assert_eq!(bearing(&f), "pins");
    let events = state_rows(&f, "/events/state", SIX);
    assert!(!events.is_empty());
    assert_eq!(state_rows(&f, "/final_state", SIX).len(), 1);
    state_rows(&f, "/samples", &format!("tau,{SIX}"));
}

#[test]
fn fig3_quick_on_the_turning_race_hits_only_the_ring() {
    let dir = tempfile::tempdir().unwrap();
    let args = "--quick --no-progress --threads 2";
    let (_, f) = on_the_race(dir.path(), "fig3", args);
    let r = f.read_f64("/sweep/torque_ratio").unwrap().data;
    assert_eq!(r.len(), 80);
    let contact = f.read_i64("/impacts/contact").unwrap().data;
    assert!(contact.iter().all(|&c| c == -1), "no pins: {contact:?}");
    let status = f.read_i64("/sweep/status").unwrap().data;
    assert!(status.iter().all(|&s| s >= 0), "failed runs: {status:?}");
}

#[test]
fn basins_on_the_turning_race_label_every_cell() {
    let dir = tempfile::tempdir().unwrap();
    let args = "--n 10 --x-range=-3:3 --y-range=-3:3 --no-progress --threads 2";
    let (_, f) = on_the_race(dir.path(), "basins", args);
    let labels = f.read_i64("/basins/labels").unwrap();
    assert_eq!(labels.shape, vec![10, 10]);
    let fractions = f.read_f64("/basins/fractions").unwrap().data;
    let unresolved = f.attr_f64("/basins", "unresolved_fraction").unwrap();
    let total: f64 = fractions.iter().sum::<f64>() + unresolved;
    assert!((total - 1.0).abs() < 1e-12, "fractions sum to {total}");
    for (i, _) in fractions.iter().enumerate() {
        let pts = f
            .read_f64(&format!("/attractors/{i}/section_points"))
            .unwrap();
        assert_eq!(pts.shape[1], 6);
        assert_eq!(
            f.attr_str(&format!("/attractors/{i}/section_points"), "columns")
                .unwrap(),
            "u,du,v,dv,dphi,dpsi"
        );
    }
    assert!(
        labels
            .data
            .iter()
            .all(|&l| l >= -1 && l < fractions.len() as i64)
    );
}

/// One `branches` seed on the race completes and writes a file naming the bearing. It
/// finds no branch: the race's angle `psi` is a cyclic coordinate (the bore is round), so
/// an orbit that repeats in the rotor's states and `psi'` drifts in `psi`, and at rest in
/// the race `psi` is a neutral direction of the section map (a multiplier exactly 1):
/// Newton on the full section map is singular. The seed's failure is reported, the run
/// does not abort, and the file holds the seed and no branch.
#[test]
fn a_branches_seed_on_the_turning_race_completes_and_reports_its_seed() {
    let dir = tempfile::tempdir().unwrap();
    let args = "--seeds 2 --range 1.9:2.1 --max-points 4 --threads 1";
    let (said, f) = on_the_race(dir.path(), "branches", args);
    assert!(said.contains("seed 2: torque_ratio = 2: "), "{said}");
    assert_eq!(f.read_f64("/seeds").unwrap().data, vec![2.0]);
    assert_eq!(f.attr_i64("/", "n_branches").unwrap(), 0);
}
