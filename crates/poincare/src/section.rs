//! Poincare sections, return maps and impact maps.
//!
//! A section is the zero set of a function crossed in a chosen direction, and the return
//! map is `P: x_k -> x_{k+1}`, the successive crossings of the section:
//!
//! ```text
//!     hyperplane:  g(x) = <n, x> - c,                          grad g = n,
//!     angle:       x_i = phi0 + 2 pi k,  located with the pair
//!                  g_up(x) = x_i - (phi0 + 2 pi (k + 1))  (rising),
//!                  g_down(x) = x_i - (phi0 + 2 pi k)      (falling),
//! ```
//!
//! where the branch `k = floor((x_i - phi0) / 2 pi)` is held by the wrapper and moved by
//! one at each crossing. The angle's event functions are therefore linear in the state:
//! a periodic event function such as `sin(x_i - phi0)` has many zeros inside one long
//! step when the dynamics do not limit the step size (free flight of an impact
//! oscillator is a polynomial, integrated exactly in huge steps), and a sign test then
//! misses crossings; a linear function has exactly one root per branch boundary.
//!
//! **Design: a wrapper system, not an observer.** [`Sectioned`] is a [`HybridSystem`]
//! whose events are the inner system's events (indices `0..m`, unchanged) followed by
//! the sections' event functions (one per hyperplane, two per angle section). The
//! section crossings are therefore
//! located by the integrator's own event machinery, the one that is tested against
//! analytic crossings, double roots inside a step and tangencies (hidden crossings),
//! to `Settings::event_time_tol`; an impact and a section crossing at the same instant
//! are ordered and handled in one place; and [`Variational`](integrator::Variational)
//! wrapping a `Sectioned` system sees the section events with the identity saltation
//! (no reset, same field on both sides), so the state-transition matrix is untouched.
//! The price is one step cut and restart per crossing, small against the tens of steps
//! between returns. A dense-output observer with its own root finder would save the
//! restarts but duplicate (and risk diverging from) the integrator's event location.
//!
//! **Polishing.** The integrator returns the state on the far side of the crossing, at
//! most `event_time_tol * max(1, |t|)` past it. Each recorded crossing is moved onto the
//! section by one Newton step along the flow,
//!
//! ```text
//!     t_c = t - g(x) / g'(x),      x_c = x - f(x) g(x) / g'(x),      g' = grad g . f,
//! ```
//!
//! which leaves an error of order `(g / g')^2 |f'|`, far below the integration error.

use std::collections::VecDeque;
use std::f64::consts::PI;

use integrator::{
    Direction, EventAction, HybridSystem, Integrator, Method, Settings, StepOutcome, TangentSystem,
};

use crate::error::Error;

/// A Poincare section: a hyperplane or an angle, with the direction of the crossings
/// that count.
#[derive(Clone, Debug, PartialEq)]
pub enum Section {
    /// `<normal, x> = offset`; `normal` may be shorter than the state (missing components
    /// are zero), so a section on `x` also works on the augmented state `[x; Phi]`.
    /// [`Direction::Rising`] means `<normal, x>` increasing through `offset`.
    Hyperplane {
        /// The normal `n`.
        normal: Vec<f64>,
        /// The offset `c`.
        offset: f64,
        /// Which crossings count.
        direction: Direction,
    },
    /// `x[index] mod 2 pi = phase`. [`Direction::Rising`] means the angle increasing
    /// through `phase` (the usual choice for a spinning rotor, whose angle is state 4).
    Angle {
        /// Index of the angle in the state.
        index: usize,
        /// The phase `phi0`.
        phase: f64,
        /// Which crossings count.
        direction: Direction,
    },
}

