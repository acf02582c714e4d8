//! Normal-force laws of a compliant contact.
//!
//! ```text
//!     linear          fN = K delta                                  (e = 1, alpha = 0)
//!     Hertz           fN = K delta^e                                (e = 3/2 for a point)
//!     Hunt-Crossley   fN = K delta^e (1 + 1.5 alpha delta'),   clamped at zero
//! ```
//!
//! `delta = -h >= 0` is the penetration, `delta'` its rate. The force is continuous at
//! onset (zero at `delta = 0` for any `e > 0`). With damping a fast release would make it
//! negative (the contact pulling the bodies together): it is clamped to zero, and the
//! zero of [`NormalLaw::clamp_function`], `1 + 1.5 alpha delta'`, is an event.
//!
//! The elastic part `K delta^e` stores the energy `K delta^(e+1)/(e+1)`; the rest of the
//! force, `fN - K delta^e`, dissipates `(K delta^e - fN) delta'` (non-positive).
//!
//! The pins and the ring use the linear law through [`super::ContactLaw`]'s defaults,
//! whose floating-point operations are their own; this type serves the laws that choose
//! their normal law by parameters (the ball bearing).

use crate::real::Real;

/// A normal-force law `fN = K delta^e (1 + 1.5 alpha delta')`, clamped at zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalLaw {
    /// Stiffness `K` (unit `k1 eps^(1-e)`).
    pub stiffness: f64,
    /// Exponent `e` (1 linear, 3/2 Hertz).
    pub exponent: f64,
    /// Hunt-Crossley damping `alpha >= 0` (unit `1/(eps omega)`); 0 is elastic.
    pub damping: f64,
}

impl NormalLaw {
    /// The linear law `K delta`.
    pub fn linear(stiffness: f64) -> Self {
        NormalLaw {
            stiffness,
            exponent: 1.0,
            damping: 0.0,
        }
    }

    /// `delta^e` (`delta` itself for the linear law).
    #[inline]
    fn power<R: Real>(&self, delta: R) -> R {
        if self.exponent == 1.0 {
            delta
        } else if delta.value() > 0.0 {
            if self.exponent == 1.5 {
                // Hertz's point contact: a square root instead of `powf` (the ball set's
                // hot loop).
                delta.sqrt() * delta
            } else {
                delta.powf(self.exponent)
            }
        } else {
            R::zero()
        }
    }

    /// The elastic force `K delta^e` at penetration `delta >= 0`.
    #[inline]
    pub fn elastic<R: Real>(&self, delta: R) -> R {
        self.power(delta) * self.stiffness
    }

    /// The normal force `max(K delta^e (1 + 1.5 alpha delta'), 0)`.
    #[inline]
    pub fn force<R: Real>(&self, delta: R, rate: R) -> R {
        let elastic = self.elastic(delta);
        if self.damping == 0.0 {
            return elastic;
        }
        let f = elastic * (rate * (1.5 * self.damping) + 1.0);
        if f.value() < 0.0 { R::zero() } else { f }
    }

    /// `1 + 1.5 alpha delta'`: the force is clamped while it is negative.
    #[inline]
    pub fn clamp_function<R: Real>(&self, rate: R) -> R {
        rate * (1.5 * self.damping) + 1.0
    }

    /// The elastic energy `K delta^(e+1)/(e+1)`.
    #[inline]
    pub fn energy<R: Real>(&self, delta: R) -> R {
        let e = self.exponent + 1.0;
        let p = if self.exponent == 1.0 {
            delta * delta
        } else if delta.value() > 0.0 {
            if self.exponent == 1.5 {
                delta.sqrt() * delta * delta
            } else {
                delta.powf(e)
            }
        } else {
            R::zero()
        };
        p * (self.stiffness / e)
    }

    /// Power of the damping (and of the clamp), `(K delta^e - fN) delta'` (non-positive).
    #[inline]
    pub fn dissipation<R: Real>(&self, delta: R, rate: R) -> R {
        (self.elastic(delta) - self.force(delta, rate)) * rate
    }
}
