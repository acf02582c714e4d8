//! The basins study: every run of the main grid and of every continuation as one
//! resumable sweep, its journal records, and the HDF5 writer. The computation (grid of
//! initial conditions, endpoint of a run, attractor identification, basin entropy) is
//! [`rotor::basins`].

use std::path::Path;

use anyhow::Result;
use model::Params;
use rotor::basins::{
    AttractorCriteria, Basins, Continuation, Continued, Endpoint, GridSpec, IMPACT_TOL, classify,
    contacts_text, endpoint,
};

use crate::cli::LoadedParams;
use crate::sweep::{self, SweepSpec};
use integrator::{Method, Settings};
use plot::{Figure, LegendPosition, Panel, Scatter, palette};
use rotor::signature::{self, OrbitKind, Signature, SignatureSettings, code_of};

/// A lower bound on the memory one cell's result takes (attractor label, time, state).
pub const BYTES_PER_CELL: f64 = 32.0;
/// One cell, a run until its attractor is identified, on one core (measured: `basins
/// --n 40 --threads 1 --no-plot`, 1,600 cells in 11.9 s).
pub const SECONDS_PER_CELL: f64 = 0.0075;

/// The enum mapping of `/basins/status`.
pub const STATUS_MAPPING: &str = "2=cycled,1=steady,0=unresolved,-1=failed";

/// An initial-state coordinate set by one axis of the grid (the command line's
/// [`rotor::basins::Axis`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Axis {
    /// `u0`, the initial `x/eps`.
    U0,
    /// `du0`, the initial `u'`.
    Du0,
    /// `v0`, the initial `y/eps`.
    V0,
    /// `dv0`, the initial `v'`.
    Dv0,
}

impl From<Axis> for rotor::basins::Axis {
    fn from(a: Axis) -> Self {
        match a {
            Axis::U0 => rotor::basins::Axis::U0,
            Axis::Du0 => rotor::basins::Axis::Du0,
            Axis::V0 => rotor::basins::Axis::V0,
            Axis::Dv0 => rotor::basins::Axis::Dv0,
        }
    }
}

/// A gap parameter (the command line's [`rotor::basins::GapParam`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum GapParam {
    /// The pin length `lp` (tips at `R0 - lp` from the rim).
    Lp,
    /// The clearance `R0` to the ring.
    #[value(name = "R0")]
    R0,
}

impl From<GapParam> for rotor::basins::GapParam {
    fn from(g: GapParam) -> Self {
        match g {
            GapParam::Lp => rotor::basins::GapParam::Lp,
            GapParam::R0 => rotor::basins::GapParam::R0,
        }
    }
}

impl GapParam {
    /// The parameter key.
    pub fn key(self) -> &'static str {
        rotor::basins::GapParam::from(self).key()
    }
}

/// Everything the study computes.
#[derive(Clone, Debug)]
pub struct BasinConfig {
    /// The main grid, at the parameters' torque ratio.
    pub grid: GridSpec,
    /// Continuations along other parameters (each a coarser grid per value).
    pub continuations: Vec<Continuation>,
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings.
    pub settings: Settings,
    /// Identification and matching criteria.
    pub criteria: AttractorCriteria,
}

/// One continuation's results.
#[derive(Clone, Debug)]
pub struct ContinuedBasins {
    /// The continuation.
    pub spec: Continuation,
    /// Basins at each of its values ([`Continuation::values`]).
    pub basins: Vec<Basins>,
}

/// The study's results.
#[derive(Clone, Debug)]
pub struct Study {
    /// The main basins.
    pub main: Basins,
    /// The continuations.
    pub continued: Vec<ContinuedBasins>,
}

impl BasinConfig {
    /// Everything that determines the study's results (hashed into its journal's
    /// fingerprint).
    fn description(&self, loaded: &LoadedParams) -> String {
        format!(
            "basins v1\n{}\ngrid={:?}\ncontinuations={:?}\nmethod={:?}\nsettings={:?}\ncriteria={:?}",
            loaded.params.to_toml(),
            self.grid,
            self.continuations,
            self.method,
            self.settings,
            self.criteria
        )
    }

