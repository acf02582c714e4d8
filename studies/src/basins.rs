//! The basins study: every run of the main grid and of every continuation as one
//! resumable sweep, its journal records, and the HDF5 writer. The computation (grid of
//! initial conditions, endpoint of a run, attractor identification, basin entropy) is
//! [`rotor::basins`].

use std::path::Path;

use anyhow::Result;
use model::Params;
use rotor::basins::{
    AttractorCriteria, Basins, Continuation, Continued, Endpoint, GridSpec, IMPACT_TOL, POINT_DIM,
    PointStatus, classify, contacts_text, endpoint,
};

use crate::cli::LoadedParams;
use crate::sweep::{self, SweepSpec};
use integrator::{Method, Settings};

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

/// One run of the study as its journal holds it: an [`Endpoint`] in serde's terms.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EndpointRecord {
    /// [`PointStatus`] code.
    pub status: i64,
    /// Time the run stopped.
    pub t_end: f64,
    /// Mean speed over the attractor's points.
    pub mean_speed: f64,
    /// Contact onsets per revolution.
    pub impacts_per_revolution: f64,
    /// Cycle period in section returns (0: none found).
    pub period: u64,
    /// Contacts touched: bit 0 the ring, bit `1 + i` pin `i`.
    pub contacts: i64,
    /// Largest `|B|`.
    pub max_radius: f64,
    /// Spread of the points.
    pub spread: f64,
    /// The attractor's section points.
    pub points: Vec<[f64; POINT_DIM]>,
}

impl sweep::Record for EndpointRecord {
    const NAME: &'static str = "basins.Endpoint";
    const SCHEMA: u32 = 1;
}

/// The journal record of an endpoint.
fn encode(e: &Endpoint) -> EndpointRecord {
    EndpointRecord {
        status: e.status as i64,
        t_end: e.t_end,
        mean_speed: e.mean_speed,
        impacts_per_revolution: e.impacts_per_revolution,
        period: e.period as u64,
        contacts: e.contacts,
        max_radius: e.max_radius,
        spread: e.spread,
        points: e.points.clone(),
    }
}

/// The endpoint of a journal record.
fn decode(r: EndpointRecord) -> Endpoint {
    Endpoint {
        status: PointStatus::from_code(r.status),
        t_end: r.t_end,
        mean_speed: r.mean_speed,
        impacts_per_revolution: r.impacts_per_revolution,
        period: r.period as usize,
        contacts: r.contacts,
        max_radius: r.max_radius,
        spread: r.spread,
        points: r.points,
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
    /// Its parameter values.
    pub values: Vec<f64>,
    /// Basins at each value.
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
    let mut spec = cfg.spec(loaded, out, fresh, stop_after);
    spec.progress = progress;
    let records = sweep::run(&spec, total, |i| {
        let s = offsets.partition_point(|&o| o <= i) - 1;
        let (q, g) = &stages[s];
        let k = i - offsets[s];
        let q = g.params_at(q, k);
        match endpoint(&q, cfg.method, &cfg.settings, &cfg.criteria) {
            Ok(e) => encode(&e),
            Err(err) => {
                let (a, b) = g.point(k);
                eprintln!(
                    "basins: run at T/Ta = {}, {} = {a}, {} = {b} failed: {err:#}",
                    q.torque_ratio,
                    g.x_axis.key(),
                    g.y_axis.key()
                );
                encode(&Endpoint::failed(f64::NAN))
            }
        }
    })?;
    let mut ends: Vec<Endpoint> = records.into_iter().map(decode).collect();
    let mut stage_ends: Vec<Vec<Endpoint>> = Vec::new();
    for s in (0..stages.len()).rev() {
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
                values,
                basins,
            }
        })
        .collect();
    Ok(Study { main, continued })
}

fn put(
    w: &mut store::FileWriter,
    name: &str,
    data: &[f64],
    shape: &[usize],
    unit: &str,
    desc: &str,
) -> Result<()> {
    w.write_f64(name, data, shape)?;
    w.set_unit(name, unit, desc)?;
    Ok(())
}

