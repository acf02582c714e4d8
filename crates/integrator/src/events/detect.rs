//! Detection of the crossings inside one accepted step, hidden ones included.
//!
//! The step `[t_0, t_N]` is cut into `N` sub-intervals. At every node `t_k` the event
//! functions and their rates along the flow are sampled on the dense output,
//!
//! ```text
//!     g_k = g(t_k, x(t_k)),     r_k = dg/dt = grad g . x'(t_k) + dg/dt|_x   (event_rates),
//! ```
//!
//! and on each sub-interval `[a, b]`:
//!
//! * if `r_a r_b < 0`, `g` has an extremum `m` inside: it is located by bracketing on `r`,
//!   and the two halves `[a, m]`, `[m, b]` are tested in turn with
//!   `Direction::accepts(g_a, g_m)`, `Direction::accepts(g_m, g_b)`. Two crossings or a
//!   tangency whose excursion beyond zero exceeds the interpolation error are so found
//!   even when `g_a` and `g_b` have the same sign;
//! * otherwise `[a, b]` itself is tested with `Direction::accepts(g_a, g_b)`.
//!
//! The first bracket found for each event is shrunk by [`locate`](super::locate) and the
//! earliest root wins; every event whose root lies within the event tolerance of it fires
//! with it. One extremum per sub-interval is resolved: more sub-intervals resolve more.
//!
//! Before any of this, the step is screened from the end values and end rates alone
//! (the rates come from the FSAL stages): the cubic Hermite interpolant `p` of
//! `(g_0, r_0, g_N, r_N)` clears event `i` when it keeps the sign of its ends with the
//! margin `min(|g_0|, |g_N|)/2` ([`CubicHermite::keeps_sign`]). A step whose events are
//! all cleared needs no dense output and no scan; in a scanned step, the cleared events
//! are not searched.

use super::locate::{Bracket, locate};
use crate::hermite::CubicHermite;
use crate::system::{Direction, HybridSystem};
use crate::tableau::DenseOutput;

/// Buffers of the event scan, allocated once for `n_events` functions.
#[derive(Clone, Debug)]
pub(crate) struct EventScanner {
    n_ev: usize,
    n_sub: usize,
    t_nodes: Vec<f64>,
    g_nodes: Vec<f64>,
    r_nodes: Vec<f64>,
    probe: Probe,
    root_t: Vec<f64>,
    /// Rates at the start of the screened step.
    r_start: Vec<f64>,
    /// Rates at the end of the last screened step, valid as the next step's start rates
    /// while `rates_valid` (no event, restart or mode change in between).
    r_end: Vec<f64>,
    rates_valid: bool,
    /// The step being scanned.
    t0: f64,
    t1: f64,
    /// Events fired by the last successful scan, in increasing order.
    pub(crate) fired: Vec<usize>,
    /// Observed (non-switching) events of the last scan before its switching time (or in
    /// the whole step), `(time, index)` in time order.
    pub(crate) observed: Vec<(f64, usize)>,
    /// Event functions at the end of the step (valid after a screen).
    pub(crate) g_end: Vec<f64>,
}

/// Scratch space to evaluate `g` and `dg/dt` on the dense output.
#[derive(Clone, Debug)]
struct Probe {
    x: Vec<f64>,
    dx: Vec<f64>,
    g: Vec<f64>,
    r: Vec<f64>,
    /// Number of `events` / `event_rates` evaluations.
    evals: u64,
}

/// The probe on one step: the event functions or their rates at a time of the step.
struct OnStep<'a, S: ?Sized> {
    probe: &'a mut Probe,
    sys: &'a S,
    dense: &'a DenseOutput,
}

