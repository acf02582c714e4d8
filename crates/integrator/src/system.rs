//! What a hybrid (piecewise-smooth) system must provide to be integrated.
//!
//! A hybrid system is a family of vector fields indexed by a discrete *mode*,
//!
//! ```text
//!     x' = f_m(t, x),        m = current mode (held by the system itself),
//! ```
//!
//! together with event functions `g_i(t, x)` whose zero crossings (in a stated
//! [`Direction`]) end a smooth arc. At an event the system may change its mode and apply
//! a reset `x+ = R(x-)` (identity for penalty contacts, a velocity reversal for a
//! bouncing ball). The integrator never looks inside the mode: it asks the system for
//! `f`, `g` and `dg/dt` in whatever mode the system is in, and hands the fired events
//! back through [`HybridSystem::on_events`].
//!
//! The tangent (variational) dynamics `Phi' = (df/dx) Phi` need the extra information
//! of [`TangentSystem`]: Jacobian-vector products, event gradients and the Jacobian of
//! the reset, from which the saltation matrix
//!
//! ```text
//!     S = R_x + (f+ - R_x f-) grad(g)^T / (dg/dt)-
//! ```
//!
//! is assembled at every event.

/// Which zero crossings of an event function count as events.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Only crossings from negative to positive.
    Rising,
    /// Only crossings from positive to negative.
    Falling,
    /// Crossings either way.
    Either,
}

impl Direction {
    /// Whether a change of sign from `before` to `after` counts in this direction.
    ///
    /// Exact zeros count as the side they are moving to: a crossing is reported when the
    /// function leaves one strict side and arrives at or past the other.
    pub fn accepts(self, before: f64, after: f64) -> bool {
        match self {
            Direction::Rising => before < 0.0 && after >= 0.0,
            Direction::Falling => before > 0.0 && after <= 0.0,
            Direction::Either => (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0),
        }
    }
}

/// What the integration should do after the system has handled an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventAction {
    /// Continue integrating in the (possibly new) mode from the (possibly reset) state.
    Continue,
    /// Stop the integration at this event (a terminal event).
    Stop,
}

/// A piecewise-smooth system: vector field and event functions in the current mode.
///
/// The mode lives inside the implementing type and changes only in
/// [`on_events`](HybridSystem::on_events). Every other method takes `&self` and must not
/// allocate: they are called in the integrator's inner loop.
pub trait HybridSystem {
    /// Dimension of the state vector.
    fn dim(&self) -> usize;

    /// Number of event functions. Constant for the life of the system; an event function
    /// that is dormant in the current mode returns a constant nonzero value.
    fn n_events(&self) -> usize {
        0
    }

