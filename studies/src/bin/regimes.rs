//! `regimes`: a map of the steady regimes over the torque ratio and the gap: impacts per
//! revolution, regime (as `fig3 --regimes`), mean speed, largest Lyapunov exponent and,
//! for periodic cells, the largest Floquet multiplier.
//!
//! ```text
//! cargo run --release -p studies --bin regimes -- [--torque-range 1:30] [--n-torque 60] \
//!     [--gap-param lp|R0] [--gap-range 1.0:2.1] [--n-gap 12] [--quick] \
//!     [--params FILE] [--set key=value ...] [--threads N] [--out data/out/regimes.h5]
//! ```
//!
//! Writes `regimes.h5` (datasets documented in `store::schema`) and `regimes.png`/`.svg`
//! beside it. An interrupted run resumes from its journal (`regimes.h5.journal`). With
//! `--shard K/N` it computes shard `K` of `N` of the cells only and writes a shard file
//! (default `data/out/regimes-K-of-N.shard`) for `merge`.

use anyhow::{Context, Result};
use clap::Parser;
use studies::basins::GapParam;
use studies::cli::{CommonArgs, GridArgs, output_path};
use studies::regimes::{self, RegimeMapConfig};
use studies::run::SolverArgs;

/// A lower bound on the memory one cell's result takes (regime, speed, exponents).
const BYTES_PER_CELL: f64 = 64.0;
/// One cell, a run with its regime classified, on one core (measured: `regimes
/// --n-torque 30 --n-gap 4 --no-grazing-curve --threads 1 --no-plot`, 120 cells in 11.8 s).
const SECONDS_PER_CELL: f64 = 0.098;

/// Regime map over T/Ta and the gap, each cell a run from rest to its steady regime.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("quick", |a| a.help("A coarse grid (6 x 2) for checks, without the grazing curve; overrides --n-torque and --n-gap")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/regimes.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Torque-ratio range `lo:hi`.
    #[arg(long, default_value = "1:30")]
    torque_range: String,
    /// Number of torque values.
    #[arg(long, default_value_t = 60)]
    n_torque: usize,
    /// The gap parameter: the pin length `lp` or the clearance `R0`.
    #[arg(long, value_enum, default_value_t = GapParam::Lp)]
    gap_param: GapParam,
    /// Gap range `lo:hi` (default for lp 1.0:2.1 around the paper's 1.56; for R0
    /// 3.9:5.0 around 4.47).
    #[arg(long)]
    gap_range: Option<String>,
    /// Number of gap values.
    #[arg(long, default_value_t = 12)]
    n_gap: usize,
    /// Skip the whirl's grazing curve (continuation of the grazing of the pins through
    /// the map's gap values, drawn over the map; a few seconds). `--quick` skips
    /// it too.
    #[arg(long)]
    no_grazing_curve: bool,
    #[command(flatten)]
    grid: GridArgs,
}

studies::study_main!(Cli, refuses: ["--range"]);

fn run(cli: Cli) -> Result<()> {
    let loaded = cli.common.load_params()?;
    let torque = studies::cli::parse_range_named("--torque-range", &cli.torque_range)?;
    let gap = match (&cli.gap_range, cli.gap_param) {
        (Some(s), _) => studies::cli::parse_range_named("--gap-range", s)?,
        (None, GapParam::Lp) => (1.0, 2.1),
        (None, GapParam::R0) => (3.9, 5.0),
    };
    let (nr, ng) = if cli.common.quick {
        (6, 2)
    } else {
        (cli.n_torque, cli.n_gap)
    };
    studies::cli::ensure_at_least("--n-torque", nr, 1)?;
    studies::cli::ensure_at_least("--n-gap", ng, 1)?;
    let cells = nr as f64 * ng as f64;
    studies::cli::ensure_fits(
        &format!("--n-torque {nr} x --n-gap {ng}"),
        cells,
        BYTES_PER_CELL,
    )?;
    let cfg = RegimeMapConfig {
        torque,
        n_torque: nr,
        gap_param: cli.gap_param.into(),
        gap,
        n_gap: ng,
        method: cli.solver.method.into(),
        settings: cli.solver.settings_or(rotor::DEFAULT_RTOL)?,
        criteria: Default::default(),
    };
    cfg.check(&loaded.params)?;
    studies::regimes::ensure_gap_moves_the_bearing(&loaded.params, cfg.gap_param.key())?;
    cli.grid.start()?;
    studies::cli::warn_if_long(
        &format!("regimes --n-torque {nr} --n-gap {ng}"),
        cli.grid.points(cfg.len()) as f64 * SECONDS_PER_CELL,
        true,
    );
    let (fresh, stop_after, progress) =
        (cli.common.fresh, cli.grid.stop_after, cli.common.progress());
    let out = cli.common.out.as_deref();
    let sharded = cli
        .grid
        .run_shard("regimes", out, cfg.len(), "cells", |path, shard| {
            let cells =
                regimes::run_shard(&loaded, &cfg, path, fresh, stop_after, progress, shard)?;
            Ok((cells, regimes::spec(&cfg, &loaded, path, false)))
        })?;
    if sharded {
        return Ok(());
    }
    let path = output_path(cli.common.out.as_deref(), "regimes")?;
    let start = std::time::Instant::now();
    let map = regimes::run(&loaded, &cfg, &path, fresh, stop_after, progress)?;
    let wall = start.elapsed().as_secs_f64();
    let grazing = if cli.no_grazing_curve || cli.common.quick {
        None
    } else {
        let t = std::time::Instant::now();
        let p = &loaded.params;
        let set = rotor::curves::rotor_cont_settings(p, 1e-11);
        match rotor::curves::grazing_curve_through(p, cli.gap_param.key(), &map.gaps, &set) {
            Ok(g) => {
                eprintln!(
                    "regimes: whirl grazing curve at {} gap values in {:.1} s",
                    g.gap.len(),
                    t.elapsed().as_secs_f64()
                );
                for why in &g.stopped {
                    eprintln!("regimes: warning: the grazing curve stopped short: {why}");
                }
                Some(g)
            }
            Err(e) => {
                eprintln!("regimes: no whirl grazing curve: {e:#}");
                None
            }
        }
    };
    let written = regimes::write(&path, &loaded, &cfg, &map, grazing.as_ref())?;
    studies::sweep::finish(&regimes::spec(&cfg, &loaded, &path, false))?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        regimes::draw(&map, &cfg, grazing.as_ref(), &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    let mut counts = [0usize; 5];
    for c in &map.cells {
        counts[(c.regime + 1).clamp(0, 4) as usize] += 1;
    }
    let free_chaotic = map
        .cells
        .iter()
        .filter(|c| c.regime == 3 && c.impacts_per_revolution == 0.0)
        .count();
    println!(
        "regimes: {nr} x {ng} cells (T/Ta x {}) in {wall:.1} s: {} periodic, {} quasi-periodic, {} chaotic ({} of them contact-free in the steady part), {} undetermined, {} failed -> {}",
        cli.gap_param.key(),
        counts[2],
        counts[3],
        counts[4],
        free_chaotic,
        counts[1],
        counts[0],
        written.display()
    );
    Ok(())
}
