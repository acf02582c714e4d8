//! `calibrate`: fit the unpublished parameters to the paper's two thresholds (MODEL.md §4).
//!
//! ```text
//! cargo run --release -p studies --bin calibrate -- [--quick] [--seed 1] \
//!     [--free kappa,cq_hat] [--landscape 24] [--max-iters 100] \
//!     [--params FILE] [--set key=value ...] [--out data/out/calibrate.h5] \
//!     [--write-params data/params/calibrated.toml | --no-write-params]
//! ```
//!
//! Phases: a landscape grid over `kappa` x `cq_hat` (evaluated in parallel), a
//! Nelder-Mead search started from the best grid point with a seeded initial simplex,
//! and a sensitivity study (each parameter moved by ±10 % around the best point). Every
//! evaluation goes to `calibrate.h5` (datasets in `store::schema`); the landscape figure
//! to `calibrate.png`/`.svg`; the fitted set to `data/params/calibrated.toml`.
//!
//! Unlike the other studies, the start parameters default to `data/params/baseline.toml`
//! (not `calibrated.toml`), so that a rerun with the same seed reproduces the same file.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Parser;
use integrator::Method;
use model::Params;
use plot::{Color, Figure, LegendPosition, Panel, Scatter};
use rotor::calibrate::{
    self, Bracket, Calibration, Evaluation, FreeParam, Phase, SearchResult, TARGET_LOWER,
    TARGET_UPPER, ThresholdOptions,
};
use store::FileWriter;
use studies::cli::{CommonArgs, LoadedParams, output_path};
use studies::run::SolverArgs;

/// A lower bound on the memory one evaluation's record takes (values, thresholds).
const BYTES_PER_EVALUATION: f64 = 64.0;
/// One evaluation on one core: about 60 runs from rest (the scans and bisections of both
/// thresholds) at fig3's measured cost per run (0.026 s).
const SECONDS_PER_EVALUATION: f64 = 1.6;

/// Fit kappa, cq_hat (and optionally kp, mu, zeta) to the paper's two thresholds.
#[derive(Parser, Debug)]
#[command(version, about)]
#[command(mut_arg("quick", |a| a.help("Small grids and few iterations (CI)")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/calibrate.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Seed of the initial simplex.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Free parameters, comma separated (kappa, cq_hat, kp, mu, zeta).
    #[arg(long, default_value = "kappa,cq_hat")]
    free: String,
    /// Landscape grid size per axis (kappa x cq_hat); 0 skips it.
    #[arg(long)]
    landscape: Option<usize>,
    /// Nelder-Mead iterations.
    #[arg(long)]
    max_iters: Option<u64>,
    /// Nelder-Mead stop: standard deviation of the simplex costs.
    #[arg(long, default_value_t = 1e-10)]
    sd_tol: f64,
    /// Initial simplex size in log coordinates.
    #[arg(long, default_value_t = 0.1)]
    step: f64,
    /// Skip the sensitivity study.
    #[arg(long)]
    no_sensitivity: bool,
    /// Where to write the fitted parameters.
    #[arg(
        long,
        value_name = "FILE",
        default_value = "data/params/calibrated.toml"
    )]
    write_params: PathBuf,
    /// Do not write the fitted parameters file.
    #[arg(long)]
    no_write_params: bool,
}

