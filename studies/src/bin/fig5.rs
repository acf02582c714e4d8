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
use plot::{Figure, Line, Panel, Scatter, palette};
use rotor::regime::{SteadyOrbit, Transient, bearing_outline, steady_orbit};
use rotor::steady::SteadyCriteria;
use studies::cli::{CommonArgs, output_path};
use studies::run::SolverArgs;

/// Two orbits at one torque: from the initial state of the parameters (rest by
/// default) and from a displaced disk `u(0) = u0`.
#[derive(Parser, Debug)]
#[command(version, about)]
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

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common
        .refuse("fig5", &["--quick", "--no-plot", "--fresh", "--range"])?;
    cli.common.init_threads()?;
    studies::cli::ensure_positive("--torque-ratio", cli.torque_ratio)?;
    studies::cli::ensure_finite("--u0", cli.u0)?;
    studies::cli::ensure_positive("--duration", cli.duration)?;
    // Two runs of 20 samples per time unit, a time and six state components each.
    studies::cli::ensure_fits(
        &format!("--duration {}", studies::cli::show(cli.duration)),
        2.0 * (cli.duration * 20.0).ceil(),
        56.0,
    )?;
    studies::cli::warn_if_long(
        &format!("fig5 --duration {}", studies::cli::show(cli.duration)),
        2.0 * cli.duration * studies::cli::SECONDS_PER_TIME_UNIT,
        false,
    );
    let mut loaded = cli.common.load_params()?;
    loaded
        .params
        .set("torque_ratio", Value::Number(cli.torque_ratio))?;
    loaded.params.validate()?;
    let mut displaced = loaded.params.clone();
    displaced.set("u0", Value::Number(cli.u0))?;
    displaced
        .validate()
        .with_context(|| format!("--u0 {}", studies::cli::show(cli.u0)))?;
    let method = cli.solver.method.into();
    let settings = cli.solver.settings()?;
    let path = output_path(cli.common.out.as_deref(), "fig5")?;
    let rtol = settings.rtol.get(0);
    let transient = Transient::Steady(SteadyCriteria::default());
    let samples = (cli.duration * 20.0).ceil() as usize;
    let runs: Vec<(&str, f64, SteadyOrbit)> = vec![
        (
            "rest",
            loaded.params.initial[0],
            steady_orbit(
                &loaded.params,
                method,
                rtol,
                &transient,
                cli.duration,
                samples,
            )
            .context("run from the initial state")?,
        ),
        (
            "displaced",
            cli.u0,
            steady_orbit(&displaced, method, rtol, &transient, cli.duration, samples)
                .context("run from the displaced state")?,
        ),
    ];

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    let outline = bearing_outline(&loaded.params);
    for (i, c) in outline.iter().enumerate() {
        let name = format!("/bearing/curve_{i}");
        let flat: Vec<f64> = c.iter().flat_map(|&(a, b)| [a, b]).collect();
        w.write_f64(&name, &flat, &[c.len(), 2])?;
        w.set_unit(
            &name,
            "eps",
            "disk-centre workspace: curve 0 the ring |B| = R0, then pin i's contact arc",
        )?;
    }
    let mut panels = Vec::new();
    for (k, (name, u0, o)) in runs.iter().enumerate() {
        let g = format!("/{name}");
        studies::output::write_steady_orbit(o, &mut w, &g)?;
        let ip: Vec<f64> = o.impact_points.iter().flat_map(|&(a, b)| [a, b]).collect();
        w.write_f64(
            &format!("{g}/impact_points"),
            &ip,
            &[o.impact_points.len(), 2],
        )?;
        w.set_unit(
            &format!("{g}/impact_points"),
            "eps",
            "disk centre at each contact onset",
        )?;
        w.write_i64(
            &format!("{g}/contacts_hit"),
            &o.contacts_hit,
            &[o.contacts_hit.len()],
        )?;
        w.set_attr(
            &format!("{g}/contacts_hit"),
            "description",
            "contacts touched in the steady part: pins 0..n_pins-1, ring -1",
        )?;
        w.set_attr(&g, "u0", *u0)?;
        let mut panel = Panel::new()
            .title(format!(
                "T/Ta = {}, u(0) = {u0}: {}",
                cli.torque_ratio,
                o.label()
            ))
            .x_label("u = x/eps")
            .y_label("v = y/eps");
        for c in &outline {
            panel = panel.line(Line::new(c.clone()).color(palette(7)).width(1));
        }
        let xy: Vec<(f64, f64)> = o.path.iter().map(|p| (p[1], p[2])).collect();
        panel = panel.line(Line::new(xy).color(palette(k)).width(1));
        if !o.impact_points.is_empty() {
            panel = panel.scatter(
                Scatter::new(o.impact_points.clone())
                    .color(palette(3))
                    .size(4.0)
                    .label("onsets"),
            );
        }
        panels.push(panel);
    }
    let written = w.commit()?;
    let stem = written.with_extension("");
    let mut fig = Figure::new(1400, 700).grid(1, 2);
    for p in panels {
        fig.push(p);
    }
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
