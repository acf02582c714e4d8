//! Basins of attraction of the rotor's steady regimes on a grid of initial conditions.
//!
//! The rotor starts at `x0(a_i, b_j)`: two coordinates of the initial state (default
//! the disk centre `(u0, v0)`) set on a grid of cell centres, the rest of the state from
//! the parameters (from rest: `phi = phi' = u' = v' = 0`). Each run is watched on the
//! rotor-angle section `phi = 0 (mod 2 pi)`, rising, through the points
//!
//! ```text
//!     p_m = (u, u', v, v', phi')(t_m),       phi(t_m) = 2 pi m,
//! ```
//!
//! and stops as soon as its attractor is identified:
//!
//! * **cycled**: after `t >= t_min` the last `repeats` periods of the section points
//!   repeat with a period `k <= k_max` (relative tolerance `cycle_tol`, as
//!   [`poincare::detect_period`]); the attractor is that cycle of `k` points;
//! * **steady**: two successive windows of the run agree by the steady criterion of
//!   [`rotor::steady`] (mean speed, impact count, mean peak force, radius growth); the
//!   run then goes on for `tail_returns` section returns (at most `record_windows`
//!   windows) and the attractor is that tail (a cycle found meanwhile ends it early);
//! * **unresolved** if neither happened by `t_max` (label `-1`), **failed** if the
//!   integration failed (label `-1`).
//!
//! Two runs are on the same attractor when both touch the bearing in their steady part
//! or neither does, their mean speeds agree within `speed_tol max(|s|, 0.1)`, impacting
//! ones have impacts per revolution within [`IMPACT_TOL`] (relative), and their section
//! points agree: two cycles have the same period and a point within `match_tol` (max
//! norm) of each other; otherwise (a tail: quasi-periodic, chaotic, or a slow approach
//! not yet cycled) the centroid of each set lies in the other's bounding box widened by
//! `match_tol` (two samplings of one set overlap, while a few dozen points of a chaotic
//! set are too few for a point-by-point match). Attractors are collected in grid index
//! order (each run is compared with the first run of every attractor found so far) and
//! labelled in the order of a canonical key (mean speed, then the least section point),
//! so labels depend on the grid, never on the thread count or completion order.
//!
//! Basin fractions `f_i = N_i / N`, and the basin entropy (Daza et al. 2016) over boxes
//! of `box_size^2` cells,
//!
//! ```text
//!     S_b  = (1/N_boxes) sum_boxes sum_i -p_i ln p_i,
//!     S_bb = (1/N_boundary) sum_{boxes with > 1 label} sum_i -p_i ln p_i,
//! ```
//!
//! `p_i` the fraction of the box's cells in basin `i` (unresolved cells count as one more
//! label), only complete boxes counted.

use std::cmp::Ordering;
use std::path::Path;

use anyhow::{Context, Result};
use integrator::{
    Direction, HybridSystem, IntegrateOutcome, Integrator, Method, Observer, Settings,
};
use model::state::{DPHI, DU, DV, PHI, U, V};
use model::{EventKind, Params, RotorSystem};
use poincare::{PeriodSettings, Section, Sectioned};

use crate::cli::LoadedParams;
use crate::sweep::{self, SweepSpec};
use rotor::steady::{SteadyCriteria, WindowStats};

/// Default torque ratio of the study (the paper's Figure 5).
pub const DEFAULT_TORQUE_RATIO: f64 = 14.45;

/// Default relative tolerance of the runs (as the `fig3` sweep).
pub const DEFAULT_RTOL: f64 = 1e-9;

/// Dimension of a section point `(u, u', v, v', phi')`.
pub const POINT_DIM: usize = 5;

/// Width of a journal payload row.

/// An initial-state coordinate set by one axis of the grid.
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

impl Axis {
    /// The parameter key.
    pub fn key(self) -> &'static str {
        match self {
            Axis::U0 => "u0",
            Axis::Du0 => "du0",
            Axis::V0 => "v0",
            Axis::Dv0 => "dv0",
        }
    }

    /// Index in the state `(u, u', v, v', phi, phi')`.
    pub fn index(self) -> usize {
        match self {
            Axis::U0 => U,
            Axis::Du0 => DU,
            Axis::V0 => V,
            Axis::Dv0 => DV,
        }
    }
}

/// A grid of initial conditions: `nx` columns along axis `x`, `ny` rows along `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct GridSpec {
    /// Coordinate of the columns.
    pub x_axis: Axis,
    /// Coordinate of the rows.
    pub y_axis: Axis,
    /// Range of the columns' coordinate.
    pub x: (f64, f64),
    /// Range of the rows' coordinate.
    pub y: (f64, f64),
    /// Number of columns.
    pub nx: usize,
    /// Number of rows.
    pub ny: usize,
}

