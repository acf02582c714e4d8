//! Sections for shooting, and a wrapper that stops the flow at the `k`-th return.
//!
//! The section is [`poincare::Section`], the one type of both crates (its geometry:
//! event function, gradient, projection, branch shift, tangent basis); this module adds
//! what shooting needs on top, the stricter [`check`] and the stopping wrapper [`Shot`]:
//!
//! ```text
//!     hyperplane:  g(x) = <n, x> - c,              grad g = n,
//!     angle:       g(x) = x_i - (phi0 + 2 pi j),   grad g = e_i,   j = next branch
//!                  (the previous one for an angle crossed falling),
//! ```
//!
//! The section map is `P^k(x0) = x(t_k)`, `t_k` the `k`-th accepted crossing. Its
//! derivative is the monodromy projected along the flow onto the section,
//!
//! ```text
//!     DP = (I - f grad(g)^T / (grad(g) . f)) Phi(t_k),      f = f(x(t_k)),
//! ```
//!
//! so `grad(g)^T DP = 0` and `DP` maps into the section's tangent space. For a forced
//! (non-autonomous) system make the forcing phase a state, `theta' = omega`, and cut
//! with an angle section on it: `P` is then the stroboscopic map.

use std::f64::consts::PI;

use integrator::{Direction, EventAction, HybridSystem, TangentSystem};

use crate::error::Error;

pub use poincare::Section;

/// Checks a section for shooting against the state dimension `n`: a hyperplane's
/// normal of length `n` with finite entries and a finite offset; an angle's index
/// inside the state, a finite phase, and one direction of crossing (`Rising` or
/// `Falling`: the `k`-th return of an angle crossed either way has no fixed branch
/// shift).
pub fn check(section: &Section, n: usize) -> Result<(), Error> {
    match section {
        Section::Hyperplane { normal, offset, .. } => {
            if normal.len() != n {
                return Err(Error::StateLength {
                    expected: n,
                    got: normal.len(),
                });
            }
            if let Some(&v) = normal.iter().find(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    name: "section normal",
                    value: v,
                });
            }
            if !offset.is_finite() {
                return Err(Error::NonFinite {
                    name: "section offset",
                    value: *offset,
                });
            }
        }
        Section::Angle {
            index,
            phase,
            direction,
        } => {
            if *index >= n {
                return Err(Error::InvalidSetting {
                    name: "angle section index",
                    value: *index as f64,
                });
            }
            if !phase.is_finite() {
                return Err(Error::NonFinite {
                    name: "angle section phase",
                    value: *phase,
                });
            }
            if *direction == Direction::Either {
                return Err(Error::AngleEitherWay);
            }
        }
    }
    Ok(())
}

/// A [`TangentSystem`] with one section event appended (index `inner.n_events()`),
/// stopping the integration at its `returns`-th crossing; also records, per inner event
/// index, the least absolute normal velocity `|dg_i/dt|` at its firings (the grazing
/// test) and the number of firings.
#[derive(Clone, Debug)]
pub struct Shot<S> {
    inner: S,
    section: Section,
    m: usize,
    target: f64,
    returns: usize,
    crossed: usize,
    dx: Vec<f64>,
    rates: Vec<f64>,
    /// Least `|dg_i/dt|` at the firings of inner event `i` (infinite if it never fired).
    pub min_rate: Vec<f64>,
    /// Number of firings of each inner event.
    pub count: Vec<usize>,
    /// Whether to record the states at the section crossings in [`Shot::points`].
    pub record: bool,
    /// The recorded crossing states (far side of each crossing, within the event tolerance).
    pub points: Vec<Vec<f64>>,
    /// Inner events switched off (see [`Shot::with_mask`]).
    masked: Vec<usize>,
}

impl<S: HybridSystem> Shot<S> {
    /// Wraps `inner`, starting from `x0`, stopping at the `returns`-th crossing (an
    /// angle section's first target is the first branch strictly ahead of `x0` in the
    /// angle's direction; an angle crossed [`Direction::Either`], which [`check`]
    /// refuses, is taken as rising).
    pub fn new(inner: S, section: Section, x0: &[f64], returns: usize) -> Self {
        let m = inner.n_events();
        let n = inner.dim();
        let target = match &section {
            Section::Angle {
                index,
                phase,
                direction: Direction::Falling,
            } => {
                // The first branch strictly behind x0 (x0 on the section: the one before).
                let j = ((x0[*index] - phase) / (2.0 * PI) - 1e-9).floor();
                phase + 2.0 * PI * j
            }
            Section::Angle { index, phase, .. } => {
                // The first branch strictly ahead of x0 (x0 on the section: the next one).
                let j = ((x0[*index] - phase) / (2.0 * PI) + 1e-9).ceil();
                phase + 2.0 * PI * j
            }
            Section::Hyperplane { .. } => 0.0,
        };
        Shot {
            inner,
            section,
            m,
            target,
            returns,
            crossed: 0,
            dx: vec![0.0; n],
            rates: vec![0.0; m],
            min_rate: vec![f64::INFINITY; m],
            count: vec![0; m],
            record: false,
            points: Vec::new(),
            masked: Vec::new(),
        }
    }

