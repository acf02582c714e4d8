//! What the `ta` study writes: the parameters of the criterion and the bisection, every
//! run, and the thresholds of a set of cases. The computation is [`rotor::ta`].

use std::path::Path;

use anyhow::{Context, Result};
use integrator::Method;
use plot::{Figure, LegendPosition, Line, Panel, Scatter, palette};
use rotor::ta::{
    Bisection, Criterion, DAMPING_KAPPAS, KAPPAS, Passage, Survey, Threshold, Verdict,
};
use store::{EnumMapping, FileWriter, Parameter};

use crate::cli::LoadedParams;

/// The columns of `/runs` (`output::put_table` rows), one value per run.
const RUNS: [&str; 9] = [
    "r [1] torque ratio T/Ta of the run",
    "t_pass [1/omega] time the speed first reached the pass speed eta_p (NaN: never)",
    "peak_radius [eps] peak whirl radius sqrt(u^2+v^2) up to t_pass (whole run if never)",
    "max_speed [omega] largest speed of the run",
    "window_min_speed [omega] least speed in the confirmation window (NaN: not reached)",
    "capture_max_speed [omega] largest speed over the capture window (NaN: passed)",
    "speed_end [omega] speed at the end",
    "t_end [1/omega] time the run ended",
    "t_limit [1/omega] time limit of the run",
];

/// The columns of a group of thresholds, one value per case.
const THRESHOLDS: [&str; 8] = [
    "coefficient [1] T_min / kappa^(4/3) = 1.3 r_min (bracket midpoint)",
    "coefficient_lo [1] lower end of the bracket (captured), 1.3 r_lo",
    "coefficient_hi [1] upper end of the bracket (passed), 1.3 r_hi",
    "ratio [1] T_min / Ta = r_min",
    "zeta [1] damping ratio zeta",
    "peak_radius [eps] peak whirl radius during passage of the run at r_hi",
    "t_pass [1/omega] passage time (speed reaches pass_speed) of the run at r_hi",
    "n_runs [1] runs made by the bisection",
];

/// A new output file with the model, solver and `/parameters/ta` (criterion, bisection).
pub fn open(
    path: &Path,
    loaded: &LoadedParams,
    crit: &Criterion,
    bis: &Bisection,
) -> Result<FileWriter> {
    let mut w = crate::output::create(path, loaded, Method::Dop853, &crit.settings())?;
    let mut ps = crate::output::ta_criterion_parameters(crit);
    let stop = "bisection stops when r_hi - r_lo < rel_tol r_hi";
    ps.push(Parameter::new("rel_tol", bis.rel_tol, "1", stop));
    let start = "initial bracket [g/(1+w), g(1+w)] about the reduced-system guess g";
    ps.push(Parameter::new("half_width", bis.half_width, "1", start));
    w.write_parameters("/parameters/ta", &ps)?;
    Ok(w)
}

/// Every run of every case, flattened, with the case index (`/runs`), and the cases'
/// `(kappa, zeta)` (`/cases`).
pub fn write_runs(w: &mut FileWriter, cases: &[Threshold]) -> Result<()> {
    let runs: Vec<(usize, &Passage)> = cases
        .iter()
        .enumerate()
        .flat_map(|(i, t)| t.runs.iter().map(move |r| (i, r)))
        .collect();
    let n = runs.len();
    let case: Vec<i64> = runs.iter().map(|(i, _)| *i as i64).collect();
    w.put(
        "/runs/case",
        &case,
        &[n],
        "1",
        "index of the case (row of /cases)",
    )?;
    let mapping = EnumMapping::parse(Verdict::mapping())?;
    let verdicts: Vec<i64> = runs.iter().map(|(_, r)| r.verdict.code()).collect();
    w.write_enum("/runs/verdict", &verdicts, &[n], &mapping)?;
    w.set_attr("/runs/verdict", "description", "outcome of the run")?;
    let col = |f: fn(&Passage) -> f64| runs.iter().map(|(_, r)| f(r)).collect();
    let columns = [
        col(|r| r.r),
        col(|r| r.t_pass),
        col(|r| r.peak_radius),
        col(|r| r.max_speed),
        col(|r| r.window_min_speed),
        col(|r| r.capture_max_speed),
        col(|r| r.speed_end),
        col(|r| r.t_end),
        col(|r| r.t_limit),
    ];
    crate::output::put_table(w, "/runs", &[n], &RUNS, &columns)?;
    let kz: Vec<f64> = cases.iter().flat_map(|t| [t.kappa, t.zeta]).collect();
    w.write_f64("/cases", &kz, &[cases.len(), 2])?;
    w.set_attr("/cases", "columns", "kappa,zeta")?;
    w.set_unit("/cases", "1", "(kappa, zeta) of every case")?;
    Ok(())
}

