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
//! `branches.svg` beside it.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use continuation::BifurcationKind;
use indicatif::ProgressBar;
use integrator::Method;
use plot::{Figure, LegendPosition, Line, Panel, Scatter, palette};
use rayon::prelude::*;
use rotor::branches::{
    BranchParameter, FollowSettings, OrbitSettings, RotorBifurcation, RotorBranch, RotorFamily,
    find_rotor_orbit, follow_branch, section_phase, switch_period_doubling,
};
use store::FileWriter;
use studies::cli::{CommonArgs, output_path, progress_bar};

/// The most levels of period doubling followed.
const MAX_DOUBLINGS: usize = 12;
/// A lower bound on the memory one branch point takes (state, parameter, multipliers).
const BYTES_PER_POINT: f64 = 128.0;

/// Periodic orbits of the rotor and their branches over the range of Figure 3.
#[derive(Parser, Debug)]
#[command(version, about)]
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
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    cli.common.refuse("branches", &["--fresh"])?;
    cli.common.init_threads()?;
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
    let n_branches = if cli.seeds.is_empty() {
        if cli.common.quick { 6 } else { cli.n_seeds }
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
        let n = if cli.common.quick { 6 } else { cli.n_seeds };
        studies::cli::ensure_at_least("--n-seeds", n, 1)?;
        (0..n)
            .map(|i| continuation::basins::cell_centre((lo, hi), n, i))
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
    let max_points = if cli.common.quick {
        cli.max_points.min(40)
    } else {
        cli.max_points
    };
    let oset = OrbitSettings::default();
    let mut fset = FollowSettings::default();
    fset.cont.p_min = lo;
    fset.cont.p_max = hi;
    fset.cont.h_max = cli.h_max;
    // Watch the contacts' gap events: grazings are located and continued past.
    fset.cont.gap_events = Some(rotor::curves::gap_events(&loaded.params));
    fset.cont.grazing = true;
    fset.max_points = max_points;
    let dots = match &cli.fig3 {
        Some(f) => Some(studies::fig3::read(f).with_context(|| format!("--fig3 {}", f.display()))?),
        None => None,
    };
    let path = output_path(cli.common.out.as_deref(), "branches")?;

    let start = std::time::Instant::now();
    let show = cli.common.progress();
    let bar = progress_bar(
        seeds.len() as u64,
        "branches {bar:40} {pos}/{len} seeds {msg} [{elapsed}]",
        show,
    );
    // Each seed: its orbit, then the branch both ways (independent per seed).
    let found: Vec<(f64, Result<Vec<RotorBranch>>)> = seeds
        .par_iter()
        .map(|&s| {
            let t_seed = std::time::Instant::now();
            let r = (|| -> Result<Vec<RotorBranch>> {
                let o = match find_rotor_orbit(&fam, s, &oset) {
                    Ok(o) => o,
                    // The steady run found no period: if a contact-free whirl exists
                    // at this torque, seed from its closed form (rotor::curves).
                    Err(e) => match (parameter, rotor::curves::whirl_at(&fam.params_at(s), s)) {
                        (BranchParameter::TorqueRatio, Some(x)) => rotor::branches::evaluate(
                            &fam,
                            &rotor::curves::ANGLE_SECTION,
                            &fam.params_at(s).full_state(&x),
                            s,
                            1,
                            &oset.shoot,
                        )
                        .with_context(|| format!("{e:#}; the closed-form whirl failed too"))?,
                        _ => return Err(e),
                    },
                };
                let mut out = Vec::new();
                for (dir, way) in [(-1.0, "down"), (1.0, "up")] {
                    out.push(follow_branch(&fam, &o, dir, &fset, |p| {
                        bar.set_message(format!("seed {s} {way}: {} = {p:.4}", parameter.key()));
                    })?);
                }
                Ok(out)
            })();
            let what = match &r {
                Ok(halves) => format!(
                    "{} points",
                    halves
                        .iter()
                        .map(|h| h.orbits.len())
                        .sum::<usize>()
                        .saturating_sub(1)
                ),
                Err(_) => "failed".to_string(),
            };
            say(
                &bar,
                format!(
                    "seed {} = {s}: {what} in {:.1} s",
                    parameter.key(),
                    t_seed.elapsed().as_secs_f64()
                ),
            );
            bar.inc(1);
            (s, r)
        })
        .collect();
    bar.finish_and_clear();

    // Join the two halves of each seed, drop seeds already on an earlier branch.
    let mut branches: Vec<(f64, RotorBranch)> = Vec::new();
    let mut skipped = Vec::new();
    for (s, r) in found {
        match r {
            Ok(mut halves) => {
                let up = halves.pop().context("two halves")?;
                let mut down = halves.pop().context("two halves")?;
                down.orbits.reverse();
                down.orbits.extend(up.orbits.into_iter().skip(1));
                down.bifurcations.extend(up.bifurcations);
                down.stop = format!("down: {}; up: {}", down.stop, up.stop);
                let seed_orbit = &down.orbits[0];
                let dup = branches.iter().any(|(_, b)| on_branch(b, seed_orbit));
                if dup {
                    skipped.push(format!("seed {s}: on an earlier branch"));
                } else {
                    branches.push((s, down));
                }
            }
            Err(e) => skipped.push(format!("seed {s}: {e:#}")),
        }
    }
    // Period doublings: switch to the doubled branch and follow it. The doublings of one
    // level are independent: they run in parallel and are kept in their serial order.
    let mut level = 0;
    let mut todo: Vec<usize> = (0..branches.len()).collect();
    while level < cli.doublings && !todo.is_empty() {
        let jobs: Vec<RotorBifurcation> = todo
            .iter()
            .flat_map(|&i| {
                branches[i].1.bifurcations.iter().filter(|b| {
                    b.kind == BifurcationKind::PeriodDoubling && b.critical_distance < 1e-3
                })
            })
            .cloned()
            .collect();
        let bar = progress_bar(
            jobs.len() as u64,
            &format!(
                "period doublings, level {} {{bar:40}} {{pos}}/{{len}} [{{elapsed}}]",
                level + 1
            ),
            show,
        );
        let doubled: Vec<(f64, Result<RotorBranch>)> = jobs
            .par_iter()
            .map(|pd| {
                let t_pd = std::time::Instant::now();
                let r = follow_doubling(&fam, pd, &fset);
                let what = match &r {
                    Ok(b) => format!("{} points", b.orbits.len()),
                    Err(_) => "failed".to_string(),
                };
                say(
                    &bar,
                    format!(
                        "period doubling at {} = {:.6}: {what} in {:.1} s",
                        parameter.key(),
                        pd.p,
                        t_pd.elapsed().as_secs_f64()
                    ),
                );
                bar.inc(1);
                (pd.p, r)
            })
            .collect();
        bar.finish_and_clear();
        let mut next = Vec::new();
        for (p, r) in doubled {
            match r {
                Ok(b) => {
                    next.push(branches.len());
                    branches.push((p, b));
                }
                Err(e) => skipped.push(format!("period doubling at {p}: {e:#}")),
            }
        }
        todo = next;
        level += 1;
    }
    let wall = start.elapsed().as_secs_f64();

    let written = write(&path, &loaded, &fam, &oset, &branches, &seeds)?;
    if !cli.common.no_plot {
        let stem = written.with_extension("");
        draw(&branches, dots.as_ref(), lo, hi, parameter, &stem)
            .with_context(|| format!("drawing {}", stem.display()))?;
    }
    for s in &skipped {
        eprintln!("branches: {s}");
    }
    let nb: usize = branches.iter().map(|(_, b)| b.bifurcations.len()).sum();
    // Each bifurcation once, by parameter: a branch's symmetric copies and the doubled
    // branches through their parent's period doublings meet the same points again.
    let mut found: Vec<(f64, &'static str)> = branches
        .iter()
        .flat_map(|(_, b)| b.bifurcations.iter().map(|f| (f.p, kind_name(f.kind))))
        .collect();
    found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(b.1)));
    let mut list: Vec<String> = found
        .iter()
        .map(|(p, kind)| format!("{kind}@{p:.4}"))
        .collect();
    list.dedup();
    println!(
        "branches: {} seeds, {} branches, {} points, {nb} bifurcations ({} distinct to 4 \
         decimals: {}) in {wall:.1} s -> {}",
        seeds.len(),
        branches.len(),
        branches.iter().map(|(_, b)| b.orbits.len()).sum::<usize>(),
        list.len(),
        list.join(", "),
        written.display()
    );
    Ok(())
}