    /// Switches off the inner events `masked`: they never fire, so the flow stays in its
    /// mode through them. The orbit of a masked gap event is the *virtual* orbit that
    /// ignores the obstacle; its least gap passes smoothly through zero at a grazing,
    /// which is how grazings are located (see [`crate::grazing`]). Indices beyond the
    /// inner events are ignored.
    pub fn with_mask(mut self, masked: &[usize]) -> Self {
        self.masked = masked.iter().copied().filter(|&i| i < self.m).collect();
        self
    }

    /// The inner system.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// Crossings so far.
    pub fn crossed(&self) -> usize {
        self.crossed
    }

    /// Value of the section function at `x`.
    pub fn section_value(&self, x: &[f64]) -> f64 {
        self.section.value(x, self.target)
    }

    fn section_rate(&self, dx: &[f64]) -> f64 {
        self.section.rate(dx)
    }

    /// Which way the section's event function crosses zero at the crossings that count.
    fn way(&self) -> Direction {
        match &self.section {
            Section::Hyperplane { direction, .. } => *direction,
            Section::Angle {
                direction: Direction::Falling,
                ..
            } => Direction::Falling,
            Section::Angle { .. } => Direction::Rising,
        }
    }
}

impl<S: HybridSystem> HybridSystem for Shot<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn n_events(&self) -> usize {
        self.m + 1
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx)
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.inner.events(t, x, &mut g[..self.m]);
        for &i in &self.masked {
            g[i] = 1.0;
        }
        g[self.m] = self.section_value(x);
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        self.inner.event_rates(t, x, dx, &mut dg[..self.m]);
        for &i in &self.masked {
            dg[i] = 0.0;
        }
        dg[self.m] = self.section_rate(dx);
    }
    fn events_and_rates(&self, t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        self.inner
            .events_and_rates(t, x, dx, &mut g[..self.m], &mut dg[..self.m]);
        for &i in &self.masked {
            g[i] = 1.0;
            dg[i] = 0.0;
        }
        g[self.m] = self.section_value(x);
        dg[self.m] = self.section_rate(dx);
    }
    fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
        if i == self.m {
            self.section_value(x)
        } else if self.masked.contains(&i) {
            1.0
        } else {
            self.inner.event(i, t, x, &mut scratch[..self.m])
        }
    }
    fn event_rate(&self, i: usize, t: f64, x: &[f64], dx: &[f64], scratch: &mut [f64]) -> f64 {
        if i == self.m {
            self.section_rate(dx)
        } else if self.masked.contains(&i) {
            0.0
        } else {
            self.inner.event_rate(i, t, x, dx, &mut scratch[..self.m])
        }
    }
    fn direction(&self, i: usize) -> Direction {
        if i < self.m {
            self.inner.direction(i)
        } else {
            self.way()
        }
    }
    fn switches(&self, i: usize) -> bool {
        i >= self.m || self.inner.switches(i)
    }
    fn mode_key(&self) -> u64 {
        self.inner.mode_key()
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        let p = fired.iter().take_while(|&&i| i < self.m).count();
        let mut action = EventAction::Continue;
        if p > 0 {
            self.inner.rhs(t, x, &mut self.dx);
            self.inner.event_rates(t, x, &self.dx, &mut self.rates);
            for &i in &fired[..p] {
                if self.inner.switches(i) {
                    self.count[i] += 1;
                    self.min_rate[i] = self.min_rate[i].min(self.rates[i].abs());
                }
            }
            action = self.inner.on_events(t, x, &fired[..p]);
        }
        if p < fired.len() {
            self.crossed += 1;
            if self.record {
                self.points.push(x.to_vec());
            }
            if let Section::Angle { .. } = self.section {
                if self.way() == Direction::Falling {
                    self.target -= 2.0 * PI;
                } else {
                    self.target += 2.0 * PI;
                }
            }
            if self.crossed >= self.returns {
                action = EventAction::Stop;
            }
        }
        action
    }
}

impl<S: TangentSystem> TangentSystem for Shot<S> {
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        self.inner.jvp(t, x, v, out)
    }
    fn jvp_columns(&self, t: f64, x: &[f64], vs: &[f64], out: &mut [f64]) {
        self.inner.jvp_columns(t, x, vs, out)
    }
    fn event_gradient(&self, i: usize, t: f64, x: &[f64], grad: &mut [f64]) {
        if i < self.m {
            self.inner.event_gradient(i, t, x, grad)
        } else {
            self.section.gradient_into(grad);
        }
    }
    fn reset_jacobian(&self, t: f64, x_minus: &[f64], fired: &[usize], jac: &mut [f64]) -> bool {
        let p = fired.iter().take_while(|&&i| i < self.m).count();
        if p == 0 {
            return false;
        }
        self.inner.reset_jacobian(t, x_minus, &fired[..p], jac)
    }
}
