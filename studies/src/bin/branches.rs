//! `branches`: the rotor's periodic orbits on the rotor-angle section, continued in
//! `T/Ta` (or the gap `R0` / `lp`), with Floquet multipliers, stability and located
//! folds, period doublings (with a switch to the doubled branch) and Neimark-Sacker
//! points, drawn over the dots of a Figure 3 sweep.
//!
//! ```text
//! cargo run --release -p studies --bin branches -- [--fig3 FILE.h5] [--seeds 5.4,6.5] \
//!     [--parameter torque_ratio] [--range 1:30] [--quick] [--params FILE] \
//!     [--set key=value ...] [--out data/out/branches.h5] [--no-plot]
//! ```
//!
//! Each seed value is run to its steady regime; where that regime is periodic with a
//! contact-free section point its orbit is found by Newton and followed both ways. A
//! torque seed whose steady run shows no period starts instead from the closed-form
//! contact-free whirl (`rotor::curves::whirl_at`) where one clears the pins. Grazings
//! of the contacts are located and continued past.
//! Writes `branches.h5` (datasets documented in `store::schema`) and `branches.png` /
//! `branches.svg` beside it. The seeds' branches are a sweep journaled beside the output
//! (an interrupted run resumes, `--fresh` starts again) and run as shards with
//! `--shard K/N` (merged by `merge`, which then follows the doublings).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use rotor::branches::{BranchParameter, ExploreSettings, RotorFamily};
use rotor::branches::{explore_with, seed_work, seeds_description};
use studies::cli::{CommonArgs, GridArgs, output_path};
use studies::sweep::{self, SweepSpec};

/// The most levels of period doubling followed.
const MAX_DOUBLINGS: usize = 12;
/// A lower bound on the memory one branch point takes (state, parameter, multipliers).
const BYTES_PER_POINT: f64 = 128.0;

/// Periodic orbits of the rotor and their branches over the range of Figure 3.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("range", |a| a.help("Parameter range `lo:hi` of the continuation").default_value("1:30")))]
#[command(mut_arg("quick", |a| a.help("A small run for checks: 6 seeds, 40 points per branch")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/branches.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// Seed values of the parameter (comma-separated); default: an even grid over the
    /// range (`--n-seeds` values).
    #[arg(long, value_delimiter = ',')]
    seeds: Vec<f64>,
    /// Number of seeds of the default grid.
    #[arg(long, default_value_t = 30)]
    n_seeds: usize,
    /// The continuation parameter: torque_ratio, R0 or lp.
    #[arg(long, default_value = "torque_ratio")]
    parameter: String,
    /// Largest number of points per branch.
    #[arg(long, default_value_t = 300)]
    max_points: usize,
    /// Largest arclength step.
    #[arg(long, default_value_t = 0.2)]
    h_max: f64,
    /// Levels of period doubling followed (0: none).
    #[arg(long, default_value_t = 2)]
    doublings: usize,
    /// A fig3 output file whose dots are drawn under the branches.
    #[arg(long, value_name = "FILE")]
    fig3: Option<PathBuf>,
    #[command(flatten)]
    grid: GridArgs,
}

studies::study_main!(Cli, refuses: []);

fn run(cli: Cli) -> Result<()> {
    let loaded = cli.common.load_params()?;
    let parameter = BranchParameter::parse(&cli.parameter)?;
    let (lo, hi) = cli.common.range()?;
    studies::cli::ensure_positive("--h-max", cli.h_max)?;
    studies::cli::ensure_at_least("--max-points", cli.max_points, 2)?;
    anyhow::ensure!(
        cli.doublings <= MAX_DOUBLINGS,
        "--doublings {} is more than {MAX_DOUBLINGS}: each level doubles the period, and an orbit of 2^{MAX_DOUBLINGS} revolutions is beyond the shooting",
        cli.doublings
    );
    let n_grid = if cli.common.quick { 6 } else { cli.n_seeds };
    let n_branches = if cli.seeds.is_empty() {
        n_grid
    } else {
        cli.seeds.len()
    } as f64;
    // Each seed: a branch both ways, and one more per doubling level, each point a state,
    // the parameter and its Floquet multipliers.
    studies::cli::ensure_fits(
        &format!("--n-seeds {} --max-points {}", n_branches, cli.max_points),
        n_branches * 2.0 * (cli.doublings as f64 + 1.0) * cli.max_points as f64,
        BYTES_PER_POINT,
    )?;
    let fam = RotorFamily::new(loaded.params.clone(), parameter)?;
    let seeds: Vec<f64> = if !cli.seeds.is_empty() {
        cli.seeds.clone()
    } else {
        studies::cli::ensure_at_least("--n-seeds", n_grid, 1)?;
        (0..n_grid)
            .map(|i| continuation::basins::cell_centre((lo, hi), n_grid, i))
            .collect()
    };
    for &s in &seeds {
        anyhow::ensure!(
            s.is_finite() && s >= lo && s <= hi,
            "seed {} = {s} is outside --range {lo}:{hi}",
            parameter.key()
        );
        fam.checked_params_at(s)?;
    }
    let mut set = ExploreSettings {
        doublings: cli.doublings,
        ..ExploreSettings::default()
    };
    let cont = &mut set.follow.cont;
    (cont.p_min, cont.p_max, cont.h_max) = (lo, hi, cli.h_max);
    // Watch the contacts' gap events: grazings are located and continued past.
    cont.gap_events = Some(rotor::curves::gap_events(&loaded.params));
    cont.grazing = true;
    set.follow.max_points = match cli.common.quick {
        true => cli.max_points.min(40),
        false => cli.max_points,
    };
    let dots = match &cli.fig3 {
        Some(f) => Some(studies::fig3::read(f).with_context(|| format!("--fig3 {}", f.display()))?),
        None => None,
    };
    cli.grid.start()?;
    let (description, progress) = (seeds_description(&fam, &seeds, &set), cli.common.reporter());
    let (n, fresh, stop_after) = (seeds.len(), cli.common.fresh, cli.grid.stop_after);
    let progress = &*progress;
    let spec = |out: &std::path::Path| {
        SweepSpec::new(
            "branches: seeds",
            &description,
            out,
            fresh,
            stop_after,
            false,
        )
    };
    let out = cli.common.out.as_deref();
    let sharded = cli
        .grid
        .run_shard("branches", out, n, "seeds", |path, shard| {
            let work = seed_work(&fam, &seeds, &set, progress);
            Ok((
                sweep::run_shard_with(&spec(path), n, shard, progress, work)?,
                spec(path),
            ))
        })?;
    if sharded {
        return Ok(());
    }
    let path = output_path(out, "branches")?;
    let start = std::time::Instant::now();
    let found = explore_with(&fam, &seeds, &set, progress, |n, work| {
        sweep::run_with(&spec(&path), n, progress, work)
    })?;
    let wall = start.elapsed().as_secs_f64();
    let (oset, branches) = (&set.orbit, &found.branches);
    let written = studies::branches::write(&path, &loaded, &fam, oset, branches, &seeds)?;
    sweep::finish(&spec(&path))?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        studies::branches::draw(branches, dots.as_ref(), (lo, hi), parameter, &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    for s in &found.skipped {
        eprintln!("branches: {s}");
    }
    let list = found.distinct_bifurcations();
    println!(
        "branches: {} seeds, {} branches, {} points, {} bifurcations ({} distinct to 4 \
         decimals: {}) in {wall:.1} s -> {}",
        seeds.len(),
        branches.len(),
        found.n_points(),
        found.n_bifurcations(),
        list.len(),
        list.join(", "),
        written.display()
    );
    Ok(())
}
