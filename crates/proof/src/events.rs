//! Validated crossings of a section and the Poincaré map:
//!
//! ```text
//! G(s) = g(φ(s, x)),   g(x) = n·x − a,   G'(s) = n·f(φ(s, x)) ∈ n·f(E),
//! N(S) = s_m − G(s_m) / (n·f(E)),   N(S) ⊆ S  ⟹  a unique zero τ(x) ∈ S for every x,
//! DP = (I − f nᵀ / (n·f)) V   at (φ(τ, x), τ)   (the saltation of the time to the section),
//! Dτ = −nᵀV / (n·f),
//! V⁺ = S V⁻,   S = DR + (f⁺ − DR f⁻) nᵀ / (n·f⁻)   (an impact x⁺ = R(x⁻) on the section).
//! ```
//!
//! Why: in a step whose a priori enclosure `E` meets the section, `G` is monotone when
//! `0 ∉ n·f(E)` (transversality, proved or reported as [`ProofError::Transversality`],
//! never passed over); the interval Newton operator, evaluated with `G(s_m)` enclosed over
//! the whole set of initial conditions, contains the Newton operator of each member, so
//! `N(S) ⊆ S` proves a unique crossing for each of them (and `N(S) ∩ S = ∅` proves none).
//! Differentiating `P(x) = φ(τ(x), x)` with `n·φ(τ(x), x) = a` gives `Dτ = −nᵀV / (n·f)`
//! and `DP = V + f Dτ`. At an impact the derivative at a fixed time after it is that of
//! `R(φ(τ(x), x))` flowed on by `t − τ(x)`: `DR (V⁻ + f⁻ Dτ) − f⁺ Dτ`, which is `S V⁻`.

use crate::interval::Interval;
use crate::matrix;
use crate::matrix::{IMat, IVec};
use crate::taylor::lohner::LohnerSet;
use crate::taylor::lohner::{C1Set, Integrator, ProofError, Step};
use crate::taylor::series::{Dual, Scalar, VectorField};

/// The direction of the crossing that counts as an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// `g` increases through zero.
    Increasing,
    /// `g` decreases through zero.
    Decreasing,
}

/// A hyperplane section `g(x) = n·x − a = 0`, crossed in one direction.
#[derive(Clone, Debug)]
pub struct Section {
    /// The normal `n`.
    pub normal: Vec<f64>,
    /// The offset `a`.
    pub offset: f64,
    /// The direction of the crossings that count.
    pub direction: Direction,
}

impl Section {
    /// `n·v` in interval arithmetic.
    pub fn dot(&self, v: &[Interval]) -> Interval {
        self.normal
            .iter()
            .zip(v)
            .fold(Interval::ZERO, |s, (&ni, &vi)| s + ni * vi)
    }

    /// `g(x) = n·x − a` in interval arithmetic.
    pub fn gap(&self, x: &[Interval]) -> Interval {
        self.dot(x) - self.offset
    }
}

/// A validated crossing of a section by every member of a set of initial conditions.
#[derive(Clone, Debug)]
pub struct Crossing {
    /// An enclosure of the crossing times (from the start of the integration).
    pub t: Interval,
    /// An enclosure of the states at the crossing.
    pub x: IVec,
    /// An enclosure of `n·f` at the crossing (bounded away from zero).
    pub dg: Interval,
    /// An enclosure of the derivative of the flow at the crossing, if carried.
    pub v: Option<IMat>,
    /// An enclosure of the derivative of the map to the section, `(I − f nᵀ/(n·f)) V`.
    pub dp: Option<IMat>,
    /// An enclosure of the gradient of the crossing time, `−nᵀV/(n·f)`.
    pub dt: Option<IVec>,
}

/// The crossing in one step, if any: `Ok(None)` when one is excluded (no zero of `g`
/// on the step, or one in the other direction), an error when neither is proved.
pub fn crossing_in_step<F: VectorField>(
    f: &F,
    step: &Step,
    section: &Section,
) -> Result<Option<Crossing>, ProofError> {
    newton_crossing(
        f,
        step,
        section.direction,
        |x| section.gap(x),
        |_| |w: &[Interval]| section.dot(w),
    )
}

