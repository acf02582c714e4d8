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
use integrator::observers::Sampler;
use integrator::{IntegrateOutcome, Method};
use model::EventKind;
use plot::{Figure, LegendPosition, Line, Panel, Scatter, palette};
use rotor::regime::bearing_outline;
use rotor::run::{ContactLog, rotor_integrator};
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// One trajectory of the rotor (from rest unless u0, v0, phi0 ... are set), with every
/// contact onset, release, slip reversal, stick, unstick and force peak.
#[derive(Parser, Debug)]
#[command(version, about)]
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

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common
        .refuse("orbit", &["--quick", "--fresh", "--range"])?;
    cli.common.init_threads()?;
    studies::cli::ensure_positive("--t-end", cli.t_end)?;
    if let Some(n) = cli.samples {
        studies::cli::ensure_at_least("--samples", n, 1)?;
    }
    studies::cli::warn_if_long(
        &format!("orbit --t-end {}", studies::cli::show(cli.t_end)),
        cli.t_end * studies::cli::SECONDS_PER_TIME_UNIT,
        false,
    );
    let loaded = cli.common.load_params()?;
    let method: Method = cli.solver.method.into();
    // Dense output on every step only when samples are asked for.
    let settings = integrator::Settings {
        dense_output: cli.samples.is_some(),
        ..cli.solver.settings()?
    };
    let mut it = rotor_integrator(&loaded.params, method, settings.clone())
        .context("setting up the integrator")?;
    let dim = it.state().len();
    if let Some(n) = cli.samples {
        // Each sample: its time (also kept apart) and the system's state components.
        let bytes = 8.0 * (dim as f64 + 2.0);
        studies::cli::ensure_fits(&format!("--samples {n}"), n as f64 + 1.0, bytes)?;
    }
    let path = output_path(cli.common.out.as_deref(), "orbit")?;
    let names = it.system().state_names();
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
    studies::output::set_state_columns(&mut w, "/events/state", &names)?;
    w.set_unit(
        "/events/state",
        "eps, eps omega, rad, omega",
        "state at the event, columns as named in `columns`",
    )?;
    w.write_f64("/events/normal_force", &ev.normal_force, &[n])?;
    w.set_unit(
        "/events/normal_force",
        "k1 eps",
        "normal force at the event; at a force peak, the peak force",
    )?;
    w.write_f64("/final_state", it.state(), &[dim])?;
    studies::output::set_state_columns(&mut w, "/final_state", &names)?;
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
        studies::output::write_samples(&mut w, "/samples", &rows, &names)?;
    }
    let stats = it.stats();
    w.set_attr("/", "rhs_evals", stats.rhs_evals as i64)?;
    w.set_attr("/", "event_evals", stats.event_evals as i64)?;
    w.set_attr("/", "accepted_steps", stats.accepted_steps as i64)?;
    w.set_attr("/", "rejected_steps", stats.rejected_steps as i64)?;
    let written = w.commit()?;
    let mut drawn = "";
    if cli.samples.is_some() && !cli.common.no_plot {
        let stem = written.with_extension("");
        draw(&loaded.params, &rec.1.samples, ev)
            .save(&stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
        drawn = " (+ .png, .svg)";
    }
    println!(
        "orbit: tau = {t_final} in {wall:.3} s, {} steps, {} rhs evals, {} impacts, {} stick phases, {} slip reversals, final speed {:.6} -> {}{drawn}",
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

/// The path of the disk centre in the bearing with the contact onsets, and `|B|` and
/// `phi'` against time.
fn draw(p: &model::Params, samples: &[(f64, Vec<f64>)], ev: &ContactLog) -> Figure {
    use model::state::{DPHI, U, V};
    let mut path = Panel::new()
        .title("disk centre")
        .x_label("u = x/eps")
        .y_label("v = y/eps");
    for c in bearing_outline(p) {
        path = path.line(Line::new(c).color(palette(7)).width(1));
    }
    path = path.line(
        Line::new(samples.iter().map(|(_, x)| (x[U], x[V])).collect())
            .color(palette(0))
            .width(1),
    );
    let onsets: Vec<(f64, f64)> = ev
        .kind
        .iter()
        .zip(ev.state.chunks(ev.dim.max(1)))
        .filter(|&(&k, _)| k == EventKind::Onset.code())
        .map(|(_, x)| (x[U], x[V]))
        .collect();
    if !onsets.is_empty() {
        path = path.scatter(
            Scatter::new(onsets)
                .color(palette(3))
                .size(4.0)
                .label("onsets"),
        );
    }
    let series = |f: &dyn Fn(&[f64]) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|(t, x)| (*t, f(x))).collect()
    };
    let t_end = samples.last().map_or(1.0, |(t, _)| *t);
    let radius = Panel::new()
        .title("lateral displacement")
        .x_label("tau")
        .y_label("|B| (eps)")
        .line(
            Line::new(series(&|x| x[U].hypot(x[V])))
                .color(palette(0))
                .width(1),
        );
    let speed = Panel::new()
        .title("rotor speed")
        .x_label("tau")
        .y_label("phi' (omega)")
        .line(
            Line::new(vec![(0.0, 1.0), (t_end, 1.0)])
                .color(palette(7))
                .width(1)
                .label("critical speed"),
        )
        .line(Line::new(series(&|x| x[DPHI])).color(palette(1)).width(2))
        .legend(LegendPosition::BottomRight);
    Figure::new(1800, 600)
        .grid(1, 3)
        .panel(path)
        .panel(radius)
        .panel(speed)
}
