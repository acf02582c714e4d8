//! `orbit`: one trajectory of the rotor, every contact event logged, to HDF5.
//!
//! ```text
//! cargo run --release -p studies --bin orbit -- [--params FILE] [--set key=value ...] \
//!     --t-end T --out FILE.h5 [--samples N] [--no-plot]
//! ```
//!
//! With `--samples`, a figure beside the file (PNG and SVG): the disk centre's path in
//! the bearing with the contact onsets, and `|B|` and `phi'` against time.

use anyhow::{Context, Result};
use clap::Parser;
use integrator::Method;
use model::EventKind;
use rotor::orbits::trajectory;
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// One trajectory of the rotor (from rest unless u0, v0, phi0 ... are set), with every
/// contact onset, release, slip reversal, stick, unstick and force peak.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/orbit.h5)")))]
#[command(mut_arg("no_plot", |a| a.help("No figure, even with --samples")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// End time tau (unit 1/omega).
    #[arg(long, value_name = "T")]
    t_end: f64,
    /// Also store N + 1 evenly spaced samples of the state in /samples (and draw them).
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
}

studies::study_main!(Cli, refuses: ["--quick", "--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    studies::cli::ensure_positive("--t-end", cli.t_end)?;
    let loaded = cli.common.load_params()?;
    if let Some(n) = cli.samples {
        studies::cli::ensure_at_least("--samples", n, 1)?;
        // Each sample: its time (also kept apart) and the system's state components.
        let dim = studies::output::state_names(&loaded.params).len();
        let bytes = 8.0 * (dim as f64 + 2.0);
        studies::cli::ensure_fits(&format!("--samples {n}"), n as f64 + 1.0, bytes)?;
    }
    studies::cli::warn_if_long(
        &format!("orbit --t-end {}", studies::cli::show(cli.t_end)),
        cli.t_end * studies::cli::SECONDS_PER_TIME_UNIT,
        false,
    );
    let method: Method = cli.solver.method.into();
    // Dense output on every step only when samples are asked for.
    let settings = integrator::Settings {
        dense_output: cli.samples.is_some(),
        ..cli.solver.settings()?
    };
    let path = output_path(cli.common.out.as_deref(), "orbit")?;
    let start = std::time::Instant::now();
    let tr = trajectory(&loaded.params, method, &settings, cli.t_end, cli.samples)?;
    let wall = start.elapsed().as_secs_f64();

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    studies::orbit::write(&mut w, &loaded.params, &tr, cli.samples.is_some())?;
    let written = w.commit()?;
    let mut drawn = "";
    if cli.samples.is_some() && !cli.common.no_plot {
        let stem = written.with_extension("");
        studies::orbit::draw(&loaded.params, &tr)
            .save(&stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
        drawn = " (+ .png, .svg)";
    }
    let (ev, stats) = (&tr.events, &tr.stats);
    println!(
        "orbit: tau = {} in {wall:.3} s, {} steps, {} rhs evals, {} impacts, {} stick phases, {} slip reversals, final speed {:.6} -> {}{drawn}",
        tr.t_final,
        stats.accepted_steps,
        stats.rhs_evals,
        ev.count(EventKind::Onset),
        ev.count(EventKind::Stick),
        ev.count(EventKind::SlipReversal),
        tr.final_state[model::state::DPHI],
        written.display()
    );
    Ok(())
}
