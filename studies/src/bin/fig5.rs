//! `fig5`: two orbits at one torque (paper: `T/Ta = 14.45`, a four-impact "star" from
//! rest, a two-pin "lemon" from `u(0) = 1`), each labelled by its impacts per revolution
//! and the contacts it hits over the steady part.
//!
//! ```text
//! cargo run --release -p studies --bin fig5 -- [--params FILE] [--set key=value ...] \
//!     [--torque-ratio 14.45] [--u0 1] [--duration 200] [--out FILE.h5]
//! ```
//!
//! Writes, for `run` in `rest` and `displaced`: `/<run>/orbit` `[n, 3]` (`tau, u, v`),
//! `/<run>/impact_points` `[m, 2]`, `/<run>/contacts_hit` `[k]`, attributes
//! `impacts`, `revolutions`, `impacts_per_revolution`, `mean_speed`, `t_start`, `u0`;
//! `/bearing/curve_<i>` `[n, 2]` (ring, then the pin arcs). PNG and SVG beside the file.

use anyhow::{Context, Result};
use clap::Parser;
use model::params::Value;
use plot::{Figure, palette};
use rotor::orbits::SteadySettings;
use studies::cli::{CommonArgs, output_path, show};
use studies::run::SolverArgs;

/// Two orbits at one torque: from the initial state of the parameters (rest by
/// default) and from a displaced disk `u(0) = u0`.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/fig5.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// Torque ratio T/Ta of both runs.
    #[arg(long, value_name = "R", default_value_t = 14.45)]
    torque_ratio: f64,
    /// Initial displacement u(0) of the second run (unit eps).
    #[arg(long, value_name = "U", default_value_t = 1.0)]
    u0: f64,
    /// Length of the steady part drawn (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 200.0)]
    duration: f64,
}

studies::study_main!(Cli, refuses: ["--quick", "--no-plot", "--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    studies::cli::ensure_positive("--torque-ratio", cli.torque_ratio)?;
    studies::cli::ensure_finite("--u0", cli.u0)?;
    studies::cli::ensure_positive("--duration", cli.duration)?;
    // Two runs of 20 samples per time unit, a time and six state components each.
    let duration = format!("--duration {}", show(cli.duration));
    studies::cli::ensure_fits(&duration, 2.0 * (cli.duration * 20.0).ceil(), 56.0)?;
    let seconds = 2.0 * cli.duration * studies::cli::SECONDS_PER_TIME_UNIT;
    studies::cli::warn_if_long(&format!("fig5 {duration}"), seconds, false);
    let mut loaded = cli.common.load_params()?;
    let ratio = Value::Number(cli.torque_ratio);
    loaded.params.set("torque_ratio", ratio)?;
    loaded.params.validate()?;
    let mut displaced = loaded.params.clone();
    displaced.set("u0", Value::Number(cli.u0))?;
    let u0 = format!("--u0 {}", show(cli.u0));
    displaced.validate().context(u0)?;
    let method = cli.solver.method.into();
    let settings = cli.solver.settings()?;
    let path = output_path(cli.common.out.as_deref(), "fig5")?;
    let set = SteadySettings {
        method,
        rtol: settings.rtol.get(0),
        duration: cli.duration,
    };
    let rest = set
        .run(&loaded.params)
        .context("run from the initial state")?;
    let moved = set
        .run(&displaced)
        .context("run from the displaced state")?;
    let runs = [
        ("rest", loaded.params.initial[0], rest),
        ("displaced", cli.u0, moved),
    ];

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    let outline = studies::output::write_bearing(&mut w, &loaded.params)?;
    let mut fig = Figure::new(1400, 700).grid(1, 2);
    for (k, (name, u0, o)) in runs.iter().enumerate() {
        let g = format!("/{name}");
        studies::output::write_steady_orbit(o, &loaded.params, &mut w, &g)?;
        let ip: Vec<f64> = o.impact_points.iter().flat_map(|&(a, b)| [a, b]).collect();
        let (n, doc) = (o.impact_points.len(), "disk centre at each contact onset");
        w.put(&format!("{g}/impact_points"), &ip, &[n, 2], "eps", doc)?;
        let hit = &o.contacts_hit;
        w.write_i64(&format!("{g}/contacts_hit"), hit, &[hit.len()])?;
        let doc = "contacts touched in the steady part: pins 0..n_pins-1, ring -1";
        w.set_attr(&format!("{g}/contacts_hit"), "description", doc)?;
        w.set_attr(&g, "u0", *u0)?;
        let xy = o.path.iter().map(|p| (p[1], p[2])).collect();
        let panel = studies::orbit::bearing_panel(&outline, xy, palette(k), &o.impact_points);
        let sig = studies::output::orbit_signature(o, &loaded.params);
        let title = format!(
            "T/Ta = {}, u(0) = {u0}: {}, {}",
            cli.torque_ratio,
            sig.kind.name(),
            o.label()
        );
        fig.push(panel.title(title));
    }
    let written = w.commit()?;
    let stem = written.with_extension("");
    fig.save(&stem)
        .with_context(|| format!("drawing {}", stem.display()))?;
    for (name, u0, o) in &runs {
        println!(
            "fig5 {name} (u0 = {u0}): settled {} at tau = {:.0}, mean speed {:.4}, {}",
            o.settled,
            o.t_start,
            o.mean_speed,
            o.label()
        );
    }
    println!("fig5 -> {} (+ .png, .svg)", written.display());
    Ok(())
}
