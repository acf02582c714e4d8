//! One run from rest to its steady regime, and the statistics of that regime.
//!
//! The run is cut into windows of length `W`. For each window `k` we measure
//!
//! ```text
//!     mean speed       s_k = (phi(t_k + W) - phi(t_k)) / W
//!     impacts          n_k = number of contact intervals ending in the window
//!     mean peak force  F_k = mean of their peak normal forces
//!     largest radius   R_k = max |B| (step ends and dense-output quarter points)
//! ```
//!
//! The transient is over at the end of window `k` (the *settle time*) once
//! `t_k + W >= t_min` and windows `k-1` and `k` agree: `|s_k - s_{k-1}| <= eps_s max(s, 0.1)`,
//! `|n_k - n_{k-1}| <= max(n_abs, eps_n max(n))`, `|F_k - F_{k-1}| <= eps_F max(F)` and
//! `R_k - R_{k-1} <= eps_R max(R)` (a shrinking orbit, a decaying free whirl, cannot bring
//! new impacts, so only growth keeps the transient open). The steady regime is then recorded over the next
//! `m` windows (or until `max_impacts` impacts are in): every impact's peak force and
//! the disk centre at the peak. A run that
//! has not settled by `t_max` is flagged and its last `m` windows are recorded anyway,
//! so that nothing is silently kept or dropped.

use anyhow::Result;
use integrator::hermite::CubicHermite;
use integrator::{Method, Settings};
use model::state::{DU, DV, PHI, U, V};
use model::{EventKind, Params, RotorSystem, Transition};

use crate::run::{ContactRecorder, contact_observer, radius, rotor_integrator};

/// The criterion that ends the transient, and how much steady motion to record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyCriteria {
    /// Window length `W` (unit `1/omega`).
    pub window: f64,
    /// No settle before this time (covers the run-up from rest).
    pub min_time: f64,
    /// Give up settling at this time; the run is flagged unsettled.
    pub max_time: f64,
    /// Relative tolerance `eps_s` on the mean speed of successive windows.
    pub speed_tol: f64,
    /// Relative tolerance `eps_n` on the impact count of successive windows.
    pub count_tol: f64,
    /// Absolute tolerance `n_abs` on the impact count.
    pub count_abs: usize,
    /// Relative tolerance `eps_F` on the mean peak force.
    pub force_tol: f64,
    /// Relative tolerance `eps_R` on the largest radius.
    pub radius_tol: f64,
    /// Number of steady windows `m` recorded after the settle time.
    pub record_windows: usize,
    /// Stop recording earlier, at the end of a tenth of a window, once this many steady
    /// impacts are in (a rubbing regime makes thousands per window).
    pub max_impacts: usize,
}

impl Default for SteadyCriteria {
    fn default() -> Self {
        SteadyCriteria {
            window: 100.0,
            min_time: 300.0,
            max_time: 2000.0,
            speed_tol: 2e-3,
            count_tol: 0.25,
            count_abs: 3,
            force_tol: 0.25,
            radius_tol: 0.05,
            record_windows: 3,
            max_impacts: 1000,
        }
    }
}

/// One impact of the steady regime: a contact interval and its peak normal force.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Impact {
    /// Time of the force peak.
    pub time: f64,
    /// Peak normal force of the contact interval (unit `k1 eps`).
    pub force: f64,
    /// Disk centre `u` at the peak.
    pub u: f64,
    /// Disk centre `v` at the peak.
    pub v: f64,
    /// Contact: pins `0..np-1`, ring `-1`.
    pub contact: i64,
}

/// Statistics of one window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowStats {
    /// Mean speed.
    pub mean_speed: f64,
    /// Number of contact intervals that ended in the window.
    pub impacts: usize,
    /// Mean of their peak forces (0 without impacts).
    pub mean_force: f64,
    /// Largest radius `|B|` seen.
    pub max_radius: f64,
}

