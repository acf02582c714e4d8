//! The rotor in a pinned back-up bearing, written over [`Scalar`] for the proofs.
//!
//! State `x = (u, u', v, v', φ, φ')` (the model's order). With the pins in contact
//! (`C`, each slipping in a fixed direction `σⱼ = ±1`), `dⱼ = Pⱼ − B`, `|dⱼ| = √(dⱼ·dⱼ)`,
//! `nⱼ = dⱼ/|dⱼ|`, `tⱼ = (−nⱼy, nⱼx)`, `hⱼ = |dⱼ| − ρ`, `fNⱼ = −hⱼ kp`,
//! `λⱼ = fNⱼ (−μ σⱼ)`:
//!
//! ```text
//! fx = Σ_{j∈C} −nⱼx fNⱼ + tⱼx λⱼ,   fy = Σ_{j∈C} −nⱼy fNⱼ + tⱼy λⱼ,   tc = Σ_{j∈C} |dⱼ| λⱼ,
//! φ'' = (T0 − cq φ'²) + k tc + k [cos φ (v + 2ζ v' − fy) − sin φ (u + 2ζ u' − fx)],
//! u'' = φ'' sin φ + φ'² cos φ − 2ζ u' − u + fx,
//! v'' = −φ'' cos φ + φ'² sin φ − 2ζ v' − v + fy,
//! ```
//!
//! which is the model's field (paper/model.md, sections 2-3) wherever `φ' > 0` (the drag
//! `cq φ'|φ'|` is `cq φ'²` there) and the ring is not touched; both are checked on every
//! enclosure by the proof ([`GapKind::Speed`], [`GapKind::Ring`]). The events are gap
//! functions: a pin's onset or release at `hⱼ = 0`, a slip reversal at
//! `vtⱼ = B'·tⱼ + φ' |dⱼ| = 0`, the ring at `R0 − |B|`, written as the model's smooth
//! equivalent `(R0² − |B|²)/(2 R0)`.

use crate::interval::Interval;
use crate::taylor::series::{Scalar, VectorField};

pub mod map;

/// Index of `u`.
pub const U: usize = 0;
/// Index of `u'`.
pub const DU: usize = 1;
/// Index of `v`.
pub const V: usize = 2;
/// Index of `v'`.
pub const DV: usize = 3;
/// Index of `φ`.
pub const PHI: usize = 4;
/// Index of `φ'`.
pub const DPHI: usize = 5;

/// The constants of the rotor and its bearing (the model's floating point numbers).
#[derive(Clone, Debug, PartialEq)]
pub struct RotorConstants {
    /// `k = κ²`.
    pub k: f64,
    /// Shaft damping ratio `ζ`.
    pub zeta: f64,
    /// Constant drive torque `T0 = r Ta`.
    pub t0: f64,
    /// Quadratic drag `cq = ĉq Ta`.
    pub cq: f64,
    /// Disk radius `ρ`.
    pub rho: f64,
    /// Pin tips `Pⱼ` (unit `ε`).
    pub tips: Vec<[f64; 2]>,
    /// Pin stiffness `kp`.
    pub kp: f64,
    /// Pin friction `μ`.
    pub mu: f64,
    /// Ring clearance `R0`, if the ring is present.
    pub ring: Option<f64>,
}

/// The state of one pin in a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PinMode {
    /// Not touching.
    Open,
    /// Touching, slipping with slip velocity of sign `+1` (`true`) or `−1` (`false`).
    Slip(bool),
}

/// The rotor's vector field in one mode (every pin open or slipping).
#[derive(Clone, Debug)]
pub struct RotorField {
    /// The constants.
    pub c: RotorConstants,
    /// One mode per pin.
    pub modes: Vec<PinMode>,
}

/// The kinematics of pin `j` over any [`Scalar`]: `(|d|, n, t)`.
fn pin_geometry<S: Scalar>(c: &RotorConstants, j: usize, x: &[S]) -> (S, [S; 2], [S; 2]) {
    let p = c.tips[j];
    let dx = -x[U].clone() + x[U].konst(Interval::point(p[0]));
    let dy = -x[V].clone() + x[V].konst(Interval::point(p[1]));
    let dist = (dx.clone() * dx.clone() + dy.clone() * dy.clone()).sqrt();
    let inv = dist.recip();
    let n = [dx * inv.clone(), dy * inv];
    let t = [-n[1].clone(), n[0].clone()];
    (dist, n, t)
}

