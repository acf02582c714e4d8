//! `orbit`: one trajectory of the rotor, every contact event logged, to HDF5.
//!
//! ```text
//! cargo run --release -p studies --bin orbit -- [--params FILE] [--set key=value ...] \
//!     --t-end T --out FILE.h5 [--samples N]
//! ```

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use integrator::observers::Sampler;
use integrator::{IntegrateOutcome, Method};
use model::EventKind;
use studies::cli::{CommonArgs, output_path};
use studies::run::{ContactLog, SolverArgs, rotor_integrator};

/// One trajectory of the rotor (from rest unless u0, v0, phi0 ... are set), with every
/// contact onset, release, slip reversal, stick, unstick and force peak.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// End time tau (unit 1/omega).
    #[arg(long, value_name = "T")]
    t_end: f64,
    /// Output file (default data/out/orbit.h5).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Also store N + 1 evenly spaced samples of the state in /samples.
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    anyhow::ensure!(
        cli.t_end.is_finite() && cli.t_end > 0.0,
        "--t-end must be a positive number, got {}",
        cli.t_end
    );
    if let Some(n) = cli.samples {
        anyhow::ensure!(n >= 1, "--samples must be at least 1, got {n}");
    }
    let loaded = cli.common.load_params()?;
    let path = output_path(cli.out.as_deref(), "orbit")?;
    let method: Method = cli.solver.method.into();
    // Dense output on every step only when samples are asked for.
    let settings = integrator::Settings {
        dense_output: cli.samples.is_some(),
        ..cli.solver.settings()?
    };

    let mut it = rotor_integrator(&loaded.params, method, settings.clone())
        .context("setting up the integrator")?;
    let dim = it.state().len();
    let times: Vec<f64> = match cli.samples {
        Some(n) => (0..=n).map(|i| cli.t_end * i as f64 / n as f64).collect(),
        None => Vec::new(),
    };
    let mut rec = (ContactLog::default(), Sampler::new(times));
    let start = std::time::Instant::now();
    let outcome = it
        .integrate(cli.t_end, &mut rec)
        .context("integrating the trajectory")?;
    let wall = start.elapsed().as_secs_f64();
    let t_final = match outcome {
        IntegrateOutcome::Reached { t } | IntegrateOutcome::Terminated { t } => t,
    };

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    let ev = &rec.0;
    let n = ev.len();
    w.write_f64("/events/time", &ev.time, &[n])?;
    w.set_unit("/events/time", "1/omega", "event time tau")?;
    w.write_i64("/events/kind", &ev.kind, &[n])?;
    w.set_attr("/events/kind", "kinds", EventKind::mapping())?;
    w.set_attr(
        "/events/kind",
        store::schema::ENUM_MAPPING_ATTR,
        EventKind::mapping(),
    )?;
    w.set_attr(
        "/events/kind",
        "description",
        "event kind code, mapping in `kinds`",
    )?;
    w.write_i64("/events/contact", &ev.contact, &[n])?;
    w.set_attr(
        "/events/contact",
        "description",
        "contact: pins 0..n_pins-1, ring -1",
    )?;
    w.write_f64("/events/state", &ev.state, &[n, dim])?;
    w.set_attr("/events/state", "columns", model::state::NAMES.join(","))?;
    w.set_unit(
        "/events/state",
        "eps, eps omega, rad, omega",
        "state (u, u', v, v', phi, phi') at the event",
    )?;
    w.write_f64("/events/normal_force", &ev.normal_force, &[n])?;
    w.set_unit(
        "/events/normal_force",
        "k1 eps",
        "normal force at the event; at a force peak, the peak force",
    )?;
    w.write_f64("/final_state", it.state(), &[dim])?;
    w.set_unit(
        "/final_state",
        "eps, eps omega, rad, omega",
        "state at the end time",
    )?;
    w.set_attr("/", "t_end", t_final)?;
    if cli.samples.is_some() {
        let rows: Vec<f64> = rec
            .1
            .samples
            .iter()
            .flat_map(|(t, x)| std::iter::once(*t).chain(x.iter().copied()))
            .collect();
        studies::output::write_samples(&mut w, "/samples", &rows, dim)?;
    }
    let stats = it.stats();
    w.set_attr("/", "rhs_evals", stats.rhs_evals as i64)?;
    w.set_attr("/", "event_evals", stats.event_evals as i64)?;
    w.set_attr("/", "accepted_steps", stats.accepted_steps as i64)?;
    w.set_attr("/", "rejected_steps", stats.rejected_steps as i64)?;
    let written = w.commit()?;
    println!(
        "orbit: tau = {t_final} in {wall:.3} s, {} steps, {} rhs evals, {} impacts, {} stick phases, {} slip reversals, final speed {:.6} -> {}",
        stats.accepted_steps,
        stats.rhs_evals,
        ev.count(EventKind::Onset),
        ev.count(EventKind::Stick),
        ev.count(EventKind::SlipReversal),
        it.state()[model::state::DPHI],
        written.display()
    );
    Ok(())
}
