//! Pseudo-arclength continuation of periodic orbits in a parameter `p`.
//!
//! ```text
//!     F(x, p) = P^k(x; p) - x - s = 0,
//!     predictor:  y_pred = y_j + h tau_j,    [F_x  F_p] tau = 0,  |tau| = 1,
//!     corrector:  F(y) = 0,  tau_j . (y - y_pred) = 0      (Newton, Jacobian [F_x F_p; tau^T]),
//! ```
//!
//! `F_x = DP - I` (saltation-aware), `F_p` by central differences. Bifurcation test
//! functions on the reduced multipliers `lambda_i`:
//!
//! ```text
//!     fold:             tau_p  (the parameter component of the tangent; also det(M - I)),
//!     period doubling:  det(M + I) = prod (lambda_i + 1),
//!     Neimark-Sacker:   prod_{i<j} (lambda_i lambda_j - 1)   (real part),
//!     grazing:          min over impacts of |dg/dt|  (normal velocity -> 0).
//! ```
//!
//! A sign change between two branch points is located by the Illinois (regula falsi)
//! method in the arclength, re-correcting at each trial point.

use integrator::{HybridSystem, TangentSystem};

use crate::error::Error;
use crate::linalg;
use crate::section::Section;
use crate::shooting::{self, SectionReturn, ShootSettings, multipliers, residual, section_map};

/// A family of systems with one parameter.
pub trait Family {
    /// The system type.
    type System: TangentSystem + Clone;
    /// The system at parameter value `p`.
    fn build(&self, p: f64) -> Self::System;
}

/// Continuation settings.
#[derive(Clone, Debug)]
pub struct ContSettings {
    /// Shooting settings (the corrector uses `tol` and `max_iter`).
    pub shoot: ShootSettings,
    /// Initial arclength step.
    pub h0: f64,
    /// Smallest step.
    pub h_min: f64,
    /// Largest step.
    pub h_max: f64,
    /// Number of steps.
    pub steps: usize,
    /// Stop when the parameter leaves `[p_min, p_max]`.
    pub p_min: f64,
    /// See `p_min`.
    pub p_max: f64,
    /// Relative step of the central difference for `F_p`.
    pub fd_step: f64,
    /// Locate bifurcations to this arclength.
    pub locate_tol: f64,
    /// Stop when a grazing test value falls below this.
    pub graze_stop: f64,
}

impl Default for ContSettings {
    fn default() -> Self {
        ContSettings {
            shoot: ShootSettings::default(),
            h0: 0.01,
            h_min: 1e-8,
            h_max: 0.1,
            steps: 200,
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            fd_step: 1e-6,
            locate_tol: 1e-10,
            graze_stop: 0.0,
        }
    }
}

/// One point of a branch.
#[derive(Clone, Debug)]
pub struct BranchPoint {
    /// The state on the section.
    pub x: Vec<f64>,
    /// The parameter.
    pub p: f64,
    /// The unit tangent `(tau_x, tau_p)`.
    pub tangent: Vec<f64>,
    /// The period.
    pub period: f64,
    /// Floquet multipliers `(re, im)`.
    pub multipliers: Vec<(f64, f64)>,
    /// Test functions `[fold, period doubling, Neimark-Sacker, grazing]`.
    pub tests: [f64; 4],
}

/// Kinds of detected points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BifurcationKind {
    /// Turning point in the parameter, a multiplier through `+1`.
    Fold,
    /// A multiplier through `-1`.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    NeimarkSacker,
    /// An impact's normal velocity reaching zero (located by extrapolation).
    Grazing,
}

/// A located bifurcation.
#[derive(Clone, Debug)]
pub struct Bifurcation {
    /// Its kind.
    pub kind: BifurcationKind,
    /// The branch point at the location.
    pub point: BranchPoint,
}

/// A computed branch.
#[derive(Clone, Debug, Default)]
pub struct Branch {
    /// The points in order.
    pub points: Vec<BranchPoint>,
    /// The located bifurcations in order.
    pub bifurcations: Vec<Bifurcation>,
}

struct Ctx<'a, F: Family> {
    fam: &'a F,
    section: &'a Section,
    set: &'a ContSettings,
    n: usize,
}

