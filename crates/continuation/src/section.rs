//! Sections for shooting, and a wrapper that stops the flow at the `k`-th return.
//!
//! ```text
//!     hyperplane:  g(x) = <n, x> - c,              grad g = n,
//!     angle:       g(x) = x_i - (phi0 + 2 pi j),   grad g = e_i,   j = next branch,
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

/// A section: a hyperplane or an angle (phase) surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Section {
    /// `<normal, x> = offset`, crossings in `direction`.
    Hyperplane {
        /// The normal (same length as the state).
        normal: Vec<f64>,
        /// The offset.
        offset: f64,
        /// Which crossings count.
        direction: Direction,
    },
    /// `x[index] = phase mod 2 pi`, crossed with `x[index]` increasing.
    Angle {
        /// Index of the angle in the state.
        index: usize,
        /// The phase.
        phase: f64,
    },
}

impl Section {
    /// The gradient of the section function (length `n`).
    pub fn gradient(&self, n: usize) -> Vec<f64> {
        let mut g = vec![0.0; n];
        match self {
            Section::Hyperplane { normal, .. } => g[..normal.len()].copy_from_slice(normal),
            Section::Angle { index, .. } => g[*index] = 1.0,
        }
        g
    }

    /// Checks the section against a state dimension.
    pub fn check(&self, n: usize) -> Result<(), Error> {
        match self {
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
            Section::Angle { index, phase } => {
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
            }
        }
        Ok(())
    }

    /// Moves `x` onto the section (orthogonal projection; for an angle, onto the nearest
    /// branch).
    pub fn project(&self, x: &mut [f64]) {
        match self {
            Section::Hyperplane { normal, offset, .. } => {
                let nn: f64 = normal.iter().map(|v| v * v).sum();
                let g: f64 = normal.iter().zip(x.iter()).map(|(a, b)| a * b).sum::<f64>() - offset;
                for (v, a) in x.iter_mut().zip(normal) {
                    *v -= a * g / nn;
                }
            }
            Section::Angle { index, phase } => {
                let j = ((x[*index] - phase) / (2.0 * PI)).round();
                x[*index] = phase + 2.0 * PI * j;
            }
        }
    }

    /// The shift of `P^k(x)` against `x` at a fixed point: `2 pi k` in an angle's
    /// component, zero elsewhere.
    pub fn shift(&self, n: usize, k: usize) -> Vec<f64> {
        let mut s = vec![0.0; n];
        if let Section::Angle { index, .. } = self {
            s[*index] = 2.0 * PI * k as f64;
        }
        s
    }

    /// An orthonormal basis of the section's tangent space, row-major `n x (n-1)`
    /// (column `j` is basis vector `j`).
    pub fn tangent_basis(&self, n: usize) -> Vec<f64> {
        let g = self.gradient(n);
        let gn = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut basis: Vec<Vec<f64>> = vec![g.iter().map(|v| v / gn).collect()];
        for j in 0..n {
            let mut v = vec![0.0; n];
            v[j] = 1.0;
            for b in &basis {
                let d: f64 = b.iter().zip(&v).map(|(a, c)| a * c).sum();
                for (vi, bi) in v.iter_mut().zip(b) {
                    *vi -= d * bi;
                }
            }
            let nv = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            if nv > 0.5 && basis.len() < n {
                basis.push(v.iter().map(|a| a / nv).collect());
            }
        }
        let m = n - 1;
        let mut q = vec![0.0; n * m];
        for (j, b) in basis.iter().skip(1).enumerate() {
            for i in 0..n {
                q[i * m + j] = b[i];
            }
        }
        q
    }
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
    /// angle section's first target is the first branch strictly ahead of `x0`).
    pub fn new(inner: S, section: Section, x0: &[f64], returns: usize) -> Self {
        let m = inner.n_events();
        let n = inner.dim();
        let target = match &section {
            Section::Angle { index, phase } => {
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
        match &self.section {
            Section::Hyperplane { normal, offset, .. } => {
                normal.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() - offset
            }
            Section::Angle { index, .. } => x[*index] - self.target,
        }
    }

    fn section_rate(&self, dx: &[f64]) -> f64 {
        match &self.section {
            Section::Hyperplane { normal, .. } => normal.iter().zip(dx).map(|(a, b)| a * b).sum(),
            Section::Angle { index, .. } => dx[*index],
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
            match &self.section {
                Section::Hyperplane { direction, .. } => *direction,
                Section::Angle { .. } => Direction::Rising,
            }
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
                self.target += 2.0 * PI;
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
    fn event_gradient(&self, i: usize, t: f64, x: &[f64], grad: &mut [f64]) {
        if i < self.m {
            self.inner.event_gradient(i, t, x, grad)
        } else {
            grad.copy_from_slice(&self.section.gradient(x.len()));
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
