//! `bearings`: one rotor, the same free clearance `R0 - lp`: the pinned bearing, the ring
//! alone and the ball bearing (and no bearing) side by side over T/Ta, each run from rest
//! (`paper/bearings.md`).
//!
//! ```text
//! cargo run --release -p studies --bin bearings -- [--n 30] [--range 1:30] [--t-end 1500]
//!     [--ball FILE] [--race-translation] [--quick] [--out data/out/bearings.h5]
//! ```

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use model::Params;
use rotor::bearing::BallKeys;
use rotor::bearings::RunSpec;
use studies::bearings::{self, BEARINGS, BearingsConfig};
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// The ball bearing of `data/params/ball-bearing.toml` (a 6204 on the calibrated rotor):
/// its keys are the default ones.
const BALL_BEARING_TOML: &str = include_str!("../../../data/params/ball-bearing.toml");

/// One run from rest on one core, on average over the four bearings at the default run
/// length (measured: `bearings --threads 1 --no-plot`, see `paper/bearings.md`).
const SECONDS_PER_RUN: f64 = 1.0;

/// Pins, ring alone and ball bearing on the same free clearance, from rest.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("range", |a| a.help("Torque-ratio range `lo:hi`").default_value("1:30")))]
#[command(mut_arg("quick", |a| a.help("A coarse grid (4 values) and runs to tau 400; overrides --n and --t-end")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/bearings.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Number of torque values (evenly spaced over --range).
    #[arg(long, default_value_t = 30)]
    n: usize,
    /// End of each run (unit 1/omega).
    #[arg(long, default_value_t = 1500.0)]
    t_end: f64,
    /// Final window over which the final speeds, whirl and regime are taken.
    #[arg(long, default_value_t = 200.0)]
    window: f64,
    /// Step cap of one run (accepted and rejected steps); a run stopped there is flagged.
    #[arg(long, default_value_t = 3_000_000)]
    max_steps: u64,
    /// A ball-bearing parameters file (`bearing = "ball"`) whose ball-bearing keys to use
    /// (default: those of data/params/ball-bearing.toml); its rotor keys and
    /// `bb_clearance` are not used: the clearance is the rotor's R0 - lp.
    #[arg(long, value_name = "FILE")]
    ball: Option<PathBuf>,
    /// Let the inner race translate on its balls (12 states; about 30 times slower);
    /// without it the race turns with its centre held on the axis (8 states).
    #[arg(long)]
    race_translation: bool,
}

studies::study_main!(Cli, refuses: []);

fn run(cli: Cli) -> Result<()> {
    let loaded = cli.common.load_params()?;
    let quick = cli.common.quick;
    let n = if quick { 4 } else { cli.n };
    studies::cli::ensure_at_least("--n", n, 2)?;
    let t_end = if quick { 400.0 } else { cli.t_end };
    anyhow::ensure!(
        cli.window.is_finite() && cli.window > 0.0,
        "--window must be positive, got {}",
        cli.window
    );
    anyhow::ensure!(
        t_end.is_finite() && t_end >= cli.window,
        "--t-end must be at least --window ({}), got {t_end}",
        cli.window
    );
    let (ball_params, ball_source) = match &cli.ball {
        Some(path) => (Params::from_toml_file(path)?, path.display().to_string()),
        None => (
            Params::from_toml_str(BALL_BEARING_TOML, "ball-bearing.toml")?,
            "data/params/ball-bearing.toml (built in)".to_string(),
        ),
    };
    let mut ball = BallKeys::from_params(&ball_params).with_context(|| ball_source.clone())?;
    ball.0.insert(
        "race_translation".into(),
        f64::from(u8::from(cli.race_translation)),
    );
    let (lo, hi) = cli.common.range()?;
    let config = BearingsConfig {
        r: rotor::linspace((lo, hi), n),
        spec: RunSpec {
            method: cli.solver.method.into(),
            settings: cli.solver.settings_or(rotor::DEFAULT_RTOL)?,
            t_end,
            window: cli.window,
            chunk: 50.0,
            max_steps: cli.max_steps,
        },
        ball,
        ball_source,
        progress: cli.common.progress(),
    };
    let runs = BEARINGS.len() * n;
    studies::cli::warn_if_long(
        &format!("bearings --n {n} ({} bearings each)", BEARINGS.len()),
        runs as f64 * SECONDS_PER_RUN * t_end / 1500.0,
        true,
    );
    let path = output_path(cli.common.out.as_deref(), "bearings")?;
    let start = std::time::Instant::now();
    let f = bearings::run(&loaded, &config, &path, cli.common.fresh, None)?;
    let written = bearings::write(&path, &loaded, &config, &f)?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        bearings::draw(&f, &stem).with_context(|| format!("drawing {}", stem.display()))?;
    }
    let summary: Vec<String> = (BEARINGS.iter().zip(&f.runs))
        .map(|(b, runs)| {
            let passed = runs.iter().filter(|r| r.passed).count();
            let capped = runs.iter().filter(|r| r.status != 1).count();
            format!(
                "{} passes at {passed}/{n} (capped or failed {capped})",
                b.name()
            )
        })
        .collect();
    println!(
        "bearings: {n} torque values x {} bearings in {:.1} s; {} -> {}",
        BEARINGS.len(),
        start.elapsed().as_secs_f64(),
        summary.join(", "),
        written.display()
    );
    Ok(())
}
