//! Modified Gram-Schmidt over faer column views: the one orthogonalisation behind the
//! Lyapunov frame's re-orthonormalisation ([`crate::lyapunov`]) and the sections'
//! tangent bases ([`Section::tangent_basis`](crate::Section::tangent_basis)).
//!
//! ```text
//!     for each pass:  for each column q of Q:   r = q . v,   v <- v - r q,
//! ```
//!
//! written out (not faer's Householder QR) so that the rounding, and with it every
//! stored exponent, stays as it was: faer's QR changes the exponents in the last bits.

use faer::prelude::{Reborrow, ReborrowMut};
use faer::{ColMut, MatRef};

/// Removes from `v` its components along the orthonormal columns of `q`, one column at a
/// time (modified Gram-Schmidt), `passes` times over; returns the Euclidean norm of what
/// is left.
pub(crate) fn orthogonalise(q: MatRef<'_, f64>, mut v: ColMut<'_, f64>, passes: usize) -> f64 {
    for _pass in 0..passes {
        for qc in q.col_iter() {
            let r: f64 = qc.iter().zip(v.rb().iter()).map(|(a, b)| a * b).sum();
            for (c, qv) in v.rb_mut().iter_mut().zip(qc.iter()) {
                *c -= r * qv;
            }
        }
    }
    norm(v.rb())
}

/// The Euclidean norm of a column, summed in order.
pub(crate) fn norm(v: faer::ColRef<'_, f64>) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}
