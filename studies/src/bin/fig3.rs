//! `fig3`: the bifurcation diagram of the peak impact force against the torque ratio
//! (the paper's Figure 3), every run from rest to its steady regime.
//!
//! ```text
//! cargo run --release -p studies --bin fig3 -- [--n 2000] [--range 1:30] [--quick] \
//!     [--params FILE] [--set key=value ...] [--out data/out/fig3.h5]
//! ```
//!
//! Writes `fig3.h5` (datasets documented in `store::schema`) and `fig3.png`/`fig3.svg`
//! beside it. An interrupted run resumes from its journal (`fig3.h5.journal`).

use anyhow::{Context, Result};
use clap::Parser;
use integrator::Method;
use plot::{Figure, LegendPosition, Panel, Scatter};
use studies::cli::{CommonArgs, output_path};
use studies::fig3::{self, DotClass, Fig3Config, Zoom};
use studies::run::SolverArgs;

/// A lower bound on the memory one run's results take (torque, impacts, contact, state).
const BYTES_PER_RUN: f64 = 128.0;
/// One run from rest to its steady regime on one core (measured: `fig3 --quick
/// --threads 1 --no-plot`, 80 runs in 2.0 s).
const SECONDS_PER_RUN: f64 = 0.026;
/// The same with `--regimes` (measured likewise: 80 runs in 56 s).
const SECONDS_PER_RUN_WITH_REGIMES: f64 = 0.7;

/// Peak impact force against T/Ta, each run from rest to its steady regime.
#[derive(Parser, Debug)]
#[command(version, about)]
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
    /// The three enlarged regions `lo:hi,lo:hi,lo:hi` of T/Ta.
    #[arg(long, default_value = fig3::DEFAULT_ZOOM)]
    zoom: String,
    /// Also classify every run (Lyapunov spectrum with saltation, 0-1 test, period):
    /// records `/sweep/regime`, `/sweep/largest_exponent`, ...; several times slower.
    #[arg(long)]
    regimes: bool,
    /// Colour the dots by `contact` (pin, ring, not settled) or by `regime` (needs
    /// `--regimes`).
    #[arg(long, value_enum, default_value_t = Colour::Contact)]
    colour: Colour,
    /// Stop after this many new points (simulates an interruption, for tests).
    #[arg(long, hide = true)]
    stop_after: Option<usize>,
}

/// What the dots' colours show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Colour {
    /// Pin impact, ring contact, run not settled.
    Contact,
    /// The run's regime.
    Regime,
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common.init_threads()?;
    let loaded = cli.common.load_params()?;
    let (lo, hi) = cli.common.range()?;
    let n = if cli.common.quick { 80 } else { cli.n };
    studies::cli::ensure_at_least("--n", n, 2)?;
    studies::cli::ensure_fits(&format!("--n {n}"), n as f64, BYTES_PER_RUN)?;
    let zoom = Zoom::parse(&cli.zoom)?;
    for &(a, b) in &zoom.regions {
        anyhow::ensure!(
            a.is_finite() && b.is_finite(),
            "--zoom {}: the region {a}:{b} must have finite bounds",
            cli.zoom
        );
    }
    anyhow::ensure!(
        cli.colour == Colour::Contact || cli.regimes,
        "--colour regime needs --regimes"
    );
    if let Some(k) = cli.stop_after {
        studies::cli::ensure_at_least("--stop-after", k, 1)?;
    }
    let method: Method = cli.solver.method.into();
    let settings = cli.solver.settings_or(rotor::DEFAULT_RTOL)?;
    studies::cli::warn_if_long(
        &format!("fig3 --n {n}"),
        n as f64
            * if cli.regimes {
                SECONDS_PER_RUN_WITH_REGIMES
            } else {
                SECONDS_PER_RUN
            },
        true,
    );
    let path = output_path(cli.common.out.as_deref(), "fig3")?;
    let config = Fig3Config {
        lo,
        hi,
        n,
        method,
        settings,
        criteria: Default::default(),
        progress: cli.common.progress(),
    };

    let start = std::time::Instant::now();
    let sweep = fig3::run(
        &loaded,
        &config,
        &path,
        cli.common.fresh,
        cli.stop_after,
        cli.regimes,
    )?;
    let wall = start.elapsed().as_secs_f64();
    let written = fig3::write(&path, &loaded, &config, &sweep, &zoom)?;
    let spec = if cli.regimes {
        fig3::sweep_spec_with_regimes(&loaded, &config, &path, false, None)
    } else {
        fig3::sweep_spec(&loaded, &config, &path, false, None)
    };
    studies::sweep::finish(&spec)?;

    if !cli.common.no_plot {
        let stem = written.with_extension("");
        draw(&sweep, &zoom, &stem, cli.colour)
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

fn draw(sweep: &fig3::Sweep, zoom: &Zoom, stem: &std::path::Path, colour: Colour) -> Result<()> {
    let dots = sweep.force_dots();
    let points: Vec<(f64, f64)> = dots.iter().map(|d| d.0).collect();
    let (classes, labels): (Vec<u16>, Vec<String>) = match colour {
        Colour::Contact => (
            dots.iter().map(|d| d.1 as u16).collect(),
            DotClass::LABELS.iter().map(|s| s.to_string()).collect(),
        ),
        Colour::Regime => (
            sweep
                .points
                .iter()
                .flat_map(|p| {
                    let c = p
                        .regime
                        .map_or(4, |r| if r.code < 0 { 4 } else { r.code as u16 });
                    std::iter::repeat_n(c, p.impacts.len())
                })
                .collect(),
            fig3::REGIME_LABELS.iter().map(|s| s.to_string()).collect(),
        ),
    };
    let mut main = Panel::new()
        .title("Peak impact force in the steady regime, each run from rest")
        .x_label("torque ratio T/Ta")
        .y_label("peak normal force (k1 eps)")
        .x_range(sweep.lo, sweep.hi)
        .y_auto(0.05)
        .scatter(Scatter::new(points).categories(classes, labels).size(1.5))
        .legend(LegendPosition::TopRight);
    // Each enlargement spans the robust range of the forces in its window, so that a
    // spike (marked on the main panel's edge) does not flatten it.
    for &(a, b) in &zoom.regions {
        let forces: Vec<f64> = dots
            .iter()
            .filter(|d| d.0.0 >= a && d.0.0 <= b)
            .map(|d| d.0.1)
            .collect();
        let r = plot::robust_range(&forces, 0.08);
        main = main.mark_region((a, b), (r.lo, r.hi), "");
    }
    let mut fig = Figure::new(1600, 1150).main_and_row(0.58);
    fig.push(main.clone());
    for i in 0..zoom.regions.len() {
        fig.push(main.enlargement(i)?.legend(LegendPosition::Hidden));
    }
    fig.save(stem)?;
    Ok(())
}