impl<F: Family> Ctx<'_, F> {
    fn eval(&self, x: &[f64], p: f64) -> Result<(Vec<f64>, SectionReturn), Error> {
        let sys = self.fam.build(p);
        let ret = section_map(&sys, self.section, x, &self.set.shoot)?;
        Ok((residual(self.section, x, &ret, self.set.shoot.returns), ret))
    }

    fn fp(&self, x: &[f64], p: f64) -> Result<Vec<f64>, Error> {
        let h = self.set.fd_step * (1.0 + p.abs());
        let (a, _) = self.eval(x, p + h)?;
        let (b, _) = self.eval(x, p - h)?;
        Ok(a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect())
    }

    /// `[F_x F_p]`, row-major `n x (n+1)`.
    fn jac(&self, ret: &SectionReturn, fp: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut j = vec![0.0; n * (n + 1)];
        for i in 0..n {
            for k in 0..n {
                j[i * (n + 1) + k] = ret.dp[i * n + k] - if i == k { 1.0 } else { 0.0 };
            }
            j[i * (n + 1) + n] = fp[i];
        }
        j
    }

    fn tangent(&self, jac: &[f64], prev: &[f64]) -> Result<Vec<f64>, Error> {
        let m = self.n + 1;
        let mut a = jac.to_vec();
        a.extend_from_slice(prev);
        let mut rhs = vec![0.0; m];
        rhs[m - 1] = 1.0;
        let t = linalg::solve(&a, &rhs)?;
        let nt = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        let sgn = if t.iter().zip(prev).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
            -1.0
        } else {
            1.0
        };
        Ok(t.iter().map(|v| sgn * v / nt).collect())
    }

    /// Newton on `F = 0, tau.(y - y_pred) = 0`; returns the point and iterations.
    fn correct(&self, ypred: &[f64], tau: &[f64]) -> Result<(BranchPoint, usize), Error> {
        let n = self.n;
        let mut y = ypred.to_vec();
        self.section.project(&mut y[..n]);
        let shoot = &self.set.shoot;
        let mut last = f64::INFINITY;
        for iter in 0..=shoot.max_iter {
            let (r, ret) = self.eval(&y[..n], y[n])?;
            let c: f64 = tau
                .iter()
                .zip(y.iter().zip(ypred))
                .map(|(t, (a, b))| t * (a - b))
                .sum();
            let norm = r.iter().fold(c.abs(), |a, v| a.max(v.abs()));
            last = norm;
            let fp = self.fp(&y[..n], y[n])?;
            let jac = self.jac(&ret, &fp);
            if norm <= shoot.tol {
                let tangent = self.tangent(&jac, tau)?;
                let pt = self.point(y, tangent, &ret)?;
                return Ok((pt, iter));
            }
            let mut a = jac.clone();
            a.extend_from_slice(tau);
            let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
            rhs.push(-c);
            let d = linalg::solve(&a, &rhs)?;
            for (yi, di) in y.iter_mut().zip(&d) {
                *yi += di;
            }
            self.section.project(&mut y[..n]);
        }
        Err(Error::NewtonFailed {
            iterations: shoot.max_iter,
            residual: last,
        })
    }

    fn point(
        &self,
        y: Vec<f64>,
        tangent: Vec<f64>,
        ret: &SectionReturn,
    ) -> Result<BranchPoint, Error> {
        let n = self.n;
        let mu = multipliers(self.section, &ret.dp, n)?;
        let tests = test_functions(&mu, tangent[n], ret);
        Ok(BranchPoint {
            p: y[n],
            x: y[..n].to_vec(),
            tangent,
            period: ret.t,
            multipliers: mu,
            tests,
        })
    }
}

/// The test functions `[fold, PD, NS, grazing]` from multipliers, the parameter
/// component of the tangent and a section return.
pub fn test_functions(mu: &[(f64, f64)], tau_p: f64, ret: &SectionReturn) -> [f64; 4] {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let mut pd = (1.0, 0.0);
    for &l in mu {
        pd = mul(pd, (l.0 + 1.0, l.1));
    }
    let mut ns = (1.0, 0.0);
    for i in 0..mu.len() {
        for j in i + 1..mu.len() {
            let l = mul(mu[i], mu[j]);
            ns = mul(ns, (l.0 - 1.0, l.1));
        }
    }
    let graze = ret
        .min_rate
        .iter()
        .zip(&ret.count)
        .filter(|(_, c)| **c > 0)
        .fold(f64::INFINITY, |a, (r, _)| a.min(*r));
    [tau_p, pd.0, ns.0, graze]
}

