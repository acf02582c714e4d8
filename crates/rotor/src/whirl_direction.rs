//! The whirl direction of a run: whether the disk centre travels with the rotation
//! (forward whirl), against it (backward whirl, the "dry whip" of a rotor rolling on its
//! back-up bearing) or neither.
//!
//! Over the steady part `[t0, t1]` that the regime analysis averages over
//! ([`crate::regime::analyse_from`], `t1 = t0 + t_total`), the disk centre `B = (u, v)`
//! is sampled at the end of every accepted step, `B_0, B_1, ..., B_N`, and
//!
//! ```text
//!     d_k      = atan2(u_{k-1} v_k - v_{k-1} u_k, u_{k-1} u_k + v_{k-1} v_k)   in (-pi, pi]
//!                (0 if |B_{k-1}| < r_min or |B_k| < r_min)
//!     theta_B  = sum_k d_k                  the unwrapped angle of B travelled
//!     w        = theta_B / (t1 - t0)        the whirl rate
//!     W        = (phi(t1) - phi(t0)) / (t1 - t0)   the mean rotor speed (phi' > 0)
//!     ratio    = w / W                      the whirl ratio
//!
//!     forward   if w >= +c W
//!     backward  if w <= -c W
//!     none      otherwise, when W is not positive, or when |B| < r_min throughout
//! ```
//!
//! with `c = `[`DIRECTION_THRESHOLD`]` = 0.05` and `r_min = `[`AXIS_FRACTION`]` * g`, `g`
//! the bearing's radial clearance ([`clearance`]: the smallest gap of a contact with the
//! disk centred; without a bearing, the unit length `eps`).
//!
//! `d_k` is the angle the chord from `B_{k-1}` to `B_k` subtends at the bearing axis,
//! which is the angle `B` turns in the step as long as a step is a small part of a turn
//! of `B` (a revolution of the rotor takes tens to thousands of steps). Near the axis
//! the angle of `B` loses its meaning (as `|B| -> 0` a fixed error in the position is an
//! ever larger error in the angle, and at `|B| = 0` there is none): a step with an end
//! closer than `r_min` to the axis adds nothing, so a passage through that small disc
//! costs at most `pi` of `theta_B`, and an orbit that never leaves it has `w = 0` and no
//! direction. The two oracles of the ratio: `+1` for a synchronous forward whirl (the
//! unbalance whirl of a contact-free run turns with the rotor), and `-rho / R0` for a
//! disk rolling without slip on the ring of clearance `R0` (`R0 w + rho phi' = 0` at the
//! contact point).
//!
//! Why `c = 0.05`: the window's ends fall anywhere in the orbit, so a steady part of `T`
//! resolves the ratio to about `2 pi / (W T)` (below `0.01` for the analysis's
//! `T = 1000` at speeds `W >= 1`), and `c` stays five times above that; and it stays
//! well below the whirls of interest: `+1` synchronous, `-rho / R0` (`-9` at the
//! baseline) for dry whip, `1 / k` for an orbit whose centre turns once in `k`
//! revolutions of the rotor (`k < 20`). An orbit with less than one twentieth of a turn
//! of its centre per revolution (a back-and-forth rattle between pins) has none.

use model::state::{PHI, U, V};
use model::{ContactLaw, RotorSystem};

/// The whirl direction's enum mapping, as stored (`-1` a failed analysis).
pub const WHIRL_MAPPING: &str = "-1=failed,0=none,1=forward,2=backward";

/// `c`: the smallest `|w| / W` that has a direction (see the module docs).
pub const DIRECTION_THRESHOLD: f64 = 0.05;

/// `r_min / g`: the fraction of the bearing's clearance within which the disk centre is
/// on the axis, its angle undefined (see the module docs).
pub const AXIS_FRACTION: f64 = 1e-3;

/// The direction of the whirl.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Neither: `|w| < c W`, the rotor not turning forward, or `B` on the axis.
    None,
    /// The disk centre travels with the rotation, `w >= c W`.
    Forward,
    /// The disk centre travels against the rotation, `w <= -c W`.
    Backward,
}

impl Direction {
    /// The stored code ([`WHIRL_MAPPING`]): 0 none, 1 forward, 2 backward.
    pub fn code(self) -> i64 {
        match self {
            Direction::None => 0,
            Direction::Forward => 1,
            Direction::Backward => 2,
        }
    }

    /// The name, as in [`WHIRL_MAPPING`]: `none`, `forward`, `backward`.
    pub fn name(self) -> &'static str {
        match self {
            Direction::None => "none",
            Direction::Forward => "forward",
            Direction::Backward => "backward",
        }
    }

    /// The direction of whirl rate `w` at mean rotor speed `big_w` (see the module docs).
    pub fn of(w: f64, big_w: f64) -> Self {
        if big_w.is_nan() || big_w <= 0.0 || !w.is_finite() {
            Direction::None
        } else if w >= DIRECTION_THRESHOLD * big_w {
            Direction::Forward
        } else if w <= -DIRECTION_THRESHOLD * big_w {
            Direction::Backward
        } else {
            Direction::None
        }
    }
}