impl WindowStats {
    /// Whether this window (the newer) and `o` (the one before) agree by the criteria
    /// `c` (see the module docs): the transient is over once they do.
    pub fn agrees(&self, o: &WindowStats, c: &SteadyCriteria) -> bool {
        let speed = (self.mean_speed - o.mean_speed).abs()
            <= c.speed_tol * self.mean_speed.abs().max(o.mean_speed.abs()).max(0.1);
        let nmax = self.impacts.max(o.impacts);
        let count = self.impacts.abs_diff(o.impacts) as f64
            <= (c.count_abs as f64).max(c.count_tol * nmax as f64);
        let force = self.impacts == 0
            || o.impacts == 0
            || (self.mean_force - o.mean_force).abs()
                <= c.force_tol * self.mean_force.max(o.mean_force);
        // `self` is the newer window. A shrinking orbit (a decaying free whirl) cannot
        // bring new impacts: only growth of the largest radius keeps the transient open.
        let radius =
            self.max_radius - o.max_radius <= c.radius_tol * self.max_radius.max(o.max_radius);
        speed && count && force && radius
    }
}

/// The steady regime of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyResult {
    /// Whether the settle criterion was met before `max_time`.
    pub settled: bool,
    /// End of the transient (the time recording started).
    pub settle_time: f64,
    /// Length of the recorded steady part.
    pub duration: f64,
    /// Mean speed over the recorded part.
    pub mean_speed: f64,
    /// Largest radius over the recorded part.
    pub max_radius: f64,
    /// Largest radius over the whole run, transient included.
    pub max_radius_overall: f64,
    /// Impacts of the recorded part, in time order.
    pub impacts: Vec<Impact>,
    /// Whether any contact happened at any time of the run.
    pub ever_touched: bool,
    /// Right-hand-side evaluations of the run.
    pub rhs_evals: u64,
}

/// The largest `|B|` over a step from its end states: the maximum of the cubic Hermite
/// interpolant of `q = u^2 + v^2` (with `q' = 2 (u u' + v v')` from the states), whose
/// error on an accepted step is far below the radius itself.
fn hermite_max_radius(x0: &[f64], x1: &[f64], h: f64) -> f64 {
    let q = |x: &[f64]| x[U] * x[U] + x[V] * x[V];
    let dq = |x: &[f64]| 2.0 * (x[U] * x[DU] + x[V] * x[DV]);
    CubicHermite::new(q(x0), dq(x0), q(x1), dq(x1), h)
        .max()
        .max(0.0)
        .sqrt()
}

/// The largest force peak of each contact's open interval, by the contact's mode index,
/// with the disk centre there: reset at the onset, raised by each force peak, handed out
/// at the release (the impact of the run's records).
#[derive(Clone, Debug, Default)]
pub(crate) struct OpenPeaks(Vec<Option<Impact>>);

impl OpenPeaks {
    /// Room for `n` contacts (the system's modes), the peaks so far kept.
    pub(crate) fn fit(&mut self, n: usize) {
        if self.0.len() < n {
            self.0.resize(n, None);
        }
    }

    /// Follows one transition; the contact's impact at its release.
    pub(crate) fn transition(
        &mut self,
        t: f64,
        x_after: &[f64],
        tr: &Transition,
    ) -> Option<Impact> {
        let open = &mut self.0[tr.index];
        match tr.kind {
            EventKind::Onset => *open = None,
            EventKind::ForcePeak if open.is_none_or(|p| tr.normal_force > p.force) => {
                *open = Some(Impact {
                    time: t,
                    force: tr.normal_force,
                    u: x_after[U],
                    v: x_after[V],
                    contact: tr.contact,
                });
            }
            EventKind::Release => return open.take(),
            _ => {}
        }
        None
    }
}

/// Collects the window statistics from the integrator's callbacks.
#[derive(Default)]
struct WindowObserver {
    impacts: Vec<Impact>,
    force_sum: f64,
    max_radius: f64,
    touched: bool,
    /// Peak so far of each contact's open interval, with the state there.
    open_peak: OpenPeaks,
}

impl WindowObserver {
    fn reset_window(&mut self) -> (Vec<Impact>, f64, f64) {
        let out = (
            std::mem::take(&mut self.impacts),
            self.force_sum,
            self.max_radius,
        );
        self.force_sum = 0.0;
        self.max_radius = 0.0;
        out
    }
}

impl ContactRecorder for WindowObserver {
    fn step(&mut self, t0: f64, x0: &[f64], t1: f64, x1: &[f64]) {
        let r = hermite_max_radius(x0, x1, t1 - t0);
        self.max_radius = self.max_radius.max(r);
    }

    fn switching(&mut self, _t: f64, x_after: &[f64], system: &RotorSystem) {
        self.open_peak.fit(system.modes().len());
        self.max_radius = self.max_radius.max(radius(x_after));
    }

