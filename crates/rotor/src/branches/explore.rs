//! The branches through a list of seed values: each seed's orbit, its branch followed
//! both ways, the seeds already on an earlier branch dropped, then the branches of doubled
//! period through the period doublings, level by level.
//!
//! ```text
//!     seed s ─▶ orbit at s (steady run + Newton; for T/Ta, else the closed-form whirl)
//!            ─▶ branch down ∪ branch up          (seeds in parallel, kept in seed order)
//!     level l ─▶ every period doubling of level l - 1 (|mu + 1| < 1e-3) ─▶ branch of 2k
//! ```
//!
//! Every parallel step collects in its serial order: the result is the same for any
//! number of threads. The seeds' branches, the costly and independent part, are the
//! records of a sweep ([`Seed`]) that [`explore_with`] has its caller run (journaled,
//! resumable, as shards: [`sweep::run`]); [`explore`] runs them in memory.

use std::time::Instant;

use anyhow::{Context, Result};
use continuation::BifurcationKind;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sweep::Progress;

use super::{
    BranchParameter, FollowSettings, OrbitSettings, RotorBifurcation, RotorBranch, RotorFamily,
    RotorOrbit, evaluate, find_rotor_orbit, follow_branch, section_phase, switch_period_doubling,
};

/// Settings of [`explore`].
#[derive(Clone, Debug, Default)]
pub struct ExploreSettings {
    /// The orbit search at each seed.
    pub orbit: OrbitSettings,
    /// The continuation of every branch.
    pub follow: FollowSettings,
    /// Levels of period doubling followed (0: none).
    pub doublings: usize,
}

/// What [`explore`] found.
#[derive(Clone, Debug, Default)]
pub struct Exploration {
    /// The branches and the value each started from (its seed, or the parameter of the
    /// period doubling it was born at): the seeds' branches in seed order, then the
    /// doubled branches level by level, each level in its parents' order.
    pub branches: Vec<(f64, RotorBranch)>,
    /// Why a seed or a period doubling gave no branch, one line each.
    pub skipped: Vec<String>,
}

impl Exploration {
    /// Each bifurcation once, as `kind@p` with `p` to 4 decimals, sorted by parameter
    /// then kind: a branch's symmetric copies and the doubled branches through their
    /// parent's period doublings meet the same points again.
    pub fn distinct_bifurcations(&self) -> Vec<String> {
        let mut found: Vec<(f64, &'static str)> = self
            .branches
            .iter()
            .flat_map(|(_, b)| b.bifurcations.iter().map(|f| (f.p, f.kind.name())))
            .collect();
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(b.1)));
        let mut list: Vec<String> = found
            .iter()
            .map(|(p, kind)| format!("{kind}@{p:.4}"))
            .collect();
        list.dedup();
        list
    }

    /// Number of branch points over every branch.
    pub fn n_points(&self) -> usize {
        self.branches.iter().map(|(_, b)| b.orbits.len()).sum()
    }

    /// Number of located bifurcations over every branch.
    pub fn n_bifurcations(&self) -> usize {
        self.branches
            .iter()
            .map(|(_, b)| b.bifurcations.len())
            .sum()
    }
}

/// The orbit at the seed `s`: from the steady run there ([`find_rotor_orbit`]); where
/// that shows no period and the parameter is the torque, from the closed-form
/// contact-free whirl ([`crate::curves::whirl_at`]) if one clears the pins.
pub fn seed_orbit(fam: &RotorFamily, s: f64, set: &OrbitSettings) -> Result<RotorOrbit> {
    match find_rotor_orbit(fam, s, set) {
        Ok(o) => Ok(o),
        Err(e) => match (fam.parameter, crate::curves::whirl_at(&fam.params_at(s), s)) {
            (BranchParameter::TorqueRatio, Some(x)) => evaluate(
                fam,
                &crate::curves::ANGLE_SECTION,
                &fam.params_at(s).full_state(&x),
                s,
                1,
                &set.shoot,
            )
            .with_context(|| format!("{e:#}; the closed-form whirl failed too")),
            _ => Err(e),
        },
    }
}