/// The crossing in one step of the zero of a gap `g` (`gap`), in `direction`, by interval
/// Newton (module docs): `normal_at(x)` is `w ↦ ∇g(x)·w` on the enclosure `x`. Shared by
/// the linear sections and the smooth gaps of the rotor's switchings.
pub(crate) fn newton_crossing<F, G, N, D>(
    f: &F,
    step: &Step,
    direction: Direction,
    gap: G,
    normal_at: N,
) -> Result<Option<Crossing>, ProofError>
where
    F: VectorField,
    G: Fn(&[Interval]) -> Interval,
    N: Fn(&[Interval]) -> D,
    D: Fn(&[Interval]) -> Interval,
{
    let t_step = step.start.t + Interval::from_zero(step.h);
    if !gap(&step.e).contains(0.0) {
        return Ok(None);
    }
    let dg = normal_at(&step.e)(&f.eval(&step.e));
    if dg.contains(0.0) {
        return Err(ProofError::Transversality { t: t_step, dg });
    }
    let increasing = dg.is_positive();
    if increasing != (direction == Direction::Increasing) {
        return Ok(None);
    }
    // Interval Newton on S ⊆ [0, h]; every member's zero stays in N(S) ∩ S.
    let mut s = Interval::from_zero(step.h);
    let mut proved = false;
    for _ in 0..40 {
        let sm = Interval::point(s.mid());
        let Some(x) = step.hull_at(sm) else {
            return Err(ProofError::Crossing { t: t_step });
        };
        let g = gap(&x);
        let n = sm - g / dg;
        proved = proved || n.subset(s);
        match n.intersect(s) {
            None if !proved => return Ok(None),
            None => return Err(ProofError::Crossing { t: t_step }),
            Some(next) => {
                let stalled = next.width() >= s.width();
                s = next;
                if proved && stalled {
                    break;
                }
            }
        }
    }
    if !proved {
        return Err(ProofError::Crossing { t: t_step });
    }
    let Some(x) = step.hull_at(s) else {
        return Err(ProofError::Crossing { t: t_step });
    };
    let v = step.derivative_at(s);
    let fx = f.eval(&x);
    let normal = normal_at(&x);
    let dgx = normal(&fx);
    let dgx = dgx.intersect(dg).unwrap_or(dg);
    let dt: Option<IVec> = v.as_ref().map(|v| {
        (0..v.len())
            .map(|j| {
                let column: IVec = v.iter().map(|vi| vi[j]).collect();
                -(normal(&column) / dgx)
            })
            .collect()
    });
    let dp = v.as_ref().zip(dt.as_ref()).map(|(v, dt)| {
        (0..v.len())
            .map(|i| (0..v.len()).map(|j| v[i][j] + fx[i] * dt[j]).collect())
            .collect()
    });
    Ok(Some(Crossing {
        t: step.start.t + s,
        x,
        dg: dgx,
        v,
        dp,
        dt,
    }))
}

/// The first crossing of `section` in a step that starts at or after `t_min` (the
/// Poincaré map), integrating `set` with `integrator` until `t_max`. Every step after
/// `t_min` either excludes a crossing or encloses it; an unprovable step is an error.
pub fn first_crossing<F: VectorField>(
    f: &F,
    integrator: &Integrator,
    set: &C1Set,
    section: &Section,
    t_min: f64,
    t_max: f64,
) -> Result<Crossing, ProofError> {
    let mut cur = set.clone();
    while cur.t.hi() < t_max {
        let step = integrator.step(f, &cur, integrator.h)?;
        if cur.t.lo() >= t_min
            && let Some(c) = crossing_in_step(f, &step, section)?
        {
            return Ok(c);
        }
        cur = step.advance(step.h)?;
    }
    Err(ProofError::NoReturn { t_max })
}

/// The reset map `x⁺ = R(x⁻)` of an impact, written once for every [`Scalar`].
pub trait Reset {
    /// `R(x)`.
    fn apply<S: Scalar>(&self, x: &[S]) -> Vec<S>;
}

/// The saltation matrix `S = DR + (f⁺ − DR f⁻) nᵀ / (n·f⁻)` on the enclosure `x` of the
/// state at the impact (module docs).
pub fn saltation<F: VectorField, R: Reset>(
    f: &F,
    reset: &R,
    section: &Section,
    x: &[Interval],
) -> IMat {
    let n = x.len();
    let duals: Vec<Dual> = x
        .iter()
        .enumerate()
        .map(|(i, &xi)| Dual::variable(xi, i, n))
        .collect();
    let dr: IMat = reset.apply(&duals).into_iter().map(|d| d.d).collect();
    let fm = f.eval(x);
    let fp = f.eval(&reset.apply(x));
    let nf = section.dot(&fm);
    let drf = matrix::mat_vec(&dr, &fm);
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| dr[i][j] + (fp[i] - drf[i]) * section.normal[j] / nf)
                .collect()
        })
        .collect()
}

/// Impacts of a hybrid system: flow until the section is crossed (in its direction),
/// apply `reset` to the enclosure of the state there, and go on, `count` times, each
/// within `t_max` of the start. Returns the crossings (the states before the reset).
/// With the derivative carried, it jumps by the saltation matrix at each impact, so each
/// crossing's `v` and `dt` are derivatives with respect to the initial state of `set`.
///
/// Every crossing encloses the true impact of every initial condition of `set`: the
/// reset state is enclosed by `reset` of the enclosure at the crossing times, and the
/// time of the next flight starts from the enclosure of the impact time (the field is
/// autonomous).
pub fn impacts<F: VectorField, R: Reset>(
    f: &F,
    integrator: &Integrator,
    set: &C1Set,
    section: &Section,
    reset: &R,
    count: usize,
    t_max: f64,
) -> Result<Vec<Crossing>, ProofError> {
    let mut out = Vec::with_capacity(count);
    let mut cur = set.clone();
    for _ in 0..count {
        let c = first_crossing(f, integrator, &cur, section, cur.t.lo(), t_max)?;
        let mut next = C1Set::from_box(&reset.apply(&c.x), false);
        next.t = c.t;
        if let Some(v) = &c.v {
            let vp = matrix::mat_mul(&saltation(f, reset, section, &c.x), v);
            next.v = Some(LohnerSet::boxed(&vp));
        }
        out.push(c);
        cur = next;
    }
    Ok(out)
}
