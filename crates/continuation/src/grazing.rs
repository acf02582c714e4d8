//! Grazing of periodic orbits: the signed distance of each gap event to grazing.
//!
//! For a gap event `g_i` (positive in free flight for a falling event, negative for a
//! rising one: the free gap is `gamma_i = g_i` or `-g_i`),
//!
//! ```text
//!     s_i =  min_t gamma_i(x(t))          if event i never fires on the orbit (free flight),
//!     s_i = -min_firings |dg_i/dt|        if it fires (an impact or a contact onset/release).
//! ```
//!
//! A grazing is `s_i = 0`: the least free-flight gap or an impact's normal velocity
//! reaching zero. Across it the orbit's impact signature (which gap events fire) changes.
//! It is located on the *virtual* free-flight family, the orbits that ignore the grazed
//! obstacles (their events masked, [`crate::section::Shot::with_mask`]): there
//! `L(p) = min_i gamma_i` is smooth in the parameter and passes through zero, so a secant
//! iteration on `L(p) = 0` converges fast whatever the contact law (rigid impacts, where
//! the section map has a square-root singularity at grazing, or compliant contacts).
//!
//! The least free gap along a step is found on the dense output: the step's end values
//! and rates give a cubic Hermite bound; where it may dip below the end values, a golden
//! section search on the dense output locates the minimum (a flat minimum: an error
//! `dt` in time costs `O(dt^2)` in the value).

use integrator::{DenseOutput, Direction, HybridSystem, Integrator, Method, Observer};

use crate::error::Error;
use crate::section::{Section, Shot};
use crate::shooting::ShootSettings;

/// The grazing state of one gap event along an orbit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GapState {
    /// Firings of the event along the orbit.
    pub fired: usize,
    /// Least free gap `min gamma_i` along the orbit (over the steps where the event did
    /// not fire; infinite if none).
    pub least_gap: f64,
    /// Least `|dg_i/dt|` at its firings (infinite if none).
    pub min_rate: f64,
}

impl GapState {
    /// The signed distance to grazing `s_i` (see the module documentation).
    pub fn signed_distance(&self) -> f64 {
        if self.fired > 0 {
            -self.min_rate
        } else {
            self.least_gap
        }
    }
}

/// Observer recording the least free gap of chosen events over every accepted step.
#[derive(Clone, Debug)]
pub struct LeastGaps {
    events: Vec<usize>,
    /// Least free gap of each chosen event so far.
    pub least: Vec<f64>,
    x: Vec<f64>,
    dx: Vec<f64>,
    g: Vec<f64>,
    dg: Vec<f64>,
    all: Vec<f64>,
}

impl LeastGaps {
    /// Watches the inner events `events`.
    pub fn new(events: &[usize]) -> Self {
        LeastGaps {
            events: events.to_vec(),
            least: vec![f64::INFINITY; events.len()],
            x: Vec::new(),
            dx: Vec::new(),
            g: Vec::new(),
            dg: Vec::new(),
            all: Vec::new(),
        }
    }

    /// Free gaps of the watched events at `t` on the dense output (and their rates when
    /// `rates` is set), into `self.g` / `self.dg` indexed like `events`.
    fn sample<S: HybridSystem>(&mut self, dense: &DenseOutput, sys: &Shot<S>, t: f64, rates: bool) {
        let inner = sys.inner();
        if dense.eval(t, &mut self.x).is_err() {
            return;
        }
        self.all.resize(inner.n_events(), 0.0);
        inner.events(t, &self.x, &mut self.all);
        for (k, &i) in self.events.iter().enumerate() {
            self.g[k] = free_sign(inner.direction(i)) * self.all[i];
        }
        if rates {
            inner.rhs(t, &self.x, &mut self.dx);
            inner.event_rates(t, &self.x, &self.dx, &mut self.all);
            for (k, &i) in self.events.iter().enumerate() {
                self.dg[k] = free_sign(inner.direction(i)) * self.all[i];
            }
        }
    }
}