impl<S: HybridSystem + ?Sized> OnStep<'_, S> {
    /// Event function `i` at time `t`.
    fn g(&mut self, t: f64, i: usize) -> f64 {
        let p = &mut *self.probe;
        self.dense.eval_unchecked(t, &mut p.x);
        p.evals += 1;
        self.sys.event(i, t, &p.x, &mut p.g)
    }

    /// The rate of event function `i` at time `t`.
    fn rate(&mut self, t: f64, i: usize) -> f64 {
        let p = &mut *self.probe;
        self.dense.eval_unchecked(t, &mut p.x);
        self.dense.eval_derivative_unchecked(t, &mut p.dx);
        p.evals += 1;
        self.sys.event_rate(i, t, &p.x, &p.dx, &mut p.r)
    }

    /// The event functions (into `g`) and their rates (into the probe's `r`) at time `t`.
    fn values_and_rates(&mut self, t: f64, g: &mut [f64]) {
        let p = &mut *self.probe;
        self.dense.eval_unchecked(t, &mut p.x);
        self.dense.eval_derivative_unchecked(t, &mut p.dx);
        p.r.fill(0.0);
        self.sys.events_and_rates(t, &p.x, &p.dx, g, &mut p.r);
        p.evals += 1;
    }
}

impl Probe {
    /// The probe on the step of `sys` that `dense` covers.
    fn on<'a, S: HybridSystem + ?Sized>(
        &'a mut self,
        sys: &'a S,
        dense: &'a DenseOutput,
    ) -> OnStep<'a, S> {
        OnStep {
            probe: self,
            sys,
            dense,
        }
    }
}

/// Screen for an extremum of `g` inside `[a, a + h]`: whether the cubic Hermite
/// interpolant of `(g_a, r_a, g_b, r_b)` stays on the side of `g_a` with a margin of half
/// the smaller end value ([`CubicHermite::keeps_sign`]). The cubic's error,
/// `O(h^4 max|g^(4)|)`, is far below that margin on any step the error control accepts,
/// so such a step holds no root; near zero (grazing) the screen fails and the extremum is
/// located.
#[inline]
fn hermite_keeps_sign(ga: f64, ra: f64, gb: f64, rb: f64, h: f64) -> bool {
    CubicHermite::new(ga, ra, gb, rb, h).keeps_sign()
}

/// The predicate "on the far side" of a crossing that starts from value `g_a`.
fn far_side(dir: Direction, g_a: f64) -> impl Fn(f64) -> bool {
    move |g: f64| match dir {
        Direction::Rising => g >= 0.0,
        Direction::Falling => g <= 0.0,
        Direction::Either => {
            if g_a < 0.0 {
                g >= 0.0
            } else {
                g <= 0.0
            }
        }
    }
}

impl EventScanner {
    pub(crate) fn new(dim: usize, n_ev: usize, n_sub: usize) -> Self {
        let nodes = n_sub + 1;
        EventScanner {
            n_ev,
            n_sub,
            t_nodes: vec![0.0; nodes],
            g_nodes: vec![0.0; nodes * n_ev],
            r_nodes: vec![0.0; nodes * n_ev],
            probe: Probe {
                x: vec![0.0; dim],
                dx: vec![0.0; dim],
                g: vec![0.0; n_ev],
                r: vec![0.0; n_ev],
                evals: 0,
            },
            root_t: vec![f64::INFINITY; n_ev],
            r_start: vec![0.0; n_ev],
            r_end: vec![0.0; n_ev],
            rates_valid: false,
            t0: 0.0,
            t1: 0.0,
            fired: Vec::with_capacity(n_ev),
            observed: Vec::with_capacity(n_ev),
            g_end: vec![0.0; n_ev],
        }
    }

    /// Forget the cached start rates (the state or the mode changed other than by a
    /// plain accepted step).
    pub(crate) fn invalidate_rates(&mut self) {
        self.rates_valid = false;
    }

    /// Number of event-function evaluations so far.
    pub(crate) fn evals(&self) -> u64 {
        self.probe.evals
    }

