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

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use integrator::Method;
use model::Params;
use rotor::calibrate::{self, Calibration, FreeParam, Plan, ThresholdOptions};
use studies::cli::{CommonArgs, LoadedParams, output_path};
use studies::run::SolverArgs;

/// A lower bound on the memory one evaluation's record takes (values, thresholds).
const BYTES_PER_EVALUATION: f64 = 64.0;
/// One evaluation on one core: about 60 runs from rest (the scans and bisections of both
/// thresholds) at fig3's measured cost per run (0.0098 s).
const SECONDS_PER_EVALUATION: f64 = 0.6;

/// Fit kappa, cq_hat (and optionally kp, mu, zeta) to the paper's two thresholds.
#[derive(Parser, Debug)]
#[command(version)]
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

studies::study_main!(Cli, refuses: ["--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    let loaded = load(&cli)?;
    let method: Method = cli.solver.method.into();
    let settings = cli.solver.settings_or(calibrate::DEFAULT_RTOL)?;
    let quick = cli.common.quick;
    let options = if quick {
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
    let plan = Plan {
        landscape: cli.landscape.unwrap_or(if quick { 3 } else { 24 }),
        step: cli.step,
        seed: cli.seed,
        max_iters: cli.max_iters.unwrap_or(if quick { 4 } else { 100 }),
        sd_tol: cli.sd_tol,
        sensitivity: !cli.no_sensitivity,
    };
    let (n_land, max_iters) = (plan.landscape, plan.max_iters);
    studies::cli::ensure_positive("--sd-tol", cli.sd_tol)?;
    studies::cli::ensure_positive("--step", cli.step)?;
    anyhow::ensure!(
        n_land != 1,
        "--landscape 1: a landscape needs at least 2 points per axis (0 skips it)"
    );
    studies::cli::ensure_at_least("--max-iters", max_iters as usize, 1)?;
    let evaluations = (n_land as f64).powi(2) + max_iters as f64 * (free.len() as f64 + 1.0);
    let what = format!("--landscape {n_land}");
    studies::cli::ensure_fits(&what, (n_land as f64).powi(2), BYTES_PER_EVALUATION)?;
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
    let r = cal.run(&plan, &*cli.common.reporter())?;
    let wall = start_time.elapsed().as_secs_f64();

    let written = studies::calibrate::write(&path, &loaded, &cal, &r, cli.seed)?;
    if !cli.common.no_plot && !r.landscape.is_empty() {
        let stem = written.with_extension("");
        studies::calibrate::draw(&cal, &r, &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    if !cli.no_write_params {
        let text = cal.params_toml(&r, cli.seed, quick, &cli.common.set)?;
        studies::cli::write_atomically(&cli.write_params, text.as_bytes())
            .with_context(|| format!("writing --write-params {}", cli.write_params.display()))?;
    }
    let n = r.evaluations.len();
    println!(
        "calibrate: {n} evaluations in {wall:.1} s; {}; {} -> {}",
        r.best_summary(&cal),
        r.search.termination,
        written.display()
    );
    for s in &r.sensitivity {
        println!("sensitivity: {s}");
    }
    Ok(())
}
