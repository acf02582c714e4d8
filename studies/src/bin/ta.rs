//! `ta`: the least constant torque that takes the contact-free rotor from rest through
//! its critical speed, against the paper's `Ta = 1.3 kappa^(4/3)` (Eq. 7).
//!
//! ```text
//! cargo run --release -p studies --bin ta -- [--quick] [--out FILE.h5]
//! cargo run --release -p studies --bin ta -- --set kappa=0.01 [--set zeta=0] --out FILE.h5
//! ```
//!
//! Full mode (no `--set`): the undamped threshold for `kappa` in {0.003, 0.01, 0.03, 0.1},
//! and, for `kappa` in {0.003, 0.01}, its dependence on `zeta_hat = zeta kappa^(-2/3)` from
//! 0 to 1.5 (step 0.1, or 0.25 with `--quick`). Writes `data/out/ta.h5` and the figure
//! `data/out/ta.png` / `.svg` beside it.
//!
//! Single-case mode (any `--set`): the case `kappa`, `zeta` only (zeta defaults to 0, the
//! study's rotor; a `--params` file given explicitly supplies its own). The bearing is
//! always removed, the drag must be zero and the start at rest. Writes the root
//! attributes `threshold_coefficient` (`T_min / kappa^(4/3)`) and `threshold_ratio`
//! (`T_min / Ta`) and prints `threshold_coefficient = X` last.
//!
//! The passage criterion, the time limit and the bisection checks are documented in
//! [`rotor::ta`].

use std::path::Path;

use anyhow::{Context, Result};
use clap::Parser;
use integrator::Method;
use model::Params;
use plot::{Figure, LegendPosition, Line, Panel, Scatter, palette};
use rayon::prelude::*;
use rotor::ta::{
    Bisection, Criterion, Threshold, Verdict, find_threshold, reduced_threshold, zeta_from_hat,
    zeta_hat,
};
use store::{EnumMapping, FileWriter, Parameter};
use studies::cli::{CommonArgs, LoadedParams, output_path};

/// Least passing torque of the contact-free rotor (paper, Eq. 7).
#[derive(Parser, Debug)]
#[command(version, about)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/ta.h5; the figure goes beside it in full mode)")))]
#[command(mut_arg("quick", |a| a.help("Coarser zeta_hat grid (step 0.25 instead of 0.1)")))]
#[command(mut_arg("no_plot", |a| a.help("Do not render the figure")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// Relative tolerance of the bisection on r = T/Ta.
    #[arg(long, default_value_t = 1e-4, value_name = "TOL")]
    rel_tol: f64,
}

/// Eccentricity ratios of the undamped sweep.
const KAPPAS: [f64; 4] = [0.003, 0.01, 0.03, 0.1];
/// Eccentricity ratios of the damping sweep (the "small kappa" of the collapse).
const DAMPING_KAPPAS: [f64; 2] = [0.003, 0.01];
/// Largest scaled damping.
const ZETA_HAT_MAX: f64 = 1.5;
/// Relative tolerance of the reduced-system bisection that seeds the brackets.
const REDUCED_TOL: f64 = 1e-6;

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common.refuse("ta", &["--fresh", "--range"])?;
    cli.common.init_threads()?;
    anyhow::ensure!(
        cli.rel_tol.is_finite() && cli.rel_tol > 0.0 && cli.rel_tol < 0.1,
        "--rel-tol must lie in (0, 0.1), got {}",
        cli.rel_tol
    );
    let crit = Criterion::default();
    let bis = Bisection {
        rel_tol: cli.rel_tol,
        ..Bisection::default()
    };
    if cli.common.set.is_empty() {
        full(&cli, &crit, &bis)
    } else {
        single(&cli, &crit, &bis)
    }
}

/// The study's parameters: the explicit `--params` file or the undamped rotor, then the
/// overrides, then the bearing removed; drag and a non-rest start are refused.
fn study_params(common: &CommonArgs) -> Result<LoadedParams> {
    let (mut p, source) = match &common.params {
        Some(path) => (Params::from_toml_file(path)?, path.display().to_string()),
        None => (
            Params {
                zeta: 0.0,
                cq_hat: 0.0,
                ..Params::baseline()
            },
            "ta study rotor (baseline with zeta = 0, cq_hat = 0)".to_string(),
        ),
    };
    p.apply_overrides(&common.set)
        .with_context(|| format!("--set, on the parameters of {source}"))?;
    anyhow::ensure!(
        p.cq_hat == 0.0,
        "the ta study is defined without drag: cq_hat must be 0, got {}",
        p.cq_hat
    );
    if let Some((i, x)) = p.initial.iter().enumerate().find(|(_, x)| **x != 0.0) {
        anyhow::bail!(
            "the ta study starts from rest: {} must be 0, got {x}",
            model::state::NAMES[i]
        );
    }
    let p = rotor::ta::contact_free_params(p.kappa, p.zeta, 1.0)?;
    Ok(LoadedParams { params: p, source })
}