/// `+1` where the free gap is the event function itself (falling events), `-1` for
/// rising ones.
fn free_sign(d: Direction) -> f64 {
    match d {
        Direction::Rising => -1.0,
        _ => 1.0,
    }
}

impl<S: HybridSystem> Observer<Shot<S>> for LeastGaps {
    fn on_step(&mut self, dense: &DenseOutput, sys: &Shot<S>) {
        let n = dense.dim();
        let m = self.events.len();
        if self.x.len() != n {
            self.x = vec![0.0; n];
            self.dx = vec![0.0; n];
            self.g = vec![0.0; m];
            self.dg = vec![0.0; m];
        }
        let (ta, tb) = (dense.t_start(), dense.t_end());
        let h = tb - ta;
        self.sample(dense, sys, ta, true);
        let (ga, ra) = (self.g.clone(), self.dg.clone());
        self.sample(dense, sys, tb, true);
        let (gb, rb) = (self.g.clone(), self.dg.clone());
        for k in 0..m {
            let lo = ga[k].min(gb[k]);
            self.least[k] = self.least[k].min(lo);
            if h <= 0.0 {
                continue;
            }
            let cubic = integrator::hermite::CubicHermite::new(ga[k], ra[k], gb[k], rb[k], h);
            let dips = cubic
                .interior_extrema()
                .iter()
                .any(|&s| !s.is_nan() && cubic.value(s) < lo);
            if !(dips || ra[k] < 0.0 && rb[k] > 0.0) {
                continue;
            }
            // Golden section search for the minimum on [ta, tb].
            let r = 0.5 * (5f64.sqrt() - 1.0);
            let (mut a, mut b) = (ta, tb);
            let mut c = b - r * (b - a);
            let mut d = a + r * (b - a);
            self.sample(dense, sys, c, false);
            let mut fc = self.g[k];
            self.sample(dense, sys, d, false);
            let mut fd = self.g[k];
            for _ in 0..80 {
                if (b - a) <= 1e-14 * (1.0 + ta.abs()) {
                    break;
                }
                if fc < fd {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - r * (b - a);
                    self.sample(dense, sys, c, false);
                    fc = self.g[k];
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + r * (b - a);
                    self.sample(dense, sys, d, false);
                    fd = self.g[k];
                }
            }
            self.least[k] = self.least[k].min(fc.min(fd));
        }
    }
}

/// Integrates one orbit from `x0` through `set.returns` crossings of `section` (no
/// variational equations; `set.masked` applies) and reports the grazing state of each
/// gap event in `events` (inner event indices).
pub fn gap_states<S: HybridSystem + Clone>(
    system: &S,
    section: &Section,
    x0: &[f64],
    events: &[usize],
    set: &ShootSettings,
) -> Result<Vec<GapState>, Error> {
    let n = system.dim();
    if x0.len() != n {
        return Err(Error::StateLength {
            expected: n,
            got: x0.len(),
        });
    }
    if let Some(&bad) = events.iter().find(|&&i| i >= system.n_events()) {
        return Err(Error::InvalidSetting {
            name: "gap event index",
            value: bad as f64,
        });
    }
    crate::section::check(section, n)?;
    let shot = Shot::new(system.clone(), section.clone(), x0, set.returns).with_mask(&set.masked);
    let mut integration = set.integration.clone();
    integration.dense_output = true;
    let mut it = Integrator::new(shot, Method::Dop853, integration, 0.0, x0)?;
    let mut obs = LeastGaps::new(events);
    it.integrate(set.t_max, &mut obs)?;
    let shot = it.system();
    if shot.crossed() < set.returns {
        return Err(Error::NoReturn {
            reached: shot.crossed(),
            returns: set.returns,
            t_max: set.t_max,
        });
    }
    Ok(events
        .iter()
        .zip(&obs.least)
        .map(|(&i, &least_gap)| GapState {
            fired: shot.count[i],
            least_gap,
            min_rate: shot.min_rate[i],
        })
        .collect())
}
