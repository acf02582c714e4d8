//! Lohner's QR method with the doubleton of the initial box, and the variational equations:
//!
//! ```text
//! x ∈ c + C r₀ + B r       ⟹  φ(h, x) ∈ T(c) + h^{p+1} x_{p+1}(E) + (DT(X) C) r₀ + (DT(X) B) r,
//!                          T(x) = Σ_{k≤p} x_k(x) h^k  (mean value theorem on X ⊇ c + C r₀ + B r),
//! c' = mid(Y),  Y = T(c) + h^{p+1} x_{p+1}(E),   C' = mid(DT(X) C),   B' = Q,
//! mid(A P) = QR,   A = DT(X) B,
//! r' = (Q⁻¹ A P)(Pᵀ r) + Q⁻¹ ((Y − c') + (DT(X) C − C') r₀),
//! Dφ(h, x) ∈ M = DT(X) + h^{p+1} Dx_{p+1}(E) E_V,   E_V = I + [−δ, δ],   δ = hL/(1 − hL),
//! V = C + B R  ⟹  M V ∈ C' + B' R'  (the same update with Y = M C, A = M B),
//! ```
//!
//! and likewise `V = C + C_V R₀ + B R` when the derivative starts from an interval matrix
//! ([`LohnerSet::boxed_initial`]).
//!
//! Why: `c' + C' r₀ + Q r' ∋ c' + (Y − c') + C' r₀ + (DT(X) C − C') r₀ + A r` since `[Q⁻¹]`
//! encloses the exact inverse of the floating point matrix `Q`
//! ([`crate::matrix::inverse_enclosure`]) and `DT(X) C − C'` encloses every member's
//! difference from the point matrix `C'`. The initial box `r₀` is never re-boxed: its
//! image is the point matrix `C` (the floating point product of the steps' midpoint
//! matrices) applied to `r₀`, so the linear part of the flow does not wrap however many
//! steps it takes (the interval hull of `C r₀` is the hull of the true parallelepiped up
//! to rounding); only the small terms (remainders, rounding, the width of `DT(X)` from the
//! nonlinearity over the set) go into `r`. There the orthogonal `Q`, chosen along the
//! columns of `A` sorted by their share of the set's size `|Aⱼ| rad rⱼ`, keeps `Q⁻¹ A`
//! well conditioned, which is what stops the wrapping effect. The remainder
//! of the derivative is the `(p+1)`-th coefficient of `s ↦ Dφ(s, x)` at some `ξ ∈ [0, h]`,
//! `Dx_{p+1}(x(ξ)) V(ξ)`, with `x(ξ) ∈ E`; and `V(ξ) ∈ E_V` by Grönwall: `V' = J V`,
//! `V(0) = I`, `‖J‖∞ ≤ L = ‖Df(E)‖∞` give `‖V(s) − I‖∞ ≤ e^{Ls} − 1 ≤ Ls/(1 − Ls)`.

use std::fmt;

use crate::interval::Interval;
use crate::matrix::{self, IMat, IVec, Mat};
use crate::taylor::enclosure::a_priori;
use crate::taylor::series::{Dual, VectorField, coefficients};

/// Why a validated computation stopped without a result. Never a silent pass: every
/// variant means that the claim could not be proved.
#[derive(Clone, Debug, PartialEq)]
pub enum ProofError {
    /// No a priori enclosure could be verified down to the smallest step.
    Apriori {
        /// The time at which the step was attempted.
        t: Interval,
    },
    /// A change of basis could not be inverted rigorously.
    Basis {
        /// The time of the step.
        t: Interval,
    },
    /// The derivative of the gap function along the flow is not bounded away from zero
    /// on an enclosure where the gap may vanish (grazing, or unprovable transversality).
    Transversality {
        /// The time interval of the step.
        t: Interval,
        /// The enclosure of `g'(x) f(x)` on the step.
        dg: Interval,
    },
    /// Interval Newton could neither isolate a crossing nor exclude one in a step.
    Crossing {
        /// The time interval of the step.
        t: Interval,
    },
    /// No crossing of the section before the time limit.
    NoReturn {
        /// The time limit.
        t_max: f64,
    },
    /// An event that must not happen on a step (a contact that must stay open, a slip
    /// that must keep its sign) could not be excluded there.
    Unexcluded {
        /// The time interval of the step.
        t: Interval,
        /// The event, in words.
        event: String,
    },
}