fn guess_for(kappa: f64, zeta: f64) -> Result<f64> {
    let zh = zeta_hat(kappa, zeta);
    let c = reduced_threshold(zh, REDUCED_TOL)
        .with_context(|| format!("reduced system at zeta_hat = {zh}"))?;
    Ok(c / model::params::TA_COEFFICIENT)
}

fn single(cli: &Cli, crit: &Criterion, bis: &Bisection) -> Result<()> {
    let loaded = study_params(&cli.common)?;
    let (kappa, zeta) = (loaded.params.kappa, loaded.params.zeta);
    let guess = guess_for(kappa, zeta)?;
    let th = find_threshold(kappa, zeta, guess, crit, bis)?;
    let path = output_path(cli.common.out.as_deref(), "ta")?;
    let mut w = open(&path, &loaded, crit, bis)?;
    w.set_attr("/", "mode", "single")?;
    w.set_attr("/", "threshold_coefficient", th.coefficient())?;
    w.set_attr("/", "threshold_ratio", th.ratio())?;
    let (clo, chi) = th.coefficient_bracket();
    w.set_attr("/", "coefficient_lo", clo)?;
    w.set_attr("/", "coefficient_hi", chi)?;
    w.set_attr("/", "ratio_lo", th.r_lo)?;
    w.set_attr("/", "ratio_hi", th.r_hi)?;
    w.set_attr("/", "zeta_hat", th.zeta_hat())?;
    w.set_attr("/", "peak_radius", th.passed.peak_radius)?;
    w.set_attr("/", "t_pass", th.passed.t_pass)?;
    write_runs(&mut w, std::slice::from_ref(&th))?;
    let written = w.commit()?;
    println!(
        "ta: kappa = {kappa}, zeta = {zeta} (zeta_hat = {:.4}): r in [{:.6}, {:.6}] after {} runs, peak whirl radius {:.2} -> {}",
        th.zeta_hat(),
        th.r_lo,
        th.r_hi,
        th.runs.len(),
        th.passed.peak_radius,
        written.display()
    );
    if let Some(sn) = rotor::ta::saddle_node(kappa, zeta) {
        println!(
            "saddle-node of the steady whirl: r_sn = {:.6} at speed {:.6}",
            sn.torque / model::params::minimum_torque(kappa),
            sn.speed
        );
    }
    println!("threshold_ratio = {:.6}", th.ratio());
    println!("threshold_coefficient = {:.6}", th.coefficient());
    Ok(())
}

fn open(
    path: &Path,
    loaded: &LoadedParams,
    crit: &Criterion,
    bis: &Bisection,
) -> Result<FileWriter> {
    let mut w = studies::output::create(path, loaded, Method::Dop853, &crit.settings())?;
    let mut ps = studies::output::ta_criterion_parameters(crit);
    ps.push(Parameter::new(
        "rel_tol",
        bis.rel_tol,
        "1",
        "bisection stops when r_hi - r_lo < rel_tol r_hi",
    ));
    ps.push(Parameter::new(
        "half_width",
        bis.half_width,
        "1",
        "initial bracket [g/(1+w), g(1+w)] about the reduced-system guess g",
    ));
    w.write_parameters("/parameters/ta", &ps)?;
    Ok(w)
}