    /// The vector field of the current mode: `dx = f(t, x)`.
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]);

    /// The event functions of the current mode: `g[i] = g_i(t, x)`, `g.len() == n_events()`.
    fn events(&self, _t: f64, _x: &[f64], _g: &mut [f64]) {}

    /// The rate of each event function along the flow:
    /// `dg[i] = grad g_i(t, x) . dx + dg_i/dt`, with `dx = f(t, x)` supplied by the caller.
    ///
    /// Used to find the crossings a sign test misses (two roots or a tangency inside one
    /// step) and as the denominator of the saltation matrix.
    fn event_rates(&self, _t: f64, _x: &[f64], _dx: &[f64], _dg: &mut [f64]) {}

    /// The event functions and their rates in one call: `g` as
    /// [`events`](HybridSystem::events) writes it, `dg` as
    /// [`event_rates`](HybridSystem::event_rates) does (on a `dg` the caller has zeroed).
    ///
    /// The integrator calls it at every step end. The default calls the two in turn; a
    /// system that gets the values as a by-product of the rates (dual numbers, say) can
    /// override it to do one pass, with `g` equal to what `events` gives.
    fn events_and_rates(&self, t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        self.events(t, x, g);
        self.event_rates(t, x, dx, dg);
    }

    /// Event function `i` alone, `g_i(t, x)`: bit for bit the `g[i]` that
    /// [`events`](HybridSystem::events) writes. Root location calls it at every iterate
    /// of the one function being located.
    ///
    /// `scratch` holds [`n_events`](HybridSystem::n_events) values. The default evaluates
    /// every event function into it and returns entry `i`; a system whose event functions
    /// are cheap apart can override it to compute only the one asked for.
    fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
        self.events(t, x, scratch);
        scratch[i]
    }

    /// The rate of event function `i` alone: bit for bit the `dg[i]` that
    /// [`event_rates`](HybridSystem::event_rates) writes. Used to locate the extremum of
    /// one event function inside a step.
    ///
    /// `scratch` holds [`n_events`](HybridSystem::n_events) values. The default zeroes it,
    /// evaluates every rate into it and returns entry `i`.
    fn event_rate(&self, i: usize, t: f64, x: &[f64], dx: &[f64], scratch: &mut [f64]) -> f64 {
        scratch.fill(0.0);
        self.event_rates(t, x, dx, scratch);
        scratch[i]
    }

    /// Which crossings of event function `i` count.
    fn direction(&self, _i: usize) -> Direction {
        Direction::Either
    }

    /// Whether event `i` switches (changes the mode or the state, the default) or is only
    /// observed. An observed event is located like any other and handed to
    /// [`on_events`](HybridSystem::on_events) on its own, but the step is not cut there and
    /// the integration goes on as if nothing happened: `on_events` must leave the mode and
    /// the state alone for it, and an [`EventAction::Stop`] it returns is not acted on. Use it for quantities that are logged, not acted on (force
    /// peaks, section crossings).
    fn switches(&self, _i: usize) -> bool {
        true
    }

    /// A key of the current mode for the integrator's step-size memory: after a switch
    /// into a mode it has integrated before, the next step starts from the step size it
    /// last settled on there (a stiff contact and free flight want very different steps,
    /// and rediscovering them costs rejected steps). The default, one key for every mode,
    /// keeps the current step size across switches.
    fn mode_key(&self) -> u64 {
        0
    }

    /// Handle the events `fired` (indices in increasing order, all located at time `t`).
    ///
    /// `x` holds the located state on the far side of the crossing; the system may change
    /// its mode and reset `x` in place. Called once per switching time, with every event
    /// that fired within the event tolerance of `t`.
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction;
}

/// Extra information for integrating the variational equations across events.
pub trait TangentSystem: HybridSystem {
    /// Jacobian-vector product of the current mode's vector field: `out = (df/dx)(t, x) v`.
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]);

    /// Jacobian-vector products of several directions at once: `vs` holds column-major
    /// columns of length `dim`, and column `j` of `out` becomes `(df/dx)(t, x) v_j`.
    ///
    /// The default calls [`TangentSystem::jvp`] once per column. An override (sharing the
    /// evaluation of the field's value between the columns) must give every column bit
    /// for bit what `jvp` gives it: [`Variational`](crate::Variational) calls this one.
    fn jvp_columns(&self, t: f64, x: &[f64], vs: &[f64], out: &mut [f64]) {
        let n = x.len();
        for (v, o) in vs.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
            self.jvp(t, x, v, o);
        }
    }

    /// Gradient of event function `i` with respect to the state: `grad = dg_i/dx (t, x)`.
    fn event_gradient(&self, i: usize, t: f64, x: &[f64], grad: &mut [f64]);

    /// Jacobian of the reset applied by the last [`HybridSystem::on_events`], evaluated at
    /// the pre-event state `x_minus`, written row-major into `jac` (`dim * dim`).
    ///
    /// Returns `false` when the reset is the identity (the default), in which case `jac`
    /// is left untouched.
    fn reset_jacobian(
        &self,
        _t: f64,
        _x_minus: &[f64],
        _fired: &[usize],
        _jac: &mut [f64],
    ) -> bool {
        false
    }
}