impl Section {
    /// The hyperplane `<normal, x> = offset`.
    pub fn hyperplane(normal: Vec<f64>, offset: f64, direction: Direction) -> Result<Self, Error> {
        if let Some(&value) = normal.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                name: "section normal component",
                value,
            });
        }
        if !offset.is_finite() {
            return Err(Error::NonFinite {
                name: "section offset",
                value: offset,
            });
        }
        let norm = normal.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 {
            return Err(Error::ZeroNormal { norm });
        }
        Ok(Section::Hyperplane {
            normal,
            offset,
            direction,
        })
    }

    /// The coordinate section `x[index] = value`.
    pub fn coordinate(
        index: usize,
        value: f64,
        dim: usize,
        direction: Direction,
    ) -> Result<Self, Error> {
        if index >= dim {
            return Err(Error::IndexOutOfRange {
                name: "section coordinate",
                index,
                dim,
            });
        }
        let mut normal = vec![0.0; index + 1];
        normal[index] = 1.0;
        Self::hyperplane(normal, value, direction)
    }

    /// The angle section `x[index] mod 2 pi = phase`.
    pub fn angle(index: usize, phase: f64, direction: Direction) -> Result<Self, Error> {
        if !phase.is_finite() {
            return Err(Error::NonFinite {
                name: "angle section phase",
                value: phase,
            });
        }
        Ok(Section::Angle {
            index,
            phase,
            direction,
        })
    }

    /// Checks the section against a state dimension.
    pub fn check(&self, dim: usize) -> Result<(), Error> {
        match self {
            Section::Hyperplane { normal, .. } if normal.len() > dim => Err(Error::NormalLength {
                dim,
                got: normal.len(),
            }),
            Section::Angle { index, .. } if *index >= dim => Err(Error::IndexOutOfRange {
                name: "angle section",
                index: *index,
                dim,
            }),
            _ => Ok(()),
        }
    }

    /// Whether crossings in the direction `d` (of the section function, or of the angle)
    /// count.
    fn accepts(&self, d: Direction) -> bool {
        let own = self.direction();
        own == Direction::Either || own == d
    }

    /// Number of event functions this section needs (1 for a hyperplane, 2 for an angle).
    fn n_slots(&self) -> usize {
        match self {
            Section::Hyperplane { .. } => 1,
            Section::Angle { .. } => 2,
        }
    }

    /// The branch `k = floor((x_i - phi0) / 2 pi)` of an angle section at `x` (0 for a
    /// hyperplane).
    fn branch(&self, x: &[f64]) -> f64 {
        match self {
            Section::Hyperplane { .. } => 0.0,
            Section::Angle { index, phase, .. } => ((x[*index] - phase) / (2.0 * PI)).floor(),
        }
    }

    /// The direction of the crossings that count.
    pub fn direction(&self) -> Direction {
        match self {
            Section::Hyperplane { direction, .. } | Section::Angle { direction, .. } => *direction,
        }
    }

    /// The section's event function at `x`: `<n, x> - c` for a hyperplane, and
    /// `x_i - level` for an angle, `level = phi0 + 2 pi j` the branch boundary watched
    /// (ignored by a hyperplane).
    pub fn value(&self, x: &[f64], level: f64) -> f64 {
        match self {
            Section::Hyperplane { normal, offset, .. } => {
                normal.iter().zip(x).map(|(n, v)| n * v).sum::<f64>() - offset
            }
            Section::Angle { index, .. } => x[*index] - level,
        }
    }

    /// The rate of the event function along the field value `dx`, `grad g . dx`.
    pub fn rate(&self, dx: &[f64]) -> f64 {
        match self {
            Section::Hyperplane { normal, .. } => normal.iter().zip(dx).map(|(n, v)| n * v).sum(),
            Section::Angle { index, .. } => dx[*index],
        }
    }

    /// Writes the gradient of the event function, `n` or `e_i`, into `grad` (the
    /// components a short normal does not reach are zero).
    pub fn gradient_into(&self, grad: &mut [f64]) {
        grad.fill(0.0);
        match self {
            Section::Hyperplane { normal, .. } => grad[..normal.len()].copy_from_slice(normal),
            Section::Angle { index, .. } => grad[*index] = 1.0,
        }
    }

    /// The gradient of the event function, of length `n`.
    pub fn gradient(&self, n: usize) -> Vec<f64> {
        let mut g = vec![0.0; n];
        self.gradient_into(&mut g);
        g
    }

    /// Moves `x` onto the section: the orthogonal projection on a hyperplane; for an
    /// angle, the angle set to the nearest branch `phi0 + 2 pi j`.
    pub fn project(&self, x: &mut [f64]) {
        match self {
            Section::Hyperplane { normal, offset, .. } => {
                let nn: f64 = normal.iter().map(|v| v * v).sum();
                let g: f64 = normal.iter().zip(x.iter()).map(|(a, b)| a * b).sum::<f64>() - offset;
                for (v, a) in x.iter_mut().zip(normal) {
                    *v -= a * g / nn;
                }
            }
            Section::Angle { index, phase, .. } => {
                let j = ((x[*index] - phase) / (2.0 * PI)).round();
                x[*index] = phase + 2.0 * PI * j;
            }
        }
    }

    /// The shift of the `k`-th return against its start on a periodic orbit: `2 pi k`
    /// in an angle's component (`-2 pi k` for an angle crossed falling), zero elsewhere.
    pub fn shift(&self, n: usize, k: usize) -> Vec<f64> {
        let mut s = vec![0.0; n];
        if let Section::Angle {
            index, direction, ..
        } = self
        {
            let turn = 2.0 * PI * k as f64;
            s[*index] = if *direction == Direction::Falling {
                -turn
            } else {
                turn
            };
        }
        s
    }

    /// An orthonormal basis of the section's tangent space (the gradient's orthogonal
    /// complement), row-major `n x (n-1)`, column `j` basis vector `j`: the unit vectors
    /// `e_0, e_1, ..` orthogonalised in turn against the unit gradient and the vectors
    /// already taken (modified Gram-Schmidt, one pass), those left shorter than `1/2`
    /// skipped.
    pub fn tangent_basis(&self, n: usize) -> Vec<f64> {
        let g = self.gradient(n);
        let gn = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut basis = faer::Mat::<f64>::zeros(n, n);
        for (b, v) in basis.col_mut(0).iter_mut().zip(&g) {
            *b = v / gn;
        }
        let mut taken = 1;
        let mut v = faer::Col::<f64>::zeros(n);
        for j in 0..n {
            v.fill(0.0);
            v[j] = 1.0;
            let nv = crate::gram_schmidt::orthogonalise(basis.get(.., ..taken), v.as_mut(), 1);
            if nv > 0.5 && taken < n {
                for (b, a) in basis.col_mut(taken).iter_mut().zip(v.iter()) {
                    *b = a / nv;
                }
                taken += 1;
            }
        }
        let m = n - 1;
        let mut q = vec![0.0; n * m];
        for j in 0..taken - 1 {
            for i in 0..n {
                q[i * m + j] = basis[(i, j + 1)];
            }
        }
        q
    }
}