/// The branch through `o` followed down and up, joined into one in increasing order of
/// the steps away from `o` downwards, then upwards (`o` once).
pub fn follow_both_ways(
    fam: &RotorFamily,
    o: &RotorOrbit,
    set: &FollowSettings,
) -> Result<RotorBranch> {
    let mut down = follow_branch(fam, o, -1.0, set, |_| {})?;
    let up = follow_branch(fam, o, 1.0, set, |_| {})?;
    down.orbits.reverse();
    down.orbits.extend(up.orbits.into_iter().skip(1));
    down.bifurcations.extend(up.bifurcations);
    down.stop = format!("down: {}; up: {}", down.stop, up.stop);
    Ok(down)
}

/// Whether the orbit `o` lies on the branch `b`: between two consecutive points of the
/// branch, the linear interpolation matches `o` within 1e-2 (relative). On the same
/// section the states are compared; on another section (a seed picks its own phase) the
/// phase-free features are: the period, and the peak forces of the period, sorted.
pub fn on_branch(b: &RotorBranch, o: &RotorOrbit) -> bool {
    if b.k != o.k {
        return false;
    }
    let same_section = section_phase(&b.section) == section_phase(&o.section);
    let close =
        |a: f64, c: f64, s: f64, v: f64| (a + s * (c - a) - v).abs() <= 1e-2 * (1.0 + v.abs());
    let all_close = |a: &[f64], c: &[f64], s: f64, v: &[f64]| {
        a.len() == v.len()
            && c.len() == v.len()
            && a.iter()
                .zip(c)
                .zip(v)
                .all(|((xa, xc), xo)| close(*xa, *xc, s, *xo))
    };
    let sorted = |x: &RotorOrbit| {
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
            return all_close(&a.x, &c.x, s, &o.x);
        }
        close(a.period, c.period, s, o.period) && all_close(&sorted(a), &sorted(c), s, &fo)
    })
}

/// The branch of doubled period born at the period doubling `pd`, followed away from it;
/// its first point is the period doubling's orbit, counted twice round.
pub fn follow_doubling(
    fam: &RotorFamily,
    pd: &RotorBifurcation,
    set: &FollowSettings,
) -> Result<RotorBranch> {
    let o = switch_period_doubling(fam, pd, &set.cont.shoot)?;
    let dir = (o.p - pd.p).signum();
    let mut b = follow_branch(fam, &o, dir, set, |_| {})?;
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

/// `work()`, with one note of `progress` naming `what`: the branch's number of points (or
/// its failure) and the time taken.
fn timed<E>(
    progress: &dyn Progress,
    what: String,
    work: impl FnOnce() -> Result<RotorBranch, E>,
) -> Result<RotorBranch, E> {
    let t = Instant::now();
    let r = work();
    let done = match &r {
        Ok(b) => format!("{} points", b.orbits.len()),
        Err(_) => "failed".to_string(),
    };
    progress.note(&format!(
        "branches: {what}: {done} in {:.1} s",
        t.elapsed().as_secs_f64()
    ));
    r
}

/// `work` over `items` in parallel, collected in their order; one note (`what` names the
/// item, [`timed`]) and one advance of `progress` per item.
fn each<T: Sync, E: Send>(
    items: &[T],
    progress: &dyn Progress,
    what: impl Fn(&T) -> String + Sync,
    work: impl Fn(&T) -> Result<RotorBranch, E> + Sync,
) -> Vec<Result<RotorBranch, E>> {
    items
        .par_iter()
        .map(|item| {
            let r = timed(progress, what(item), || work(item));
            progress.advance();
            r
        })
        .collect()
}

/// One seed's branch followed both ways from its orbit, or why it has none (the error
/// and its causes on one line, `{e:#}`): a record of the seeds' sweep of
/// [`explore_with`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Seed(pub Result<RotorBranch, String>);

impl sweep::Record for Seed {
    const NAME: &'static str = "branches.Seed";
    const SCHEMA: u32 = 1;
}

/// The seeds' sweep: `work(i)` is the [`Seed`] of `seeds[i]`, its orbit
/// ([`seed_orbit`]) followed both ways ([`follow_both_ways`]), with one note of
/// `progress` (no advance: the sweep advances).
pub fn seed_work<'a>(
    fam: &'a RotorFamily,
    seeds: &'a [f64],
    settings: &'a ExploreSettings,
    progress: &'a dyn Progress,
) -> impl Fn(usize) -> Seed + Sync + 'a {
    let key = fam.parameter.key();
    move |i| {
        let s = seeds[i];
        Seed(timed(progress, format!("seed {key} = {s}"), || {
            let o = seed_orbit(fam, s, &settings.orbit).map_err(|e| format!("{e:#}"))?;
            follow_both_ways(fam, &o, &settings.follow).map_err(|e| format!("{e:#}"))
        }))
    }
}