/// Checks at `(t, x)` that a system's shortcuts agree bit for bit with its full passes:
/// [`HybridSystem::event`] and [`HybridSystem::event_rate`] with each entry of
/// [`HybridSystem::events`] and [`HybridSystem::event_rates`], and
/// [`HybridSystem::events_and_rates`] with both. The integrator mixes them (full passes at
/// step ends, single functions during root location), so a system or wrapper that
/// overrides one must keep them consistent; a conformance test calls this on states in
/// every mode. Returns the first mismatch, named.
pub fn check_event_consistency<S: HybridSystem + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
) -> Result<(), String> {
    let n = sys.n_events();
    let mut dx = vec![0.0; sys.dim()];
    sys.rhs(t, x, &mut dx);
    let (mut g, mut dg) = (vec![0.0; n], vec![0.0; n]);
    sys.events(t, x, &mut g);
    sys.event_rates(t, x, &dx, &mut dg);
    let (mut g2, mut dg2, mut scratch) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    sys.events_and_rates(t, x, &dx, &mut g2, &mut dg2);
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
    for i in 0..n {
        let one = sys.event(i, t, x, &mut scratch);
        let rate = sys.event_rate(i, t, x, &dx, &mut scratch);
        let mismatch = [
            ("event", one, "events", g[i]),
            ("event_rate", rate, "event_rates", dg[i]),
            ("events_and_rates value", g2[i], "events", g[i]),
            ("events_and_rates rate", dg2[i], "event_rates", dg[i]),
        ]
        .into_iter()
        .find(|&(_, a, _, b)| !same(a, b));
        if let Some((name_a, a, name_b, b)) = mismatch {
            return Err(format!(
                "event function {i} at t = {t:e}: {name_a} gives {a:e}, {name_b} gives {b:e}"
            ));
        }
    }
    Ok(())
}

/// Implements [`HybridSystem`] for a one-field wrapper `Wrapper<S>(S)` by forwarding
/// every method to the wrapped system, so that a wrapper which changes only its tangent
/// map (hiding the saltation, say) states only that, and a method added to the trait is
/// forwarded by every such wrapper at once.
///
/// ```
/// use integrator::problems::BouncingBall;
/// use integrator::{HybridSystem, forward_hybrid_system};
///
/// /// The same system under another name.
/// struct Renamed<S>(S);
/// forward_hybrid_system!(Renamed);
///
/// let wrapped = Renamed(BouncingBall::new(9.81, 0.8, 1e-3));
/// let plain = BouncingBall::new(9.81, 0.8, 1e-3);
/// let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
/// wrapped.rhs(0.0, &[1.0, -0.5], &mut a);
/// plain.rhs(0.0, &[1.0, -0.5], &mut b);
/// assert_eq!((wrapped.dim(), wrapped.n_events(), a), (plain.dim(), plain.n_events(), b));
/// ```
#[macro_export]
macro_rules! forward_hybrid_system {
    ($wrapper:ident) => {
        impl<S: $crate::HybridSystem> $crate::HybridSystem for $wrapper<S> {
            fn dim(&self) -> usize {
                self.0.dim()
            }
            fn n_events(&self) -> usize {
                self.0.n_events()
            }
            fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
                self.0.rhs(t, x, dx);
            }
            fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
                self.0.events(t, x, g);
            }
            fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
                self.0.event_rates(t, x, dx, dg);
            }
            fn events_and_rates(
                &self,
                t: f64,
                x: &[f64],
                dx: &[f64],
                g: &mut [f64],
                dg: &mut [f64],
            ) {
                self.0.events_and_rates(t, x, dx, g, dg);
            }
            fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
                self.0.event(i, t, x, scratch)
            }
            fn event_rate(
                &self,
                i: usize,
                t: f64,
                x: &[f64],
                dx: &[f64],
                scratch: &mut [f64],
            ) -> f64 {
                self.0.event_rate(i, t, x, dx, scratch)
            }
            fn direction(&self, i: usize) -> $crate::Direction {
                self.0.direction(i)
            }
            fn switches(&self, i: usize) -> bool {
                self.0.switches(i)
            }
            fn mode_key(&self) -> u64 {
                self.0.mode_key()
            }
            fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> $crate::EventAction {
                self.0.on_events(t, x, fired)
            }
        }
    };
}