fn write_basins(w: &mut store::FileWriter, g: &str, b: &Basins) -> Result<()> {
    let (nx, ny) = (b.grid.nx, b.grid.ny);
    let (kx, ky) = (b.grid.x_axis.key(), b.grid.y_axis.key());
    put(
        w,
        &format!("{g}/{kx}"),
        &b.grid.xs(),
        &[nx],
        "1",
        &format!("initial {kx} of the grid's columns (cell centres)"),
    )?;
    put(
        w,
        &format!("{g}/{ky}"),
        &b.grid.ys(),
        &[ny],
        "1",
        &format!("initial {ky} of the grid's rows (cell centres)"),
    )?;
    w.set_attr(g, "x_axis", kx)?;
    w.set_attr(g, "y_axis", ky)?;
    w.write_i64(&format!("{g}/labels"), &b.labels, &[ny, nx])?;
    w.set_attr(&format!("{g}/labels"), "description", "attractor of each initial condition (row = y axis, column = x axis); -1 unresolved or failed")?;
    let status: Vec<i64> = b.endpoints.iter().map(|e| e.status as i64).collect();
    w.write_i64(&format!("{g}/status"), &status, &[ny, nx])?;
    w.set_attr(
        &format!("{g}/status"),
        store::schema::ENUM_MAPPING_ATTR,
        STATUS_MAPPING,
    )?;
    w.set_attr(&format!("{g}/status"), "description", "how each run ended: section points cycled, steady criterion met, neither by the time limit, integration failed")?;
    let col = |f: &dyn Fn(&Endpoint) -> f64| b.endpoints.iter().map(f).collect::<Vec<f64>>();
    put(
        w,
        &format!("{g}/t_end"),
        &col(&|e| e.t_end),
        &[ny, nx],
        "1/omega",
        "time each run stopped (attractor identified)",
    )?;
    put(
        w,
        &format!("{g}/mean_speed"),
        &col(&|e| e.mean_speed),
        &[ny, nx],
        "omega",
        "mean speed of each run on its attractor",
    )?;
    put(
        w,
        &format!("{g}/impacts_per_revolution"),
        &col(&|e| e.impacts_per_revolution),
        &[ny, nx],
        "1",
        "contact onsets per revolution of each run on its attractor",
    )?;
    put(
        w,
        &format!("{g}/fractions"),
        &b.fractions,
        &[b.fractions.len()],
        "1",
        "fraction of the grid in each attractor's basin",
    )?;
    let counts: Vec<i64> = b.counts.iter().map(|&c| c as i64).collect();
    w.write_i64(&format!("{g}/counts"), &counts, &[counts.len()])?;
    w.set_attr(
        &format!("{g}/counts"),
        "description",
        "cells in each attractor's basin",
    )?;
    w.set_attr(g, "entropy", b.entropy)?;
    w.set_attr(g, "boundary_entropy", b.boundary_entropy)?;
    w.set_attr(g, "unresolved_fraction", b.unresolved)?;
    Ok(())
}