impl RotorConstants {
    /// The gap `hⱼ = |dⱼ| − ρ` of pin `j` (contact while negative).
    pub fn pin_gap<S: Scalar>(&self, j: usize, x: &[S]) -> S {
        let (dist, _, _) = pin_geometry(self, j, x);
        dist.clone() - dist.konst(Interval::point(self.rho))
    }

    /// The slip velocity `vtⱼ = B'·tⱼ + φ' |dⱼ|` of the disk at pin `j`.
    pub fn pin_slip<S: Scalar>(&self, j: usize, x: &[S]) -> S {
        let (dist, _, t) = pin_geometry(self, j, x);
        x[DU].clone() * t[0].clone() + x[DV].clone() * t[1].clone() + x[DPHI].clone() * dist
    }

    /// The ring's smooth gap `(R0² − |B|²) / (2 R0)` (positive: no contact); `1` without
    /// a ring.
    pub fn ring_gap<S: Scalar>(&self, x: &[S]) -> S {
        match self.ring {
            None => x[U].konst(Interval::ONE),
            Some(r0) => {
                let r0i = Interval::point(r0);
                let b2 = x[U].clone() * x[U].clone() + x[V].clone() * x[V].clone();
                (-b2 + x[U].konst(r0i * r0i)).scale(Interval::ONE / (Interval::point(2.0) * r0i))
            }
        }
    }
}

impl VectorField for RotorField {
    fn dim(&self) -> usize {
        6
    }

    fn eval<S: Scalar>(&self, x: &[S]) -> Vec<S> {
        let c = &self.c;
        let zero = x[U].konst(Interval::ZERO);
        let (mut fx, mut fy, mut tc) = (zero.clone(), zero.clone(), zero);
        for (j, mode) in self.modes.iter().enumerate() {
            let PinMode::Slip(positive) = *mode else {
                continue;
            };
            let (dist, n, t) = pin_geometry(c, j, x);
            let gap = dist.clone() - dist.konst(Interval::point(c.rho));
            let fnormal = -gap.scale(Interval::point(c.kp));
            let sign = if positive { 1.0 } else { -1.0 };
            let lambda = fnormal.scale(Interval::point(-c.mu * sign));
            fx = fx - n[0].clone() * fnormal.clone() + t[0].clone() * lambda.clone();
            fy = fy - n[1].clone() * fnormal.clone() + t[1].clone() * lambda.clone();
            tc = tc + dist * lambda;
        }
        let k = Interval::point(c.k);
        let z2 = Interval::point(2.0 * c.zeta);
        let (s, co) = x[PHI].sin_cos();
        let dphi = x[DPHI].clone();
        let w2 = dphi.clone() * dphi.clone();
        let drive = -w2.scale(Interval::point(c.cq)) + dphi.konst(Interval::point(c.t0));
        let bracket = co.clone() * (x[V].clone() + x[DV].scale(z2) - fy.clone())
            - s.clone() * (x[U].clone() + x[DU].scale(z2) - fx.clone());
        let phidd = drive + tc.scale(k) + bracket.scale(k);
        vec![
            x[DU].clone(),
            phidd.clone() * s.clone() + w2.clone() * co.clone() - x[DU].scale(z2) - x[U].clone()
                + fx,
            x[DV].clone(),
            -(phidd.clone() * co) + w2 * s - x[DV].scale(z2) - x[V].clone() + fy,
            dphi,
            phidd,
        ]
    }
}

/// What a gap function watches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GapKind {
    /// The gap `hⱼ` of pin `j`.
    Pin(usize),
    /// The slip velocity of pin `j`.
    Slip(usize),
    /// The ring's gap.
    Ring,
    /// The spin `φ'` (the drag law is `cq φ'²` only while it is positive).
    Speed,
}

impl GapKind {
    /// The gap's value over any [`Scalar`].
    pub fn eval<S: Scalar>(self, c: &RotorConstants, x: &[S]) -> S {
        match self {
            GapKind::Pin(j) => c.pin_gap(j, x),
            GapKind::Slip(j) => c.pin_slip(j, x),
            GapKind::Ring => c.ring_gap(x),
            GapKind::Speed => x[DPHI].clone(),
        }
    }
}