/// Which event function of a section an event index stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SlotKind {
    Plane,
    Up,
    Down,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Slot {
    section: usize,
    kind: SlotKind,
}

/// One crossing of a section: the time and the state on the section.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionPoint {
    /// Which section (index into the sections of [`Sectioned`]).
    pub section: usize,
    /// Crossing time (polished by one Newton step, see the module docs).
    pub t: f64,
    /// State at the crossing (polished).
    pub x: Vec<f64>,
}

/// One recorded event of the inner system (a point of the impact map).
#[derive(Clone, Debug, PartialEq)]
pub struct EventPoint {
    /// The inner event index.
    pub event: usize,
    /// Event time, as located by the integrator (far side of the crossing).
    pub t: f64,
    /// The located state before the reset.
    pub x_before: Vec<f64>,
    /// The state after the inner system handled every event of this switching time.
    pub x_after: Vec<f64>,
}

/// A [`HybridSystem`] with Poincare sections added to its events, recording crossings
/// and (optionally) the inner system's events of chosen indices.
///
/// Event indices `0..m` are the inner system's (unchanged); the sections' event
/// functions follow (one per hyperplane, two per angle section). Forwards
/// [`TangentSystem`] with the identity saltation for section events (no reset, the same
/// field on both sides), so `Variational<Sectioned<S>>` integrates the tangent flow
/// across sections exactly, and `Sectioned<Variational<S>>` records `[x; Phi]` at the
/// crossings.
///
/// The angle sections' branches are set from the state given to [`Sectioned::new`];
/// after restarting an integrator from an unrelated state, call [`Sectioned::sync`].
#[derive(Clone, Debug)]
pub struct Sectioned<S> {
    inner: S,
    m: usize,
    sections: Vec<Section>,
    slots: Vec<Slot>,
    branches: Vec<f64>,
    record: Vec<bool>,
    crossings: Vec<SectionPoint>,
    events: Vec<EventPoint>,
    dx: Vec<f64>,
    x_before: Vec<f64>,
}