fn kind_name(k: BifurcationKind) -> &'static str {
    match k {
        BifurcationKind::Fold => "fold",
        BifurcationKind::PeriodDoubling => "period_doubling",
        BifurcationKind::NeimarkSacker => "neimark_sacker",
        BifurcationKind::Grazing => "grazing",
    }
}

fn kind_code(k: BifurcationKind) -> i64 {
    match k {
        BifurcationKind::Fold => 0,
        BifurcationKind::PeriodDoubling => 1,
        BifurcationKind::NeimarkSacker => 2,
        BifurcationKind::Grazing => 3,
    }
}

/// The branch of doubled period born at the period doubling `pd`, followed away from it;
/// its first point is the period doubling's orbit, counted twice round.
fn follow_doubling(
    fam: &RotorFamily,
    pd: &RotorBifurcation,
    fset: &FollowSettings,
) -> Result<RotorBranch> {
    let o = switch_period_doubling(fam, pd, &fset.cont.shoot)?;
    let dir = (o.p - pd.p).signum();
    let mut b = follow_branch(fam, &o, dir, fset, |_| {})?;
    let mut first = pd.orbit.clone();
    first.k = o.k;
    first.contacts.peaks.extend(pd.orbit.contacts.peaks.clone());
    b.orbits.insert(0, first);
    b.stop = format!(
        "from the period doubling at {} = {:.6}; {}",
        fam.parameter.key(),
        pd.p,
        b.stop
    );
    Ok(b)
}

