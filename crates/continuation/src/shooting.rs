//! Periodic orbits as fixed points of a section map, by Newton's method.
//!
//! ```text
//!     r(x0) = P^k(x0) - x0 - s = 0,        (DP - I) dx = -r,     x0 <- x0 + dx,
//! ```
//!
//! `s` the branch shift of an angle section (`2 pi k` in the angle), `DP` the
//! saltation-aware monodromy projected on the section ([`crate::section`]). As
//! `grad(g)^T DP = 0` and both `x0` and `P^k(x0)` lie on the section, every Newton step
//! stays on it. The Floquet multipliers are the eigenvalues of `DP` restricted to the
//! section's tangent space, `M = Q^T DP Q` (`Q` an orthonormal basis): the trivial
//! multiplier of the flow direction (or of the phase) is removed by the section.
//!
//! Multiple shooting through several sections is in [`crate::multishoot`].

use integrator::{
    HybridSystem, IntegrateOutcome, Integrator, Method, Settings, TangentSystem, Variational,
};

use crate::error::Error;
use crate::linalg;
use crate::section::{Section, Shot};

/// Settings of the shooting Newton iteration.
#[derive(Clone, Debug)]
pub struct ShootSettings {
    /// Integrator settings of the variational integration.
    pub integration: Settings,
    /// Number of section returns `k` (the map is `P^k`).
    pub returns: usize,
    /// Give up if the section is not reached `returns` times by this time.
    pub t_max: f64,
    /// Converged when `|r|_inf <= tol`.
    pub tol: f64,
    /// Newton iteration limit.
    pub max_iter: usize,
    /// Inner events switched off ([`Shot::with_mask`]): the orbits are then the virtual
    /// ones that ignore those obstacles. Empty by default.
    pub masked: Vec<usize>,
}

impl Default for ShootSettings {
    fn default() -> Self {
        ShootSettings {
            integration: Settings::with_tolerances(1e-12, 1e-13),
            returns: 1,
            t_max: 1e4,
            tol: 1e-10,
            max_iter: 30,
            masked: Vec::new(),
        }
    }
}

/// One evaluation of the section map and its derivative.
#[derive(Clone, Debug)]
pub struct SectionReturn {
    /// `P^k(x0)`, polished onto the section.
    pub x: Vec<f64>,
    /// Return time.
    pub t: f64,
    /// The projected monodromy `DP`, row-major `n x n`.
    pub dp: Vec<f64>,
    /// The unprojected state-transition matrix `Phi(t_k)`, row-major.
    pub phi: Vec<f64>,
    /// Per inner event: least `|dg/dt|` at its firings (infinite if none).
    pub min_rate: Vec<f64>,
    /// Per inner event: number of firings.
    pub count: Vec<usize>,
}

/// Integrates `system` with its variational equations from `x0` to the `returns`-th
/// crossing of `section`.
pub fn section_map<S: TangentSystem + Clone>(
    system: &S,
    section: &Section,
    x0: &[f64],
    set: &ShootSettings,
) -> Result<SectionReturn, Error> {
    let n = system.dim();
    if x0.len() != n {
        return Err(Error::StateLength {
            expected: n,
            got: x0.len(),
        });
    }
    crate::section::check(section, n)?;
    let shot = Shot::new(system.clone(), section.clone(), x0, set.returns).with_mask(&set.masked);
    let var = Variational::new(shot);
    let z0 = var.initial_state(x0)?;
    let mut it = Integrator::new(var, Method::Dop853, set.integration.clone(), 0.0, &z0)?;
    let out = it.integrate(set.t_max, &mut ())?;
    let reached = it.system().inner().crossed();
    let t = match out {
        IntegrateOutcome::Terminated { t } if reached >= set.returns => t,
        _ => {
            return Err(Error::NoReturn {
                reached,
                returns: set.returns,
                t_max: set.t_max,
            });
        }
    };
    let var = it.system();
    let z = it.state();
    let shot = var.inner();
    let mut x = z[..n].to_vec();
    let mut f = vec![0.0; n];
    shot.rhs(t, &x, &mut f);
    let g = section.gradient(n);
    let gf: f64 = g.iter().zip(&f).map(|(a, b)| a * b).sum();
    // The section value at the stop (the branch target has moved on: measure against the
    // crossed one).
    let gval = match section {
        Section::Angle { index, .. } => {
            let mut y = x.clone();
            section.project(&mut y);
            x[*index] - y[*index]
        }
        Section::Hyperplane { .. } => shot.section_value(&x),
    };
    let shift = gval / gf;
    for (xi, fi) in x.iter_mut().zip(&f) {
        *xi -= fi * shift;
    }
    let mut phi = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            phi[i * n + j] = var.phi(z, i, j);
        }
    }
    let mut dp = phi.clone();
    for i in 0..n {
        for j in 0..n {
            let gphi: f64 = (0..n).map(|k| g[k] * phi[k * n + j]).sum();
            dp[i * n + j] -= f[i] * gphi / gf;
        }
    }
    Ok(SectionReturn {
        x,
        t: t - shift,
        dp,
        phi,
        min_rate: shot.min_rate.clone(),
        count: shot.count.clone(),
    })
}

