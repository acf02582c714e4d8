//! Basins of attraction of the rotor's steady regimes on a grid of initial conditions.
//!
//! The rotor starts at `x0(a_i, b_j)`: two coordinates of the initial state (default
//! the disk centre `(u0, v0)`) set on a grid of cell centres, the rest of the state from
//! the parameters (from rest: `phi = phi' = u' = v' = 0`). Each run is watched on the
//! rotor-angle section `phi = 0 (mod 2 pi)`, rising, through the points
//!
//! ```text
//!     p_m = (u, u', v, v', phi', ...)(t_m),       phi(t_m) = 2 pi m,
//! ```
//!
//! every state but the angles ([`ANGLES`]: `phi`, and a bearing's own angle such as the
//! turning race's `psi`, which grows without bound on a turning attractor and would tell
//! two runs on one attractor apart); a bearing's other states (the race's `psi'`) follow
//! the rotor's five in the law's order ([`point_columns`]), and
//!
//! and stops as soon as its attractor is identified:
//!
//! * **cycled**: after `t >= t_min` the last `repeats` periods of the section points
//!   repeat with a period `k <= k_max` (relative tolerance `cycle_tol`, as
//!   [`poincare::detect_period`]); the attractor is that cycle of `k` points;
//! * **steady**: two successive windows of the run agree by the steady criterion of
//!   [`crate::steady`] (mean speed, impact count, mean peak force, radius growth); the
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

//!
//! The attractor identification and the basin entropy are in [`attractor`].

pub mod attractor;

use anyhow::{Context, Result};
use integrator::{Direction, IntegrateOutcome, Integrator, Method, Settings};
use model::state::{DU, DV, PHI, U, V};
use model::{EventKind, Params, Transition};
use poincare::{Section, Sectioned};

use continuation::basins::cell_centre;

use crate::branches::BranchParameter;
use crate::run::{ContactRecorder, contact_observer, radius};
use crate::steady::{SteadyCriteria, WindowStats};
pub use attractor::{Basins, IMPACT_TOL, classify, same_attractor};
use attractor::{converging, cycle, least_period, lex, spread};

/// Default torque ratio of the study (the paper's Figure 5).
pub const DEFAULT_TORQUE_RATIO: f64 = 14.45;

/// The angle states: cyclic coordinates, not part of a section point (see the module
/// docs). A contact law whose own state is an angle names it here.
pub const ANGLES: [&str; 2] = ["phi", "psi"];

/// Indices and names of the states of a section point, in state order: every state of
/// `names` (the system's [`model::RotorSystem::state_names`]) but the [`ANGLES`].
pub fn point_states(names: &[String]) -> Vec<(usize, String)> {
    names
        .iter()
        .enumerate()
        .filter(|(_, n)| !ANGLES.contains(&n.as_str()))
        .map(|(i, n)| (i, n.clone()))
        .collect()
}

/// The names of the columns of the section points of the rotor of `p`
/// (`u, du, v, dv, dphi`, then the bearing law's non-angle states).
pub fn point_columns(p: &Params) -> Vec<String> {
    let names = crate::run::rotor_system(p).0.state_names();
    point_states(&names).into_iter().map(|(_, n)| n).collect()
}