/// A line above the progress bar, or on stderr when the bar is hidden (not a terminal).
fn say(bar: &ProgressBar, line: String) {
    if bar.is_hidden() {
        eprintln!("branches: {line}");
    } else {
        bar.println(line);
    }
}

/// Whether the orbit `o` lies on the branch `b`: between two consecutive points of the
/// branch, the linear interpolation matches `o` within 1e-2 (relative). On the same
/// section the states are compared; on another section (a seed picks its own phase) the
/// phase-free features are: the period, and the peak forces of the period, sorted.
fn on_branch(b: &RotorBranch, o: &rotor::branches::RotorOrbit) -> bool {
    if b.k != o.k {
        return false;
    }
    let same_section = section_phase(&b.section) == section_phase(&o.section);
    let close =
        |a: f64, c: f64, s: f64, v: f64| (a + s * (c - a) - v).abs() <= 1e-2 * (1.0 + v.abs());
    let sorted = |x: &rotor::branches::RotorOrbit| {
        let mut f = x.peak_forces();
        f.sort_by(f64::total_cmp);
        f
    };
    let fo = sorted(o);
    b.orbits.windows(2).any(|w| {
        let (a, c) = (&w[0], &w[1]);
        let (pa, pc) = (a.p.min(c.p), a.p.max(c.p));
        if o.p < pa || o.p > pc || pc == pa {
            return false;
        }
        let s = (o.p - a.p) / (c.p - a.p);
        if same_section {
            return a
                .x
                .iter()
                .zip(&c.x)
                .zip(&o.x)
                .all(|((xa, xc), xo)| close(*xa, *xc, s, *xo));
        }
        let (fa, fc) = (sorted(a), sorted(c));
        close(a.period, c.period, s, o.period)
            && fa.len() == fo.len()
            && fc.len() == fo.len()
            && fa
                .iter()
                .zip(&fc)
                .zip(&fo)
                .all(|((x, y), z)| close(*x, *y, s, *z))
    })
}