impl GridSpec {
    /// The square grid `n x n` of `(u0, v0)` over `[-g, g]^2`, `g = R0 - lp` the pin gap
    /// of `p` (the disk starts clear of every pin).
    pub fn clearance_square(p: &Params, n: usize) -> GridSpec {
        let g = p.pin_gap();
        GridSpec {
            x_axis: Axis::U0,
            y_axis: Axis::V0,
            x: (-g, g),
            y: (-g, g),
            nx: n,
            ny: n,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column coordinates (cell centres).
    pub fn xs(&self) -> Vec<f64> {
        centres(self.x, self.nx)
    }

    /// Row coordinates (cell centres).
    pub fn ys(&self) -> Vec<f64> {
        centres(self.y, self.ny)
    }

    /// The cell centre of index `k = row * nx + col`.
    pub fn point(&self, k: usize) -> (f64, f64) {
        let (row, col) = (k / self.nx, k % self.nx);
        (centre(self.x, self.nx, col), centre(self.y, self.ny, row))
    }

    /// The parameters of cell `k`: `p` with the two coordinates set.
    pub fn params_at(&self, p: &Params, k: usize) -> Params {
        let (a, b) = self.point(k);
        let mut q = p.clone();
        q.initial[self.x_axis.index()] = a;
        q.initial[self.y_axis.index()] = b;
        q
    }

    /// Checks sizes and ranges; the error names the bad value.
    pub fn check(&self) -> Result<()> {
        anyhow::ensure!(
            self.nx >= 1 && self.ny >= 1,
            "grid must have at least one cell per side, got {} x {}",
            self.nx,
            self.ny
        );
        anyhow::ensure!(
            self.x_axis != self.y_axis,
            "the two grid axes must differ, both are {}",
            self.x_axis.key()
        );
        for (name, (a, b)) in [(self.x_axis.key(), self.x), (self.y_axis.key(), self.y)] {
            anyhow::ensure!(
                a.is_finite() && b.is_finite() && a < b,
                "range of {name} must be lo < hi, got {a}:{b}"
            );
        }
        Ok(())
    }
}

fn centre(r: (f64, f64), n: usize, i: usize) -> f64 {
    r.0 + (r.1 - r.0) * (i as f64 + 0.5) / n as f64
}

fn centres(r: (f64, f64), n: usize) -> Vec<f64> {
    (0..n).map(|i| centre(r, n, i)).collect()
}

/// When a run's attractor counts as identified, and how attractors are matched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttractorCriteria {
    /// The steady criterion (window, `t_min`, `t_max`, tolerances); its
    /// `record_windows` caps the tail recorded after it is met.
    pub steady: SteadyCriteria,
    /// Longest cycle looked for on the section, `k_max`.
    pub max_period: usize,
    /// Whole periods that must repeat.
    pub repeats: usize,
    /// Relative tolerance of the cycle test.
    pub cycle_tol: f64,
    /// Section returns recorded after the steady criterion is met.
    pub tail_returns: usize,
    /// Absolute tolerance of the section-point match (max norm).
    pub match_tol: f64,
    /// Relative tolerance of the mean-speed match.
    pub speed_tol: f64,
    /// Entropy box side in cells.
    pub box_size: usize,
}

impl Default for AttractorCriteria {
    fn default() -> Self {
        AttractorCriteria {
            steady: SteadyCriteria {
                max_time: 3000.0,
                ..SteadyCriteria::default()
            },
            max_period: 8,
            repeats: 3,
            cycle_tol: 1e-5,
            tail_returns: 24,
            match_tol: 0.05,
            speed_tol: 0.05,
            box_size: 5,
        }
    }
}

impl AttractorCriteria {
    /// Checks the settings; the error names the bad value.
    pub fn check(&self) -> Result<()> {
        let s = &self.steady;
        anyhow::ensure!(
            s.window > 0.0 && s.max_time >= s.window && s.min_time >= 0.0,
            "bad steady criteria: window {}, min time {}, max time {}",
            s.window,
            s.min_time,
            s.max_time
        );
        anyhow::ensure!(
            self.max_period >= 1 && self.repeats >= 1 && self.tail_returns >= 2,
            "need max_period >= 1, repeats >= 1, tail_returns >= 2, got {}, {}, {}",
            self.max_period,
            self.repeats,
            self.tail_returns
        );
        for (name, v) in [
            ("cycle_tol", self.cycle_tol),
            ("match_tol", self.match_tol),
            ("speed_tol", self.speed_tol),
        ] {
            crate::cli::ensure_positive(name, v)?;
        }
        anyhow::ensure!(
            self.box_size >= 1,
            "box size must be at least 1, got {}",
            self.box_size
        );
        Ok(())
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointStatus {
    /// The section points cycled.
    Cycled = 2,
    /// The steady criterion was met; the attractor is the recorded tail.
    Steady = 1,
    /// Neither by the time limit.
    Unresolved = 0,
    /// The integration failed.
    Failed = -1,
}

/// The enum mapping of `/basins/status`.
pub const STATUS_MAPPING: &str = "2=cycled,1=steady,0=unresolved,-1=failed";

impl PointStatus {
    fn from_code(c: i64) -> PointStatus {
        match c {
            2 => PointStatus::Cycled,
            1 => PointStatus::Steady,
            0 => PointStatus::Unresolved,
            _ => PointStatus::Failed,
        }
    }

    /// Whether the run's attractor was identified.
    pub fn resolved(self) -> bool {
        matches!(self, PointStatus::Cycled | PointStatus::Steady)
    }
}

/// Where one run ended: the identified attractor's description.
#[derive(Clone, Debug, PartialEq)]
pub struct Endpoint {
    /// How the run ended.
    pub status: PointStatus,
    /// Time the run stopped.
    pub t_end: f64,
    /// Mean speed over the attractor's points (the cycle or the tail).
    pub mean_speed: f64,
    /// Contact onsets per revolution over the same part.
    pub impacts_per_revolution: f64,
    /// Cycle period in section returns (0: none found).
    pub period: usize,
    /// Contacts touched over the same part: bit 0 the ring, bit `1 + i` pin `i`.
    pub contacts: i64,
    /// Largest `|B|` over the same part (sampled at step ends and events).
    pub max_radius: f64,
    /// Spread of the points: the mean distance of each to its nearest other point (zero
    /// for a cycle).
    pub spread: f64,
    /// The attractor's section points `(u, u', v, v', phi')` (the cycle from its least
    /// point, or the tail in time order).
    pub points: Vec<[f64; POINT_DIM]>,
}

impl Endpoint {
    fn failed(t: f64) -> Endpoint {
        Endpoint {
            status: PointStatus::Failed,
            t_end: t,
            mean_speed: f64::NAN,
            impacts_per_revolution: f64::NAN,
            period: 0,
            contacts: 0,
            max_radius: f64::NAN,
            spread: f64::NAN,
            points: Vec::new(),
        }
    }

    /// Whether the attractor touches the bearing.
    pub fn touches(&self) -> bool {
        self.contacts != 0
    }

    /// A short description: `"contact-free"` or `"4.00 impacts/rev (ring, pins 0,1)"`,
    /// with the period or `steady` and the mean speed.
    pub fn describe(&self) -> String {
        let kind = if self.period > 0 {
            format!("period {}", self.period)
        } else {
            "not periodic".into()
        };
        let what = if self.touches() {
            let mut c = Vec::new();
            if self.contacts & 1 != 0 {
                c.push("ring".to_string());
            }
            let pins: Vec<String> = (0..62)
                .filter(|i| self.contacts & (1i64 << (i + 1)) != 0)
                .map(|i| i.to_string())
                .collect();
            if !pins.is_empty() {
                c.push(format!("pins {}", pins.join(",")));
            }
            format!(
                "{:.2} impacts/rev ({})",
                self.impacts_per_revolution,
                c.join(", ")
            )
        } else {
            "contact-free".into()
        };
        format!("{what}, {kind}, mean speed {:.4}", self.mean_speed)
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

/// Contact onsets and radii seen by the run.
#[derive(Default)]
struct Watch {
    /// `(time, contact bit)` of every onset.
    onsets: Vec<(f64, i64)>,
    /// `(time, |B|)` at step ends and events.
    radius: Vec<(f64, f64)>,
}

impl Observer<Sectioned<RotorSystem>> for Watch {
    fn on_accepted(
        &mut self,
        _t0: f64,
        _x0: &[f64],
        t1: f64,
        x1: &[f64],
        _system: &Sectioned<RotorSystem>,
    ) {
        self.radius.push((t1, x1[U].hypot(x1[V])));
    }

    fn on_event(
        &mut self,
        t: f64,
        _x_before: &[f64],
        _x_after: &[f64],
        fired: &[usize],
        system: &Sectioned<RotorSystem>,
    ) {
        // The rotor's transitions are fresh only when one of its own events fired (a
        // section crossing alone leaves those of its last contact event in place).
        let m = system.inner().n_events();
        if !fired.iter().any(|&i| i < m) {
            return;
        }
        for tr in system.inner().last_transitions() {
            if tr.kind == EventKind::Onset {
                let bit = if tr.contact < 0 {
                    1
                } else {
                    1i64 << (1 + tr.contact.clamp(0, 61))
                };
                self.onsets.push((t, bit));
            }
        }
    }
}

impl Watch {
    /// Onsets, contacts and largest radius over `[a, b]`.
    fn over(&self, a: f64, b: f64) -> (usize, i64, f64) {
        let mut n = 0;
        let mut bits = 0;
        for &(t, c) in &self.onsets {
            if t >= a && t <= b {
                n += 1;
                bits |= c;
            }
        }
        let r = self
            .radius
            .iter()
            .filter(|(t, _)| *t >= a && *t <= b)
            .fold(0.0f64, |m, (_, r)| m.max(*r));
        (n, bits, r)
    }

    /// Statistics of the window `[a, b]` for the steady criterion.
    fn window(&self, a: f64, b: f64, phi_a: f64, phi_b: f64) -> WindowStats {
        let (n, _, r) = self.over(a, b);
        WindowStats {
            mean_speed: (phi_b - phi_a) / (b - a),
            impacts: n,
            // The onsets carry no force: the force test passes whenever a window has
            // impacts (mean force 1 in both); speed, count and radius decide.
            mean_force: if n > 0 { 1.0 } else { 0.0 },
            max_radius: r,
        }
    }
}

fn point_of(x: &[f64]) -> [f64; POINT_DIM] {
    [x[U], x[DU], x[V], x[DV], x[DPHI]]
}

fn dist(a: &[f64; POINT_DIM], b: &[f64; POINT_DIM]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn lex(a: &[f64], b: &[f64]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        match x.total_cmp(y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

/// Mean distance of each point to its nearest other point (0 with fewer than 2).
fn spread(a: &[[f64; POINT_DIM]]) -> f64 {
    if a.len() < 2 {
        return 0.0;
    }
    (0..a.len())
        .map(|i| {
            (0..a.len())
                .filter(|&j| j != i)
                .map(|j| dist(&a[i], &a[j]))
                .fold(f64::INFINITY, f64::min)
        })
        .sum::<f64>()
        / a.len() as f64
}

/// The cycle of the section points, if their tail repeats (see the module docs).
fn cycle(points: &[[f64; POINT_DIM]], c: &AttractorCriteria) -> Option<usize> {
    let need = 2 * (c.repeats + 1);
    if points.len() < need {
        return None;
    }
    let set = PeriodSettings {
        k_max: c.max_period,
        tol: c.cycle_tol,
        repeats: c.repeats,
        ..PeriodSettings::default()
    };
    let from = points.len().saturating_sub((c.repeats + 1) * c.max_period);
    poincare::detect_period(&points[from..], &set)
        .ok()
        .flatten()
        .map(|p| p.k)
}

/// The least divisor `d` of the cycle's length `k` under which the cycle repeats within
/// `tol` (max norm): a slowly spiralling approach to a fixed point can pass the cycle test
/// first at a multiple of the true period.
fn least_period(cyc: &[[f64; POINT_DIM]], tol: f64) -> usize {
    let k = cyc.len();
    (1..k)
        .filter(|&d| k.is_multiple_of(d))
        .find(|&d| (0..k).all(|j| dist(&cyc[(j + d) % k], &cyc[j]) <= tol))
        .unwrap_or(k)
}

/// Whether a tail of section points is still converging onto a cycle. Cut into blocks
/// of `b = k_max` returns, either
///
/// * onto a fixed point: with `A_b = max_{p in block b} |p - mean_b|` (max norm) the
///   block's amplitude, the last block's is below `0.8` times the first's (at least
///   three blocks); or
/// * onto a `k`-cycle (`k <= k_max`): with `E_b(k) = max_{p_i in block b} |p_i - p_{i-k}|`
///   the block's defect, the last block's is below `0.8` times the first's and below
///   `0.05` times the amplitude of the whole tail (nearly closed already; at least two
///   blocks after the first `k_max` returns);
///
/// an approach that is still shrinking, not the steady scatter of a chaotic or
/// quasi-periodic tail (whose defects are of the size of the set for every `k`).
fn converging(points: &[[f64; POINT_DIM]], c: &AttractorCriteria) -> bool {
    converging_to_point(points, c) || converging_to_cycle(points, c)
}

fn converging_to_cycle(points: &[[f64; POINT_DIM]], c: &AttractorCriteria) -> bool {
    let b = c.max_period.max(2);
    let n = points.len();
    // Blocks after the first `k_max` points (each point needs its predecessor k back).
    let nb = n.saturating_sub(b) / b;
    if nb < 2 {
        return false;
    }
    let mut mean = [0.0; POINT_DIM];
    for p in points {
        for (a, v) in mean.iter_mut().zip(p) {
            *a += v / n as f64;
        }
    }
    let size = points.iter().map(|p| dist(p, &mean)).fold(0.0f64, f64::max);
    let defect = |k: usize, from: usize| {
        (from..from + b)
            .map(|i| dist(&points[i], &points[i - k]))
            .fold(0.0f64, f64::max)
    };
    (1..=c.max_period).any(|k| {
        let first = defect(k, n - nb * b);
        let last = defect(k, n - b);
        last < 0.8 * first && last < 0.05 * size
    })
}

fn converging_to_point(points: &[[f64; POINT_DIM]], c: &AttractorCriteria) -> bool {
    let b = c.max_period.max(2);
    let nb = points.len() / b;
    if nb < 3 {
        return false;
    }
    let amp = |blk: &[[f64; POINT_DIM]]| {
        let mut m = [0.0; POINT_DIM];
        for p in blk {
            for (a, v) in m.iter_mut().zip(p) {
                *a += v / blk.len() as f64;
            }
        }
        blk.iter().map(|p| dist(p, &m)).fold(0.0f64, f64::max)
    };
    let n = points.len();
    let first = amp(&points[n - nb * b..n - (nb - 1) * b]);
    let last = amp(&points[n - b..]);
    last < 0.8 * first
}

/// Runs the rotor of `p` from its initial state until its attractor is identified (see
/// the module docs).
pub fn endpoint(
    p: &Params,
    method: Method,
    settings: &Settings,
    c: &AttractorCriteria,
) -> Result<Endpoint> {
    c.check()?;
    let settings = Settings {
        dense_output: false,
        ..settings.clone()
    };
    let (sys, x0) = rotor::run::rotor_system(p);
    let section = Section::angle(PHI, 0.0, Direction::Rising)?;
    let sys = Sectioned::new(sys, vec![section], &x0)?;
    let mut it = Integrator::new(sys, method, settings, 0.0, &x0)?;
    let mut watch = Watch::default();
    // Section points and their times.
    let mut times: Vec<f64> = Vec::new();
    let mut points: Vec<[f64; POINT_DIM]> = Vec::new();
    let s = &c.steady;
    let chunk = s.window / 10.0;
    let mut windows: Vec<WindowStats> = Vec::new();
    let (mut win_t, mut win_phi) = (0.0, x0[PHI]);
    // Start of the last completed window.
    let mut prev_win = (0.0, x0[PHI]);
    // Once steady: (settle time, phi there, number of section points then).
    let mut settled: Option<(f64, f64, usize)> = None;
    let mut first_after_min = None;
    loop {
        let t_next = (it.t() + chunk).min(s.max_time);
        if let IntegrateOutcome::Terminated { t } = it.integrate(t_next, &mut watch)? {
            anyhow::bail!("integration stopped at tau = {t}");
        }
        for cr in it.system_mut().take_crossings() {
            times.push(cr.t);
            points.push(point_of(&cr.x));
        }
        let t = it.t();
        // Keep the watch short: drop what no window, tail or cycle can need (a cycle
        // found just after the settle time reaches back before it: keep the window
        // before too).
        let keep_from = prev_win.0;
        watch.onsets.retain(|(tt, _)| *tt >= keep_from);
        watch.radius.retain(|(tt, _)| *tt >= keep_from);
        if t >= s.min_time {
            let from = *first_after_min.get_or_insert(
                times
                    .iter()
                    .position(|&tt| tt >= s.min_time)
                    .unwrap_or(times.len()),
            );
            if let Some(k) = cycle(&points[from..], c) {
                let n = points.len();
                let k = least_period(&points[n - k..], c.match_tol);
                let span = c.repeats * k;
                let (ta, tb) = (times[n - 1 - span], times[n - 1]);
                let (imp, bits, r) = watch.over(ta, tb);
                let revs = span as f64;
                let cyc = &points[n - k..];
                let start = (0..k).min_by(|&a, &b| lex(&cyc[a], &cyc[b])).unwrap_or(0);
                return Ok(Endpoint {
                    status: PointStatus::Cycled,
                    t_end: t,
                    mean_speed: 2.0 * std::f64::consts::PI * revs / (tb - ta),
                    impacts_per_revolution: imp as f64 / revs,
                    period: k,
                    contacts: bits,
                    max_radius: r,
                    spread: 0.0,
                    points: (0..k).map(|j| cyc[(start + j) % k]).collect(),
                });
            }
        }
        if let Some((ts, phis, n0)) = settled {
            let tail = points.len() - n0;
            let cap = ts + s.window * s.record_windows.max(1) as f64;
            let done = tail >= c.tail_returns || t >= cap;
            // A tail still converging onto a cycle runs on until it cycles (above) or
            // the time limit.
            if (done && !converging(&points[n0..], c)) || t >= s.max_time {
                let e = tail_endpoint(
                    PointStatus::Steady,
                    &watch,
                    (ts, phis),
                    (t, it.state()[PHI]),
                    &points[n0..],
                );
                // The tail must confirm the windows that ended the transient: if its
                // mean speed left theirs, the transient goes on.
                let w = windows.last().map_or(e.mean_speed, |w| w.mean_speed);
                let confirmed = (e.mean_speed - w).abs()
                    <= c.speed_tol * e.mean_speed.abs().max(w.abs()).max(0.1);
                if tail < 2 {
                    return Ok(Endpoint {
                        status: PointStatus::Unresolved,
                        ..e
                    });
                }
                if confirmed || t >= s.max_time {
                    return Ok(e);
                }
                settled = None;
                windows.clear();
                prev_win = (win_t, win_phi);
                (win_t, win_phi) = (t, it.state()[PHI]);
            }
            continue;
        }
        if t >= win_t + s.window * (1.0 - 1e-12) {
            let phi = it.state()[PHI];
            windows.push(watch.window(win_t, t, win_phi, phi));
            prev_win = (win_t, win_phi);
            (win_t, win_phi) = (t, phi);
            let k = windows.len();
            if t >= s.min_time && k >= 2 && windows[k - 1].agrees(&windows[k - 2], s) {
                settled = Some((t, phi, points.len()));
                continue;
            }
        }
        if t >= s.max_time {
            let n0 = times
                .iter()
                .position(|&tt| tt >= prev_win.0)
                .unwrap_or(times.len());
            return Ok(tail_endpoint(
                PointStatus::Unresolved,
                &watch,
                prev_win,
                (t, it.state()[PHI]),
                &points[n0..],
            ));
        }
    }
}

fn tail_endpoint(
    status: PointStatus,
    watch: &Watch,
    (ta, phia): (f64, f64),
    (tb, phib): (f64, f64),
    points: &[[f64; POINT_DIM]],
) -> Endpoint {
    let (imp, bits, r) = watch.over(ta, tb);
    let revs = (phib - phia) / (2.0 * std::f64::consts::PI);
    Endpoint {
        status,
        t_end: tb,
        mean_speed: (phib - phia) / (tb - ta),
        impacts_per_revolution: if revs > 0.0 {
            imp as f64 / revs
        } else {
            f64::NAN
        },
        period: 0,
        contacts: bits,
        max_radius: r,
        spread: spread(points),
        points: points.to_vec(),
    }
}

/// Whether two resolved endpoints are on the same attractor (see the module docs).
pub fn same_attractor(a: &Endpoint, b: &Endpoint, c: &AttractorCriteria) -> bool {
    if a.touches() != b.touches() {
        return false;
    }
    let s = a.mean_speed.abs().max(b.mean_speed.abs()).max(0.1);
    if (a.mean_speed - b.mean_speed).abs() > c.speed_tol * s {
        return false;
    }
    if a.touches() {
        let (na, nb) = (a.impacts_per_revolution, b.impacts_per_revolution);
        if (na - nb).abs() > IMPACT_TOL * na.max(nb) {
            return false;
        }
    }
    match (a.points.is_empty(), b.points.is_empty()) {
        (true, true) => true,
        (false, false) if a.period > 0 && b.period > 0 => {
            a.period == b.period
                && a.points
                    .iter()
                    .any(|q| dist(q, &b.points[0]) <= c.match_tol)
        }
        (false, false) => within_box(a, b, c.match_tol) && within_box(b, a, c.match_tol),
        _ => false,
    }
}

/// Relative tolerance on the impacts per revolution of two impacting attractors.
pub const IMPACT_TOL: f64 = 0.25;

/// Whether the centroid of `a`'s section points lies in the box of `b`'s, widened by
/// `tol` on every side.
fn within_box(a: &Endpoint, b: &Endpoint, tol: f64) -> bool {
    let mut m = [0.0; POINT_DIM];
    for p in &a.points {
        for (x, v) in m.iter_mut().zip(p) {
            *x += v / a.points.len() as f64;
        }
    }
    (0..POINT_DIM).all(|i| {
        let lo = b.points.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = b
            .points
            .iter()
            .map(|p| p[i])
            .fold(f64::NEG_INFINITY, f64::max);
        m[i] >= lo - tol && m[i] <= hi + tol
    })
}

/// Basins on one grid.
#[derive(Clone, Debug)]
pub struct Basins {
    /// The grid.
    pub grid: GridSpec,
    /// Every run, in grid index order (`row * nx + col`).
    pub endpoints: Vec<Endpoint>,
    /// Labels in grid index order; `-1` where unresolved or failed.
    pub labels: Vec<i64>,
    /// The attractors (each the first run found on it), in canonical order.
    pub attractors: Vec<Endpoint>,
    /// Number of cells in each attractor's basin.
    pub counts: Vec<usize>,
    /// Fraction of the grid in each attractor's basin.
    pub fractions: Vec<f64>,
    /// Fraction of unresolved or failed cells.
    pub unresolved: f64,
    /// Basin entropy `S_b`.
    pub entropy: f64,
    /// Boundary basin entropy `S_bb`.
    pub boundary_entropy: f64,
}

/// Labels, fractions and entropies of runs on `grid` (see the module docs).
pub fn classify(grid: &GridSpec, endpoints: Vec<Endpoint>, c: &AttractorCriteria) -> Basins {
    let n = endpoints.len();
    let mut reps: Vec<usize> = Vec::new();
    let mut raw: Vec<Option<usize>> = Vec::with_capacity(n);
    for (k, e) in endpoints.iter().enumerate() {
        if !e.status.resolved() {
            raw.push(None);
            continue;
        }
        match reps
            .iter()
            .position(|&r| same_attractor(&endpoints[r], e, c))
        {
            Some(i) => raw.push(Some(i)),
            None => {
                reps.push(k);
                raw.push(Some(reps.len() - 1));
            }
        }
    }
    let mut order: Vec<usize> = (0..reps.len()).collect();
    order.sort_by(|&a, &b| {
        let (ea, eb) = (&endpoints[reps[a]], &endpoints[reps[b]]);
        ea.mean_speed.total_cmp(&eb.mean_speed).then_with(|| {
            match (ea.points.first(), eb.points.first()) {
                (Some(p), Some(q)) => lex(p, q),
                _ => Ordering::Equal,
            }
        })
    });
    let mut relabel = vec![0usize; reps.len()];
    for (new, &old) in order.iter().enumerate() {
        relabel[old] = new;
    }
    let labels: Vec<i64> = raw
        .iter()
        .map(|l| l.map_or(-1, |l| relabel[l] as i64))
        .collect();
    let attractors: Vec<Endpoint> = order.iter().map(|&i| endpoints[reps[i]].clone()).collect();
    let na = attractors.len();
    let mut counts = vec![0usize; na];
    let mut unresolved = 0usize;
    for &l in &labels {
        if l >= 0 {
            counts[l as usize] += 1;
        } else {
            unresolved += 1;
        }
    }
    let fractions = counts.iter().map(|&k| k as f64 / n.max(1) as f64).collect();
    let (entropy, boundary_entropy) = basin_entropy(&labels, grid.nx, grid.ny, c.box_size);
    Basins {
        grid: grid.clone(),
        endpoints,
        labels,
        attractors,
        counts,
        fractions,
        unresolved: unresolved as f64 / n.max(1) as f64,
        entropy,
        boundary_entropy,
    }
}

/// The basin entropy and boundary basin entropy of `labels` (row-major `ny x nx`, `-1`
/// one more label) over complete boxes of `b x b` cells (module docs).
pub fn basin_entropy(labels: &[i64], nx: usize, ny: usize, b: usize) -> (f64, f64) {
    let (mut sum, mut boxes, mut sum_b, mut boxes_b) = (0.0, 0usize, 0.0, 0usize);
    if b == 0 {
        return (f64::NAN, f64::NAN);
    }
    for br in 0..ny / b {
        for bc in 0..nx / b {
            let mut seen: Vec<(i64, usize)> = Vec::new();
            for r in 0..b {
                for q in 0..b {
                    let l = labels[(br * b + r) * nx + bc * b + q];
                    match seen.iter_mut().find(|(m, _)| *m == l) {
                        Some(e) => e.1 += 1,
                        None => seen.push((l, 1)),
                    }
                }
            }
            let tot = (b * b) as f64;
            let s: f64 = seen
                .iter()
                .map(|&(_, v)| {
                    let p = v as f64 / tot;
                    -p * p.ln()
                })
                .sum();
            sum += s;
            boxes += 1;
            if seen.len() > 1 {
                sum_b += s;
                boxes_b += 1;
            }
        }
    }
    (
        if boxes > 0 { sum / boxes as f64 } else { 0.0 },
        if boxes_b > 0 {
            sum_b / boxes_b as f64
        } else {
            0.0
        },
    )
}

/// A parameter along which the basin fractions are continued.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum GapParam {
    /// The pin length `lp` (tips at `R0 - lp` from the rim).
    Lp,
    /// The clearance `R0` to the ring.
    #[value(name = "R0")]
    R0,
}

impl GapParam {
    /// The parameter key.
    pub fn key(self) -> &'static str {
        match self {
            GapParam::Lp => "lp",
            GapParam::R0 => "R0",
        }
    }
}

/// The continued parameter of one continuation stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Continued {
    /// The torque ratio `T/Ta`.
    Torque,
    /// The gap (`lp` or `R0`).
    Gap(GapParam),
}

/// One continuation: `steps` values of a parameter over `range`, basins on `grid`
/// (its axes and ranges as the main grid, its size coarser) at each.
#[derive(Clone, Debug, PartialEq)]
pub struct Continuation {
    /// What is continued.
    pub what: Continued,
    /// Range of the parameter.
    pub range: (f64, f64),
    /// Number of values (>= 1; one value sits at the range's lower end).
    pub steps: usize,
    /// The grid at every value.
    pub grid: GridSpec,
}

impl Continuation {
    /// The parameter values `lo + (hi - lo) i / (steps - 1)`.
    pub fn values(&self) -> Vec<f64> {
        let d = (self.steps.max(2) - 1) as f64;
        (0..self.steps)
            .map(|i| self.range.0 + (self.range.1 - self.range.0) * i as f64 / d)
            .collect()
    }

    /// The parameters at value `v` (`p` with the parameter set and validated).
    pub fn params_at(&self, p: &Params, v: f64) -> Result<Params> {
        let mut q = p.clone();
        match self.what {
            Continued::Torque => q.torque_ratio = v,
            Continued::Gap(g) => q.set(g.key(), model::params::Value::Number(v))?,
        }
        q.validate()
            .with_context(|| format!("{} = {v}", self.key()))?;
        Ok(q)
    }

    /// The key of the continued parameter.
    pub fn key(&self) -> &'static str {
        match self.what {
            Continued::Torque => "torque_ratio",
            Continued::Gap(g) => g.key(),
        }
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
    /// The journal specification of the study writing to `out`.
    pub fn spec(
        &self,
        loaded: &LoadedParams,
        out: &Path,
        fresh: bool,
        stop_after: Option<usize>,
    ) -> SweepSpec {
        let description = format!(
            "basins v1\n{}\ngrid={:?}\ncontinuations={:?}\nmethod={:?}\nsettings={:?}\ncriteria={:?}",
            loaded.params.to_toml(),
            self.grid,
            self.continuations,
            self.method,
            self.settings,
            self.criteria
        );
        SweepSpec {
            journal: SweepSpec::journal_for(out),
            fingerprint: sweep::fingerprint(&description),
            label: "basins".into(),
            fresh,
            stop_after,
            progress: true,
        }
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

/// The contacts of a bit mask as text: `"ring, pins 0,1"`, or `"none"`.
pub fn contacts_text(bits: i64) -> String {
    let mut c = Vec::new();
    if bits & 1 != 0 {
        c.push("ring".to_string());
    }
    let pins: Vec<String> = (0..62)
        .filter(|i| bits & (1i64 << (i + 1)) != 0)
        .map(|i| i.to_string())
        .collect();
    if !pins.is_empty() {
        c.push(format!("pins {}", pins.join(",")));
    }
    if c.is_empty() {
        "none".into()
    } else {
        c.join(", ")
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A period-2 cycle `a, b, a, b, ...` with a perturbation `eps q^m`.
    fn approach(eps: f64, q: f64, n: usize) -> Vec<[f64; POINT_DIM]> {
        (0..n)
            .map(|m| {
                let base = if m % 2 == 0 { 1.0 } else { -1.0 };
                let e = eps * q.powi(m as i32);
                [base + e, 0.5 * base - e, 0.0, 0.2, 2.4]
            })
            .collect()
    }

    #[test]
    fn an_approach_to_a_two_cycle_is_converging_a_closed_cycle_or_chaos_is_not() {
        let c = AttractorCriteria::default();
        // Contracting by 0.9 per return: still shrinking after 24 returns.
        assert!(converging(&approach(0.01, 0.9, 24), &c));
        // Closed: nothing left to wait for.
        assert!(!converging(&approach(0.0, 0.9, 24), &c));
        // Not contracting (a neutral, quasi-periodic-like drift of constant size).
        assert!(!converging(&approach(0.01, 1.0, 24), &c));
        // The logistic map at r = 4 (chaotic), embedded in the first coordinate: its
        // defects are of the size of the set for every k.
        let mut x = 0.3;
        let chaos: Vec<[f64; POINT_DIM]> = (0..24)
            .map(|_| {
                x = 4.0 * x * (1.0 - x);
                [x, 0.0, 0.0, 0.0, 2.4]
            })
            .collect();
        assert!(!converging(&chaos, &c));
    }
}