    /// The journal specification of the study writing to `out`.
    pub fn spec(
        &self,
        loaded: &LoadedParams,
        out: &Path,
        fresh: bool,
        stop_after: Option<usize>,
    ) -> SweepSpec {
        let description = self.description(loaded);
        SweepSpec::new("basins", &description, out, fresh, stop_after, true)
    }

    /// The number of runs of the study: the main grid's, then every continuation's.
    pub fn runs(&self) -> usize {
        let continued = self.continuations.iter();
        self.grid.len()
            + continued
                .map(|c| c.values().len() * c.grid.len())
                .sum::<usize>()
    }

    /// Checks the grids and the criteria; errors name the bad value.
    pub fn check(&self, p: &Params) -> Result<()> {
        self.grid.check()?;
        self.criteria.check()?;
        for c in &self.continuations {
            c.grid.check()?;
            anyhow::ensure!(c.steps >= 1, "--steps must be at least 1, got {}", c.steps);
            for v in c.values() {
                c.params_at(p, v)?;
            }
        }
        Ok(())
    }
}

/// Runs the study (resuming from the journal next to `out` if there is one): every run
/// of the main grid, then of every continuation, as one sweep in index order.
pub fn run(
    loaded: &LoadedParams,
    cfg: &BasinConfig,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    progress: bool,
) -> Result<Study> {
    let mut spec = cfg.spec(loaded, out, fresh, stop_after);
    spec.progress = progress;
    let (records, offsets) = with_runs(loaded, cfg, &spec, |spec, n, work| {
        sweep::run(spec, n, work)
    })?;
    let stages = offsets.len() - 1;
    let mut ends: Vec<Endpoint> = records;
    let mut stage_ends: Vec<Vec<Endpoint>> = Vec::new();
    for s in (0..stages).rev() {
        stage_ends.push(ends.split_off(offsets[s]));
    }
    stage_ends.reverse();
    let mut it = stage_ends.into_iter();
    let main = classify(&cfg.grid, it.next().unwrap_or_default(), &cfg.criteria);
    let continued = cfg
        .continuations
        .iter()
        .map(|c| {
            let values = c.values();
            let basins = values
                .iter()
                .map(|_| classify(&c.grid, it.next().unwrap_or_default(), &cfg.criteria))
                .collect();
            ContinuedBasins {
                spec: c.clone(),
                basins,
            }
        })
        .collect();
    Ok(Study { main, continued })
}

/// Runs shard `shard` of the study's runs only, journaled as `spec` says
/// ([`BasinConfig::spec`], [`sweep::run_shard`]): their endpoints with their indices, in
/// index order.
pub fn run_shard(
    loaded: &LoadedParams,
    cfg: &BasinConfig,
    spec: &SweepSpec,
    shard: sweep::Shard,
) -> Result<Vec<(usize, Endpoint)>> {
    let run = |spec: &SweepSpec, n, work: &(dyn Fn(usize) -> Endpoint + Sync)| {
        sweep::run_shard(spec, n, shard, work)
    };
    Ok(with_runs(loaded, cfg, spec, run)?.0)
}

/// The study checked, then `run_sweep(spec, n, work)` with its journal specification,
/// its number of runs (the main grid's, then every continuation's) and the computation
/// of run `i`; returns its result and the index of each stage's first run (and the
/// number of runs).
fn with_runs<T>(
    loaded: &LoadedParams,
    cfg: &BasinConfig,
    spec: &SweepSpec,
    run_sweep: impl FnOnce(&SweepSpec, usize, &(dyn Fn(usize) -> Endpoint + Sync)) -> Result<T>,
) -> Result<(T, Vec<usize>)> {
    let p = &loaded.params;
    cfg.check(p)?;
    // Every run of the study: (parameters of its stage, grid, cell).
    let mut stages: Vec<(Params, &GridSpec)> = vec![(p.clone(), &cfg.grid)];
    for c in &cfg.continuations {
        for v in c.values() {
            stages.push((c.params_at(p, v)?, &c.grid));
        }
    }
    let mut offsets = vec![0usize];
    for (_, g) in &stages {
        offsets.push(offsets[offsets.len() - 1] + g.len());
    }
    let total = offsets[stages.len()];
    let done = run_sweep(spec, total, &|i| {
        let s = offsets.partition_point(|&o| o <= i) - 1;
        let (q, g) = &stages[s];
        let k = i - offsets[s];
        let q = g.params_at(q, k);
        match endpoint(&q, cfg.method, &cfg.settings, &cfg.criteria) {
            Ok(e) => e,
            Err(err) => {
                let (a, b) = g.point(k);
                eprintln!(
                    "basins: run at T/Ta = {}, {} = {a}, {} = {b} failed: {err:#}",
                    q.torque_ratio,
                    g.x_axis.key(),
                    g.y_axis.key()
                );
                Endpoint::failed(f64::NAN)
            }
        }
    })?;
    Ok((done, offsets))
}