/// The threshold columns of `ths` under `group`, of shape `shape`.
pub fn write_thresholds(
    w: &mut FileWriter,
    group: &str,
    ths: &[Threshold],
    shape: &[usize],
) -> Result<()> {
    let col = |f: fn(&Threshold) -> f64| ths.iter().map(f).collect();
    let columns = [
        col(|t| t.coefficient()),
        col(|t| t.coefficient_bracket().0),
        col(|t| t.coefficient_bracket().1),
        col(|t| t.ratio()),
        col(|t| t.zeta),
        col(|t| t.passed.peak_radius),
        col(|t| t.passed.t_pass),
        col(|t| t.runs.len() as f64),
    ];
    crate::output::put_table(w, group, shape, &THRESHOLDS, &columns)
}

/// The figure (`stem.png`, `stem.svg`): the undamped coefficient against `kappa`, and the
/// damped coefficients against `zeta_hat` over the reduced system's curve.
pub fn figure(s: &Survey, stem: &Path) -> Result<()> {
    let (sweep, damped, zeta_hats, reduced) = (&s.sweep, &s.damped, &s.zeta_hats, &s.reduced);
    let kpts: Vec<(f64, f64)> = sweep.iter().map(|t| (t.kappa, t.coefficient())).collect();
    let (kmin, kmax) = (KAPPAS[0] / 1.5, KAPPAS[KAPPAS.len() - 1] * 1.5);
    let dots = Scatter::new(kpts.clone()).color(palette(0)).size(6.0);
    let left = Panel::new()
        .title("undamped (zeta = 0), from rest")
        .x_label("kappa = eps/Rg (log scale)")
        .y_label("T_min / kappa^(4/3)  [m Rg^2 omega^2]")
        .x_log()
        .x_range(kmin, kmax)
        .line(
            Line::new(vec![(kmin, reduced[0]), (kmax, reduced[0])])
                .color(palette(7))
                .label(format!("kappa -> 0 limit (slow system) {:.4}", reduced[0])),
        )
        .line(
            Line::new(vec![(kmin, 1.3), (kmax, 1.3)])
                .color(palette(2))
                .label("paper, Eq. 7: 1.3"),
        )
        .line(Line::new(kpts.clone()).color(palette(0)))
        .scatter(dots.label("full equations, bisection"))
        .legend(LegendPosition::BottomLeft);
    let n = zeta_hats.len();
    let mut right = Panel::new()
        .title("damped: one curve for small kappa")
        .x_label("zeta_hat = zeta kappa^(-2/3)")
        .y_label("T_min / kappa^(4/3)  [m Rg^2 omega^2]")
        .line(
            Line::from_xy(zeta_hats, reduced)
                .color(palette(7))
                .label("kappa -> 0 (slow system)"),
        );
    for (i, k) in DAMPING_KAPPAS.iter().enumerate() {
        let pts: Vec<(f64, f64)> = damped[i * n..(i + 1) * n]
            .iter()
            .map(|t| (t.zeta_hat(), t.coefficient()))
            .collect();
        right = right.scatter(
            Scatter::new(pts)
                .color(palette(i))
                .size(if i == 0 { 7.0 } else { 4.0 })
                .label(format!("kappa = {k}")),
        );
    }
    right = right.legend(LegendPosition::TopRight);
    Figure::new(1500, 650)
        .title("Least constant torque to pass the critical speed (contact-free rotor)")
        .grid(1, 2)
        .panel(left)
        .panel(right)
        .save(stem)
        .with_context(|| format!("saving the figure {}", stem.display()))?;
    Ok(())
}
