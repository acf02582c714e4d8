//! What the `calibrate` study writes: every evaluation, the landscape and the
//! sensitivities (`calibrate.h5`), and the landscape figure. The calibration itself is
//! [`rotor::calibrate`].

use std::path::{Path, PathBuf};

use anyhow::Result;
use plot::{Color, Figure, LegendPosition, Panel, Scatter};
use rotor::calibrate::{
    Calibration, CalibrationResult, Evaluation, Phase, TARGET_LOWER, TARGET_UPPER,
};
use store::FileWriter;
use store::schema::ENUM_MAPPING_ATTR;

use crate::cli::LoadedParams;

/// The evaluations' threshold and objective columns (`output::put_table` rows).
const EVALUATIONS: [&str; 3] = [
    "upper [Ta] upper threshold: least T/Ta above which runs from rest never touch a pin",
    "lower [Ta] lower threshold: T/Ta below which runs never touch a pin and stay subcritical",
    "objective [1] ln(upper/27.5)^2 + ln(lower/1.5)^2, or the penalty",
];
/// The landscape's columns, each `[kappa, cq_hat]`.
const LANDSCAPE: [&str; 3] = [
    "objective [1] objective [kappa, cq_hat]",
    "upper [Ta] upper threshold [kappa, cq_hat]",
    "lower [Ta] lower threshold [kappa, cq_hat]",
];
/// The sensitivity's columns, one row per parameter and factor.
const SENSITIVITY: [&str; 3] = [
    "factor [1] factor applied to the parameter",
    "upper [Ta] upper threshold of the moved set",
    "lower [Ta] lower threshold of the moved set",
];

/// A column of the evaluations: `f(e)` for every evaluation `e`.
fn col<T>(evals: &[Evaluation], f: impl Fn(&Evaluation) -> T) -> Vec<T> {
    evals.iter().map(f).collect()
}

/// Write `calibrate.h5` at `path` (atomically); returns the path written.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    cal: &Calibration,
    r: &CalibrationResult,
    seed: u64,
) -> Result<PathBuf> {
    let mut w: FileWriter = crate::output::create(path, loaded, cal.method, &cal.settings)?;
    let evals = &r.evaluations;
    let (n, nf) = (evals.len(), cal.free.len());
    let keys: Vec<String> = cal.free.iter().map(|f| f.key.clone()).collect();
    let values: Vec<f64> = evals.iter().flat_map(|e| e.values.clone()).collect();
    let described = "values of the free parameters, columns as attribute `columns`";
    w.put("/evaluations/values", &values, &[n, nf], "1", described)?;
    w.set_attr("/evaluations/values", "columns", keys.join(","))?;
    let model: Vec<f64> = evals.iter().flat_map(|e| e.model).collect();
    let described = "kappa, cq_hat, zeta, kp, mu of the evaluated set (NaN if rejected)";
    w.put("/evaluations/model", &model, &[n, 5], "1", described)?;
    w.set_attr("/evaluations/model", "columns", "kappa,cq_hat,zeta,kp,mu")?;
    let columns = [
        col(evals, |e| e.upper),
        col(evals, |e| e.lower),
        col(evals, |e| e.objective),
    ];
    crate::output::put_table(&mut w, "/evaluations", &[n], &EVALUATIONS, &columns)?;
    let mapping = "0=landscape,1=search,2=sensitivity";
    w.write_i64("/evaluations/phase", &col(evals, |e| e.phase as i64), &[n])?;
    w.set_attr("/evaluations/phase", ENUM_MAPPING_ATTR, mapping)?;
    let penalised = col(evals, |e| i64::from(e.penalised));
    w.write_i64("/evaluations/penalised", &penalised, &[n])?;
    let described =
        "1 if the candidate was rejected and given the penalty (reason in /evaluations/reasons)";
    w.set_attr("/evaluations/penalised", "description", described)?;
    let status: Vec<i64> = evals.iter().flat_map(|e| e.status).collect();
    w.write_i64("/evaluations/bracket", &status, &[n, 2])?;
    let mapping = "0=found,1=below_range,2=above_range,-1=failed";
    w.set_attr("/evaluations/bracket", ENUM_MAPPING_ATTR, mapping)?;
    w.set_attr("/evaluations/bracket", "columns", "upper,lower")?;
    let changes: Vec<i64> = evals.iter().flat_map(|e| e.changes).collect();
    w.write_i64("/evaluations/scan_changes", &changes, &[n, 2])?;
    let described =
        "changes of the predicate along each scan grid (1: monotone), columns upper,lower";
    w.set_attr("/evaluations/scan_changes", "description", described)?;
    w.write_i64("/evaluations/runs", &col(evals, |e| e.runs as i64), &[n])?;
    w.set_attr("/evaluations/runs", "description", "runs from rest made")?;
    let reasons: Vec<String> = evals
        .iter()
        .enumerate()
        .filter(|(_, e)| !e.reason.is_empty())
        .map(|(i, e)| format!("{i}: {}", e.reason))
        .collect();
    w.set_attr("/evaluations", "reasons", reasons.join("\n"))?;
    if !r.landscape.is_empty() {
        let (ka, ca) = &r.axes;
        for (key, axis) in [("kappa", ka), ("cq_hat", ca)] {
            let description = format!("{key} axis of the landscape");
            let path = format!("/landscape/{key}");
            w.put(&path, axis, &[axis.len()], "1", &description)?;
        }
        let l = &r.landscape;
        let columns = [
            col(l, |e| e.objective),
            col(l, |e| e.upper),
            col(l, |e| e.lower),
        ];
        let shape = [ka.len(), ca.len()];
        crate::output::put_table(&mut w, "/landscape", &shape, &LANDSCAPE, &columns)?;
    }
    if !r.sensitivity.is_empty() {
        let s = &r.sensitivity;
        let keys: Vec<&str> = s.iter().map(|s| s.key.as_str()).collect();
        let columns = [
            s.iter().map(|s| s.factor).collect(),
            s.iter().map(|s| s.evaluation.upper).collect(),
            s.iter().map(|s| s.evaluation.lower).collect(),
        ];
        crate::output::put_table(&mut w, "/sensitivity", &[s.len()], &SENSITIVITY, &columns)?;
        w.set_attr("/sensitivity/factor", "parameters", keys.join(","))?;
    }
    let best = &r.best;
    w.set_attr("/", "seed", seed as i64)?;
    w.set_attr("/", "target_upper", TARGET_UPPER)?;
    w.set_attr("/", "target_lower", TARGET_LOWER)?;
    w.set_attr("/", "best_upper", best.upper)?;
    w.set_attr("/", "best_lower", best.lower)?;
    w.set_attr("/", "best_objective", best.objective)?;
    w.set_attr("/", "best_values", best.values.clone())?;
    w.set_attr("/", "nelder_mead_iterations", r.search.iterations as i64)?;
    w.set_attr("/", "nelder_mead_termination", r.search.termination.clone())?;
    w.set_attr("/", "threshold_method", cal.options.method())?;
    w.set_attr("/", "bounds", cal.bounds("; "))?;
    Ok(w.commit()?)
}