fn write_basins(w: &mut store::FileWriter, g: &str, b: &Basins) -> Result<()> {
    let (nx, ny) = (b.grid.nx, b.grid.ny);
    let (kx, ky) = (b.grid.x_axis.key(), b.grid.y_axis.key());
    let at = |name: &str| format!("{g}/{name}");
    for (k, v, n, what) in [
        (kx, b.grid.xs(), nx, "columns"),
        (ky, b.grid.ys(), ny, "rows"),
    ] {
        let desc = format!("initial {k} of the grid's {what} (cell centres)");
        w.put(&at(k), &v, &[n], "1", &desc)?;
    }
    w.set_attr(g, "x_axis", kx)?;
    w.set_attr(g, "y_axis", ky)?;
    w.put(&at("labels"), &b.labels, &[ny, nx], "1", "attractor of each initial condition (row = y axis, column = x axis); -1 unresolved or failed")?;
    let status: Vec<i64> = b.endpoints.iter().map(|e| e.status as i64).collect();
    w.put(&at("status"), &status, &[ny, nx], "1", "how each run ended: section points cycled, steady criterion met, neither by the time limit, integration failed")?;
    w.set_attr(
        &at("status"),
        store::schema::ENUM_MAPPING_ATTR,
        STATUS_MAPPING,
    )?;
    let col = |f: fn(&Endpoint) -> f64| b.endpoints.iter().map(f).collect::<Vec<f64>>();
    for (name, data, unit, desc) in [
        (
            "t_end",
            col(|e| e.t_end),
            "1/omega",
            "time each run stopped (attractor identified)",
        ),
        (
            "mean_speed",
            col(|e| e.mean_speed),
            "omega",
            "mean speed of each run on its attractor",
        ),
        (
            "impacts_per_revolution",
            col(|e| e.impacts_per_revolution),
            "1",
            "contact onsets per revolution of each run on its attractor",
        ),
    ] {
        w.put(&at(name), &data, &[ny, nx], unit, desc)?;
    }
    let (nf, desc) = (
        b.fractions.len(),
        "fraction of the grid in each attractor's basin",
    );
    w.put(&at("fractions"), &b.fractions, &[nf], "1", desc)?;
    let counts: Vec<i64> = b.counts.iter().map(|&c| c as i64).collect();
    w.put(
        &at("counts"),
        &counts,
        &[nf],
        "1",
        "cells in each attractor's basin",
    )?;
    w.set_attr(g, "entropy", b.entropy)?;
    w.set_attr(g, "boundary_entropy", b.boundary_entropy)?;
    w.set_attr(g, "unresolved_fraction", b.unresolved)?;
    Ok(())
}

/// The unit of a section point's column: `u, v` in `eps`, their rates in `eps omega`,
/// the angles' rates in `omega`.
fn point_unit(column: &str) -> &'static str {
    match column {
        "u" | "v" => "eps",
        "du" | "dv" => "eps omega",
        _ => "omega",
    }
}

/// The orbit signature of each attractor of `b` ([`rotor::signature::of_attractor`]
/// with the study's solver and steady criteria, default signature settings); `None`
/// where its run failed (reported on stderr).
pub fn attractor_signatures(cfg: &BasinConfig, p: &Params, b: &Basins) -> Vec<Option<Signature>> {
    let set = SignatureSettings::default();
    let steady = &cfg.criteria.steady;
    (b.attractors.iter().enumerate())
        .map(|(i, a)| {
            signature::of_attractor(a, p, cfg.method, &cfg.settings, steady, &set)
                .map_err(|e| eprintln!("basins: signature of attractor {i} failed: {e:#}"))
                .ok()
        })
        .collect()
}

