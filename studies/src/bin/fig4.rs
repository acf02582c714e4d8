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

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Parser;
use model::params::Value;
use plot::{Figure, Line, Panel, Panel3d, Plane, Scatter, Series3d, palette, plane};
use rotor::regime::{Transient, bearing_outline, steady_orbit};
use rotor::steady::SteadyCriteria;
use studies::cli::{CommonArgs, output_path};
use studies::fig3::{self, Fig3Config};
use studies::run::SolverArgs;

/// Impact points of the fig3 sweep in (T/Ta, u, v) and the orbits at chosen torques.
#[derive(Parser, Debug)]
#[command(version, about)]
#[command(mut_arg("quick", |a| a.help("Run a small sweep (40 torque values over [1, 30]) instead of reading --from")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/fig4.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    solver: SolverArgs,
    /// The fig3 file to read the impact points from.
    #[arg(long, value_name = "FILE", default_value = "data/out/fig3.h5")]
    from: PathBuf,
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

/// `(T/Ta, u, v)` and the contact of every steady impact.
fn read_points(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<i64>)> {
    anyhow::ensure!(
        path.is_file(),
        "{} not found: make it with `cargo run --release -p studies --bin fig3` \
         (or pass --quick for a small sweep, or --from FILE)",
        path.display()
    );
    let r = store::FileReader::open(path).with_context(|| format!("opening {}", path.display()))?;
    let pos = r.read_f64("/impacts/position")?;
    let tr = r.read_f64("/impacts/torque_ratio")?;
    let contact = r.read_i64("/impacts/contact")?;
    let m = tr.data.len();
    anyhow::ensure!(
        pos.data.len() == 2 * m && contact.data.len() == m,
        "{}: /impacts/position, /impacts/torque_ratio and /impacts/contact disagree in length",
        path.display()
    );
    let pts = (0..m)
        .map(|i| [tr.data[i], pos.data[2 * i], pos.data[2 * i + 1]])
        .collect();
    Ok((pts, contact.data))
}