/// A periodic orbit: a fixed point of `P^k`.
#[derive(Clone, Debug)]
pub struct PeriodicOrbit {
    /// The point on the section.
    pub x: Vec<f64>,
    /// The period (time of `k` returns).
    pub period: f64,
    /// The last section return (at the converged point).
    pub ret: SectionReturn,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final residual `|r|_inf`.
    pub residual: f64,
}

/// The residual `r = P^k(x0) - x0 - s` of a section return.
pub fn residual(section: &Section, x0: &[f64], ret: &SectionReturn, returns: usize) -> Vec<f64> {
    let s = section.shift(x0.len(), returns);
    ret.x
        .iter()
        .zip(x0)
        .zip(&s)
        .map(|((p, x), s)| p - x - s)
        .collect()
}

/// Newton's method on `P^k(x0) = x0` from the guess `x0` (projected on the section).
pub fn find_orbit<S: TangentSystem + Clone>(
    system: &S,
    section: &Section,
    x0: &[f64],
    set: &ShootSettings,
) -> Result<PeriodicOrbit, Error> {
    newton(system, section, x0, set, false)
}

/// Newton's method with backtracking: a step is halved (up to 30 times) until the
/// residual's max norm decreases. Slower than [`find_orbit`] far from a solution's
/// neighbourhood of quadratic convergence, but it does not leap across a non-smooth
/// section map (near a grazing of rigid impacts the map has a square-root singularity
/// and full steps jump to another fixed point).
pub fn find_orbit_damped<S: TangentSystem + Clone>(
    system: &S,
    section: &Section,
    x0: &[f64],
    set: &ShootSettings,
) -> Result<PeriodicOrbit, Error> {
    newton(system, section, x0, set, true)
}

/// Newton on `(DP - I) dx = -r`, full steps or (`damped`) halved until `|r|_inf` falls.
fn newton<S: TangentSystem + Clone>(
    system: &S,
    section: &Section,
    x0: &[f64],
    set: &ShootSettings,
    damped: bool,
) -> Result<PeriodicOrbit, Error> {
    let n = system.dim();
    let inf = |r: &[f64]| r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut x = x0.to_vec();
    section.project(&mut x);
    let mut ret = section_map(system, section, &x, set)?;
    let mut r = residual(section, &x, &ret, set.returns);
    let mut norm = inf(&r);
    for iter in 0..=set.max_iter {
        if !norm.is_finite() {
            return Err(Error::NonFinite {
                name: "shooting residual",
                value: norm,
            });
        }
        if norm <= set.tol {
            return Ok(PeriodicOrbit {
                period: ret.t,
                x,
                ret,
                iterations: iter,
                residual: norm,
            });
        }
        if iter == set.max_iter {
            break;
        }
        let mut a = ret.dp.clone();
        for i in 0..n {
            a[i * n + i] -= 1.0;
        }
        let rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        let dx = linalg::solve(&a, &rhs)?;
        let mut lambda = 1.0;
        let mut next = None;
        for _ in 0..if damped { 30 } else { 1 } {
            let mut y: Vec<f64> = x.iter().zip(&dx).map(|(a, d)| a + lambda * d).collect();
            section.project(&mut y);
            match section_map(system, section, &y, set) {
                Ok(rt) => {
                    let ry = residual(section, &y, &rt, set.returns);
                    let ny = inf(&ry);
                    if !damped || ny < norm {
                        next = Some((y, rt, ry, ny));
                        break;
                    }
                }
                Err(e) if !damped => return Err(e),
                Err(_) => {}
            }
            lambda *= 0.5;
        }
        match next {
            Some(v) => (x, ret, r, norm) = v,
            None => break,
        }
    }
    Err(Error::NewtonFailed {
        iterations: set.max_iter,
        residual: norm,
    })
}

/// The section-reduced monodromy `M = Q^T DP Q`, row-major `(n-1) x (n-1)`.
pub fn reduced_monodromy(section: &Section, dp: &[f64], n: usize) -> Vec<f64> {
    let q = section.tangent_basis(n);
    reduce(&q, dp, &q, n)
}

/// `Q_to^T DP Q_from`, row-major `(n-1) x (n-1)`, of a derivative `DP` (row-major
/// `n x n`) between the tangent spaces of two sections with bases `q_from` and `q_to`
/// (row-major `n x (n-1)`, [`Section::tangent_basis`]).
pub fn reduce(q_to: &[f64], dp: &[f64], q_from: &[f64], n: usize) -> Vec<f64> {
    let m = n - 1;
    let mut out = vec![0.0; m * m];
    for a in 0..m {
        for b in 0..m {
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    s += q_to[i * m + a] * dp[i * n + j] * q_from[j * m + b];
                }
            }
            out[a * m + b] = s;
        }
    }
    out
}

/// Floquet multipliers `(re, im)` of an orbit from its projected monodromy, the trivial
/// one removed, sorted by decreasing modulus.
pub fn multipliers(section: &Section, dp: &[f64], n: usize) -> Result<Vec<(f64, f64)>, Error> {
    let m = reduced_monodromy(section, dp, n);
    linalg::eigenvalues(&m, n - 1)
}