/// The whirl of a stretch of a run (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Whirl {
    /// The direction.
    pub direction: Direction,
    /// The whirl ratio `w / W` (NaN unless `W > 0`).
    pub ratio: f64,
    /// The whirl rate `w = theta_B / (t1 - t0)` (NaN for an empty stretch).
    pub rate: f64,
    /// The mean rotor speed `W` over the same stretch.
    pub mean_speed: f64,
    /// The unwrapped angle `theta_B` the disk centre travelled.
    pub angle: f64,
    /// The largest `|B|` sampled.
    pub max_radius: f64,
    /// The axis radius `r_min` used.
    pub axis_radius: f64,
}

/// Accumulates the unwrapped angle of the disk centre over states handed in time order
/// (the end of every step of a run).
#[derive(Clone, Debug)]
pub struct WhirlAngle {
    t0: f64,
    phi0: f64,
    t: f64,
    phi: f64,
    b: (f64, f64),
    angle: f64,
    max_radius: f64,
    axis_radius: f64,
}

impl WhirlAngle {
    /// Starts at the state `x0` at `t0`; `axis_radius` is `r_min`.
    pub fn new(t0: f64, x0: &[f64], axis_radius: f64) -> Self {
        WhirlAngle {
            t0,
            phi0: x0[PHI],
            t: t0,
            phi: x0[PHI],
            b: (x0[U], x0[V]),
            angle: 0.0,
            max_radius: x0[U].hypot(x0[V]),
            axis_radius,
        }
    }

    /// The next state `x` at `t`.
    pub fn push(&mut self, t: f64, x: &[f64]) {
        let (u0, v0) = self.b;
        let (u1, v1) = (x[U], x[V]);
        let r1 = u1.hypot(v1);
        if u0.hypot(v0) >= self.axis_radius && r1 >= self.axis_radius {
            self.angle += (u0 * v1 - v0 * u1).atan2(u0 * u1 + v0 * v1);
        }
        self.max_radius = self.max_radius.max(r1);
        self.b = (u1, v1);
        self.t = t;
        self.phi = x[PHI];
    }

    /// The whirl from the start to the last state handed in.
    pub fn whirl(&self) -> Whirl {
        let span = self.t - self.t0;
        let (rate, mean_speed) = if span > 0.0 {
            (self.angle / span, (self.phi - self.phi0) / span)
        } else {
            (f64::NAN, f64::NAN)
        };
        let on_axis = self.max_radius.is_nan() || self.max_radius < self.axis_radius;
        let direction = if on_axis {
            Direction::None
        } else {
            Direction::of(rate, mean_speed)
        };
        Whirl {
            direction,
            ratio: if mean_speed > 0.0 {
                rate / mean_speed
            } else {
                f64::NAN
            },
            rate,
            mean_speed,
            angle: self.angle,
            max_radius: self.max_radius,
            axis_radius: self.axis_radius,
        }
    }
}

/// The whirl of the states `(t, x)` of a run, in time order (at least one).
pub fn whirl_of_states<'a>(
    mut states: impl Iterator<Item = (f64, &'a [f64])>,
    axis_radius: f64,
) -> Option<Whirl> {
    let (t0, x0) = states.next()?;
    let mut acc = WhirlAngle::new(t0, x0, axis_radius);
    for (t, x) in states {
        acc.push(t, x);
    }
    Some(acc.whirl())
}

/// The bearing's radial clearance `g`: the smallest gap of its contacts with the disk
/// centred (`u = v = u' = v' = 0`, the other coordinates as in `x`): the pins' `R0 - lp`,
/// the ring's `R0`. Without a contact (or no finite positive gap) the unit length `1`
/// (`eps`, the radius of the unbalance whirl above the critical speed).
pub fn clearance(sys: &RotorSystem, x: &[f64]) -> f64 {
    let mut centred = x.to_vec();
    for i in [U, model::state::DU, V, model::state::DV] {
        centred[i] = 0.0;
    }
    let law = &sys.rotor().contacts;
    let g = (0..law.n_contacts())
        .map(|j| law.kinematics(j, &centred).gap)
        .filter(|g| g.is_finite() && *g > 0.0)
        .fold(f64::INFINITY, f64::min);
    if g.is_finite() { g } else { 1.0 }
}

/// The axis radius `r_min = AXIS_FRACTION * clearance` of the system at `x`.
pub fn axis_radius(sys: &RotorSystem, x: &[f64]) -> f64 {
    AXIS_FRACTION * clearance(sys, x)
}