impl<S: HybridSystem> Sectioned<S> {
    /// Wraps `inner` with `sections` (checked against `inner.dim()`), the angle
    /// sections' branches set from the initial state `x0`.
    pub fn new(inner: S, sections: Vec<Section>, x0: &[f64]) -> Result<Self, Error> {
        let n = inner.dim();
        if x0.len() != n {
            return Err(Error::StateLength {
                expected: n,
                got: x0.len(),
            });
        }
        for s in &sections {
            s.check(n)?;
        }
        let m = inner.n_events();
        let slots = sections
            .iter()
            .enumerate()
            .flat_map(|(k, s)| {
                let kinds: &[SlotKind] = match s.n_slots() {
                    1 => &[SlotKind::Plane],
                    _ => &[SlotKind::Up, SlotKind::Down],
                };
                kinds.iter().map(move |&kind| Slot { section: k, kind })
            })
            .collect();
        let mut w = Sectioned {
            inner,
            m,
            branches: vec![0.0; sections.len()],
            sections,
            slots,
            record: vec![false; m],
            crossings: Vec::new(),
            events: Vec::new(),
            dx: vec![0.0; n],
            x_before: vec![0.0; n],
        };
        w.sync(x0);
        Ok(w)
    }

    /// Resets the angle sections' branches to those of the state `x` (after restarting
    /// an integrator of this system from a state not reached by integration).
    pub fn sync(&mut self, x: &[f64]) {
        for (b, s) in self.branches.iter_mut().zip(&self.sections) {
            *b = s.branch(x);
        }
    }

    /// Also records the inner events of the given indices (the impact map).
    pub fn with_recorded_events(mut self, events: &[usize]) -> Result<Self, Error> {
        for &i in events {
            if i >= self.m {
                return Err(Error::EventIndex {
                    index: i,
                    n_events: self.m,
                });
            }
            self.record[i] = true;
        }
        Ok(self)
    }

    /// The sections.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// The crossings recorded so far, in time order.
    pub fn crossings(&self) -> &[SectionPoint] {
        &self.crossings
    }

    /// The inner events recorded so far, in time order.
    pub fn recorded_events(&self) -> &[EventPoint] {
        &self.events
    }

    /// Takes the recorded crossings out, leaving the record empty.
    pub fn take_crossings(&mut self) -> Vec<SectionPoint> {
        std::mem::take(&mut self.crossings)
    }

    /// Takes the recorded inner events out, leaving the record empty.
    pub fn take_recorded_events(&mut self) -> Vec<EventPoint> {
        std::mem::take(&mut self.events)
    }

    /// The inner system.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// Number of leading entries of the increasing list `fired` that are inner events.
    fn inner_prefix(&self, fired: &[usize]) -> usize {
        fired.iter().take_while(|&&i| i < self.m).count()
    }