/// The signature's name of an attractor, `failed` without one.
fn signature_name(sig: Option<&Signature>) -> &'static str {
    sig.map_or("failed", |s| s.kind.name())
}

/// Writes the attractors of the main grid under `/attractors/<i>`.
fn write_attractors(
    w: &mut store::FileWriter,
    p: &Params,
    b: &Basins,
    sigs: &[Option<Signature>],
) -> Result<()> {
    let columns = rotor::basins::point_columns(p);
    let units: Vec<&str> = columns.iter().map(|c| point_unit(c)).collect();
    for (i, a) in b.attractors.iter().enumerate() {
        let g = format!("/attractors/{i}");
        let ds = format!("{g}/section_points");
        let flat: Vec<f64> = a.points.iter().flatten().copied().collect();
        let desc = format!(
            "points ({}) of the attractor on phi = 0 mod 2 pi (rising): the cycle, or the tail of its first run",
            columns.join(", ")
        );
        let shape = [a.points.len(), columns.len()];
        w.put(&ds, &flat, &shape, &units.join(", "), &desc)?;
        w.set_attr(&ds, "columns", columns.join(","))?;
        w.set_attr(&g, "impacts_per_revolution", a.impacts_per_revolution)?;
        w.set_attr(&g, "mean_speed", a.mean_speed)?;
        w.set_attr(&g, "period", a.period as i64)?;
        w.set_attr(&g, "contacts", contacts_text(a.contacts))?;
        w.set_attr(&g, "max_radius", a.max_radius)?;
        w.set_attr(&g, "fraction", b.fractions[i])?;
        w.set_attr(&g, "label", a.describe())?;
        let sig = sigs.get(i).and_then(Option::as_ref);
        w.set_attr(&g, "signature", signature_name(sig))?;
        if let Some(sig) = sig {
            w.set_attr(&g, "signature_label", sig.label())?;
        }
    }
    let cells: Vec<i64> = (b.labels.iter())
        .map(|&l| {
            let sig = usize::try_from(l).ok().and_then(|l| sigs.get(l));
            code_of(sig.and_then(Option::as_ref))
        })
        .collect();
    let (nx, ny) = (b.grid.nx, b.grid.ny);
    let desc = "orbit signature of each cell's attractor (its /attractors/<i> signature, mapping in `kinds`); -1 unresolved, failed, or the attractor's run failed";
    w.put("/basins/signature", &cells, &[ny, nx], "1", desc)?;
    w.set_attr("/basins/signature", "kinds", OrbitKind::mapping())?;
    let mapping = store::schema::ENUM_MAPPING_ATTR;
    w.set_attr("/basins/signature", mapping, OrbitKind::mapping())?;
    Ok(())
}