/// What determines the seeds' records of [`seed_work`] (for a sweep's fingerprint): the
/// parameters, the family's parameter, the seeds, the orbit and follow settings.
pub fn seeds_description(fam: &RotorFamily, seeds: &[f64], settings: &ExploreSettings) -> String {
    format!(
        "branches.seeds v1\n{}\nparameter={}\nseeds={seeds:?}\norbit={:?}\nfollow={:?}",
        fam.base.to_toml(),
        fam.parameter.key(),
        settings.orbit,
        settings.follow
    )
}

/// The branches through `seeds` (see the module): every seed's orbit and branch, those on
/// an earlier seed's branch dropped, then `settings.doublings` levels of doubled branches
/// through the period doublings (`|mu + 1| < 1e-3` at the located point). Seeds and the
/// doublings of a level run in parallel; a seed or doubling that fails is listed in
/// [`Exploration::skipped`].
pub fn explore(
    fam: &RotorFamily,
    seeds: &[f64],
    settings: &ExploreSettings,
    progress: &dyn Progress,
) -> Exploration {
    progress.start("branches: seeds", seeds.len(), 0);
    let work = seed_work(fam, seeds, settings, progress);
    let found = (0..seeds.len())
        .into_par_iter()
        .map(|i| {
            let r = work(i);
            progress.advance();
            r
        })
        .collect();
    explore_seeds(fam, seeds, settings, progress, found)
}

/// [`explore`] with the seeds' branches from `run_seeds(n, work)`, which returns
/// `work(i)` for each of the `n` seeds in order (e.g. [`sweep::run`], journaled and
/// resumable; `work` is [`seed_work`]); then the seeds on an earlier branch are dropped
/// and the doublings followed as [`explore`] does, the result the same.
pub fn explore_with(
    fam: &RotorFamily,
    seeds: &[f64],
    settings: &ExploreSettings,
    progress: &dyn Progress,
    run_seeds: impl FnOnce(usize, &(dyn Fn(usize) -> Seed + Sync)) -> Result<Vec<Seed>>,
) -> Result<Exploration> {
    let found = run_seeds(seeds.len(), &seed_work(fam, seeds, settings, progress))?;
    anyhow::ensure!(
        found.len() == seeds.len(),
        "{} branches for {} seeds",
        found.len(),
        seeds.len()
    );
    Ok(explore_seeds(fam, seeds, settings, progress, found))
}

/// The exploration from the seeds' branches `found` (in seed order): those on an
/// earlier branch dropped, then the doubling levels.
fn explore_seeds(
    fam: &RotorFamily,
    seeds: &[f64],
    settings: &ExploreSettings,
    progress: &dyn Progress,
    found: Vec<Seed>,
) -> Exploration {
    let key = fam.parameter.key();
    let fset = &settings.follow;
    let mut out = Exploration::default();
    for (&s, Seed(r)) in seeds.iter().zip(found) {
        match r {
            Ok(b) if out.branches.iter().any(|(_, e)| on_branch(e, &b.orbits[0])) => {
                out.skipped.push(format!("seed {s}: on an earlier branch"))
            }
            Ok(b) => out.branches.push((s, b)),
            Err(e) => out.skipped.push(format!("seed {s}: {e:#}")),
        }
    }
    let mut todo: Vec<usize> = (0..out.branches.len()).collect();
    for level in 1..=settings.doublings {
        let jobs: Vec<RotorBifurcation> = todo
            .iter()
            .flat_map(|&i| &out.branches[i].1.bifurcations)
            .filter(|b| b.kind == BifurcationKind::PeriodDoubling && b.critical_distance < 1e-3)
            .cloned()
            .collect();
        if jobs.is_empty() {
            break;
        }
        progress.start(
            &format!("branches: period doublings, level {level}"),
            jobs.len(),
            0,
        );
        let doubled = each(
            &jobs,
            progress,
            |pd| format!("period doubling at {key} = {:.6}", pd.p),
            |pd| follow_doubling(fam, pd, fset),
        );
        todo.clear();
        for (pd, r) in jobs.iter().zip(doubled) {
            match r {
                Ok(b) => {
                    todo.push(out.branches.len());
                    out.branches.push((pd.p, b));
                }
                Err(e) => out
                    .skipped
                    .push(format!("period doubling at {}: {e:#}", pd.p)),
            }
        }
    }
    progress.finish();
    out
}