    /// Value of the event function of `slot` at `x`.
    fn slot_value(&self, slot: Slot, x: &[f64]) -> f64 {
        let section = &self.sections[slot.section];
        let level = match section {
            Section::Hyperplane { .. } => 0.0,
            Section::Angle { phase, .. } => {
                let k =
                    self.branches[slot.section] + if slot.kind == SlotKind::Up { 1.0 } else { 0.0 };
                phase + 2.0 * PI * k
            }
        };
        section.value(x, level)
    }

    /// Rate of the event function of `slot` along the field value `dx`.
    fn slot_rate(&self, slot: Slot, dx: &[f64]) -> f64 {
        self.sections[slot.section].rate(dx)
    }
}

impl<S: HybridSystem> HybridSystem for Sectioned<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    fn n_events(&self) -> usize {
        self.m + self.slots.len()
    }

    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx);
    }

    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let (gi, gs) = g.split_at_mut(self.m);
        self.inner.events(t, x, gi);
        for (&slot, g) in self.slots.iter().zip(gs) {
            *g = self.slot_value(slot, x);
        }
    }

    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        let (gi, gs) = dg.split_at_mut(self.m);
        self.inner.event_rates(t, x, dx, gi);
        for (&slot, g) in self.slots.iter().zip(gs) {
            *g = self.slot_rate(slot, dx);
        }
    }

    fn events_and_rates(&self, t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        let (gi, gs) = g.split_at_mut(self.m);
        let (ri, rs) = dg.split_at_mut(self.m);
        self.inner.events_and_rates(t, x, dx, gi, ri);
        for ((&slot, g), r) in self.slots.iter().zip(gs).zip(rs) {
            *g = self.slot_value(slot, x);
            *r = self.slot_rate(slot, dx);
        }
    }

    fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
        match i.checked_sub(self.m) {
            Some(k) => self.slot_value(self.slots[k], x),
            None => self.inner.event(i, t, x, &mut scratch[..self.m]),
        }
    }

    fn event_rate(&self, i: usize, t: f64, x: &[f64], dx: &[f64], scratch: &mut [f64]) -> f64 {
        match i.checked_sub(self.m) {
            Some(k) => self.slot_rate(self.slots[k], dx),
            None => self.inner.event_rate(i, t, x, dx, &mut scratch[..self.m]),
        }
    }

    fn mode_key(&self) -> u64 {
        self.inner.mode_key()
    }

    fn switches(&self, i: usize) -> bool {
        // Section events switch (they may nudge the state onto the section).
        i >= self.m || self.inner.switches(i)
    }

    fn direction(&self, i: usize) -> Direction {
        if i < self.m {
            return self.inner.direction(i);
        }
        let slot = self.slots[i - self.m];
        match (&self.sections[slot.section], slot.kind) {
            (Section::Hyperplane { direction, .. }, _) => *direction,
            (_, SlotKind::Up) => Direction::Rising,
            (_, _) => Direction::Falling,
        }
    }

    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        let p = self.inner_prefix(fired);
        // Section crossings first, on the located state (before any reset).
        if p < fired.len() {
            self.inner.rhs(t, x, &mut self.dx);
            for &i in &fired[p..] {
                let slot = self.slots[i - self.m];
                let g = self.slot_value(slot, x);
                let rate = self.slot_rate(slot, &self.dx);
                let way = match slot.kind {
                    SlotKind::Up => Direction::Rising,
                    SlotKind::Down => Direction::Falling,
                    SlotKind::Plane if rate >= 0.0 => Direction::Rising,
                    SlotKind::Plane => Direction::Falling,
                };
                match slot.kind {
                    SlotKind::Up => self.branches[slot.section] += 1.0,
                    SlotKind::Down => self.branches[slot.section] -= 1.0,
                    SlotKind::Plane => {}
                }
                if !self.sections[slot.section].accepts(way) {
                    continue;
                }
                let shift = if rate != 0.0 && rate.is_finite() {
                    g / rate
                } else {
                    0.0
                };
                let xc = x.iter().zip(&self.dx).map(|(v, f)| v - f * shift).collect();
                self.crossings.push(SectionPoint {
                    section: slot.section,
                    t: t - shift,
                    x: xc,
                });
            }
        }
        if p == 0 {
            return EventAction::Continue;
        }
        let inner_fired = &fired[..p];
        let record = inner_fired.iter().any(|&i| self.record[i]);
        if record {
            self.x_before.copy_from_slice(x);
        }
        let action = self.inner.on_events(t, x, inner_fired);
        if record {
            for &i in inner_fired.iter().filter(|&&i| self.record[i]) {
                self.events.push(EventPoint {
                    event: i,
                    t,
                    x_before: self.x_before.clone(),
                    x_after: x.to_vec(),
                });
            }
        }
        action
    }
}