fn load(cli: &Cli) -> Result<LoadedParams> {
    let mut common = cli.common.clone();
    if common.params.is_none() {
        let b = PathBuf::from("data/params/baseline.toml");
        if b.is_file() {
            common.params = Some(b);
        } else {
            let mut params = Params::baseline();
            params.apply_overrides(&common.set)?;
            return Ok(LoadedParams {
                params,
                source: "built-in baseline".into(),
            });
        }
    }
    common.load_params()
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common.refuse("calibrate", &["--fresh", "--range"])?;
    cli.common.init_threads()?;
    let loaded = load(&cli)?;
    let method: Method = cli.solver.method.into();
    let settings = cli.solver.settings_or(calibrate::DEFAULT_RTOL)?;
    let options = if cli.common.quick {
        ThresholdOptions::quick()
    } else {
        ThresholdOptions::default()
    };
    let free = cli
        .free
        .split(',')
        .map(|k| FreeParam::default_for(k.trim()))
        .collect::<Result<Vec<_>>>()?;
    anyhow::ensure!(!free.is_empty(), "--free: no free parameters");
    let n_land = cli
        .landscape
        .unwrap_or(if cli.common.quick { 3 } else { 24 });
    let max_iters = cli
        .max_iters
        .unwrap_or(if cli.common.quick { 4 } else { 100 });
    studies::cli::ensure_positive("--sd-tol", cli.sd_tol)?;
    studies::cli::ensure_positive("--step", cli.step)?;
    anyhow::ensure!(
        n_land != 1,
        "--landscape 1: a landscape needs at least 2 points per axis (0 skips it)"
    );
    studies::cli::ensure_at_least("--max-iters", max_iters as usize, 1)?;
    let evaluations = (n_land as f64).powi(2) + max_iters as f64 * (free.len() as f64 + 1.0);
    studies::cli::ensure_fits(
        &format!("--landscape {n_land}"),
        (n_land as f64).powi(2),
        BYTES_PER_EVALUATION,
    )?;
    studies::cli::warn_if_long(
        &format!("calibrate --landscape {n_land} --max-iters {max_iters}"),
        evaluations * SECONDS_PER_EVALUATION,
        true,
    );
    if !cli.no_write_params {
        anyhow::ensure!(
            !cli.write_params.is_dir(),
            "--write-params {} is a directory, not a file name",
            cli.write_params.display()
        );
    }
    let path = output_path(cli.common.out.as_deref(), "calibrate")?;
    let cal = Calibration::new(loaded.params.clone(), free, method, settings, options);
    let start_time = std::time::Instant::now();

    // 1. Landscape over kappa x cq_hat (the other free parameters at their start values).
    let start: Vec<f64> = cal
        .free
        .iter()
        .map(|f| loaded.params.get(&f.key).unwrap_or(f64::NAN))
        .collect();
    let (ik, ic) = (
        cal.free.iter().position(|f| f.key == "kappa"),
        cal.free.iter().position(|f| f.key == "cq_hat"),
    );
    let mut landscape = Vec::new();
    let mut land_axes = (Vec::new(), Vec::new());
    if n_land >= 2
        && let (Some(ik), Some(ic)) = (ik, ic)
    {
        let axis = |f: &FreeParam| -> Vec<f64> {
            (0..n_land)
                .map(|i| {
                    let s = i as f64 / (n_land - 1) as f64;
                    // Exact ends: exp(ln(hi)) may round just outside the bounds.
                    let v = (f.lo.ln() + (f.hi.ln() - f.lo.ln()) * s).exp();
                    v.clamp(f.lo, f.hi)
                })
                .collect()
        };
        let (ka, ca) = (axis(&cal.free[ik]), axis(&cal.free[ic]));
        let mut points = Vec::new();
        for &k in &ka {
            for &c in &ca {
                let mut v = start.clone();
                v[ik] = k;
                v[ic] = c;
                points.push(v);
            }
        }
        eprintln!("calibrate: landscape of {} points", points.len());
        landscape = cal.evaluate_many(&points, Phase::Landscape);
        land_axes = (ka, ca);
    }

    // 2. Nelder-Mead from the best of the start point and the landscape.
    let mut from = start.clone();
    let best_land = landscape
        .iter()
        .filter(|e| !e.penalised)
        .min_by(|a, b| a.objective.total_cmp(&b.objective));
    if let Some(b) = best_land {
        from = b.values.clone();
    }
    eprintln!("calibrate: Nelder-Mead from {from:?}");
    let result = calibrate::search(&cal, &from, cli.step, cli.seed, max_iters, cli.sd_tol)?;
    let best_eval = cal
        .evaluations()
        .into_iter()
        .filter(|e| e.phase == Phase::Search && !e.penalised)
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .context("no successful evaluation in the search")?;
    let best_params = cal.params_of(&best_eval.values)?;

    // 3. Sensitivity: every free parameter and zeta moved by ±10 %.
    let mut sens_rows: Vec<(String, f64, Evaluation)> = Vec::new();
    if !cli.no_sensitivity {
        let keys = ["kappa", "cq_hat", "zeta", "kp", "mu"];
        let mut points = Vec::new();
        let sens_free: Vec<FreeParam> = keys
            .iter()
            .map(|k| FreeParam {
                key: (*k).into(),
                lo: 0.0,
                hi: f64::INFINITY,
                log: false,
            })
            .collect();
        let sens = Calibration::new(
            best_params.clone(),
            sens_free,
            method,
            cal.settings.clone(),
            cal.options,
        );
        let base: Vec<f64> = keys
            .iter()
            .map(|k| best_params.get(k).unwrap_or(f64::NAN))
            .collect();
        let mut labels = Vec::new();
        for (i, k) in keys.iter().enumerate() {
            for f in [0.9, 1.1] {
                let mut v = base.clone();
                v[i] *= f;
                points.push(v);
                labels.push(((*k).to_string(), f));
            }
        }
        eprintln!("calibrate: sensitivity, {} points", points.len());
        let evals = sens.evaluate_many(&points, Phase::Sensitivity);
        for ((k, f), e) in labels.into_iter().zip(evals) {
            // Also in the main log, with the main fit's free-parameter columns.
            let mut logged = e.clone();
            logged.values = cal
                .free
                .iter()
                .map(|fp| match keys.iter().position(|k| *k == fp.key) {
                    Some(j) => e.model[j],
                    None => f64::NAN,
                })
                .collect();
            cal.record(logged);
            sens_rows.push((k, f, e));
        }
    }
    let wall = start_time.elapsed().as_secs_f64();

    let evals = cal.evaluations();
    let written = write(
        &path, &loaded, &cal, &evals, &landscape, &land_axes, &result, &best_eval, &sens_rows,
        cli.seed,
    )?;
    if !cli.common.no_plot && !landscape.is_empty() {
        let stem = written.with_extension("");
        draw(&landscape, &evals, &best_eval, &cal, &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    if !cli.no_write_params {
        let text = calibrated_toml(
            &best_params,
            &best_eval,
            &result,
            &cal,
            cli.seed,
            cli.common.quick,
            &cli.common.set,
        );
        // Check it reads back to the same parameters before publishing it.
        let back = Params::from_toml_str(&text, "calibrated.toml")?;
        anyhow::ensure!(
            back == best_params,
            "calibrated.toml does not read back to the fitted parameters"
        );
        studies::cli::write_atomically(&cli.write_params, text.as_bytes())
            .with_context(|| format!("writing --write-params {}", cli.write_params.display()))?;
    }
    println!(
        "calibrate: {} evaluations in {wall:.1} s; best {}: upper {:.4} ({:+.2} %), lower {:.4} ({:+.2} %), objective {:.3e}; {} -> {}",
        evals.len(),
        describe(&cal.free, &best_eval.values),
        best_eval.upper,
        100.0 * (best_eval.upper / TARGET_UPPER - 1.0),
        best_eval.lower,
        100.0 * (best_eval.lower / TARGET_LOWER - 1.0),
        best_eval.objective,
        result.termination,
        written.display()
    );
    for (k, f, e) in &sens_rows {
        println!(
            "sensitivity: {k} x {f}: upper {:.4}, lower {:.4}{}",
            e.upper,
            e.lower,
            if e.reason.is_empty() {
                String::new()
            } else {
                format!(" ({})", e.reason)
            }
        );
    }
    Ok(())
}

fn describe(free: &[FreeParam], v: &[f64]) -> String {
    free.iter()
        .zip(v)
        .map(|(f, x)| format!("{} = {x:.6}", f.key))
        .collect::<Vec<_>>()
        .join(", ")
}

#[allow(clippy::too_many_arguments)]
fn write(
    path: &Path,
    loaded: &LoadedParams,
    cal: &Calibration,
    evals: &[Evaluation],
    landscape: &[Evaluation],
    axes: &(Vec<f64>, Vec<f64>),
    result: &SearchResult,
    best: &Evaluation,
    sens: &[(String, f64, Evaluation)],
    seed: u64,
) -> Result<PathBuf> {
    let mut w: FileWriter = studies::output::create(path, loaded, cal.method, &cal.settings)?;
    let n = evals.len();
    let nf = cal.free.len();
    let col = |f: &dyn Fn(&Evaluation) -> f64| evals.iter().map(f).collect::<Vec<f64>>();
    let icol = |f: &dyn Fn(&Evaluation) -> i64| evals.iter().map(f).collect::<Vec<i64>>();
    let vals: Vec<f64> = evals.iter().flat_map(|e| e.values.clone()).collect();
    w.write_f64("/evaluations/values", &vals, &[n, nf])?;
    w.set_unit(
        "/evaluations/values",
        "1",
        "values of the free parameters, columns as attribute `columns`",
    )?;
    w.set_attr(
        "/evaluations/values",
        "columns",
        cal.free
            .iter()
            .map(|f| f.key.clone())
            .collect::<Vec<_>>()
            .join(","),
    )?;
    let model: Vec<f64> = evals.iter().flat_map(|e| e.model).collect();
    w.write_f64("/evaluations/model", &model, &[n, 5])?;
    w.set_unit(
        "/evaluations/model",
        "1",
        "kappa, cq_hat, zeta, kp, mu of the evaluated set (NaN if rejected)",
    )?;
    w.set_attr("/evaluations/model", "columns", "kappa,cq_hat,zeta,kp,mu")?;
    for (name, f, desc) in [
        (
            "upper",
            (&|e: &Evaluation| e.upper) as &dyn Fn(&Evaluation) -> f64,
            "upper threshold: least T/Ta above which runs from rest never touch a pin",
        ),
        (
            "lower",
            &|e: &Evaluation| e.lower,
            "lower threshold: T/Ta below which runs never touch a pin and stay subcritical",
        ),
    ] {
        let p = format!("/evaluations/{name}");
        w.write_f64(&p, &col(f), &[n])?;
        w.set_unit(&p, "Ta", desc)?;
    }
    w.write_f64("/evaluations/objective", &col(&|e| e.objective), &[n])?;
    w.set_unit(
        "/evaluations/objective",
        "1",
        "ln(upper/27.5)^2 + ln(lower/1.5)^2, or the penalty",
    )?;
    w.write_i64("/evaluations/phase", &icol(&|e| e.phase as i64), &[n])?;
    w.set_attr(
        "/evaluations/phase",
        store::schema::ENUM_MAPPING_ATTR,
        "0=landscape,1=search,2=sensitivity",
    )?;
    w.write_i64(
        "/evaluations/penalised",
        &icol(&|e| i64::from(e.penalised)),
        &[n],
    )?;
    w.set_attr(
        "/evaluations/penalised",
        "description",
        "1 if the candidate was rejected and given the penalty (reason in /evaluations/reasons)",
    )?;
    let st: Vec<i64> = evals.iter().flat_map(|e| e.status).collect();
    w.write_i64("/evaluations/bracket", &st, &[n, 2])?;
    w.set_attr(
        "/evaluations/bracket",
        store::schema::ENUM_MAPPING_ATTR,
        "0=found,1=below_range,2=above_range,-1=failed",
    )?;
    w.set_attr("/evaluations/bracket", "columns", "upper,lower")?;
    let ch: Vec<i64> = evals.iter().flat_map(|e| e.changes).collect();
    w.write_i64("/evaluations/scan_changes", &ch, &[n, 2])?;
    w.set_attr(
        "/evaluations/scan_changes",
        "description",
        "changes of the predicate along each scan grid (1: monotone), columns upper,lower",
    )?;
    w.write_i64("/evaluations/runs", &icol(&|e| e.runs as i64), &[n])?;
    w.set_attr("/evaluations/runs", "description", "runs from rest made")?;
    let reasons: Vec<String> = evals
        .iter()
        .enumerate()
        .filter(|(_, e)| !e.reason.is_empty())
        .map(|(i, e)| format!("{i}: {}", e.reason))
        .collect();
    w.set_attr("/evaluations", "reasons", reasons.join("\n"))?;
    if !landscape.is_empty() {
        let (ka, ca) = axes;
        w.write_f64("/landscape/kappa", ka, &[ka.len()])?;
        w.set_unit("/landscape/kappa", "1", "kappa axis of the landscape")?;
        w.write_f64("/landscape/cq_hat", ca, &[ca.len()])?;
        w.set_unit("/landscape/cq_hat", "1", "cq_hat axis of the landscape")?;
        let sh = [ka.len(), ca.len()];
        let lc = |f: &dyn Fn(&Evaluation) -> f64| landscape.iter().map(f).collect::<Vec<f64>>();
        w.write_f64("/landscape/objective", &lc(&|e| e.objective), &sh)?;
        w.set_unit("/landscape/objective", "1", "objective [kappa, cq_hat]")?;
        w.write_f64("/landscape/upper", &lc(&|e| e.upper), &sh)?;
        w.set_unit("/landscape/upper", "Ta", "upper threshold [kappa, cq_hat]")?;
        w.write_f64("/landscape/lower", &lc(&|e| e.lower), &sh)?;
        w.set_unit("/landscape/lower", "Ta", "lower threshold [kappa, cq_hat]")?;
    }
    if !sens.is_empty() {
        let m = sens.len();
        w.write_f64(
            "/sensitivity/factor",
            &sens.iter().map(|s| s.1).collect::<Vec<_>>(),
            &[m],
        )?;
        w.set_unit(
            "/sensitivity/factor",
            "1",
            "factor applied to the parameter",
        )?;
        w.set_attr(
            "/sensitivity/factor",
            "parameters",
            sens.iter()
                .map(|s| s.0.clone())
                .collect::<Vec<_>>()
                .join(","),
        )?;
        w.write_f64(
            "/sensitivity/upper",
            &sens.iter().map(|s| s.2.upper).collect::<Vec<_>>(),
            &[m],
        )?;
        w.set_unit(
            "/sensitivity/upper",
            "Ta",
            "upper threshold of the moved set",
        )?;
        w.write_f64(
            "/sensitivity/lower",
            &sens.iter().map(|s| s.2.lower).collect::<Vec<_>>(),
            &[m],
        )?;
        w.set_unit(
            "/sensitivity/lower",
            "Ta",
            "lower threshold of the moved set",
        )?;
    }
    w.set_attr("/", "seed", seed as i64)?;
    w.set_attr("/", "target_upper", TARGET_UPPER)?;
    w.set_attr("/", "target_lower", TARGET_LOWER)?;
    w.set_attr("/", "best_upper", best.upper)?;
    w.set_attr("/", "best_lower", best.lower)?;
    w.set_attr("/", "best_objective", best.objective)?;
    w.set_attr("/", "best_values", best.values.clone())?;
    w.set_attr("/", "nelder_mead_iterations", result.iterations as i64)?;
    w.set_attr("/", "nelder_mead_termination", result.termination.clone())?;
    let o = &cal.options;
    w.set_attr(
        "/",
        "threshold_method",
        format!(
            "upper: geometric scan {} points on [{}, {}], lower: linear scan {} points on [{}, {}], then {} bisections; runs: {:?}",
            o.upper_points,
            o.upper_range.0,
            o.upper_range.1,
            o.lower_points,
            o.lower_range.0,
            o.lower_range.1,
            o.bisections,
            o.touch
        ),
    )?;
    w.set_attr(
        "/",
        "bounds",
        cal.free
            .iter()
            .map(|f| format!("{} in [{}, {}]", f.key, f.lo, f.hi))
            .collect::<Vec<_>>()
            .join("; "),
    )?;
    Ok(w.commit()?)
}

fn calibrated_toml(
    p: &Params,
    best: &Evaluation,
    r: &SearchResult,
    cal: &Calibration,
    seed: u64,
    quick: bool,
    overrides: &[String],
) -> String {
    let o = &cal.options;
    // Keys set on the command line (`--set key=value`), in the order given.
    let set_keys: Vec<&str> = overrides
        .iter()
        .filter_map(|kv| kv.split_once('=').map(|(k, _)| k.trim()))
        .collect();
    let status = |s: i64| {
        if s == Bracket::Found as i64 {
            "bracketed and bisected"
        } else {
            "NOT bracketed: clipped to the scan range"
        }
    };
    let mut s = String::new();
    s.push_str(&format!(
        "# Calibrated parameters (study `calibrate`{}, seed {seed}); baseline.toml kept for comparison.\n",
        if quick { ", --quick" } else { "" }
    ));
    s.push_str(
        "# Fit targets (paper, Sec. 3; MODEL.md §4), each a threshold found on runs from rest:\n",
    );
    s.push_str(&format!(
        "#   upper threshold {:.4} (target {TARGET_UPPER}, {:+.2} %), {}\n",
        best.upper,
        100.0 * (best.upper / TARGET_UPPER - 1.0),
        status(best.status[0])
    ));
    s.push_str(&format!(
        "#   lower threshold {:.4} (target {TARGET_LOWER}, {:+.2} %), {}\n",
        best.lower,
        100.0 * (best.lower / TARGET_LOWER - 1.0),
        status(best.status[1])
    ));
    s.push_str(&format!(
        "#   objective ln(up/27.5)^2 + ln(lo/1.5)^2 = {:.3e}; Nelder-Mead {} iterations ({})\n",
        best.objective, r.iterations, r.termination
    ));
    s.push_str(&format!(
        "#   free: {}\n",
        cal.free
            .iter()
            .map(|f| format!("{} in [{}, {}]", f.key, f.lo, f.hi))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    s.push_str(&format!(
        "#   scans: upper {} pts on [{}, {}], lower {} pts on [{}, {}], {} bisections; rtol {:?}\n",
        o.upper_points,
        o.upper_range.0,
        o.upper_range.1,
        o.lower_points,
        o.lower_range.0,
        o.lower_range.1,
        o.bisections,
        cal.settings.rtol
    ));
    s.push_str("# Every evaluation: data/out/calibrate.h5. Method and sensitivity: paper/calibration.md.\n");
    if set_keys.is_empty() {
        s.push_str(
            "# Values not listed in `free` are those of the start file (baseline.toml).\n\n",
        );
    } else {
        s.push_str(&format!(
            "# Values not listed in `free` are those of the start file (baseline.toml), except\n\
             # those set on the command line ({}).\n\n",
            overrides.join(", ")
        ));
    }
    let fitted = |k: &str| {
        if cal.free.iter().any(|f| f.key == k) {
            "  # fitted"
        } else if set_keys.contains(&k) {
            "  # set (--set)"
        } else {
            ""
        }
    };
    let num = |k: &str| p.get(k).unwrap_or(f64::NAN);
    for k in ["kappa", "zeta", "torque_ratio", "cq_hat"] {
        s.push_str(&format!("{k} = {:?}{}\n", num(k), fitted(k)));
    }
    if let Some(rho) = p.rho {
        s.push_str(&format!("rho = {rho:?}\n"));
    } else {
        s.push_str("# rho: default sqrt(2)/kappa (uniform disk)\n");
    }
    let drive = match p.drive {
        model::params::DriveKind::QuadraticDrag => "quadratic",
        model::params::DriveKind::Linear => "linear",
    };
    s.push_str(&format!(
        "drive = \"{drive}\"\nmotor_slope = {:?}\n",
        p.motor_slope
    ));
    for k in ["R0", "lp"] {
        s.push_str(&format!("{k} = {:?}{}\n", num(k), fitted(k)));
    }
    match &p.pin_angles {
        Some(a) => s.push_str(&format!("pin_angles = {a:?}\n")),
        None => s.push_str(&format!(
            "n_pins = {}\npin_angle0 = {:?}\n",
            p.n_pins, p.pin_angle0
        )),
    }
    for k in ["kp", "mu"] {
        s.push_str(&format!("{k} = {:?}{}\n", num(k), fitted(k)));
    }
    if let Some(kw) = p.kw {
        s.push_str(&format!("kw = {kw:?}\n"));
    }
    if let Some(m) = p.mu_ring {
        s.push_str(&format!("mu_ring = {m:?}\n"));
    }
    s.push_str(&format!("ring = {}\n", p.ring));
    s.push_str(&format!("friction_v0 = {:?}\n", num("friction_v0")));
    for (k, v) in ["u0", "du0", "v0", "dv0", "phi0", "dphi0"]
        .iter()
        .zip(p.initial)
    {
        s.push_str(&format!("{k} = {v:?}\n"));
    }
    s
}

fn draw(
    landscape: &[Evaluation],
    evals: &[Evaluation],
    best: &Evaluation,
    cal: &Calibration,
    stem: &Path,
) -> Result<()> {
    let ik = cal.free.iter().position(|f| f.key == "kappa").unwrap_or(0);
    let ic = cal.free.iter().position(|f| f.key == "cq_hat").unwrap_or(1);
    // Colour: log10 of the objective from 1e-3 (dark blue) through teal to 1e1 (yellow).
    let shade = |j: f64| {
        let s = ((j.max(1e-3).log10() + 3.0) / 4.0).clamp(0.0, 1.0);
        let mix = |a: (f64, f64, f64), b: (f64, f64, f64), t: f64| {
            Color::rgb(
                (a.0 + (b.0 - a.0) * t) as u8,
                (a.1 + (b.1 - a.1) * t) as u8,
                (a.2 + (b.2 - a.2) * t) as u8,
            )
        };
        let (lo, mid, hi) = (
            (20.0, 20.0, 110.0),
            (30.0, 150.0, 140.0),
            (250.0, 230.0, 40.0),
        );
        if s < 0.5 {
            mix(lo, mid, 2.0 * s)
        } else {
            mix(mid, hi, 2.0 * s - 2.0 * 0.5)
        }
    };
    let pts = |es: &[&Evaluation]| -> Vec<(f64, f64)> {
        es.iter()
            .map(|e| (e.values[ik], e.values[ic]))
            .collect::<Vec<_>>()
    };
    let land: Vec<&Evaluation> = landscape.iter().collect();
    let colors = land.iter().map(|e| shade(e.objective)).collect();
    let search: Vec<&Evaluation> = evals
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
            Scatter::new(pts(&[best]))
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
