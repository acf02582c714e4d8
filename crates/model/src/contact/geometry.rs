//! Plane geometry of the contacts on `nalgebra`'s fixed-size vectors, over any
//! [`Real`] (so the dual-number Jacobian sees the same operations).
//!
//! Every expression keeps the model's floating-point order: a 2-D dot product is
//! `a_x b_x + a_y b_y` (`nalgebra` sums a 2-vector in that order), a norm is the square
//! root of that dot product, and a difference with a constant point is written
//! `-b + p` (a dual number's derivative part then stays `-b'`, with the sign of its
//! zeros, where `p - b` on lifted constants would give `0 - b'`).

use nalgebra::Vector2;

use super::Kinematics;
use crate::real::Real;
use crate::state::{DPHI, DU, DV, U, V};

/// The disk centre `B = (u, v)` of a state.
#[inline]
pub(crate) fn centre<R: Real>(x: &[R]) -> Vector2<R> {
    Vector2::new(x[U], x[V])
}

/// The velocity `B' = (u', v')` of the disk centre.
#[inline]
pub(crate) fn centre_velocity<R: Real>(x: &[R]) -> Vector2<R> {
    Vector2::new(x[DU], x[DV])
}

/// `p - b` for a constant point `p`, as `-b + p`.
#[inline]
pub(crate) fn from_point_to<R: Real>(b: &Vector2<R>, p: [f64; 2]) -> Vector2<R> {
    Vector2::from(p).zip_map(b, |p, b| -b + p)
}

/// The unit tangent `t = (-n_y, n_x)` of a unit normal.
#[inline]
pub(crate) fn tangent<R: Real>(n: &Vector2<R>) -> Vector2<R> {
    Vector2::new(-n.y, n.x)
}

/// `|a|` and `a / |a|` of a nonzero vector.
#[inline]
pub(crate) fn length_and_direction<R: Real>(a: &Vector2<R>) -> (R, Vector2<R>) {
    let r = a.dot(a).sqrt();
    (r, a.map(|c| c / r))
}

/// The kinematics of a contact of gap `gap`, unit normal `normal` and lever `lever`,
/// its slip `B'.t + spin` (`spin` the disk's rotation's part, `phi'` times the lever)
/// and its penetration rate `n.B'`.
#[inline]
pub(crate) fn kinematics<R: Real>(
    x: &[R],
    gap: R,
    normal: Vector2<R>,
    lever: R,
    spin: R,
) -> Kinematics<R> {
    let t = tangent(&normal);
    let velocity = centre_velocity(x);
    Kinematics {
        gap,
        normal: normal.into(),
        tangent: t.into(),
        lever,
        slip: velocity.dot(&t) + spin,
        penetration_rate: normal.dot(&velocity),
    }
}

/// The wall of a circle of radius `clearance + rho` about the origin met by a disk of
/// radius `rho` centred at `B`: gap `clearance - |B|`, normal `B/|B|` (any unit vector
/// at the centre), lever `rho`. The ring's and the turning race's geometry.
#[inline]
pub(crate) fn circle_wall<R: Real>(clearance: f64, rho: f64, x: &[R]) -> Kinematics<R> {
    let b = centre(x);
    // The normal is undefined at the centre, where the wall is `clearance` away; any
    // unit vector will do there.
    let (r, n) = if b.dot(&b).value() > 0.0 {
        length_and_direction(&b)
    } else {
        (R::zero(), Vector2::new(R::cst(1.0), R::zero()))
    };
    kinematics(x, -r + clearance, n, R::cst(rho), x[DPHI] * rho)
}

/// The circle wall's smooth equivalent gap `(clearance^2 - |B|^2) / (2 clearance)`:
/// the sign and zero set of the gap, and no kink at `B = 0`.
#[inline]
pub(crate) fn circle_wall_event_gap<R: Real>(clearance: f64, x: &[R]) -> R {
    let b = centre(x);
    (-b.dot(&b) + clearance * clearance) / (2.0 * clearance)
}

/// The point where the disk touches the circle wall, `B + rho B/|B|` (`(rho, 0)` at the
/// centre).
pub(crate) fn circle_wall_contact_point(rho: f64, x: &[f64]) -> [f64; 2] {
    let b = centre(x);
    let r = b.x.hypot(b.y);
    if r > 0.0 {
        (b + b.map(|c| rho * c / r)).into()
    } else {
        [rho, 0.0]
    }
}