impl<S: TangentSystem> TangentSystem for Sectioned<S> {
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        self.inner.jvp(t, x, v, out);
    }

    fn jvp_columns(&self, t: f64, x: &[f64], vs: &[f64], out: &mut [f64]) {
        self.inner.jvp_columns(t, x, vs, out);
    }

    fn event_gradient(&self, i: usize, t: f64, x: &[f64], grad: &mut [f64]) {
        if i < self.m {
            return self.inner.event_gradient(i, t, x, grad);
        }
        self.sections[self.slots[i - self.m].section].gradient_into(grad);
    }

    fn reset_jacobian(&self, t: f64, x_minus: &[f64], fired: &[usize], jac: &mut [f64]) -> bool {
        let p = self.inner_prefix(fired);
        if p == 0 {
            return false;
        }
        self.inner.reset_jacobian(t, x_minus, &fired[..p], jac)
    }
}

/// Takes one step of `it` towards `t_end`; `Ok(false)` once the integration is over.
fn advance<S: HybridSystem>(it: &mut Integrator<Sectioned<S>>, t_end: f64) -> Result<bool, Error> {
    if it.t() >= t_end {
        return Ok(false);
    }
    match it.step(t_end)? {
        StepOutcome::Step { .. } | StepOutcome::Events { .. } => Ok(true),
        StepOutcome::ReachedStop { .. } | StepOutcome::Terminated { .. } => Ok(false),
    }
}

/// The integrator behind a map iterator, with the items recorded but not yet yielded.
#[derive(Debug)]
struct Driver<S: HybridSystem, T> {
    it: Integrator<Sectioned<S>>,
    t_end: f64,
    queue: VecDeque<T>,
    running: bool,
}

impl<S: HybridSystem, T> Driver<S, T> {
    fn new(it: Integrator<Sectioned<S>>, t_end: f64) -> Self {
        Driver {
            it,
            t_end,
            queue: VecDeque::new(),
            running: true,
        }
    }

    /// The next item: `pull` moves what the system has recorded into the queue; the
    /// integrator is stepped until an item is queued or the integration is over (after
    /// yielding an error once if it failed).
    fn next(
        &mut self,
        mut pull: impl FnMut(&mut Integrator<Sectioned<S>>, &mut VecDeque<T>),
    ) -> Option<Result<T, Error>> {
        loop {
            pull(&mut self.it, &mut self.queue);
            if let Some(p) = self.queue.pop_front() {
                return Some(Ok(p));
            }
            if !self.running {
                return None;
            }
            match advance(&mut self.it, self.t_end) {
                Ok(r) => self.running = r,
                Err(e) => {
                    self.running = false;
                    return Some(Err(e));
                }
            }
        }
    }
}