    fn transition(&mut self, t: f64, x_after: &[f64], tr: &Transition) {
        if tr.kind == EventKind::Onset {
            self.touched = true;
        }
        if let Some(imp) = self.open_peak.transition(t, x_after, tr) {
            self.force_sum += imp.force;
            self.impacts.push(imp);
        }
    }
}

contact_observer!(WindowObserver);

/// The hybrid state of a run at one time: what an analysis needs to continue the run.
#[derive(Clone, Debug)]
pub struct HybridState {
    /// The time `tau`.
    pub t: f64,
    /// The state (the rotor's six, then the bearing's own).
    pub x: Vec<f64>,
    /// The system with its contact modes at `t`.
    pub system: RotorSystem,
}

/// Run the rotor of `p` from its initial state until its steady regime and record it.
pub fn steady_run(
    p: &Params,
    method: Method,
    settings: &Settings,
    c: &SteadyCriteria,
) -> Result<SteadyResult> {
    steady_run_settled(p, method, settings, c).map(|(r, _)| r)
}

/// [`steady_run`], and the hybrid state at its settle time, where the recording starts:
/// an analysis of the steady regime continues the trajectory from there instead of
/// integrating the transient again.
pub fn steady_run_settled(
    p: &Params,
    method: Method,
    settings: &Settings,
    c: &SteadyCriteria,
) -> Result<(SteadyResult, HybridState)> {
    anyhow::ensure!(
        c.window > 0.0 && c.max_time >= c.window,
        "bad steady criteria {c:?}"
    );
    // No observer here needs the dense output: it is built only where events need it.
    let settings = Settings {
        dense_output: false,
        ..settings.clone()
    };
    let mut it = rotor_integrator(p, method, settings)?;
    let mut obs = WindowObserver::default();
    let mut history: Vec<WindowStats> = Vec::new();
    let mut overall_radius = 0.0_f64;
    let window = |it: &mut integrator::Integrator<RotorSystem>,
                  obs: &mut WindowObserver|
     -> Result<(WindowStats, Vec<Impact>)> {
        let t0 = it.t();
        let phi0 = it.state()[PHI];
        it.integrate(t0 + c.window, obs)?;
        let (impacts, force_sum, max_radius) = obs.reset_window();
        let n = impacts.len();
        let stats = WindowStats {
            mean_speed: (it.state()[PHI] - phi0) / (it.t() - t0),
            impacts: n,
            mean_force: if n > 0 { force_sum / n as f64 } else { 0.0 },
            max_radius,
        };
        Ok((stats, impacts))
    };
    let mut settled = false;
    while it.t() + c.window <= c.max_time * (1.0 + 1e-12) {
        let (stats, _) = window(&mut it, &mut obs)?;
        overall_radius = overall_radius.max(stats.max_radius);
        history.push(stats);
        let k = history.len();
        if it.t() >= c.min_time && k >= 2 && history[k - 1].agrees(&history[k - 2], c) {
            settled = true;
            break;
        }
    }
    let settle_time = it.t();
    let at_settle = HybridState {
        t: settle_time,
        x: it.state().to_vec(),
        system: it.system().clone(),
    };
    let mut impacts = Vec::new();
    let mut max_radius = 0.0_f64;
    let phi0 = it.state()[PHI];
    // Record in tenths of a window, up to `record_windows` windows or `max_impacts`
    // impacts, whichever comes first.
    let chunk = c.window / 10.0;
    let record_end = settle_time + c.window * c.record_windows as f64;
    while it.t() < record_end * (1.0 - 1e-15) && impacts.len() < c.max_impacts {
        it.integrate((it.t() + chunk).min(record_end), &mut obs)?;
        let (imp, _, radius) = obs.reset_window();
        max_radius = max_radius.max(radius);
        impacts.extend(imp);
    }
    overall_radius = overall_radius.max(max_radius);
    let duration = it.t() - settle_time;
    let result = SteadyResult {
        settled,
        settle_time,
        duration,
        mean_speed: (it.state()[PHI] - phi0) / duration,
        max_radius,
        max_radius_overall: overall_radius,
        impacts,
        ever_touched: obs.touched,
        rhs_evals: it.stats().rhs_evals,
    };
    Ok((result, at_settle))
}