fn write(
    path: &std::path::Path,
    loaded: &studies::cli::LoadedParams,
    fam: &RotorFamily,
    oset: &OrbitSettings,
    branches: &[(f64, RotorBranch)],
    seeds: &[f64],
) -> Result<PathBuf> {
    let mut w: FileWriter =
        studies::output::create(path, loaded, Method::Dop853, &oset.shoot.integration)?;
    let key = fam.parameter.key();
    w.set_attr("/", "continuation_parameter", key)?;
    w.write_f64("/seeds", seeds, &[seeds.len()])?;
    w.set_unit("/seeds", "1", "seed values of the continuation parameter")?;
    let names = studies::output::state_names(&fam.base);
    for (i, (seed, b)) in branches.iter().enumerate() {
        let g = format!("/branches/{i}");
        let n = b.orbits.len();
        let pv: Vec<f64> = b.orbits.iter().map(|o| o.p).collect();
        w.write_f64(&format!("{g}/{key}"), &pv, &[n])?;
        w.set_unit(
            &format!("{g}/{key}"),
            "1",
            "continuation parameter at each point",
        )?;
        if key != "torque_ratio" {
            let tr = vec![fam.base.torque_ratio; n];
            w.write_f64(&format!("{g}/torque_ratio"), &tr, &[n])?;
            w.set_unit(&format!("{g}/torque_ratio"), "Ta", "torque ratio (fixed)")?;
        }
        let dim = b.orbits[0].x.len();
        let st: Vec<f64> = b.orbits.iter().flat_map(|o| o.x.clone()).collect();
        w.write_f64(&format!("{g}/state"), &st, &[n, dim])?;
        studies::output::set_state_columns(&mut w, &format!("{g}/state"), &names)?;
        w.set_unit(
            &format!("{g}/state"),
            "eps, eps omega, rad, omega",
            "orbit point on the section, columns as named in `columns`",
        )?;
        let per: Vec<f64> = b.orbits.iter().map(|o| o.period).collect();
        w.write_f64(&format!("{g}/period"), &per, &[n])?;
        w.set_unit(
            &format!("{g}/period"),
            "1/omega",
            "time of k section returns",
        )?;
        let m = dim - 1;
        let mu: Vec<f64> = b
            .orbits
            .iter()
            .flat_map(|o| {
                let mut v: Vec<f64> = o.multipliers.iter().flat_map(|(a, c)| [*a, *c]).collect();
                v.resize(2 * m, f64::NAN);
                v
            })
            .collect();
        w.write_f64(&format!("{g}/multipliers"), &mu, &[n, m, 2])?;
        w.set_unit(
            &format!("{g}/multipliers"),
            "1",
            "Floquet multipliers (re, im), decreasing modulus",
        )?;
        let stable: Vec<i64> = b.orbits.iter().map(|o| i64::from(o.stable())).collect();
        w.write_i64(&format!("{g}/stable"), &stable, &[n])?;
        w.set_attr(
            &format!("{g}/stable"),
            "description",
            "1 if every multiplier is inside the unit circle",
        )?;
        let np = b
            .orbits
            .iter()
            .map(|o| o.contacts.peaks.len())
            .max()
            .unwrap_or(0);
        let pf: Vec<f64> = b
            .orbits
            .iter()
            .flat_map(|o| {
                let mut v = o.peak_forces();
                v.resize(np, f64::NAN);
                v
            })
            .collect();
        w.write_f64(&format!("{g}/peak_force"), &pf, &[n, np])?;
        w.set_unit(
            &format!("{g}/peak_force"),
            "k1 eps",
            "peak normal force of each contact interval of the period, in time order (NaN padding)",
        )?;
        let pc: Vec<i64> = b
            .orbits
            .iter()
            .flat_map(|o| {
                let mut v: Vec<i64> = o.contacts.peaks.iter().map(|p| p.contact).collect();
                v.resize(np, -2);
                v
            })
            .collect();
        w.write_i64(&format!("{g}/peak_contact"), &pc, &[n, np])?;
        w.set_attr(
            &format!("{g}/peak_contact"),
            "description",
            "contact of each interval: pins 0..n_pins-1, ring -1, padding -2",
        )?;
        w.set_attr(&g, "returns", b.k as i64)?;
        w.set_attr(&g, "section_phase", section_phase(&b.section))?;
        w.set_attr(&g, "seed", *seed)?;
        w.set_attr(&g, "stop", b.stop.as_str())?;
        let nb = b.bifurcations.len();
        let kinds: Vec<i64> = b.bifurcations.iter().map(|f| kind_code(f.kind)).collect();
        w.write_i64(&format!("{g}/bifurcations/kind"), &kinds, &[nb])?;
        w.set_attr(
            &format!("{g}/bifurcations/kind"),
            store::schema::ENUM_MAPPING_ATTR,
            "0=fold,1=period_doubling,2=neimark_sacker,3=grazing",
        )?;
        let bp: Vec<f64> = b.bifurcations.iter().map(|f| f.p).collect();
        w.write_f64(&format!("{g}/bifurcations/{key}"), &bp, &[nb])?;
        w.set_unit(
            &format!("{g}/bifurcations/{key}"),
            "1",
            "located parameter value",
        )?;
        let cd: Vec<f64> = b.bifurcations.iter().map(|f| f.critical_distance).collect();
        w.write_f64(&format!("{g}/bifurcations/critical_distance"), &cd, &[nb])?;
        w.set_unit(&format!("{g}/bifurcations/critical_distance"), "1", "distance of the nearest multiplier to +1, -1 or the unit circle at the located point (large: a jump across it)")?;
        let bm: Vec<f64> = b
            .bifurcations
            .iter()
            .flat_map(|f| {
                let mut v: Vec<f64> = f
                    .orbit
                    .multipliers
                    .iter()
                    .flat_map(|(a, c)| [*a, *c])
                    .collect();
                v.resize(2 * m, f64::NAN);
                v
            })
            .collect();
        w.write_f64(&format!("{g}/bifurcations/multipliers"), &bm, &[nb, m, 2])?;
        w.set_unit(
            &format!("{g}/bifurcations/multipliers"),
            "1",
            "Floquet multipliers at the located point",
        )?;
        let bs: Vec<f64> = b
            .bifurcations
            .iter()
            .flat_map(|f| f.orbit.x.clone())
            .collect();
        w.write_f64(&format!("{g}/bifurcations/state"), &bs, &[nb, dim])?;
        studies::output::set_state_columns(&mut w, &format!("{g}/bifurcations/state"), &names)?;
        w.set_unit(
            &format!("{g}/bifurcations/state"),
            "eps, eps omega, rad, omega",
            "orbit point on the section at the located point",
        )?;
    }
    w.set_attr("/", "n_branches", branches.len() as i64)?;
    Ok(w.commit()?)
}