impl fmt::Display for ProofError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProofError::Apriori { t } => write!(f, "no a priori enclosure verified at t = {t}"),
            ProofError::Basis { t } => write!(f, "no rigorous inverse of the basis at t = {t}"),
            ProofError::Transversality { t, dg } => write!(
                f,
                "transversality not proved at t = {t}: g'(x) f(x) ∈ {dg} contains zero"
            ),
            ProofError::Crossing { t } => {
                write!(
                    f,
                    "a crossing could neither be isolated nor excluded at t = {t}"
                )
            }
            ProofError::NoReturn { t_max } => write!(f, "no return to the section before {t_max}"),
            ProofError::Unexcluded { t, event } => {
                write!(f, "{event} could not be excluded at t = {t}")
            }
        }
    }
}

impl std::error::Error for ProofError {}

/// A set of vectors `{c + C r₀ + B r : r₀ ∈ R₀, r ∈ R}` (Lohner's form, with the initial
/// box's linear image `C r₀` kept apart when `initial` is set: the doubleton of the module
/// docs); a single vector is the case of one column.
#[derive(Clone, Debug)]
pub struct LohnerSet {
    /// The centre, `n × m`.
    pub c: Mat,
    /// The basis, `n × n`, close to orthogonal.
    pub b: Mat,
    /// The coordinates in the basis, `n × m`.
    pub r: IMat,
    /// `(C, R₀)`: the linear image `C` (`n × k`, a point matrix) of the initial box `R₀`
    /// (`k × m`, kept unchanged from the start), or `None` for the plain form `c + B r`.
    pub initial: Option<(Mat, IMat)>,
}

impl LohnerSet {
    /// A matrix enclosure `A` as a Lohner set of basis `I`: `c = mid(A)`, `R = A − c`.
    pub fn boxed(a: &IMat) -> LohnerSet {
        let c = matrix::mid(a);
        let r = matrix::sub_point(a, &c);
        LohnerSet {
            c,
            b: matrix::identity(a.len()),
            r,
            initial: None,
        }
    }

    /// A matrix enclosure `A` as a doubleton: `c = mid(A)`, `C = I`, `R₀ = A − c`, `B = I`,
    /// `R = 0`, so that the box `A − c` is carried through the flow by its linear image
    /// `C R₀` (no wrapping), and only what the flow adds goes into `B R`.
    pub fn boxed_initial(a: &IMat) -> LohnerSet {
        let n = a.len();
        let m = a.first().map_or(0, Vec::len);
        let c = matrix::mid(a);
        let r0 = matrix::sub_point(a, &c);
        LohnerSet {
            c,
            b: matrix::identity(n),
            r: vec![vec![Interval::ZERO; m]; n],
            initial: Some((matrix::identity(n), r0)),
        }
    }

    /// `C R₀ + B R` (the set about its centre).
    fn spread(&self) -> IMat {
        let br = matrix::mat_mul(&matrix::point(&self.b), &self.r);
        match &self.initial {
            None => br,
            Some((cm, r0)) => matrix::mat_add(&matrix::mat_mul(&matrix::point(cm), r0), &br),
        }
    }

    /// The interval hull `c + C R₀ + B R`.
    pub fn hull(&self) -> IMat {
        matrix::mat_add(&matrix::point(&self.c), &self.spread())
    }

    /// `M (C R₀ + B R)` for a matrix `M` applied to the set about its centre, enclosed
    /// as `(M C) R₀ + (M B) R` (each product of the point factors first, which is tighter
    /// than applying `M` to the hull).
    fn image_spread(&self, m: &IMat) -> IMat {
        let mb = matrix::mat_mul(m, &matrix::point(&self.b));
        let br = matrix::mat_mul(&mb, &self.r);
        match &self.initial {
            None => br,
            Some((cm, r0)) => {
                let mc = matrix::mat_mul(m, &matrix::point(cm));
                matrix::mat_add(&matrix::mat_mul(&mc, r0), &br)
            }
        }
    }
}