/// An initial-state coordinate set by one axis of the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
        (0..self.nx)
            .map(|i| cell_centre(self.x, self.nx, i))
            .collect()
    }

    /// Row coordinates (cell centres).
    pub fn ys(&self) -> Vec<f64> {
        (0..self.ny)
            .map(|i| cell_centre(self.y, self.ny, i))
            .collect()
    }

    /// The cell centre of index `k = row * nx + col`.
    pub fn point(&self, k: usize) -> (f64, f64) {
        let (row, col) = (k / self.nx, k % self.nx);
        (
            cell_centre(self.x, self.nx, col),
            cell_centre(self.y, self.ny, row),
        )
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
            anyhow::ensure!(
                v.is_finite() && v > 0.0,
                "{name} must be a positive number, got {v}"
            );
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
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
impl PointStatus {
    /// The status of a code (`STATUS_MAPPING` in the studies); any other code is
    /// `Failed`.
    pub fn from_code(c: i64) -> PointStatus {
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
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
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
    /// The attractor's section points ([`point_columns`]: `u, u', v, v', phi'` and the
    /// bearing's non-angle states), the cycle from its least point, or the tail in time
    /// order.
    pub points: Vec<Vec<f64>>,
}

/// An endpoint is the basins sweep's journal record (schema 2: section points of the
/// law's dimension).
impl sweep::Record for Endpoint {
    const NAME: &'static str = "basins.Endpoint";
    const SCHEMA: u32 = 2;
}

impl Endpoint {
    /// The endpoint of a run whose integration failed at `t`.
    pub fn failed(t: f64) -> Endpoint {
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
            format!(
                "{:.2} impacts/rev ({})",
                self.impacts_per_revolution,
                contacts_text(self.contacts)
            )
        } else {
            "contact-free".into()
        };
        format!("{what}, {kind}, mean speed {:.4}", self.mean_speed)
    }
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

/// Contact onsets and radii seen by the run.
#[derive(Default)]
struct Watch {
    /// `(time, contact bit)` of every onset.
    onsets: Vec<(f64, i64)>,
    /// `(time, |B|)` at step ends and events.
    radius: Vec<(f64, f64)>,
}

impl ContactRecorder for Watch {
    fn step(&mut self, _t0: f64, _x0: &[f64], t1: f64, x1: &[f64]) {
        self.radius.push((t1, radius(x1)));
    }

    fn transition(&mut self, t: f64, _x_after: &[f64], tr: &Transition) {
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

contact_observer!(Watch);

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
    let (sys, x0) = crate::run::rotor_system(p);
    let keep: Vec<usize> = point_states(&sys.state_names())
        .into_iter()
        .map(|(i, _)| i)
        .collect();
    let section = Section::angle(PHI, 0.0, Direction::Rising)?;
    let sys = Sectioned::new(sys, vec![section], &x0)?;
    let mut it = Integrator::new(sys, method, settings, 0.0, &x0)?;
    let mut watch = Watch::default();
    // Section points and their times.
    let mut times: Vec<f64> = Vec::new();
    let mut points: Vec<Vec<f64>> = Vec::new();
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
            points.push(keep.iter().map(|&i| cr.x[i]).collect());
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
                    points: (0..k).map(|j| cyc[(start + j) % k].clone()).collect(),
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
    points: &[Vec<f64>],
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

/// A parameter along which the basin fractions are continued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GapParam {
    /// The pin length `lp` (tips at `R0 - lp` from the rim).
    Lp,
    /// The clearance `R0` to the ring.
    R0,
}

impl GapParam {
    /// The parameter key.
    pub fn key(self) -> &'static str {
        Continued::Gap(self).parameter().key()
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

impl Continued {
    /// The parameter, as the continuation of branches names and sets it.
    pub fn parameter(self) -> BranchParameter {
        match self {
            Continued::Torque => BranchParameter::TorqueRatio,
            Continued::Gap(GapParam::Lp) => BranchParameter::Lp,
            Continued::Gap(GapParam::R0) => BranchParameter::R0,
        }
    }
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
        crate::linspace(self.range, self.steps)
    }

    /// The parameters at value `v` (`p` with the parameter set and validated).
    pub fn params_at(&self, p: &Params, v: f64) -> Result<Params> {
        let mut q = p.clone();
        self.what.parameter().set(&mut q, v);
        q.validate()
            .with_context(|| format!("{} = {v}", self.key()))?;
        Ok(q)
    }

    /// The key of the continued parameter.
    pub fn key(&self) -> &'static str {
        self.what.parameter().key()
    }
}
