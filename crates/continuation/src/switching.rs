//! Branch switching at a period doubling: onto the orbit of twice the period.
//!
//! At a period doubling `(x*, p*)` of `P^k` the reduced monodromy has the eigenvector
//! `w` of the multiplier `-1`; `v = Q w` in state coordinates (`Q` the section's tangent
//! basis). The doubled orbits are fixed points of `P^{2k}`, which near `(x*, p*)` has a
//! pitchfork: both the period-one branch and the doubled branch solve
//! `P^{2k}(x) = x`. The doubled orbit at amplitude `eps` is the solution of
//!
//! ```text
//!     P^{2k}(x; p) - x - s = 0,       l . (x - x*) = eps,
//!     l = v - (v . t) t,              t = the period-one branch's unit tangent in x,
//! ```
//!
//! found by Newton from `(x* + eps v, p*)` (Jacobian `[DP^{2k} - I, F_p; l^T, 0]`). The
//! constraint is orthogonal to the period-one branch, which therefore cannot satisfy
//! it to first order: Newton lands on the doubled branch, which is checked
//! (`|P^k(x) - x - s|` far above the tolerance).

use crate::continuation::{Bifurcation, BifurcationKind, Branch, ContSettings, Family};
use crate::error::Error;
use crate::linalg;
use crate::section::Section;
use crate::shooting::{ShootSettings, reduced_monodromy, residual, section_map};

/// A starting point on the doubled branch.
#[derive(Clone, Debug)]
pub struct DoubledStart {
    /// The section point of the doubled orbit.
    pub x: Vec<f64>,
    /// Its parameter.
    pub p: f64,
    /// Section returns of the doubled orbit (`2k`).
    pub returns: usize,
    /// `|P^k(x) - x - s|_inf`: how far the point is from the period-one orbit.
    pub split: f64,
}

/// The eigenvector (state coordinates, unit length) of the reduced monodromy for the
/// multiplier nearest `-1`, by inverse iteration.
fn flip_vector(section: &Section, dp: &[f64], n: usize) -> Result<Vec<f64>, Error> {
    let m = n - 1;
    let mut a = reduced_monodromy(section, dp, n);
    for i in 0..m {
        a[i * m + i] += 1.0 + 1e-9;
    }
    let mut w = vec![1.0; m];
    for _ in 0..4 {
        w = linalg::solve(&a, &w)?;
        let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
        w.iter_mut().for_each(|v| *v /= norm);
    }
    let q = section.tangent_basis(n);
    Ok((0..n)
        .map(|i| (0..m).map(|j| q[i * m + j] * w[j]).sum())
        .collect())
}

/// Finds the doubled orbit at amplitude `eps` next to the period doubling `pd` (see the
/// module documentation). `set.returns` is the period-one orbit's `k`.
pub fn doubled_start<F: Family>(
    fam: &F,
    section: &Section,
    pd: &Bifurcation,
    eps: f64,
    set: &ShootSettings,
) -> Result<DoubledStart, Error> {
    if pd.kind != BifurcationKind::PeriodDoubling {
        return Err(Error::NotPeriodDoubling { kind: pd.kind });
    }
    if eps.is_nan() || eps == 0.0 {
        return Err(Error::InvalidSetting {
            name: "doubled-branch amplitude eps",
            value: eps,
        });
    }
    let (xs, ps) = (&pd.point.x, pd.point.p);
    let n = xs.len();
    let ret = section_map(&fam.build(ps), section, xs, set)?;
    let v = flip_vector(section, &ret.dp, n)?;
    // The constraint row: v without its component along the period-one branch.
    let tx = &pd.point.tangent[..n];
    let tn = tx.iter().map(|a| a * a).sum::<f64>().sqrt();
    let vt: f64 = if tn > 0.0 {
        v.iter().zip(tx).map(|(a, b)| a * b).sum::<f64>() / tn
    } else {
        0.0
    };
    let l: Vec<f64> = v
        .iter()
        .zip(tx)
        .map(|(a, b)| if tn > 0.0 { a - vt * b / tn } else { *a })
        .collect();
    let set2 = ShootSettings {
        returns: 2 * set.returns,
        ..set.clone()
    };
    let mut y: Vec<f64> = xs.iter().zip(&v).map(|(a, b)| a + eps * b).collect();
    section.project(&mut y);
    y.push(ps);
    let fd = 1e-6 * (1.0 + ps.abs());
    let mut last = f64::INFINITY;
    for _ in 0..=set.max_iter {
        let sys = fam.build(y[n]);
        let ret = section_map(&sys, section, &y[..n], &set2)?;
        let r = residual(section, &y[..n], &ret, set2.returns);
        let c: f64 = l
            .iter()
            .zip(y.iter().zip(xs))
            .map(|(a, (b, x))| a * (b - x))
            .sum::<f64>()
            - eps;
        let norm = r.iter().fold(c.abs(), |a, v| a.max(v.abs()));
        last = norm;
        if norm <= set.tol {
            let once = section_map(&sys, section, &y[..n], set)?;
            let split = residual(section, &y[..n], &once, set.returns)
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
            if split <= 100.0 * set.tol {
                return Err(Error::NewtonFailed {
                    iterations: 0,
                    residual: split,
                });
            }
            return Ok(DoubledStart {
                x: y[..n].to_vec(),
                p: y[n],
                returns: set2.returns,
                split,
            });
        }
        let rp = residual(
            section,
            &y[..n],
            &section_map(&fam.build(y[n] + fd), section, &y[..n], &set2)?,
            set2.returns,
        );
        let rm = residual(
            section,
            &y[..n],
            &section_map(&fam.build(y[n] - fd), section, &y[..n], &set2)?,
            set2.returns,
        );
        let m = n + 1;
        let mut a = vec![0.0; m * m];
        for i in 0..n {
            for k in 0..n {
                a[i * m + k] = ret.dp[i * n + k] - if i == k { 1.0 } else { 0.0 };
            }
            a[i * m + n] = (rp[i] - rm[i]) / (2.0 * fd);
        }
        a[n * m..n * m + n].copy_from_slice(&l);
        let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        rhs.push(-c);
        let d = linalg::solve(&a, &rhs)?;
        for (yi, di) in y.iter_mut().zip(&d) {
            *yi += di;
        }
        section.project(&mut y[..n]);
    }
    Err(Error::NewtonFailed {
        iterations: set.max_iter,
        residual: last,
    })
}

/// Switches at the period doubling `pd` onto the doubled branch (amplitude `eps`) and
/// continues it with `set` (its shooting `returns` is the period-one `k`; the doubled
/// branch uses `2k`), initially away from the bifurcation in the parameter.
pub fn continue_doubled<F: Family>(
    fam: &F,
    section: &Section,
    pd: &Bifurcation,
    eps: f64,
    set: &ContSettings,
) -> Result<(DoubledStart, Branch), Error> {
    let start = doubled_start(fam, section, pd, eps, &set.shoot)?;
    let mut set2 = set.clone();
    set2.shoot.returns = start.returns;
    let dir = if start.p >= pd.point.p { 1.0 } else { -1.0 };
    let branch = crate::continuation::continue_branch(fam, section, &start.x, start.p, dir, &set2)?;
    Ok((start, branch))
}