/// The state of a validated integration: the time, the set of states and (if asked for)
/// the derivative of the flow from the start, both in Lohner's form.
#[derive(Clone, Debug)]
pub struct C1Set {
    /// An enclosure of the time.
    pub t: Interval,
    /// The states, one column.
    pub x: LohnerSet,
    /// The derivative of the flow with respect to the initial state.
    pub v: Option<LohnerSet>,
}

impl C1Set {
    /// The box `x` at time `t = 0`, with the derivative `I` if `variational`.
    pub fn from_box(x: &[Interval], variational: bool) -> C1Set {
        let n = x.len();
        let c: Vec<f64> = x.iter().map(|xi| xi.mid()).collect();
        let r0 = x
            .iter()
            .zip(&c)
            .map(|(&xi, &ci)| vec![xi - Interval::point(ci)])
            .collect();
        C1Set {
            t: Interval::ZERO,
            x: LohnerSet {
                c: c.iter().map(|&ci| vec![ci]).collect(),
                b: matrix::identity(n),
                r: vec![vec![Interval::ZERO]; n],
                initial: Some((matrix::identity(n), r0)),
            },
            v: variational.then(|| LohnerSet {
                c: matrix::identity(n),
                b: matrix::identity(n),
                r: vec![vec![Interval::ZERO; n]; n],
                initial: None,
            }),
        }
    }

    /// The interval hull of the states.
    pub fn hull(&self) -> IVec {
        self.x.hull().into_iter().map(|r| r[0]).collect()
    }

    /// The interval hull of the derivative of the flow, if carried.
    pub fn derivative(&self) -> Option<IMat> {
        self.v.as_ref().map(LohnerSet::hull)
    }
}

/// One validated step from a [`C1Set`]: what is needed to enclose the solutions and their
/// derivatives at any `s ∈ [0, h]`.
#[derive(Clone, Debug)]
pub struct Step {
    /// The step size.
    pub h: f64,
    /// The set at the start of the step.
    pub start: C1Set,
    /// The verified a priori enclosure of the solutions over `[0, h]`.
    pub e: IVec,
    fc: Vec<IVec>,
    dfx: Vec<IMat>,
    fe: IVec,
    dfe: Option<IMat>,
    ev: Option<IMat>,
}

/// `Σ_k a_k s^k` by Horner.
fn horner_vec(a: &[IVec], s: Interval) -> IVec {
    let mut p = a[a.len() - 1].clone();
    for ak in a[..a.len() - 1].iter().rev() {
        p = p.iter().zip(ak).map(|(&pi, &ai)| ai + s * pi).collect();
    }
    p
}

/// `Σ_k A_k s^k` by Horner.
fn horner_mat(a: &[IMat], s: Interval) -> IMat {
    let mut p = a[a.len() - 1].clone();
    for ak in a[..a.len() - 1].iter().rev() {
        p = p
            .iter()
            .zip(ak)
            .map(|(pr, ar)| pr.iter().zip(ar).map(|(&pi, &ai)| ai + s * pi).collect())
            .collect();
    }
    p
}

impl Step {
    fn order(&self) -> usize {
        self.fc.len() - 1
    }

    /// `T(c)` at `s ⊆ [0, h]` plus the remainder `s^{p+1} x_{p+1}(E)`.
    fn centre_at(&self, s: Interval) -> IVec {
        let sp = s.powi(self.order() as u32 + 1);
        let t = horner_vec(&self.fc, s);
        t.iter()
            .zip(&self.fe)
            .map(|(&ti, &ri)| ti + sp * ri)
            .collect()
    }

    /// `DT(X)` at `s`.
    fn dt_at(&self, s: Interval) -> IMat {
        horner_mat(&self.dfx, s)
    }

    /// Whether `s ⊆ [0, h]`, where the step's enclosures hold.
    pub fn covers(&self, s: Interval) -> bool {
        s.subset(Interval::from_zero(self.h))
    }