/// Colour of an objective value: log10 from 1e-3 (dark blue) through teal (1e-1) to 1e1
/// (yellow).
fn shade(j: f64) -> Color {
    let s = ((j.max(1e-3).log10() + 3.0) / 4.0).clamp(0.0, 1.0);
    let mix = |a: [f64; 3], b: [f64; 3], t: f64| {
        let c = |i: usize| (a[i] + (b[i] - a[i]) * t) as u8;
        Color::rgb(c(0), c(1), c(2))
    };
    let (lo, mid, hi) = (
        [20.0, 20.0, 110.0],
        [30.0, 150.0, 140.0],
        [250.0, 230.0, 40.0],
    );
    if s < 0.5 {
        mix(lo, mid, 2.0 * s)
    } else {
        mix(mid, hi, 2.0 * s - 1.0)
    }
}

/// The landscape figure (`stem.png`, `stem.svg`): the grid coloured by the objective, the
/// Nelder-Mead evaluations and the best point, over `kappa` x `cq_hat`.
pub fn draw(cal: &Calibration, r: &CalibrationResult, stem: &Path) -> Result<()> {
    let ik = cal.free.iter().position(|f| f.key == "kappa").unwrap_or(0);
    let ic = cal.free.iter().position(|f| f.key == "cq_hat").unwrap_or(1);
    let pts = |es: &[&Evaluation]| -> Vec<(f64, f64)> {
        es.iter().map(|e| (e.values[ik], e.values[ic])).collect()
    };
    let land: Vec<&Evaluation> = r.landscape.iter().collect();
    let colors = land.iter().map(|e| shade(e.objective)).collect();
    let search: Vec<&Evaluation> = r
        .evaluations
        .iter()
        .filter(|e| e.phase == Phase::Search && !e.penalised)
        .collect();
    let f = &cal.free;
    let panel = Panel::new()
        .title("Objective ln(up/27.5)^2 + ln(lo/1.5)^2: dark blue <= 1e-3, teal 1e-1, yellow >= 10")
        .x_label("kappa")
        .y_label("cq_hat")
        .x_log()
        .y_log()
        .x_range(f[ik].lo * 0.9, f[ik].hi * 1.1)
        .y_range(f[ic].lo * 0.9, f[ic].hi * 1.1)
        .scatter(
            Scatter::new(pts(&land))
                .colors(colors)
                .size(9.0)
                .label("landscape grid"),
        )
        .scatter(
            Scatter::new(pts(&search))
                .color(Color::BLUE)
                .size(3.0)
                .label("Nelder-Mead evaluations"),
        )
        .scatter(
            Scatter::new(pts(&[&r.best]))
                .color(Color::RED)
                .size(8.0)
                .label("best"),
        )
        .legend(LegendPosition::TopRight);
    let mut fig = Figure::new(1000, 800);
    fig.push(panel);
    fig.save(stem)?;
    Ok(())
}
