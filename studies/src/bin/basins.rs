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
//! beside it. An interrupted run resumes from its journal (`basins.h5.journal`).

use std::path::Path;

use anyhow::{Context, Result};
use clap::Parser;
use model::params::Value;
use plot::{Figure, LegendPosition, Panel, Scatter, palette};
use rotor::basins::{self as compute, Continuation, Continued, GridSpec};
use studies::basins::{self, Axis, BasinConfig, GapParam, Study};
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// A lower bound on the memory one cell's result takes (attractor label, time, state).
const BYTES_PER_CELL: f64 = 32.0;
/// One cell, a run until its attractor is identified, on one core (measured: `basins
/// --quick --threads 1 --no-plot`, 100 cells in 2.6 s).
const SECONDS_PER_CELL: f64 = 0.026;

/// Basins of attraction of the rotor's steady regimes over initial conditions.
#[derive(Parser, Debug)]
#[command(version, about)]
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
    /// Stop after this many new points (simulates an interruption, for tests).
    #[arg(long, hide = true)]
    stop_after: Option<usize>,
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common.refuse("basins", &["--range"])?;
    cli.common.init_threads()?;
    studies::cli::ensure_positive("--torque-ratio", cli.torque_ratio)?;
    if let Some(k) = cli.stop_after {
        studies::cli::ensure_at_least("--stop-after", k, 1)?;
    }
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
        BYTES_PER_CELL,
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
    studies::cli::warn_if_long(&format!("basins --n {n}"), cells * SECONDS_PER_CELL, true);
    let path = output_path(cli.common.out.as_deref(), "basins")?;
    let start = std::time::Instant::now();
    let study = basins::run(
        &loaded,
        &cfg,
        &path,
        cli.common.fresh,
        cli.stop_after,
        cli.common.progress(),
    )?;
    let wall = start.elapsed().as_secs_f64();
    let written = basins::write(&path, &loaded, &cfg, &study)?;
    studies::sweep::finish(&cfg.spec(&loaded, &path, false, None))?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        draw(&study, &loaded.params, &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    let b = &study.main;
    println!(
        "basins: T/Ta = {}, {} x {} grid of ({}, {}) in {wall:.1} s; {} attractors, unresolved {:.4}; entropy S_b = {:.4}, S_bb = {:.4}",
        loaded.params.torque_ratio,
        b.grid.nx,
        b.grid.ny,
        b.grid.x_axis.key(),
        b.grid.y_axis.key(),
        b.attractors.len(),
        b.unresolved,
        b.entropy,
        b.boundary_entropy
    );
    for (i, a) in b.attractors.iter().enumerate() {
        println!(
            "  attractor {i}: fraction {:.4} ({} cells): {}",
            b.fractions[i],
            b.counts[i],
            a.describe()
        );
    }
    for c in &study.continued {
        for (v, bb) in c.values.iter().zip(&c.basins) {
            let parts: Vec<String> = bb
                .attractors
                .iter()
                .zip(&bb.fractions)
                .map(|(a, f)| {
                    let kind = if a.touches() {
                        format!("{:.2} imp/rev", a.impacts_per_revolution)
                    } else {
                        "contact-free".into()
                    };
                    format!("{f:.3} {kind} (speed {:.3})", a.mean_speed)
                })
                .collect();
            println!(
                "  {} = {v:.4}: {}; unresolved {:.3}",
                c.spec.key(),
                parts.join(", "),
                bb.unresolved
            );
        }
    }
    println!("basins -> {} (+ .png, .svg)", written.display());
    Ok(())
}

/// The attractor's legend text.
fn legend(a: &compute::Endpoint, fraction: f64) -> String {
    let what = if a.touches() {
        format!("{:.2} impacts/rev", a.impacts_per_revolution)
    } else {
        "contact-free".into()
    };
    format!(
        "{what}, speed {:.3}, {:.1} %",
        a.mean_speed,
        100.0 * fraction
    )
}

fn draw(s: &Study, p: &model::Params, stem: &Path) -> Result<()> {
    let b = &s.main;
    let na = b.attractors.len();
    let mut labels: Vec<String> = b
        .attractors
        .iter()
        .zip(&b.fractions)
        .map(|(a, f)| legend(a, *f))
        .collect();
    labels.push(format!("unresolved, {:.1} %", 100.0 * b.unresolved));
    let pts: Vec<(f64, f64)> = (0..b.grid.len()).map(|k| b.grid.point(k)).collect();
    let cats: Vec<u16> = b
        .labels
        .iter()
        .map(|&l| if l < 0 { na as u16 } else { l as u16 })
        .collect();
    let size = (760.0 / b.grid.nx.max(b.grid.ny) as f64).max(1.0) * 1.3;
    let main = Panel::new()
        .title(format!(
            "Basins at T/Ta = {}, rotor otherwise from rest ({} x {})",
            p.torque_ratio, b.grid.nx, b.grid.ny
        ))
        .x_label(format!("initial {}", b.grid.x_axis.key()))
        .y_label(format!("initial {}", b.grid.y_axis.key()))
        .x_range(b.grid.x.0, b.grid.x.1)
        .y_range(b.grid.y.0, b.grid.y.1)
        .scatter(Scatter::new(pts).categories(cats, labels).size(size))
        .legend(LegendPosition::TopRight);
    let mut panels = vec![main];
    for c in &s.continued {
        let mut free = Vec::new();
        let mut touching = Vec::new();
        let mut unresolved = Vec::new();
        for (v, bb) in c.values.iter().zip(&c.basins) {
            for (a, f) in bb.attractors.iter().zip(&bb.fractions) {
                if a.touches() {
                    touching.push((*v, *f));
                } else {
                    free.push((*v, *f));
                }
            }
            unresolved.push((*v, bb.unresolved));
        }
        let mut panel = Panel::new()
            .title(format!(
                "Basin fractions along {} ({} x {} grids)",
                c.spec.key(),
                c.spec.grid.nx,
                c.spec.grid.ny
            ))
            .x_label(c.spec.key())
            .y_label("basin fraction")
            .x_range(c.spec.range.0, c.spec.range.1.max(c.spec.range.0 + 1e-9))
            .y_range(0.0, 1.05)
            .legend(LegendPosition::TopRight);
        for (pts, label, col) in [
            (free, "contact-free attractor", 0),
            (touching, "impacting attractor", 1),
            (unresolved, "unresolved", 7),
        ] {
            if !pts.is_empty() {
                panel = panel.scatter(Scatter::new(pts).color(palette(col)).size(6.0).label(label));
            }
        }
        panels.push(panel);
    }
    let mut fig = if panels.len() == 1 {
        Figure::new(1000, 900)
    } else {
        Figure::new(1000 + 700 * (panels.len() - 1) as u32, 900).grid(1, panels.len())
    };
    for p in panels {
        fig.push(p);
    }
    fig.save(stem)?;
    Ok(())
}