/// Every run of every case, flattened, with the case index.
fn write_runs(w: &mut FileWriter, cases: &[Threshold]) -> Result<()> {
    let runs: Vec<(usize, &rotor::ta::Passage)> = cases
        .iter()
        .enumerate()
        .flat_map(|(i, t)| t.runs.iter().map(move |r| (i, r)))
        .collect();
    let n = runs.len();
    let col = |f: &dyn Fn(&rotor::ta::Passage) -> f64| -> Vec<f64> {
        runs.iter().map(|(_, r)| f(r)).collect()
    };
    w.write_i64(
        "/runs/case",
        &runs.iter().map(|(i, _)| *i as i64).collect::<Vec<_>>(),
        &[n],
    )?;
    w.set_unit("/runs/case", "1", "index of the case (row of /cases)")?;
    let mapping = EnumMapping::parse(Verdict::mapping())?;
    w.write_enum(
        "/runs/verdict",
        &runs
            .iter()
            .map(|(_, r)| r.verdict.code())
            .collect::<Vec<_>>(),
        &[n],
        &mapping,
    )?;
    w.set_attr("/runs/verdict", "description", "outcome of the run")?;
    for (name, unit, desc, data) in [
        ("r", "1", "torque ratio T/Ta of the run", col(&|r| r.r)),
        (
            "t_pass",
            "1/omega",
            "time the speed first reached the pass speed eta_p (NaN: never)",
            col(&|r| r.t_pass),
        ),
        (
            "peak_radius",
            "eps",
            "peak whirl radius sqrt(u^2+v^2) up to t_pass (whole run if never)",
            col(&|r| r.peak_radius),
        ),
        (
            "max_speed",
            "omega",
            "largest speed of the run",
            col(&|r| r.max_speed),
        ),
        (
            "window_min_speed",
            "omega",
            "least speed in the confirmation window (NaN: not reached)",
            col(&|r| r.window_min_speed),
        ),
        (
            "capture_max_speed",
            "omega",
            "largest speed over the capture window (NaN: passed)",
            col(&|r| r.capture_max_speed),
        ),
        (
            "speed_end",
            "omega",
            "speed at the end",
            col(&|r| r.speed_end),
        ),
        ("t_end", "1/omega", "time the run ended", col(&|r| r.t_end)),
        (
            "t_limit",
            "1/omega",
            "time limit of the run",
            col(&|r| r.t_limit),
        ),
    ] {
        let path = format!("/runs/{name}");
        w.write_f64(&path, &data, &[n])?;
        w.set_unit(&path, unit, desc)?;
    }
    let kz: Vec<f64> = cases.iter().flat_map(|t| [t.kappa, t.zeta]).collect();
    w.write_f64("/cases", &kz, &[cases.len(), 2])?;
    w.set_attr("/cases", "columns", "kappa,zeta")?;
    w.set_unit("/cases", "1", "(kappa, zeta) of every case")?;
    Ok(())
}

/// Threshold columns of a set of cases under `group`.
fn write_thresholds(
    w: &mut FileWriter,
    group: &str,
    ths: &[&Threshold],
    shape: &[usize],
) -> Result<()> {
    let col = |f: &dyn Fn(&Threshold) -> f64| -> Vec<f64> { ths.iter().map(|t| f(t)).collect() };
    for (name, unit, desc, data) in [
        (
            "coefficient",
            "1",
            "T_min / kappa^(4/3) = 1.3 r_min (bracket midpoint)",
            col(&|t| t.coefficient()),
        ),
        (
            "coefficient_lo",
            "1",
            "lower end of the bracket (captured), 1.3 r_lo",
            col(&|t| t.coefficient_bracket().0),
        ),
        (
            "coefficient_hi",
            "1",
            "upper end of the bracket (passed), 1.3 r_hi",
            col(&|t| t.coefficient_bracket().1),
        ),
        ("ratio", "1", "T_min / Ta = r_min", col(&|t| t.ratio())),
        ("zeta", "1", "damping ratio zeta", col(&|t| t.zeta)),
        (
            "peak_radius",
            "eps",
            "peak whirl radius during passage of the run at r_hi",
            col(&|t| t.passed.peak_radius),
        ),
        (
            "t_pass",
            "1/omega",
            "passage time (speed reaches pass_speed) of the run at r_hi",
            col(&|t| t.passed.t_pass),
        ),
        (
            "n_runs",
            "1",
            "runs made by the bisection",
            col(&|t| t.runs.len() as f64),
        ),
    ] {
        let path = format!("{group}/{name}");
        w.write_f64(&path, &data, shape)?;
        w.set_unit(&path, unit, desc)?;
    }
    Ok(())
}

