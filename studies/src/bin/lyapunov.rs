//! `lyapunov`: the regime of one run: Lyapunov spectrum (with saltation), clone estimate
//! of the largest exponent, 0-1 test, period on the rotor-angle section, classification.
//!
//! ```text
//! cargo run --release -p studies --bin lyapunov -- [--params FILE] [--set key=value ...] \
//!     [--transient T | --steady] [--t-total T] [--t-renorm T] --out FILE.h5
//! ```
//!
//! Datasets (a contract, see `store::schema`): `/lyapunov/spectrum` `[dim]`,
//! `/lyapunov/std_error` `[dim]`, `/lyapunov/clone_max` `[1]`, `/lyapunov/history`
//! `[n, 1 + dim]` (column 0 the averaging time since the frame was aligned, then the
//! running estimates), `/lyapunov/clone_history` `[n, 2]`, `/zero_one_k` `[1]`,
//! `/section/points` `[m, 1 + dim]` (tau then the state at each crossing of
//! `phi = 0 mod 2 pi`), `/period` `[1]` (0: none found, -1: not tested); root attribute
//! `regime`.

use anyhow::{Context, Result};
use clap::Parser;
use rotor::regime::{RegimeSettings, Transient, analyse};
use rotor::steady::SteadyCriteria;
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// Lyapunov spectrum, clone estimate, 0-1 test, period and regime of one run.
#[derive(Parser, Debug)]
#[command(version, about)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/lyapunov.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Fixed transient length skipped before the averaging (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 600.0)]
    transient: f64,
    /// Skip the transient up to steady_run's settle time instead of a fixed length.
    #[arg(long)]
    steady: bool,
    /// Averaging time of every indicator (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 1000.0)]
    t_total: f64,
    /// Re-orthonormalisation interval (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 1.0)]
    t_renorm: f64,
    /// Time spent aligning the tangent frame and the clone's perturbation before the
    /// averaging starts, part of --t-total (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 200.0)]
    t_align: f64,
    /// Separation of the clone trajectory (Euclidean, all components).
    #[arg(long, value_name = "D", default_value_t = 1e-8)]
    clone_d0: f64,
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common
        .refuse("lyapunov", &["--quick", "--no-plot", "--fresh", "--range"])?;
    cli.common.init_threads()?;
    studies::cli::ensure_non_negative("--transient", cli.transient)?;
    studies::cli::ensure_positive("--t-total", cli.t_total)?;
    studies::cli::ensure_positive("--t-renorm", cli.t_renorm)?;
    studies::cli::ensure_non_negative("--t-align", cli.t_align)?;
    studies::cli::ensure_positive("--clone-d0", cli.clone_d0)?;
    anyhow::ensure!(
        cli.t_total >= 2.0 * cli.t_renorm,
        "--t-total {} must be at least twice --t-renorm {}",
        cli.t_total,
        cli.t_renorm
    );
    anyhow::ensure!(
        cli.t_align + cli.t_renorm <= cli.t_total,
        "--t-align {} plus --t-renorm {} must not exceed --t-total {}",
        cli.t_align,
        cli.t_renorm,
        cli.t_total
    );
    // One history row per re-orthonormalisation: a time and six exponents, plus the clone's.
    studies::cli::ensure_fits(
        &format!(
            "--t-total {} / --t-renorm {}",
            studies::cli::show(cli.t_total),
            studies::cli::show(cli.t_renorm)
        ),
        cli.t_total / cli.t_renorm,
        72.0,
    )?;
    // The tangent flow (36 more components) and the clone cost several trajectories.
    studies::cli::warn_if_long(
        &format!(
            "lyapunov --transient {} --t-total {}",
            cli.transient, cli.t_total
        ),
        8.0 * (cli.transient + cli.t_total) * studies::cli::SECONDS_PER_TIME_UNIT,
        false,
    );
    let loaded = cli.common.load_params()?;
    let settings = cli.solver.settings()?;
    let path = output_path(cli.common.out.as_deref(), "lyapunov")?;
    let rs = RegimeSettings {
        transient: if cli.steady {
            Transient::Steady(SteadyCriteria::default())
        } else {
            Transient::Fixed(cli.transient)
        },
        t_total: cli.t_total,
        t_align: cli.t_align,
        clone_d0: cli.clone_d0,
        t_renorm: cli.t_renorm,
        method: cli.solver.method.into(),
        rtol: settings.rtol.get(0),
        ..RegimeSettings::default()
    };
    let start = std::time::Instant::now();
    let r = analyse(&loaded.params, &rs)?;
    let clone = r
        .clone
        .as_ref()
        .context("the clone estimate was not computed")?;
    let wall = start.elapsed().as_secs_f64();

    let dim = r.x_start.len();
    let mut w = studies::output::create(&path, &loaded, rs.method, &rs.integrator())?;
    let sp = &r.spectrum;
    w.write_f64("/lyapunov/spectrum", &sp.exponents, &[dim])?;
    w.set_unit(
        "/lyapunov/spectrum",
        "omega",
        "Lyapunov exponents (QR of the tangent flow with saltation), in column order",
    )?;
    w.write_f64("/lyapunov/std_error", &sp.std_error, &[dim])?;
    w.set_unit(
        "/lyapunov/std_error",
        "omega",
        "block-averaged standard error of each exponent",
    )?;
    w.write_f64("/lyapunov/clone_max", &[clone.exponent], &[1])?;
    w.set_unit(
        "/lyapunov/clone_max",
        "omega",
        "largest exponent from a perturbed copy (no Jacobian, no saltation)",
    )?;
    w.set_attr("/lyapunov/clone_max", "std_error", clone.std_error)?;
    w.set_attr("/lyapunov/clone_max", "mismatched", clone.mismatched as i64)?;
    let rows: Vec<f64> = sp
        .history
        .iter()
        .flat_map(|h| std::iter::once(h.t).chain(h.exponents.iter().copied()))
        .collect();
    w.write_f64("/lyapunov/history", &rows, &[sp.history.len(), 1 + dim])?;
    w.set_attr(
        "/lyapunov/history",
        "columns",
        "t_avg,lambda_1,...,lambda_dim",
    )?;
    w.set_unit(
        "/lyapunov/history",
        "1/omega, omega",
        "running estimates: column 0 the averaging time, then the exponents",
    )?;
    let crows: Vec<f64> = clone
        .history
        .iter()
        .flat_map(|h| [h.t, h.exponents[0]])
        .collect();
    w.write_f64("/lyapunov/clone_history", &crows, &[clone.history.len(), 2])?;
    w.set_unit(
        "/lyapunov/clone_history",
        "1/omega, omega",
        "running clone estimate: averaging time, exponent",
    )?;
    w.set_attr("/lyapunov", "averaging_time", sp.averaging_time)?;
    w.set_attr("/lyapunov", "t_renorm", rs.t_renorm)?;
    w.set_attr("/lyapunov", "t_start", r.t_start)?;
    w.set_attr("/lyapunov", "events", sp.events as i64)?;
    w.set_attr(
        "/lyapunov",
        "flow_index",
        sp.flow_index.map(|i| i as i64).unwrap_or(-1),
    )?;
    let k = r.zero_one.as_ref().map(|z| z.k).unwrap_or(f64::NAN);
    w.write_f64("/zero_one_k", &[k], &[1])?;
    w.set_unit(
        "/zero_one_k",
        "1",
        "0-1 test K on the speed phi' at the section phi = 0 mod 2 pi (NaN: too few points)",
    )?;
    let n_pts = r.section_points.len();
    let prow: Vec<f64> = r
        .section_points
        .iter()
        .flat_map(|(t, x)| std::iter::once(*t).chain(x.iter().copied()))
        .collect();
    w.write_f64("/section/points", &prow, &[n_pts, 1 + dim])?;
    w.set_attr(
        "/section/points",
        "columns",
        format!(
            "tau,{}",
            studies::output::state_names(&loaded.params).join(",")
        ),
    )?;
    w.set_unit(
        "/section/points",
        "1/omega, eps, eps omega, rad, omega",
        "crossings of phi = 0 mod 2 pi (rising) over the steady part",
    )?;
    let period = match r.period {
        Some(Some(p)) => p.k as i64,
        Some(None) => 0,
        None => -1,
    };
    w.write_i64("/period", &[period], &[1])?;
    w.set_attr(
        "/period",
        "description",
        "returns per period on the section (0: none up to k_max, -1: not tested)",
    )?;
    let regime = r.regime_name();
    w.set_attr("/", "regime", regime.as_str())?;
    let dissent: Vec<String> = r
        .classification
        .dissent
        .iter()
        .map(|d| format!("{d:?}"))
        .collect();
    w.set_attr("/", "regime_dissent", dissent.join(","))?;
    w.set_attr("/", "regime_support", r.classification.support as i64)?;
    w.set_attr("/", "mean_speed", r.mean_speed)?;
    w.set_attr("/", "settled", i64::from(r.settled))?;
    let written = w.commit()?;

    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:+.5}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("spectrum  = [{}]", fmt(&sp.exponents));
    println!("std error = [{}]", fmt(&sp.std_error));
    println!(
        "sum = {:+.6}, clone max = {:+.5} (+- {:.1e}), K = {k:.3}, period = {period}, {} section points, mean speed {:.4}",
        sp.sum(),
        clone.exponent,
        clone.std_error,
        n_pts,
        r.mean_speed
    );
    println!(
        "clone: {} intervals, {} postponed, {} mismatched",
        clone.intervals, clone.postponed, clone.mismatched
    );
    println!(
        "regime: {regime} (support {}, dissent [{}]) in {wall:.1} s -> {}",
        r.classification.support,
        dissent.join(","),
        written.display()
    );
    Ok(())
}