/// Continues the orbit through `x0` at `p0` (refined first by Newton) with
/// pseudo-arclength steps, initial direction of increasing (`direction = 1`) or
/// decreasing (`-1`) parameter; locates folds, period doublings and Neimark-Sacker
/// points on the way.
pub fn continue_branch<F: Family>(
    fam: &F,
    section: &Section,
    x0: &[f64],
    p0: f64,
    direction: f64,
    set: &ContSettings,
) -> Result<Branch, Error> {
    if set.h0.is_nan()
        || set.h0 <= 0.0
        || set.h_min.is_nan()
        || set.h_min <= 0.0
        || set.h_max < set.h0
    {
        return Err(Error::InvalidSetting {
            name: "h0",
            value: set.h0,
        });
    }
    let sys = fam.build(p0);
    let n = sys.dim();
    let orbit = shooting::find_orbit(&sys, section, x0, &set.shoot)?;
    let ctx = Ctx {
        fam,
        section,
        set,
        n,
    };
    let mut prev = vec![0.0; n + 1];
    prev[n] = direction.signum();
    let fp = ctx.fp(&orbit.x, p0)?;
    let jac = ctx.jac(&orbit.ret, &fp);
    let tangent = ctx.tangent(&jac, &prev)?;
    let mut y = orbit.x.clone();
    y.push(p0);
    let first = ctx.point(y, tangent, &orbit.ret)?;
    let mut branch = Branch {
        points: vec![first],
        bifurcations: Vec::new(),
    };
    let mut h = set.h0;
    let mut steps = 0;
    while steps < set.steps {
        let cur = branch.points.last().unwrap().clone();
        let mut ycur = cur.x.clone();
        ycur.push(cur.p);
        let ypred: Vec<f64> = ycur
            .iter()
            .zip(&cur.tangent)
            .map(|(a, t)| a + h * t)
            .collect();
        match ctx.correct(&ypred, &cur.tangent) {
            Ok((pt, iters)) => {
                for (k, kind) in [
                    (0, BifurcationKind::Fold),
                    (1, BifurcationKind::PeriodDoubling),
                    (2, BifurcationKind::NeimarkSacker),
                ] {
                    let (a, b) = (cur.tests[k], pt.tests[k]);
                    if a * b < 0.0 {
                        let loc = locate(&ctx, &cur, h, k)?;
                        branch.bifurcations.push(Bifurcation { kind, point: loc });
                    }
                }
                let stop = pt.p < set.p_min || pt.p > set.p_max || pt.tests[3] < set.graze_stop;
                branch.points.push(pt);
                steps += 1;
                if stop {
                    break;
                }
                if iters <= 3 {
                    h = (h * 1.5).min(set.h_max);
                }
            }
            Err(_) => {
                h *= 0.5;
                if h < set.h_min {
                    return Err(Error::StepTooSmall {
                        step: h,
                        min: set.h_min,
                        parameter: cur.p,
                    });
                }
            }
        }
    }
    Ok(branch)
}

/// Illinois on the arclength `s in (0, h)` from `cur` along its tangent for test `k`.
fn locate<F: Family>(
    ctx: &Ctx<F>,
    cur: &BranchPoint,
    h: f64,
    k: usize,
) -> Result<BranchPoint, Error> {
    let mut y0 = cur.x.clone();
    y0.push(cur.p);
    let at = |s: f64| -> Result<BranchPoint, Error> {
        let yp: Vec<f64> = y0
            .iter()
            .zip(&cur.tangent)
            .map(|(a, t)| a + s * t)
            .collect();
        Ok(ctx.correct(&yp, &cur.tangent)?.0)
    };
    let (mut a, mut fa) = (0.0, cur.tests[k]);
    let mut pb = at(h)?;
    let (mut b, mut fb) = (h, pb.tests[k]);
    if fa * fb > 0.0 {
        return Err(Error::NoBracket { a: fa, b: fb });
    }
    for _ in 0..60 {
        if (b - a).abs() <= ctx.set.locate_tol {
            break;
        }
        let s = (a * fb - b * fa) / (fb - fa);
        let pt = at(s)?;
        let fs = pt.tests[k];
        if fs * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = s;
        fb = fs;
        pb = pt;
        if fs == 0.0 {
            break;
        }
    }
    Ok(pb)
}