fn full(cli: &Cli, crit: &Criterion, bis: &Bisection) -> Result<()> {
    let loaded = study_params(&cli.common)?;
    let step = if cli.common.quick { 0.25 } else { 0.1 };
    let n_zh = (ZETA_HAT_MAX / step).round() as usize + 1;
    let zeta_hats: Vec<f64> = (0..n_zh).map(|i| i as f64 * step).collect();

    // The cases: the undamped sweep, then the damped grid (zeta_hat > 0).
    let mut cases: Vec<(f64, f64)> = KAPPAS.iter().map(|&k| (k, 0.0)).collect();
    for &k in &DAMPING_KAPPAS {
        for &zh in &zeta_hats[1..] {
            cases.push((k, zeta_from_hat(k, zh)));
        }
    }
    let reduced: Vec<f64> = zeta_hats
        .par_iter()
        .map(|&zh| reduced_threshold(zh, REDUCED_TOL))
        .collect::<Result<_, _>>()
        .context("reduced system")?;

    let start = std::time::Instant::now();
    let pb = studies::cli::progress_bar(
        cases.len() as u64,
        "{elapsed_precise} [{bar:40}] {pos}/{len} cases {msg}",
        cli.common.progress(),
    );
    let results: Vec<Result<Threshold>> = cases
        .par_iter()
        .map(|&(k, z)| {
            let r = guess_for(k, z).and_then(|g| Ok(find_threshold(k, z, g, crit, bis)?));
            pb.inc(1);
            r
        })
        .collect();
    pb.finish_and_clear();
    let ths: Vec<Threshold> = results.into_iter().collect::<Result<_>>()?;
    let wall = start.elapsed().as_secs_f64();

    let find = |k: f64, z: f64| -> Result<&Threshold> {
        ths.iter()
            .find(|t| t.kappa == k && t.zeta == z)
            .with_context(|| format!("missing case kappa = {k}, zeta = {z}"))
    };
    let sweep: Vec<&Threshold> = KAPPAS
        .iter()
        .map(|&k| find(k, 0.0))
        .collect::<Result<_>>()?;
    let mut damped: Vec<&Threshold> = Vec::new();
    for &k in &DAMPING_KAPPAS {
        for &zh in &zeta_hats {
            let z = if zh == 0.0 { 0.0 } else { zeta_from_hat(k, zh) };
            damped.push(find(k, z)?);
        }
    }

    let path = output_path(cli.common.out.as_deref(), "ta")?;
    let mut w = open(&path, &loaded, crit, bis)?;
    w.set_attr("/", "mode", "full")?;
    w.write_f64("/kappa_sweep/kappa", &KAPPAS, &[KAPPAS.len()])?;
    w.set_unit(
        "/kappa_sweep/kappa",
        "1",
        "eccentricity ratio eps/Rg (zeta = 0)",
    )?;
    write_thresholds(&mut w, "/kappa_sweep", &sweep, &[sweep.len()])?;
    w.write_f64("/damping/kappa", &DAMPING_KAPPAS, &[DAMPING_KAPPAS.len()])?;
    w.set_unit(
        "/damping/kappa",
        "1",
        "eccentricity ratios of the damping sweep",
    )?;
    w.write_f64("/damping/zeta_hat", &zeta_hats, &[n_zh])?;
    w.set_unit("/damping/zeta_hat", "1", "scaled damping zeta kappa^(-2/3)")?;
    write_thresholds(&mut w, "/damping", &damped, &[DAMPING_KAPPAS.len(), n_zh])?;
    w.write_f64("/reduced/zeta_hat", &zeta_hats, &[n_zh])?;
    w.set_unit("/reduced/zeta_hat", "1", "scaled damping zeta kappa^(-2/3)")?;
    w.write_f64("/reduced/coefficient", &reduced, &[n_zh])?;
    w.set_unit(
        "/reduced/coefficient",
        "1",
        "kappa -> 0 limit T_hat_min(zeta_hat) of the parameter-free slow system",
    )?;
    write_runs(&mut w, &ths)?;
    let written = w.commit()?;

    if !cli.common.no_plot {
        let stem = written.with_extension("");
        figure(&sweep, &damped, &zeta_hats, &reduced, &stem)?;
    }

    println!(
        "ta: {} cases, {} runs in {wall:.1} s -> {}",
        ths.len(),
        ths.iter().map(|t| t.runs.len()).sum::<usize>(),
        written.display()
    );
    println!("kappa      T_min/kappa^(4/3)   bracket                 peak radius");
    for t in &sweep {
        let (lo, hi) = t.coefficient_bracket();
        println!(
            "{:<10} {:<19.6} [{lo:.6}, {hi:.6}]  {:.2}",
            t.kappa,
            t.coefficient(),
            t.passed.peak_radius
        );
    }
    println!(
        "zeta_hat   reduced   {}",
        DAMPING_KAPPAS.map(|k| format!("kappa={k:<8}")).join(" ")
    );
    for (j, zh) in zeta_hats.iter().enumerate() {
        let row: Vec<String> = (0..DAMPING_KAPPAS.len())
            .map(|i| format!("{:<14.6}", damped[i * n_zh + j].coefficient()))
            .collect();
        println!("{zh:<10.2} {:<9.6} {}", reduced[j], row.join(" "));
    }
    Ok(())
}

fn figure(
    sweep: &[&Threshold],
    damped: &[&Threshold],
    zeta_hats: &[f64],
    reduced: &[f64],
    stem: &Path,
) -> Result<()> {
    let kpts: Vec<(f64, f64)> = sweep.iter().map(|t| (t.kappa, t.coefficient())).collect();
    let (kmin, kmax) = (KAPPAS[0] / 1.5, KAPPAS[KAPPAS.len() - 1] * 1.5);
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
        .scatter(
            Scatter::new(kpts)
                .color(palette(0))
                .size(6.0)
                .label("full equations, bisection"),
        )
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