/// Cuts a polyline into dashes (NaN-separated) of about `frac` of the axes per dash.
fn dashed(points: &[(f64, f64)], sx: f64, sy: f64, frac: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut acc = 0.0;
    let mut on = true;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) / sx).hypot((b.1 - a.1) / sy);
        let steps = ((len / (frac / 4.0)).ceil() as usize).max(1);
        for s in 0..steps {
            let t0 = s as f64 / steps as f64;
            let t1 = (s + 1) as f64 / steps as f64;
            let p0 = (a.0 + t0 * (b.0 - a.0), a.1 + t0 * (b.1 - a.1));
            let p1 = (a.0 + t1 * (b.0 - a.0), a.1 + t1 * (b.1 - a.1));
            if on {
                out.push(p0);
                out.push(p1);
            }
            acc += len / steps as f64;
            if acc >= frac {
                acc = 0.0;
                if on {
                    out.push((f64::NAN, f64::NAN));
                }
                on = !on;
            }
        }
    }
    out
}

fn draw(
    branches: &[(f64, RotorBranch)],
    sweep: Option<&studies::fig3::Sweep>,
    lo: f64,
    hi: f64,
    parameter: BranchParameter,
    stem: &std::path::Path,
) -> Result<()> {
    let mut fmax: f64 = 1.0;
    let mut panel = Panel::new()
        .title("Branches of periodic orbits: peak force of each contact per period (solid stable, dashed unstable)")
        .x_label(match parameter {
            BranchParameter::TorqueRatio => "torque ratio T/Ta",
            BranchParameter::R0 => "clearance R0 (eps)",
            BranchParameter::Lp => "pin length lp (eps)",
        })
        .y_label("peak normal force (k1 eps)")
        .x_range(lo, hi);
    if let Some(s) = sweep
        && parameter == BranchParameter::TorqueRatio
    {
        let pts: Vec<(f64, f64)> = s.force_dots().iter().map(|d| d.0).collect();
        fmax = pts.iter().map(|p| p.1).fold(fmax, f64::max);
        panel = panel.scatter(
            Scatter::new(pts)
                .color(plot::Color::rgb(150, 150, 150))
                .size(1.5)
                .label("fig3 sweep (from rest)"),
        );
    }
    let mut bmax: f64 = 0.0;
    let (mut pmin, mut pmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, b) in branches {
        for o in &b.orbits {
            let f = o
                .peak_forces()
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max);
            if f > 0.0 {
                pmin = pmin.min(o.p);
                pmax = pmax.max(o.p);
            }
            bmax = bmax.max(f);
        }
    }
    fmax = fmax.max(bmax);
    let sx = hi - lo;
    let sy = fmax;
    for (i, (seed, b)) in branches.iter().enumerate() {
        let color = palette(i + 1);
        let mut labelled = false;
        // Pieces of constant stability and contact count.
        let mut start = 0;
        for j in 1..=b.orbits.len() {
            let split = j == b.orbits.len()
                || b.orbits[j].stable() != b.orbits[start].stable()
                || b.orbits[j].contacts.peaks.len() != b.orbits[start].contacts.peaks.len();
            if !split {
                continue;
            }
            let end = if j < b.orbits.len() { j + 1 } else { j };
            let piece = &b.orbits[start..end.min(b.orbits.len())];
            let stable = b.orbits[start].stable();
            let nc = b.orbits[start].contacts.peaks.len();
            for c in 0..nc {
                let pts: Vec<(f64, f64)> = piece
                    .iter()
                    .filter(|o| o.contacts.peaks.len() == nc)
                    .map(|o| (o.p, o.contacts.peaks[c].force))
                    .collect();
                let pts = if pts.len() == 1 {
                    vec![pts[0], pts[0]]
                } else {
                    pts
                };
                let pts = if stable {
                    pts
                } else {
                    dashed(&pts, sx, sy, 0.01)
                };
                let mut l = Line::new(pts).color(color).width(2);
                if !labelled {
                    l = l.label(format!("period {} (seed {seed:.3})", b.k));
                    labelled = true;
                }
                panel = panel.line(l);
            }
            start = j;
        }
    }
    let full = panel
        .clone()
        .y_range(0.0, fmax * 1.05)
        .legend(LegendPosition::TopRight);
    // The branches' forces are often far below the sweep's: an enlargement to them.
    let fig = if bmax > 0.0 && bmax < 0.3 * fmax {
        let pad = 0.05 * (pmax - pmin).max(0.2 * (hi - lo) / 10.0);
        let zoom = panel
            .title(format!(
                "Enlarged to the branches with contacts: T/Ta {:.3} to {:.3}, peak forces up to {:.3}",
                pmin, pmax, bmax
            ))
            .x_range((pmin - pad).max(lo), (pmax + pad).min(hi))
            .y_range(0.0, bmax * 1.2)
            .legend(LegendPosition::TopRight);
        Figure::new(1600, 1500).grid(2, 1).panel(full).panel(zoom)
    } else {
        Figure::new(1600, 900).panel(full)
    };
    fig.save(stem)?;
    Ok(())
}