/// Writes one continuation under `/continued/torque_ratio` or `/continued/gap`.
fn write_continued(w: &mut store::FileWriter, c: &ContinuedBasins) -> Result<()> {
    let (g, unit) = match c.spec.what {
        Continued::Torque => ("/continued/torque_ratio", "Ta"),
        Continued::Gap(_) => ("/continued/gap", "eps"),
    };
    let at = |name: &str| format!("{g}/{name}");
    let values = c.spec.values();
    let n = values.len();
    let k = c
        .basins
        .iter()
        .map(|b| b.attractors.len())
        .max()
        .unwrap_or(0)
        .max(1);
    let desc = format!("values of {} along the continuation", c.spec.key());
    w.put(&at("values"), &values, &[n], unit, &desc)?;
    w.set_attr(g, "parameter", c.spec.key())?;
    w.set_attr(
        g,
        "grid",
        format!("{} x {}", c.spec.grid.nx, c.spec.grid.ny),
    )?;
    // Attractor j of each value, NaN where a value has fewer.
    let pad = |f: &dyn Fn(&Basins, usize) -> f64| -> Vec<f64> {
        let row = |b: &Basins| -> Vec<f64> {
            (0..k)
                .map(|j| {
                    if j < b.attractors.len() {
                        f(b, j)
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        };
        c.basins.iter().flat_map(row).collect()
    };
    for (name, data, unit, desc) in [
        (
            "fractions",
            pad(&|b, j| b.fractions[j]),
            "1",
            "basin fraction of each attractor at each value (attractors in canonical order; NaN padding)",
        ),
        (
            "mean_speed",
            pad(&|b, j| b.attractors[j].mean_speed),
            "omega",
            "mean speed of each attractor",
        ),
        (
            "impacts_per_revolution",
            pad(&|b, j| b.attractors[j].impacts_per_revolution),
            "1",
            "contact onsets per revolution of each attractor (0: contact-free)",
        ),
    ] {
        w.put(&at(name), &data, &[n, k], unit, desc)?;
    }
    let per_value = |f: fn(&Basins) -> f64| c.basins.iter().map(f).collect::<Vec<f64>>();
    for (name, data, desc) in [
        (
            "unresolved",
            per_value(|b| b.unresolved),
            "fraction of unresolved or failed runs",
        ),
        ("entropy", per_value(|b| b.entropy), "basin entropy S_b"),
        (
            "boundary_entropy",
            per_value(|b| b.boundary_entropy),
            "boundary basin entropy S_bb",
        ),
    ] {
        w.put(&at(name), &data, &[n], "1", desc)?;
    }
    Ok(())
}

/// Writes the study to `path` (atomically), the attractors with their signatures `sigs`
/// ([`attractor_signatures`]), and returns the path written.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    cfg: &BasinConfig,
    s: &Study,
    sigs: &[Option<Signature>],
) -> Result<std::path::PathBuf> {
    let mut w = crate::output::create(path, loaded, cfg.method, &cfg.settings)?;
    write_basins(&mut w, "/basins", &s.main)?;
    w.set_attr("/basins", "torque_ratio", loaded.params.torque_ratio)?;
    w.set_attr("/basins", "box_size", cfg.criteria.box_size as i64)?;
    write_attractors(&mut w, &loaded.params, &s.main, sigs)?;
    for c in &s.continued {
        write_continued(&mut w, c)?;
    }
    let c = &cfg.criteria;
    w.set_attr("/", "attractor_criterion", format!(
        "section phi = 0 mod 2 pi (rising); cycled: the last {} periods repeat (k <= {}, relative tolerance {}) after tau >= {}; steady: two windows of {} agree (speed {}, impact count max({}, {} n), radius growth {}) after tau >= {}, then {} returns (at most {} windows) recorded; unresolved at tau = {}; same attractor: same contact/contact-free, speeds within {} relative, impacts per revolution within {} relative, cycles: same period and a point within {}, tails: each centroid in the other's bounding box widened by {}",
        c.repeats, c.max_period, c.cycle_tol, c.steady.min_time, c.steady.window, c.steady.speed_tol, c.steady.count_abs, c.steady.count_tol, c.steady.radius_tol, c.steady.min_time, c.tail_returns, c.steady.record_windows, c.steady.max_time, c.speed_tol, IMPACT_TOL, c.match_tol, c.match_tol
    ))?;
    Ok(w.commit()?)
}

/// What an attractor is: `"2.00 imp/rev"` (`unit`) or `"contact-free"`.
fn kind(a: &Endpoint, unit: &str) -> String {
    if a.touches() {
        format!("{:.2} {unit}", a.impacts_per_revolution)
    } else {
        "contact-free".into()
    }
}

/// The study's summary, one line per attractor and per continuation value.
pub fn summary(s: &Study, torque_ratio: f64, wall: f64) -> String {
    let b = &s.main;
    let g = &b.grid;
    let mut out = format!(
        "basins: T/Ta = {torque_ratio}, {} x {} grid of ({}, {}) in {wall:.1} s; {} attractors, unresolved {:.4}; entropy S_b = {:.4}, S_bb = {:.4}\n",
        g.nx,
        g.ny,
        g.x_axis.key(),
        g.y_axis.key(),
        b.attractors.len(),
        b.unresolved,
        b.entropy,
        b.boundary_entropy
    );
    for (i, a) in b.attractors.iter().enumerate() {
        let (f, n) = (b.fractions[i], b.counts[i]);
        out += &format!(
            "  attractor {i}: fraction {f:.4} ({n} cells): {}\n",
            a.describe()
        );
    }
    for c in &s.continued {
        for (v, bb) in c.spec.values().iter().zip(&c.basins) {
            let parts: Vec<String> = (bb.attractors.iter().zip(&bb.fractions))
                .map(|(a, f)| format!("{f:.3} {} (speed {:.3})", kind(a, "imp/rev"), a.mean_speed))
                .collect();
            let (key, un) = (c.spec.key(), bb.unresolved);
            out += &format!(
                "  {key} = {v:.4}: {}; unresolved {un:.3}\n",
                parts.join(", ")
            );
        }
    }
    out
}

/// Draws the basins of the main grid (each attractor's legend label with its signature
/// of `sigs`) and the fractions of every continuation to `stem.png` and `stem.svg`.
pub fn draw(s: &Study, p: &Params, sigs: &[Option<Signature>], stem: &Path) -> Result<()> {
    let b = &s.main;
    let na = b.attractors.len();
    let mut labels: Vec<String> = (b.attractors.iter().zip(&b.fractions).enumerate())
        .map(|(i, (a, f))| {
            let what = kind(a, "impacts/rev");
            let sig = signature_name(sigs.get(i).and_then(Option::as_ref));
            format!(
                "{sig}: {what}, speed {:.3}, {:.1} %",
                a.mean_speed,
                100.0 * f
            )
        })
        .collect();
    labels.push(format!("unresolved, {:.1} %", 100.0 * b.unresolved));
    let pts: Vec<(f64, f64)> = (0..b.grid.len()).map(|k| b.grid.point(k)).collect();
    let cats: Vec<u16> = b
        .labels
        .iter()
        .map(|&l| if l < 0 { na } else { l as usize } as u16)
        .collect();
    let size = (760.0 / b.grid.nx.max(b.grid.ny) as f64).max(1.0) * 1.3;
    let main = Panel::new()
        .title(format!(
            "Basins at T/Ta = {}, rotor otherwise from rest ({} x {})",
            p.torque_ratio, b.grid.nx, b.grid.ny
        ))
        .x_label(format!("initial {}", b.grid.x_axis.key()))
        .y_label(format!("initial {}", b.grid.y_axis.key()))
        .x_range(b.grid.x.0, b.grid.x.1)
        .y_range(b.grid.y.0, b.grid.y.1)
        .scatter(Scatter::new(pts).categories(cats, labels).size(size))
        .legend(LegendPosition::TopRight);
    let mut panels = vec![main];
    for c in &s.continued {
        let (mut free, mut touching, mut unresolved) = (Vec::new(), Vec::new(), Vec::new());
        for (v, bb) in c.spec.values().iter().zip(&c.basins) {
            for (a, f) in bb.attractors.iter().zip(&bb.fractions) {
                if a.touches() {
                    touching.push((*v, *f))
                } else {
                    free.push((*v, *f))
                }
            }
            unresolved.push((*v, bb.unresolved));
        }
        let (g, key) = (&c.spec.grid, c.spec.key());
        let mut panel = Panel::new()
            .title(format!(
                "Basin fractions along {key} ({} x {} grids)",
                g.nx, g.ny
            ))
            .x_label(key)
            .y_label("basin fraction")
            .x_range(c.spec.range.0, c.spec.range.1.max(c.spec.range.0 + 1e-9))
            .y_range(0.0, 1.05)
            .legend(LegendPosition::TopRight);
        for (pts, label, col) in [
            (free, "contact-free attractor", 0),
            (touching, "impacting attractor", 1),
            (unresolved, "unresolved", 7),
        ] {
            if !pts.is_empty() {
                panel = panel.scatter(Scatter::new(pts).color(palette(col)).size(6.0).label(label));
            }
        }
        panels.push(panel);
    }
    let mut fig = if panels.len() == 1 {
        Figure::new(1000, 900)
    } else {
        Figure::new(1000 + 700 * (panels.len() - 1) as u32, 900).grid(1, panels.len())
    };
    for p in panels {
        fig.push(p);
    }
    fig.save(stem)?;
    Ok(())
}
