//! `fig6`: the final mean speed against the torque ratio with the pinned bearing, the
//! ring alone and no bearing (the paper's Figure 6).
//!
//! ```text
//! cargo run --release -p studies --bin fig6 -- [--n 300] [--range 1:30] [--quick] [--out data/out/fig6.h5]
//! ```

use anyhow::{Context, Result};
use clap::Parser;
use studies::cli::{CommonArgs, GridArgs, output_path};
use studies::fig6::{self, Fig6Config};
use studies::run::SolverArgs;

/// A lower bound on the memory one run's results take (speed, impacts, state).
const BYTES_PER_RUN: f64 = 64.0;
/// One run from rest on one core (measured: `fig6 --quick --threads 1 --no-plot`, 120 runs
/// in 0.59 s).
const SECONDS_PER_RUN: f64 = 0.0049;

/// Final mean speed with pins, with the ring only, and without any bearing.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("range", |a| a.help("Torque-ratio range `lo:hi`").default_value("1:30")))]
#[command(mut_arg("quick", |a| a.help("A coarse grid (40 values); overrides --n")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/fig6.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Number of torque values.
    #[arg(long, default_value_t = 300)]
    n: usize,
    #[command(flatten)]
    grid: GridArgs,
}

studies::study_main!(Cli, refuses: []);

fn run(cli: Cli) -> Result<()> {
    let (loaded, config) = Fig6Config::start(&cli.common, &cli.solver, cli.n, 40)?;
    let n = config.n;
    studies::cli::ensure_fits(&format!("--n {n}"), 3.0 * n as f64, BYTES_PER_RUN)?;
    cli.grid.start()?;
    studies::cli::warn_if_long(
        &format!("fig6 --n {n} (3 bearings each)"),
        cli.grid.points(3 * n) as f64 * SECONDS_PER_RUN,
        true,
    );
    let (fresh, stop_after, out) = (cli.common.fresh, cli.grid.stop_after, &cli.common.out);
    let sharded = cli
        .grid
        .run_shard("fig6", out.as_deref(), 3 * n, "runs", |path, shard| {
            let points = fig6::run_shard(&loaded, &config, path, fresh, stop_after, shard)?;
            Ok((points, config.spec("fig6", &loaded, path, false, None)))
        })?;
    if sharded {
        return Ok(());
    }
    let path = output_path(cli.common.out.as_deref(), "fig6")?;
    let start = std::time::Instant::now();
    let f = fig6::run(&loaded, &config, &path, fresh, stop_after)?;
    let written = fig6::write(&path, &loaded, &config, &f)?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        fig6::draw(&f, &stem).with_context(|| format!("drawing {}", stem.display()))?;
    }
    let matches = f.pinned_matches_free().into_iter().filter(|&m| m);
    println!(
        "fig6: {n} torque values x 3 bearings in {:.1} s; the pinned rotor ends impactless at the free rotor's speed at {} of them -> {}",
        start.elapsed().as_secs_f64(),
        matches.count(),
        written.display()
    );
    Ok(())
}