    /// First phase of the scan of an accepted step `[t0, t1]`, before any dense output:
    /// samples `g` at the end and, for hidden crossings, the rates at both ends (the start
    /// rates come from the previous step when nothing happened in between). Returns `true`
    /// when no event can lie in the step: every event function keeps its sign and, with
    /// hidden crossings on, its cubic Hermite interpolant stays clear of zero. Then the
    /// step needs no dense output for events and [`scan`](Self::scan) is not called.
    ///
    /// The bound of [`CubicHermite::clearly_keeps_sign`] is tried on every event first
    /// (branch-free); the extrema are solved for only when it fails.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn screen<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &S,
        t0: f64,
        x0: &[f64],
        f0: &[f64],
        g_start: &[f64],
        t1: f64,
        x_end: &[f64],
        f_end: &[f64],
        hidden: bool,
    ) -> bool {
        let n_ev = self.n_ev;
        self.t0 = t0;
        self.t1 = t1;
        // Only a scan of this step may hand over observed events: a cleared step has none.
        self.observed.clear();
        if !hidden {
            sys.events(t1, x_end, &mut self.g_end);
            self.probe.evals += 1;
            return (0..n_ev).all(|i| !sys.direction(i).accepts(g_start[i], self.g_end[i]));
        }
        if self.rates_valid {
            // The last step's end rates are this step's start rates.
            std::mem::swap(&mut self.r_start, &mut self.r_end);
        } else {
            self.r_start.fill(0.0);
            sys.event_rates(t0, x0, f0, &mut self.r_start);
            self.probe.evals += 1;
        }
        // Values and rates at the end in one call (counted as the two it stands for).
        self.r_end.fill(0.0);
        sys.events_and_rates(t1, x_end, f_end, &mut self.g_end, &mut self.r_end);
        self.probe.evals += 2;
        self.rates_valid = true;
        let h = t1 - t0;
        let (ra, gb, rb) = (&self.r_start, &self.g_end, &self.r_end);
        CubicHermite::all_clearly_keep_sign(g_start, ra, gb, rb, h)
            || (0..n_ev).all(|i| CubicHermite::new(g_start[i], ra[i], gb[i], rb[i], h).keeps_sign())
    }

    /// Second phase, for a step the [`screen`](Self::screen) did not clear: samples the
    /// interior nodes on `dense` (which covers the screened step) and locates the earliest
    /// root. Events the screen cleared on their own are not searched: the screen's
    /// argument (no root where the end values and rates keep the sign) holds for each
    /// event function separately. Returns the event time (the far end of the located
    /// bracket) and fills `fired`, or `None`.
    pub(crate) fn scan<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &S,
        dense: &DenseOutput,
        g_start: &[f64],
        hidden: bool,
        tol_rel: f64,
    ) -> Option<f64> {
        let n_ev = self.n_ev;
        let (t0, t1) = (self.t0, self.t1);
        let tol = tol_rel * t0.abs().max(t1.abs()).max(1.0);
        self.g_nodes[..n_ev].copy_from_slice(g_start);
        let n_sub = if hidden {
            let last = self.n_sub;
            self.g_nodes[last * n_ev..(last + 1) * n_ev].copy_from_slice(&self.g_end);
            self.r_nodes[..n_ev].copy_from_slice(&self.r_start);
            self.r_nodes[last * n_ev..(last + 1) * n_ev].copy_from_slice(&self.r_end);
            self.t_nodes[0] = t0;
            self.t_nodes[self.n_sub] = t1;
            let mut on = self.probe.on(sys, dense);
            for node in 1..self.n_sub {
                let range = node * n_ev..(node + 1) * n_ev;
                let t = t0 + (t1 - t0) * (node as f64 / self.n_sub as f64);
                self.t_nodes[node] = t;
                on.values_and_rates(t, &mut self.g_nodes[range.clone()]);
                self.r_nodes[range].copy_from_slice(&on.probe.r);
            }
            self.n_sub
        } else {
            // A single sub-interval.
            self.g_nodes[n_ev..2 * n_ev].copy_from_slice(&self.g_end);
            self.t_nodes[0] = t0;
            self.t_nodes[1] = t1;
            1
        };

        // The earliest root of each switching event, then the roots of the observed
        // events up to it.
        let mut t_min = f64::INFINITY;
        for i in 0..n_ev {
            self.root_t[i] = f64::INFINITY;
            if sys.switches(i)
                && !(hidden && self.cleared_alone(g_start, i))
                && let Some(t) = self.first_root(sys, dense, i, n_sub, hidden, tol, f64::INFINITY)
            {
                self.root_t[i] = t;
                t_min = t_min.min(t);
            }
        }
        let mut t_event = t_min;
        self.fired.clear();
        if t_min < f64::INFINITY {
            for i in 0..n_ev {
                if self.root_t[i] <= t_min + tol {
                    self.fired.push(i);
                    t_event = t_event.max(self.root_t[i]);
                }
            }
        }
        self.observed.clear();
        for i in 0..n_ev {
            if sys.switches(i) || (hidden && self.cleared_alone(g_start, i)) {
                continue;
            }
            if let Some(t) = self.first_root(sys, dense, i, n_sub, hidden, tol, t_event)
                && t <= t_event
            {
                self.observed.push((t, i));
            }
        }
        self.observed
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        (t_min < f64::INFINITY).then_some(t_event)
    }

    /// Whether the screen's test clears event `i` over the whole step on its own.
    fn cleared_alone(&self, g_start: &[f64], i: usize) -> bool {
        let h = self.t1 - self.t0;
        hermite_keeps_sign(g_start[i], self.r_start[i], self.g_end[i], self.r_end[i], h)
    }

    /// The first root of event `i` in the scanned step, looking only at sub-intervals
    /// that start before `t_limit`.
    #[allow(clippy::too_many_arguments)]
    fn first_root<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &S,
        dense: &DenseOutput,
        i: usize,
        n_sub: usize,
        hidden: bool,
        tol: f64,
        t_limit: f64,
    ) -> Option<f64> {
        let n_ev = self.n_ev;
        let dir = sys.direction(i);
        for seg in 0..n_sub {
            let (a, b) = (self.t_nodes[seg], self.t_nodes[seg + 1]);
            if a > t_limit {
                return None;
            }
            let (ga, gb) = (
                self.g_nodes[seg * n_ev + i],
                self.g_nodes[(seg + 1) * n_ev + i],
            );
            let (ra, rb) = (
                self.r_nodes[seg * n_ev + i],
                self.r_nodes[(seg + 1) * n_ev + i],
            );
            let bracket = |lo, g_lo, hi, g_hi| Bracket { lo, g_lo, hi, g_hi };
            let mut found = None;
            if hidden && ra * rb < 0.0 && !hermite_keeps_sign(ga, ra, gb, rb, b - a) {
                let (tm, gm) = self.extremum(sys, dense, i, a, b, ra, rb, tol);
                if dir.accepts(ga, gm) {
                    found = Some(bracket(a, ga, tm, gm));
                } else if dir.accepts(gm, gb) {
                    found = Some(bracket(tm, gm, b, gb));
                }
            } else if dir.accepts(ga, gb) {
                found = Some(bracket(a, ga, b, gb));
            }
            if let Some(br) = found {
                let mut on = self.probe.on(sys, dense);
                let root = locate(|t| on.g(t, i), far_side(dir, br.g_lo), br, tol);
                return Some(root.hi);
            }
        }
        None
    }

    /// Locates the extremum of `g_i` in `[a, b]` where the rate changes sign from `ra`
    /// to `rb`; returns its time and the extreme value of `g_i` there.
    #[allow(clippy::too_many_arguments)]
    fn extremum<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &S,
        dense: &DenseOutput,
        i: usize,
        a: f64,
        b: f64,
        ra: f64,
        rb: f64,
        tol: f64,
    ) -> (f64, f64) {
        let mut on = self.probe.on(sys, dense);
        let far = move |r: f64| if ra > 0.0 { r <= 0.0 } else { r >= 0.0 };
        let br = locate(
            |t| on.rate(t, i),
            far,
            Bracket {
                lo: a,
                g_lo: ra,
                hi: b,
                g_hi: rb,
            },
            tol,
        );
        let g_lo = on.g(br.lo, i);
        let g_hi = on.g(br.hi, i);
        let maximum = ra > 0.0;
        if (g_hi >= g_lo) == maximum {
            (br.hi, g_hi)
        } else {
            (br.lo, g_lo)
        }
    }
}