fn quick_points(
    loaded: &studies::cli::LoadedParams,
    cli: &Cli,
    out: &Path,
) -> Result<(Vec<[f64; 3]>, Vec<i64>)> {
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
    let mut pts = Vec::new();
    let mut contact = Vec::new();
    for p in &sweep.points {
        for i in &p.impacts {
            pts.push([p.r, i.u, i.v]);
            contact.push(i.contact);
        }
    }
    Ok((pts, contact))
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common
        .refuse("fig4", &["--no-plot", "--fresh", "--range"])?;
    cli.common.init_threads()?;
    studies::cli::ensure_positive("--duration", cli.duration)?;
    for &r in &cli.orbits {
        studies::cli::ensure_positive("--orbits: a torque ratio", r)?;
    }
    anyhow::ensure!(!cli.orbits.is_empty(), "--orbits: no torque ratios given");
    let n_orbits = cli.orbits.len() as f64;
    // Each orbit keeps 20 samples per time unit, a time and six state components each.
    studies::cli::ensure_fits(
        &format!("--duration {}", studies::cli::show(cli.duration)),
        n_orbits * (cli.duration * 20.0).ceil(),
        56.0,
    )?;
    studies::cli::warn_if_long(
        &format!("fig4 --duration {}", studies::cli::show(cli.duration)),
        n_orbits * cli.duration * studies::cli::SECONDS_PER_TIME_UNIT,
        false,
    );
    let method = cli.solver.method.into();
    let settings = cli.solver.settings()?;
    let loaded = cli.common.load_params()?;
    let read = if cli.common.quick {
        None
    } else {
        Some(read_points(&cli.from).with_context(|| format!("--from {}", cli.from.display()))?)
    };
    let path = output_path(cli.common.out.as_deref(), "fig4")?;
    let (points, contact) = match read {
        Some(r) => r,
        None => quick_points(&loaded, &cli, &path)?,
    };
    let rtol = settings.rtol.get(0);
    let transient = Transient::Steady(SteadyCriteria::default());
    let samples = (cli.duration * 20.0).ceil() as usize;
    let mut orbits = Vec::new();
    for &r in &cli.orbits {
        let mut p = loaded.params.clone();
        p.set("torque_ratio", Value::Number(r))?;
        p.validate()?;
        let o = steady_orbit(&p, method, rtol, &transient, cli.duration, samples)
            .with_context(|| format!("orbit at T/Ta = {r}"))?;
        orbits.push((r, o));
    }

    let mut w = studies::output::create(&path, &loaded, method, &settings)?;
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    w.write_f64("/impacts/points", &flat, &[points.len(), 3])?;
    w.set_unit(
        "/impacts/points",
        "Ta, eps, eps",
        "steady impacts of the sweep: torque ratio, disk centre (u, v) at the force peak",
    )?;
    w.set_attr(
        "/impacts/points",
        "source",
        if cli.common.quick {
            "quick sweep (40 torque values over [1, 30])".to_string()
        } else {
            cli.from.display().to_string()
        },
    )?;
    w.write_i64("/impacts/contact", &contact, &[contact.len()])?;
    w.set_attr(
        "/impacts/contact",
        "description",
        "pins 0..n_pins-1, ring -1",
    )?;
    let outline = bearing_outline(&loaded.params);
    for (i, c) in outline.iter().enumerate() {
        let name = format!("/bearing/curve_{i}");
        let f: Vec<f64> = c.iter().flat_map(|&(a, b)| [a, b]).collect();
        w.write_f64(&name, &f, &[c.len(), 2])?;
        w.set_unit(
            &name,
            "eps",
            "disk-centre workspace: curve 0 the ring |B| = R0, then pin i's contact arc",
        )?;
    }
    let ratios: Vec<f64> = orbits.iter().map(|o| o.0).collect();
    w.write_f64("/orbits/torque_ratio", &ratios, &[ratios.len()])?;
    w.set_unit(
        "/orbits/torque_ratio",
        "Ta",
        "torque ratio of each orbit group",
    )?;
    for (i, (_, o)) in orbits.iter().enumerate() {
        let g = format!("/orbits/{i}");
        studies::output::write_steady_orbit(o, &mut w, &g)?;
    }
    let written = w.commit()?;
    let stem = written.with_extension("");

    // Impact points: 3D view and the three projections.
    let color_of = |c: i64| {
        if c < 0 {
            palette(7)
        } else {
            palette(c as usize)
        }
    };
    let colors: Vec<_> = contact.iter().map(|&c| color_of(c)).collect();
    let view = Panel3d::new()
        .title("Steady impact points")
        .labels("T/Ta", "u", "v")
        .series(Series3d::dots(points.clone()).size(1.5));
    let proj = |pl: Plane, xl: &str, yl: &str| {
        Panel::new().x_label(xl).y_label(yl).scatter(
            Scatter::new(plane(&points, pl))
                .colors(colors.clone())
                .size(1.5),
        )
    };
    let mut fig = Figure::new(1400, 1200).grid(2, 2);
    fig.push(view);
    fig.push(proj(Plane::XY, "T/Ta", "u = x/eps").title("(T/Ta, u)"));
    fig.push(proj(Plane::XZ, "T/Ta", "v = y/eps").title("(T/Ta, v)"));
    let mut xy = proj(Plane::YZ, "u = x/eps", "v = y/eps").title("(u, v), colour: contact");
    for c in &outline {
        xy = xy.line(Line::new(c.clone()).color(palette(7)).width(1));
    }
    fig.push(xy);
    fig.save(&stem)
        .with_context(|| format!("drawing {}", stem.display()))?;

    // Orbits.
    let cols = 3.min(orbits.len().max(1));
    let rows = orbits.len().div_ceil(cols).max(1);
    let mut ofig = Figure::new(450 * cols as u32, 450 * rows as u32).grid(rows, cols);
    for (i, (r, o)) in orbits.iter().enumerate() {
        let mut pnl = Panel::new()
            .title(format!("T/Ta = {r}: {}", o.label()))
            .x_label("u")
            .y_label("v");
        for c in &outline {
            pnl = pnl.line(Line::new(c.clone()).color(palette(7)).width(1));
        }
        let xy: Vec<(f64, f64)> = o.path.iter().map(|p| (p[1], p[2])).collect();
        pnl = pnl.line(Line::new(xy).color(palette(i)).width(1));
        ofig.push(pnl);
    }
    let ostem = PathBuf::from(format!("{}_orbits", stem.display()));
    ofig.save(&ostem)
        .with_context(|| format!("drawing {}", ostem.display()))?;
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
        points.len(),
        written.display()
    );
    Ok(())
}
