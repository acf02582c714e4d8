//! `fig9`: run-ups from rest through the critical speed at one torque, with the pins, with
//! the ring alone and with no bearing: time histories of the lateral displacement and
//! the rotor speed (the simulated counterpart of the paper's experimental Figure 9).
//!
//! ```text
//! cargo run --release -p studies --bin fig9 -- [--params FILE] [--set key=value ...] \
//!     [--torque-ratio 2.4] [--t-end 2000] [--samples 4000] [--out data/out/fig9.h5] [--no-plot]
//! ```
//!
//! Writes `/pinned`, `/ring_only`, `/free`, each with `time`, `radius`, `speed`,
//! `samples`, `onsets`, `final_state` and the attributes `impacts`, `final_speed`,
//! `late_mean_speed`, `passage_time` ([`studies::runup::write`]); `torque_ratio` and
//! `t_end` on the root. PNG and SVG beside the file. With the ball bearing
//! (`--set bearing=ball`, `--params data/params/ball-bearing.toml`) the ball bearing takes
//! the pins' place: `/ball` instead of `/pinned`, its samples and final state with the
//! race's columns ([`studies::fig6::Bearing::compared`]).

use anyhow::{Context, Result};
use clap::Parser;
use model::params::Value;
use plot::{Figure, palette};
use studies::cli::{CommonArgs, output_path};
use studies::fig6::Bearing;
use studies::run::SolverArgs;
use studies::runup::{self, RunUp, RunUpConfig};

/// Run-ups from rest with the pins, with the ring alone and with no bearing.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/fig9.h5)")))]
#[command(mut_arg("no_plot", |a| a.help("Write the data only, no figure")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Torque ratio T/Ta of the three runs (default 2.4: at the calibrated damping the
    /// contacts carry the rotor past the critical speed there, the free rotor stays below).
    #[arg(long, value_name = "R", default_value_t = 2.4)]
    torque_ratio: f64,
    /// End time of each run (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 2000.0)]
    t_end: f64,
    /// Samples per run (evenly spaced, plus the start).
    #[arg(long, value_name = "N", default_value_t = 4000)]
    samples: usize,
}

studies::study_main!(Cli, refuses: ["--quick", "--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    studies::cli::ensure_positive("--torque-ratio", cli.torque_ratio)?;
    studies::cli::ensure_positive("--t-end", cli.t_end)?;
    studies::cli::ensure_at_least("--samples", cli.samples, 1)?;
    // Three runs, each sample a time and the six state components.
    studies::cli::ensure_fits(
        &format!("--samples {}", cli.samples),
        3.0 * (cli.samples as f64 + 1.0),
        56.0,
    )?;
    studies::cli::warn_if_long(
        &format!("fig9 --t-end {}", studies::cli::show(cli.t_end)),
        3.0 * cli.t_end * studies::cli::SECONDS_PER_TIME_UNIT,
        true,
    );
    let mut loaded = cli.common.load_params()?;
    loaded
        .params
        .set("torque_ratio", Value::Number(cli.torque_ratio))?;
    loaded.params.validate()?;
    let path = output_path(cli.common.out.as_deref(), "fig9")?;
    let method = cli.solver.method.into();
    let settings = cli.solver.settings()?;
    let config = RunUpConfig {
        t_end: cli.t_end,
        samples: cli.samples,
        method,
        settings: settings.clone(),
    };
    let start = std::time::Instant::now();
    let runs = runup::run_all(&loaded.params, &config)?;
    let wall = start.elapsed().as_secs_f64();

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    w.set_attr("/", "torque_ratio", cli.torque_ratio)?;
    w.set_attr("/", "t_end", cli.t_end)?;
    runup::write(&mut w, &runs)?;
    let written = w.commit()?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        draw(&runs, cli.torque_ratio, cli.t_end)
            .save(&stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    for r in &runs {
        let passage = match r.passage_time() {
            Some(t) => format!("first past the critical speed at tau = {t:.0}"),
            None => "never past the critical speed".to_string(),
        };
        let late = r.late_mean_speed();
        let regime = if late > 1.0 { "super" } else { "sub" };
        println!(
            "fig9 {:<9} {:>5} impacts, {passage}, mean speed over the last quarter {late:.4} ({regime}critical)",
            r.bearing.name(),
            r.onsets.len(),
        );
    }
    let plot = if cli.common.no_plot {
        ""
    } else {
        " (+ .png, .svg)"
    };
    println!(
        "fig9: T/Ta = {}, three run-ups to tau = {} in {wall:.1} s -> {}{plot}",
        cli.torque_ratio,
        cli.t_end,
        written.display()
    );
    Ok(())
}

/// Two rows (lateral displacement, speed) by one column per bearing, on shared axes.
fn draw(runs: &[RunUp], torque_ratio: f64, t_end: f64) -> Figure {
    let r_max = runs
        .iter()
        .flat_map(|r| r.radius())
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let s_max = runs.iter().flat_map(|r| r.speed()).fold(1.0f64, f64::max);
    let title = |b: Bearing| match b {
        Bearing::Pinned => "with pins",
        Bearing::RingOnly => "ring only (pins removed)",
        Bearing::Free => "no bearing",
        Bearing::Ring => "ring at the pins' clearance",
        Bearing::Ball => "ball bearing",
    };
    let mut fig = Figure::new(1500, 800)
        .title(format!("Run-up from rest at T/Ta = {torque_ratio}"))
        .grid(2, runs.len());
    for (k, r) in runs.iter().enumerate() {
        let radius = r.time.iter().copied().zip(r.radius()).collect();
        let panel = studies::orbit::radius_panel(radius, palette(k));
        let title = format!("{}: {} impacts", title(r.bearing), r.onsets.len());
        fig.push(
            panel
                .title(title)
                .x_range(0.0, t_end)
                .y_range(0.0, 1.05 * r_max),
        );
    }
    for (k, r) in runs.iter().enumerate() {
        let speed = r.time.iter().copied().zip(r.speed()).collect();
        let panel = studies::orbit::speed_panel(speed, t_end, palette(k));
        fig.push(panel.x_range(0.0, t_end).y_range(0.0, 1.05 * s_max));
    }
    fig
}
