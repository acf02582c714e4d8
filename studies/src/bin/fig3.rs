//! `fig3`: the bifurcation diagram of the peak impact force against the torque ratio
//! (the paper's Figure 3), every run from rest to its steady regime.
//!
//! ```text
//! cargo run --release -p studies --bin fig3 -- [--n 2000] [--range 1:30] [--quick] \
//!     [--params FILE] [--set key=value ...] [--out data/out/fig3.h5]
//! ```
//!
//! Writes `fig3.h5` (datasets documented in `store::schema`) and `fig3.png`/`fig3.svg`
//! beside it. An interrupted run resumes from its journal (`fig3.h5.journal`). With
//! `--shard K/N` it computes shard `K` of `N` of the torques only and writes a shard file
//! (default `data/out/fig3-K-of-N.shard`); `merge --out fig3.h5 SHARD...` writes from
//! the shards the file one process would have written.

use anyhow::{Context, Result};
use clap::Parser;
use studies::cli::{CommonArgs, GridArgs, output_path};
use studies::fig3::{self, Fig3Config, Zoom};
use studies::run::SolverArgs;

/// A lower bound on the memory one run's results take (torque, impacts, contact, state).
const BYTES_PER_RUN: f64 = 128.0;
/// One run from rest to its steady regime on one core (measured: `fig3 --n 400
/// --threads 1 --no-plot`, 400 runs in 3.9 s).
const SECONDS_PER_RUN: f64 = 0.0098;
/// The same with `--regimes` (measured: `fig3 --quick --regimes --threads 1 --no-plot`,
/// 80 runs in 9.1 s).
const SECONDS_PER_RUN_WITH_REGIMES: f64 = 0.11;

/// Peak impact force against T/Ta, each run from rest to its steady regime.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("range", |a| a.help("Torque-ratio range `lo:hi`").default_value("1:30")))]
#[command(mut_arg("quick", |a| a.help("A coarse grid (80 values) for checks; overrides --n")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/fig3.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Number of torque values.
    #[arg(long, default_value_t = 2000)]
    n: usize,
    /// The three enlarged regions `lo:hi,lo:hi,lo:hi` of T/Ta, or `auto`: where the
    /// diagram has the most structure.
    #[arg(long, default_value = fig3::DEFAULT_ZOOM)]
    zoom: String,
    /// Also classify every run (Lyapunov spectrum with saltation, 0-1 test, period):
    /// records `/sweep/regime`, `/sweep/whirl`, `/sweep/largest_exponent`, ...; several
    /// times slower.
    #[arg(long)]
    regimes: bool,
    /// Colour the dots by the run's orbit `signature` (lemon, star, ...), by `contact`
    /// (pin, ring, not settled) or by `regime` (needs `--regimes`).
    #[arg(long, value_enum, default_value_t = Colour::Signature)]
    colour: Colour,
    #[command(flatten)]
    grid: GridArgs,
}

/// What the dots' colours show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Colour {
    /// The run's orbit signature.
    Signature,
    /// Pin impact, ring contact, run not settled.
    Contact,
    /// The run's regime.
    Regime,
}

studies::study_main!(Cli, refuses: []);

fn run(cli: Cli) -> Result<()> {
    let (loaded, config) = Fig3Config::start(&cli.common, &cli.solver, cli.n, 80)?;
    let n = config.n;
    let (lo, hi) = (config.lo, config.hi);
    studies::cli::ensure_fits(&format!("--n {n}"), n as f64, BYTES_PER_RUN)?;
    let zoom = Zoom::parse(&cli.zoom)?;
    anyhow::ensure!(
        cli.colour != Colour::Regime || cli.regimes,
        "--colour regime needs --regimes"
    );
    cli.grid.start()?;
    studies::cli::warn_if_long(
        &format!("fig3 --n {n}"),
        cli.grid.points(n) as f64
            * if cli.regimes {
                SECONDS_PER_RUN_WITH_REGIMES
            } else {
                SECONDS_PER_RUN
            },
        true,
    );
    let label = fig3::label(cli.regimes);
    let (fresh, stop_after, out) = (cli.common.fresh, cli.grid.stop_after, &cli.common.out);
    let sharded =
        cli.grid
            .run_shard("fig3", out.as_deref(), n, "torque values", |path, shard| {
                let points = fig3::run_shard(
                    &loaded,
                    &config,
                    path,
                    fresh,
                    stop_after,
                    cli.regimes,
                    shard,
                )?;
                Ok((points, config.spec(label, &loaded, path, false, None)))
            })?;
    if sharded {
        return Ok(());
    }
    let path = output_path(cli.common.out.as_deref(), "fig3")?;

    let start = std::time::Instant::now();
    let sweep = fig3::run(
        &loaded,
        &config,
        &path,
        cli.common.fresh,
        cli.grid.stop_after,
        cli.regimes,
    )?;
    let wall = start.elapsed().as_secs_f64();
    let zoom = zoom.unwrap_or_else(|| Zoom::auto(&sweep));
    let written = fig3::write(&path, &loaded, &config, &sweep, &zoom)?;
    studies::sweep::finish(&config.spec(label, &loaded, &path, false, None))?;

    if !cli.common.no_plot {
        let stem = written.with_extension("");
        let colouring = match cli.colour {
            Colour::Signature => fig3::Colouring::Signature,
            Colour::Contact => fig3::Colouring::Contact,
            Colour::Regime => fig3::Colouring::Regime,
        };
        fig3::draw(&sweep, &zoom, &stem, colouring, &loaded.params)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    let s = sweep.summary();
    println!(
        "fig3: {n} torque values in [{lo}, {hi}] in {wall:.1} s; steady impacts for T/Ta in {}; any contact for T/Ta in {}; {} runs not settled, {} failed -> {}",
        s.impact_span
            .map_or("none".into(), |(a, b)| format!("[{a:.3}, {b:.3}]")),
        s.touch_span
            .map_or("none".into(), |(a, b)| format!("[{a:.3}, {b:.3}]")),
        s.unsettled,
        s.failed,
        written.display()
    );
    Ok(())
}