/// The accessors of the integrator behind each listed map iterator (a type with a
/// [`Driver`] in its field `driver`).
macro_rules! integrator_accessors {
    ($($map:ident),+) => {$(
        impl<S: HybridSystem> $map<S> {
            /// The integrator (its time, state, statistics, system).
            pub fn integrator(&self) -> &Integrator<Sectioned<S>> {
                &self.driver.it
            }

            /// Gives the integrator back.
            pub fn into_integrator(self) -> Integrator<Sectioned<S>> {
                self.driver.it
            }
        }
    )+};
}

integrator_accessors!(ReturnMap, ImpactMap);

fn check_t_end(t_end: f64) -> Result<(), Error> {
    if t_end.is_nan() {
        return Err(Error::NonFinite {
            name: "t_end",
            value: t_end,
        });
    }
    Ok(())
}

/// An iterator over the successive crossings of one section (the return map), driving
/// an [`Integrator`] of a [`Sectioned`] system until `t_end`.
///
/// Yields `Ok(SectionPoint)` in time order, `Err` once if the integration fails, then
/// `None`. Crossings of the other sections are discarded.
#[derive(Debug)]
pub struct ReturnMap<S: HybridSystem> {
    driver: Driver<S, SectionPoint>,
    section: usize,
}

impl<S: HybridSystem> ReturnMap<S> {
    /// The return map of `section` for `system` from `(t0, x0)`, integrated up to `t_end`.
    pub fn new(
        system: S,
        section: Section,
        method: Method,
        settings: Settings,
        t0: f64,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Self, Error> {
        let sys = Sectioned::new(system, vec![section], x0)?;
        let it = Integrator::new(sys, method, settings, t0, x0)?;
        Self::from_integrator(it, 0, t_end)
    }

    /// The return map of section `section` of an existing integrator of a [`Sectioned`]
    /// system (crossings already recorded are yielded first).
    pub fn from_integrator(
        it: Integrator<Sectioned<S>>,
        section: usize,
        t_end: f64,
    ) -> Result<Self, Error> {
        let count = it.system().sections.len();
        if section >= count {
            return Err(Error::SectionIndex {
                index: section,
                count,
            });
        }
        check_t_end(t_end)?;
        Ok(ReturnMap {
            driver: Driver::new(it, t_end),
            section,
        })
    }
}

impl<S: HybridSystem> Iterator for ReturnMap<S> {
    type Item = Result<SectionPoint, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        let k = self.section;
        self.driver.next(|it, queue| {
            if !it.system().crossings.is_empty() {
                let sys = it.system_mut();
                queue.extend(sys.crossings.drain(..).filter(|p| p.section == k));
            }
        })
    }
}

/// An iterator over the recorded inner events (the impact map): the states at every
/// event of the chosen indices, until `t_end`.
#[derive(Debug)]
pub struct ImpactMap<S: HybridSystem> {
    driver: Driver<S, EventPoint>,
}

impl<S: HybridSystem> ImpactMap<S> {
    /// The impact map of the inner events `events` of `system` from `(t0, x0)` to `t_end`.
    pub fn new(
        system: S,
        events: &[usize],
        method: Method,
        settings: Settings,
        t0: f64,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Self, Error> {
        check_t_end(t_end)?;
        let sys = Sectioned::new(system, Vec::new(), x0)?.with_recorded_events(events)?;
        let it = Integrator::new(sys, method, settings, t0, x0)?;
        Ok(ImpactMap {
            driver: Driver::new(it, t_end),
        })
    }
}

impl<S: HybridSystem> Iterator for ImpactMap<S> {
    type Item = Result<EventPoint, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        self.driver.next(|it, queue| {
            if !it.system().events.is_empty() {
                let sys = it.system_mut();
                queue.extend(sys.events.drain(..));
            }
        })
    }
}

/// Wraps an angle into `[0, 2 pi)`.
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w >= 2.0 * PI { 0.0 } else { w }
}

/// Wraps an angle difference into `(-pi, pi]`.
pub fn wrap_difference(d: f64) -> f64 {
    let w = wrap_angle(d + PI) - PI;
    if w <= -PI { w + 2.0 * PI } else { w }
}
