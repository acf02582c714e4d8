//! `basins`: basins of attraction at one torque on a grid of initial conditions (default
//! `(u0, v0)` over the pin gap, the rotor otherwise from rest), with basin fractions,
//! basin entropy, and the fractions continued along `T/Ta` and along the gap.
//!
//! ```text
//! cargo run --release -p studies --bin basins -- [--torque-ratio 14.45] [--n 400] [--quick] \
//!     [--torque-range a:b] [--gap-range a:b] [--gap-param lp|R0] [--steps n] [--coarse m] \
//!     [--params FILE] [--set key=value ...] [--threads N] [--out data/out/basins.h5]
//! ```
//!
//! Writes `basins.h5` (datasets documented in `store::schema`) and `basins.png`/`.svg`
//! beside it. An interrupted run resumes from its journal (`basins.h5.journal`). With
//! `--shard K/N` it computes shard `K` of `N` of the runs (main grid, then continuations)
//! only and writes a shard file (default `data/out/basins-K-of-N.shard`) for `merge`.

use anyhow::{Context, Result};
use clap::Parser;
use model::params::Value;
use rotor::basins::{self as compute, Continuation, Continued, GridSpec};
use studies::basins::{self, Axis, BasinConfig, GapParam};
use studies::cli::{CommonArgs, GridArgs, output_path};
use studies::run::SolverArgs;

/// Basins of attraction of the rotor's steady regimes over initial conditions.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("quick", |a| a.help("A small grid (10 x 10, continuations 3 values of 5 x 5) for checks; overrides --n, --steps and --coarse")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/basins.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Torque ratio T/Ta of the main grid.
    #[arg(long, value_name = "R", default_value_t = compute::DEFAULT_TORQUE_RATIO)]
    torque_ratio: f64,
    /// Cells per side of the main grid.
    #[arg(long, default_value_t = 400)]
    n: usize,
    /// Initial-state coordinate of the columns.
    #[arg(long, value_enum, default_value_t = Axis::U0)]
    x_axis: Axis,
    /// Initial-state coordinate of the rows.
    #[arg(long, value_enum, default_value_t = Axis::V0)]
    y_axis: Axis,
    /// Range `lo:hi` of the columns' coordinate (default: the pin gap, -g:g).
    #[arg(long)]
    x_range: Option<String>,
    /// Range `lo:hi` of the rows' coordinate (default: the pin gap, -g:g).
    #[arg(long)]
    y_range: Option<String>,
    /// Continue the basin fractions along T/Ta over `lo:hi`.
    #[arg(long)]
    torque_range: Option<String>,
    /// Continue the basin fractions along the gap parameter over `lo:hi`.
    #[arg(long)]
    gap_range: Option<String>,
    /// The gap parameter of --gap-range: the pin length `lp` or the clearance `R0`.
    #[arg(long, value_enum, default_value_t = GapParam::Lp)]
    gap_param: GapParam,
    /// Parameter values of each continuation.
    #[arg(long, default_value_t = 12)]
    steps: usize,
    /// Cells per side of the grid at each continuation value.
    #[arg(long, default_value_t = 20)]
    coarse: usize,
    #[command(flatten)]
    grid: GridArgs,
}

studies::study_main!(Cli, refuses: ["--range"]);

fn run(cli: Cli) -> Result<()> {
    studies::cli::ensure_positive("--torque-ratio", cli.torque_ratio)?;
    let mut loaded = cli.common.load_params()?;
    loaded
        .params
        .set("torque_ratio", Value::Number(cli.torque_ratio))?;
    loaded.params.validate()?;
    let (n, steps, coarse) = if cli.common.quick {
        (10, 3, 5)
    } else {
        (cli.n, cli.steps, cli.coarse)
    };
    studies::cli::ensure_at_least("--n", n, 1)?;
    studies::cli::ensure_at_least("--coarse", coarse, 1)?;
    let n_continued =
        usize::from(cli.torque_range.is_some()) + usize::from(cli.gap_range.is_some());
    if n_continued > 0 {
        studies::cli::ensure_at_least("--steps", steps, 1)?;
    }
    let cells = (n as f64).powi(2) + (n_continued * steps) as f64 * (coarse as f64).powi(2);
    studies::cli::ensure_fits(
        &format!("--n {n}, --steps {steps}, --coarse {coarse}"),
        cells,
        basins::BYTES_PER_CELL,
    )?;
    let g = loaded.params.pin_gap();
    let range = |s: &Option<String>, name: &str| -> Result<(f64, f64)> {
        match s {
            Some(s) => studies::cli::parse_range_named(&format!("--{name}"), s),
            None => Ok((-g, g)),
        }
    };
    let grid = GridSpec {
        x_axis: cli.x_axis.into(),
        y_axis: cli.y_axis.into(),
        x: range(&cli.x_range, "x-range")?,
        y: range(&cli.y_range, "y-range")?,
        nx: n,
        ny: n,
    };
    let coarse_grid = GridSpec {
        nx: coarse,
        ny: coarse,
        ..grid.clone()
    };
    let mut continuations = Vec::new();
    if let Some(s) = &cli.torque_range {
        continuations.push(Continuation {
            what: Continued::Torque,
            range: studies::cli::parse_range_named("--torque-range", s)?,
            steps,
            grid: coarse_grid.clone(),
        });
    }
    if let Some(s) = &cli.gap_range {
        let key = rotor::basins::GapParam::from(cli.gap_param).key();
        studies::regimes::ensure_gap_moves_the_bearing(&loaded.params, key)?;
        continuations.push(Continuation {
            what: Continued::Gap(cli.gap_param.into()),
            range: studies::cli::parse_range_named("--gap-range", s)?,
            steps,
            grid: coarse_grid.clone(),
        });
    }
    let cfg = BasinConfig {
        grid,
        continuations,
        method: cli.solver.method.into(),
        settings: cli.solver.settings_or(rotor::DEFAULT_RTOL)?,
        criteria: Default::default(),
    };
    cfg.check(&loaded.params)?;
    cli.grid.start()?;
    let total = cfg.runs();
    studies::cli::warn_if_long(
        &format!("basins --n {n}"),
        cli.grid.points(total) as f64 * basins::SECONDS_PER_CELL,
        true,
    );
    let out = cli.common.out.as_deref();
    let sharded = cli
        .grid
        .run_shard("basins", out, total, "runs", |path, shard| {
            let mut spec = cfg.spec(&loaded, path, cli.common.fresh, cli.grid.stop_after);
            spec.progress = cli.common.progress();
            Ok((basins::run_shard(&loaded, &cfg, &spec, shard)?, spec))
        })?;
    if sharded {
        return Ok(());
    }
    let path = output_path(cli.common.out.as_deref(), "basins")?;
    let start = std::time::Instant::now();
    let study = basins::run(
        &loaded,
        &cfg,
        &path,
        cli.common.fresh,
        cli.grid.stop_after,
        cli.common.progress(),
    )?;
    let wall = start.elapsed().as_secs_f64();
    let sigs = basins::attractor_signatures(&cfg, &loaded.params, &study.main);
    let written = basins::write(&path, &loaded, &cfg, &study, &sigs)?;
    studies::sweep::finish(&cfg.spec(&loaded, &path, false, None))?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        basins::draw(&study, &loaded.params, &sigs, &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    print!(
        "{}",
        basins::summary(&study, loaded.params.torque_ratio, wall)
    );
    let drawn = if cli.common.no_plot {
        ""
    } else {
        " (+ .png, .svg)"
    };
    println!("basins -> {}{drawn}", written.display());
    Ok(())
}
