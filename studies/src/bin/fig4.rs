//! `fig4`: the impact points of the fig3 sweep in `(T/Ta, u, v)` (a 3D view and its
//! three 2D projections), and the steady orbits at the torques the paper shows, drawn
//! in the disk-centre workspace of the bearing.
//!
//! ```text
//! cargo run --release -p studies --bin fig4 -- [--from data/out/fig3.h5 | --quick] \
//!     [--params FILE] [--set key=value ...] [--orbits 1.9,5,9.86,10,19.5,27.5] [--out FILE.h5]
//! ```
//!
//! The impact points come from `--from` (default `data/out/fig3.h5`, made by
//! `cargo run --release -p studies --bin fig3`); `--quick` runs a small sweep (40 torque
//! values over [1, 30]) instead. Writes `/impacts/points` `[m, 3]` (`T/Ta, u, v`),
//! `/impacts/contact` `[m]`, `/orbits/torque_ratio` `[k]`, `/orbits/<i>/orbit`
//! `[n, 3]` (`tau, u, v`) with attributes as in `fig5`, `/bearing/curve_<j>` `[n, 2]`;
//! PNG and SVG of the impact points (`<stem>`) and of the orbits (`<stem>_orbits`).

use anyhow::{Context, Result};
use clap::Parser;
use rotor::orbits::SteadySettings;
use studies::cli::{CommonArgs, output_path};
use studies::fig3::{self, Fig3Config};
use studies::run::SolverArgs;

/// Impact points of the fig3 sweep in (T/Ta, u, v) and the orbits at chosen torques.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("quick", |a| a.help("Run a small sweep (40 torque values over [1, 30]) instead of reading --from")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/fig4.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// The fig3 file to read the impact points from.
    #[arg(long, value_name = "FILE", default_value = "data/out/fig3.h5")]
    from: std::path::PathBuf,
    /// Torque ratios of the orbit panels, comma-separated.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "1.9,5,9.86,10,19.5,27.5",
        value_delimiter = ','
    )]
    orbits: Vec<f64>,
    /// Length of the steady part of each orbit (unit 1/omega).
    #[arg(long, value_name = "T", default_value_t = 150.0)]
    duration: f64,
}

/// The steady impacts of a small sweep (40 torque values over [1, 30]).
fn quick_sweep(
    loaded: &studies::cli::LoadedParams,
    cli: &Cli,
    out: &std::path::Path,
) -> Result<studies::fig4::Impacts> {
    let config = Fig3Config {
        lo: 1.0,
        hi: 30.0,
        n: 40,
        method: cli.solver.method.into(),
        settings: cli.solver.settings_or(rotor::DEFAULT_RTOL)?,
        criteria: Default::default(),
        progress: cli.common.progress(),
    };
    let journal = out.with_extension("quick_sweep.h5");
    let sweep = fig3::run(loaded, &config, &journal, true, None, false)?;
    studies::sweep::finish(&fig3::sweep_spec(loaded, &config, &journal, false, None))?;
    Ok(studies::fig4::impacts_of(&sweep))
}

studies::study_main!(Cli, refuses: ["--no-plot", "--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    studies::cli::ensure_positive("--duration", cli.duration)?;
    for &r in &cli.orbits {
        studies::cli::ensure_positive("--orbits: a torque ratio", r)?;
    }
    anyhow::ensure!(!cli.orbits.is_empty(), "--orbits: no torque ratios given");
    let n_orbits = cli.orbits.len() as f64;
    // Each orbit keeps 20 samples per time unit, a time and six state components each.
    let duration = format!("--duration {}", studies::cli::show(cli.duration));
    let samples = n_orbits * (cli.duration * 20.0).ceil();
    studies::cli::ensure_fits(&duration, samples, 56.0)?;
    let seconds = n_orbits * cli.duration * studies::cli::SECONDS_PER_TIME_UNIT;
    studies::cli::warn_if_long(&format!("fig4 {duration}"), seconds, false);
    let method = cli.solver.method.into();
    let settings = cli.solver.settings()?;
    let loaded = cli.common.load_params()?;
    let (read, source) = if cli.common.quick {
        let source = "quick sweep (40 torque values over [1, 30])";
        (None, source.to_string())
    } else {
        let from = cli.from.display();
        let read = studies::fig4::read(&cli.from).with_context(|| format!("--from {from}"))?;
        (Some(read), from.to_string())
    };
    let path = output_path(cli.common.out.as_deref(), "fig4")?;
    let impacts = match read {
        Some(r) => r,
        None => quick_sweep(&loaded, &cli, &path)?,
    };
    let rtol = settings.rtol.get(0);
    let set = SteadySettings {
        method,
        rtol,
        duration: cli.duration,
    };
    let orbits = set.at_torques(&loaded.params, &cli.orbits)?;

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    let outline = studies::fig4::write(&mut w, &impacts, source, &loaded.params, &orbits)?;
    let written = w.commit()?;
    studies::fig4::draw(
        &loaded.params,
        &impacts,
        &outline,
        &orbits,
        &written.with_extension(""),
    )?;
    for (r, o) in &orbits {
        println!(
            "fig4 orbit T/Ta = {r}: settled {} at tau = {:.0}, mean speed {:.4}, {}",
            o.settled,
            o.t_start,
            o.mean_speed,
            o.label()
        );
    }
    println!(
        "fig4: {} impact points -> {} (+ .png, .svg, _orbits.png, _orbits.svg)",
        impacts.0.len(),
        written.display()
    );
    Ok(())
}