    /// An enclosure of `Dφ(s, x)` for all `x` of the step's start set; `None` if the
    /// derivative is not carried or `s ⊄ [0, h]`.
    pub fn flow_derivative_at(&self, s: Interval) -> Option<IMat> {
        let (dfe, ev) = (self.dfe.as_ref()?, self.ev.as_ref()?);
        if !self.covers(s) {
            return None;
        }
        let sp = s.powi(self.order() as u32 + 1);
        let rem = matrix::mat_mul(dfe, ev);
        let dt = self.dt_at(s);
        Some(
            dt.iter()
                .zip(&rem)
                .map(|(dr, rr)| dr.iter().zip(rr).map(|(&d, &r)| d + sp * r).collect())
                .collect(),
        )
    }

    /// An enclosure of `φ(s, x)` for all `x` of the step's start set; `None` if
    /// `s ⊄ [0, h]`.
    pub fn hull_at(&self, s: Interval) -> Option<IVec> {
        if !self.covers(s) {
            return None;
        }
        let y = self.centre_at(s);
        let ar = self.start.x.image_spread(&self.dt_at(s));
        Some(y.iter().zip(&ar).map(|(&yi, ri)| yi + ri[0]).collect())
    }

    /// An enclosure of the derivative of the flow from the integration's start at `s`;
    /// `None` if it is not carried or `s ⊄ [0, h]`.
    pub fn derivative_at(&self, s: Interval) -> Option<IMat> {
        let m = self.flow_derivative_at(s)?;
        let v = self.start.v.as_ref()?;
        let mc = matrix::mat_mul(&m, &matrix::point(&v.c));
        Some(matrix::mat_add(&mc, &v.image_spread(&m)))
    }

    /// The set at `s ∈ [0, h]` in Lohner's form (the QR update of the module docs).
    pub fn advance(&self, s: f64) -> Result<C1Set, ProofError> {
        let si = Interval::point(s);
        let t = self.start.t + si;
        let err = ProofError::Basis { t };
        if !self.covers(si) {
            return Err(err);
        }
        let y: IMat = self.centre_at(si).into_iter().map(|v| vec![v]).collect();
        let x = lohner_update(&y, &self.dt_at(si), &self.start.x).ok_or(err.clone())?;
        let v = match (&self.start.v, self.flow_derivative_at(si)) {
            (Some(v), Some(m)) => {
                let y = matrix::mat_mul(&m, &matrix::point(&v.c));
                Some(lohner_update(&y, &m, v).ok_or(err)?)
            }
            _ => None,
        };
        Ok(C1Set { t, x, v })
    }
}

/// `Y + M (C R₀ + B R) ⊆ c' + C' R₀ + Q R'` (the update of the module docs): `c' = mid Y`,
/// `C' = mid(M C)`, `Q` from the QR factorisation of `mid(A P)`, `A = M B`, and
/// `R' = (Q⁻¹ A P)(Pᵀ R) + Q⁻¹ ((Y − c') + (M C − C') R₀)` (without `C`, the plain update).
fn lohner_update(y: &IMat, m: &IMat, set: &LohnerSet) -> Option<LohnerSet> {
    let n = m.len();
    let a = matrix::mat_mul(m, &matrix::point(&set.b));
    let r = &set.r;
    let am = matrix::mid(&a);
    // Column importance: |mid Aⱼ|₂ · max_k rad R_{jk}.
    let mut perm: Vec<usize> = (0..n).collect();
    let weight = |j: usize| -> f64 {
        let col = (0..n).map(|i| am[i][j] * am[i][j]).sum::<f64>().sqrt();
        let rad = r[j].iter().map(|x| x.rad()).fold(0.0, f64::max);
        col * rad
    };
    perm.sort_by(|&i, &j| weight(j).total_cmp(&weight(i)));
    let ap: IMat = (0..n)
        .map(|i| perm.iter().map(|&j| a[i][j]).collect())
        .collect();
    let rp: IMat = perm.iter().map(|&j| r[j].clone()).collect();
    let q = matrix::qr_q(&matrix::mid(&ap));
    let qt: Mat = (0..n).map(|i| (0..n).map(|j| q[j][i]).collect()).collect();
    let qinv = matrix::inverse_enclosure(&q, &qt)?;
    let c = matrix::mid(y);
    let mut z = matrix::sub_point(y, &c);
    let initial = set.initial.as_ref().map(|(cm, r0)| {
        let mc = matrix::mat_mul(m, &matrix::point(cm));
        let cm_new = matrix::mid(&mc);
        let dc = matrix::sub_point(&mc, &cm_new);
        z = matrix::mat_add(&z, &matrix::mat_mul(&dc, r0));
        (cm_new, r0.clone())
    });
    let qa = matrix::mat_mul(&qinv, &ap);
    let r_new = matrix::mat_add(&matrix::mat_mul(&qa, &rp), &matrix::mat_mul(&qinv, &z));
    Some(LohnerSet {
        c,
        b: q,
        r: r_new,
        initial,
    })
}

