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
//! `phi = 0 mod 2 pi`), `/period` `[1]` (0: none found, -1: not tested); root attributes
//! `regime` and `whirl` (`forward`, `backward` or `none`: `rotor::whirl_direction`).

use anyhow::{Context, Result};
use clap::Parser;
use rotor::regime::{RegimeSettings, Transient, analyse};
use rotor::steady::SteadyCriteria;
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// Lyapunov spectrum, clone estimate, 0-1 test, period and regime of one run.
#[derive(Parser, Debug)]
#[command(version)]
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

studies::study_main!(Cli, refuses: ["--quick", "--no-plot", "--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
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

    let mut w = studies::output::create(&path, &loaded, rs.method, &rs.integrator())?;
    let names = studies::output::state_names(&loaded.params);
    let period = studies::lyapunov::write(&mut w, &r, clone, &names, rs.t_renorm)?;
    let written = w.commit()?;
    let (sp, regime, n_pts) = (&r.spectrum, r.regime_name(), r.section_points.len());
    let k = r.zero_one.as_ref().map(|z| z.k).unwrap_or(f64::NAN);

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
        studies::lyapunov::dissent(&r),
        written.display()
    );
    Ok(())
}