/// Writes the study to `path` (atomically) and returns the path written.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    cfg: &BasinConfig,
    s: &Study,
) -> Result<std::path::PathBuf> {
    let mut w = crate::output::create(path, loaded, cfg.method, &cfg.settings)?;
    let b = &s.main;
    write_basins(&mut w, "/basins", b)?;
    w.set_attr("/basins", "torque_ratio", loaded.params.torque_ratio)?;
    w.set_attr("/basins", "box_size", cfg.criteria.box_size as i64)?;
    for (i, a) in b.attractors.iter().enumerate() {
        let g = format!("/attractors/{i}");
        let flat: Vec<f64> = a.points.iter().flatten().copied().collect();
        put(
            &mut w,
            &format!("{g}/section_points"),
            &flat,
            &[a.points.len(), POINT_DIM],
            "eps, eps omega, eps, eps omega, omega",
            "points (u, u', v, v', phi') of the attractor on phi = 0 mod 2 pi (rising): the cycle, or the tail of its first run",
        )?;
        w.set_attr(&format!("{g}/section_points"), "columns", "u,du,v,dv,dphi")?;
        w.set_attr(&g, "impacts_per_revolution", a.impacts_per_revolution)?;
        w.set_attr(&g, "mean_speed", a.mean_speed)?;
        w.set_attr(&g, "period", a.period as i64)?;
        w.set_attr(&g, "contacts", contacts_text(a.contacts))?;
        w.set_attr(&g, "max_radius", a.max_radius)?;
        w.set_attr(&g, "fraction", b.fractions[i])?;
        w.set_attr(&g, "label", a.describe())?;
    }
    for c in &s.continued {
        let g = match c.spec.what {
            Continued::Torque => "/continued/torque_ratio".to_string(),
            Continued::Gap(_) => "/continued/gap".to_string(),
        };
        let n = c.values.len();
        let k = c
            .basins
            .iter()
            .map(|b| b.attractors.len())
            .max()
            .unwrap_or(0)
            .max(1);
        put(
            &mut w,
            &format!("{g}/values"),
            &c.values,
            &[n],
            if c.spec.what == Continued::Torque {
                "Ta"
            } else {
                "eps"
            },
            &format!("values of {} along the continuation", c.spec.key()),
        )?;
        w.set_attr(&g, "parameter", c.spec.key())?;
        w.set_attr(
            &g,
            "grid",
            format!("{} x {}", c.spec.grid.nx, c.spec.grid.ny),
        )?;
        let pad = |f: &dyn Fn(&Basins, usize) -> f64| -> Vec<f64> {
            c.basins
                .iter()
                .flat_map(|b| {
                    (0..k).map(move |j| {
                        if j < b.attractors.len() {
                            f(b, j)
                        } else {
                            f64::NAN
                        }
                    })
                })
                .collect()
        };
        put(
            &mut w,
            &format!("{g}/fractions"),
            &pad(&|b, j| b.fractions[j]),
            &[n, k],
            "1",
            "basin fraction of each attractor at each value (attractors in canonical order; NaN padding)",
        )?;
        put(
            &mut w,
            &format!("{g}/mean_speed"),
            &pad(&|b, j| b.attractors[j].mean_speed),
            &[n, k],
            "omega",
            "mean speed of each attractor",
        )?;
        put(
            &mut w,
            &format!("{g}/impacts_per_revolution"),
            &pad(&|b, j| b.attractors[j].impacts_per_revolution),
            &[n, k],
            "1",
            "contact onsets per revolution of each attractor (0: contact-free)",
        )?;
        let un: Vec<f64> = c.basins.iter().map(|b| b.unresolved).collect();
        put(
            &mut w,
            &format!("{g}/unresolved"),
            &un,
            &[n],
            "1",
            "fraction of unresolved or failed runs",
        )?;
        let e: Vec<f64> = c.basins.iter().map(|b| b.entropy).collect();
        put(
            &mut w,
            &format!("{g}/entropy"),
            &e,
            &[n],
            "1",
            "basin entropy S_b",
        )?;
        let e: Vec<f64> = c.basins.iter().map(|b| b.boundary_entropy).collect();
        put(
            &mut w,
            &format!("{g}/boundary_entropy"),
            &e,
            &[n],
            "1",
            "boundary basin entropy S_bb",
        )?;
    }
    let c = &cfg.criteria;
    w.set_attr("/", "attractor_criterion", format!(
        "section phi = 0 mod 2 pi (rising); cycled: the last {} periods repeat (k <= {}, relative tolerance {}) after tau >= {}; steady: two windows of {} agree (speed {}, impact count max({}, {} n), radius growth {}) after tau >= {}, then {} returns (at most {} windows) recorded; unresolved at tau = {}; same attractor: same contact/contact-free, speeds within {} relative, impacts per revolution within {} relative, cycles: same period and a point within {}, tails: each centroid in the other's bounding box widened by {}",
        c.repeats, c.max_period, c.cycle_tol, c.steady.min_time, c.steady.window, c.steady.speed_tol, c.steady.count_abs, c.steady.count_tol, c.steady.radius_tol, c.steady.min_time, c.tail_returns, c.steady.record_windows, c.steady.max_time, c.speed_tol, IMPACT_TOL, c.match_tol, c.match_tol
    ))?;
    Ok(w.commit()?)
}