/// The validated Taylor integrator: order `p` and the largest step `h` (halved, down to
/// `h_min`, until the a priori enclosure is verified).
#[derive(Clone, Debug)]
pub struct Integrator {
    /// The order `p` of the Taylor polynomial.
    pub order: usize,
    /// The largest step size.
    pub h: f64,
    /// The smallest step size tried.
    pub h_min: f64,
}

impl Integrator {
    /// One validated step of at most `h_max` (at most `self.h`) from `set`, halved until
    /// the a priori enclosure is verified (and, with the derivative, `h‖Df(E)‖∞ < 1/2`).
    pub fn step<F: VectorField>(&self, f: &F, set: &C1Set, h_max: f64) -> Result<Step, ProofError> {
        let n = f.dim();
        let x = set.hull();
        let variational = set.v.is_some();
        let h0 = self.h.min(h_max);
        let mut h = h0;
        // The first try may be below `h_min` (the last piece of a duration).
        while h >= self.h_min || h == h0 {
            if let Some(e) = a_priori(f, &x, h) {
                let dual = |v: &[Interval]| -> Vec<Dual> {
                    v.iter()
                        .enumerate()
                        .map(|(i, &vi)| Dual::variable(vi, i, n))
                        .collect()
                };
                let (fe, dfe, ev) = if variational {
                    let ce = coefficients(f, &dual(&e), self.order + 1);
                    let jac: IMat = ce[1].iter().map(|d| d.d.clone()).collect();
                    let l = matrix::norm_inf(&jac);
                    let u = Interval::point(h) * Interval::point(l);
                    if u.hi() < 0.5 {
                        let delta = (u / (Interval::ONE - u)).hi();
                        let ev = matrix::identity_ball(n, delta);
                        let top = &ce[self.order + 1];
                        (
                            top.iter().map(|d| d.v).collect(),
                            Some(top.iter().map(|d| d.d.clone()).collect::<IMat>()),
                            Some(ev),
                        )
                    } else {
                        h *= 0.5;
                        continue;
                    }
                } else {
                    let ce = coefficients(f, &e, self.order + 1);
                    (ce[self.order + 1].clone(), None, None)
                };
                let c: IVec = set.x.c.iter().map(|r| Interval::point(r[0])).collect();
                let fc = coefficients(f, &c, self.order);
                let dfx = coefficients(f, &dual(&x), self.order)
                    .into_iter()
                    .map(|k| k.into_iter().map(|d| d.d).collect())
                    .collect();
                return Ok(Step {
                    h,
                    start: set.clone(),
                    e,
                    fc,
                    dfx,
                    fe,
                    dfe,
                    ev,
                });
            }
            h *= 0.5;
        }
        Err(ProofError::Apriori { t: set.t })
    }

    /// Integrates `set` over a duration (steps of `h`; exact times when `h` and the
    /// duration are dyadic, and in any case enclosed by the returned set's `t`).
    pub fn integrate<F: VectorField>(
        &self,
        f: &F,
        set: &C1Set,
        duration: f64,
    ) -> Result<C1Set, ProofError> {
        let mut cur = set.clone();
        let mut elapsed = 0.0_f64;
        while elapsed < duration {
            let step = self.step(f, &cur, duration - elapsed)?;
            cur = step.advance(step.h)?;
            elapsed += step.h;
        }
        Ok(cur)
    }
}
