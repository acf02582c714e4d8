//! Multiple shooting: a periodic orbit through `m` sections `S_1 .. S_m`.
//!
//! ```text
//!     r_j = P_j(x_j) - x_{j+1} = 0,      j = 1..m,   x_{m+1} = x_1,
//!     [ DP_1  -I              ]
//!     [       DP_2  -I        ]  dX = -r,
//!     [ -I          ...  DP_m ]
//! ```
//!
//! `P_j` the map from `S_j` to the next crossing of `S_{j+1}` and `DP_j` its projected,
//! saltation-aware derivative. An angle section's component of `r_j` is wrapped to
//! `(-pi, pi]`. Each segment is short, so an unstable orbit's segments stay close to it
//! and the Newton matrix is far better conditioned than `DP - I` of single shooting.
//! The multipliers are those of the cyclic product `DP_m ... DP_1`, formed from the
//! section-reduced factors `M_j = Q_{j+1}^T DP_j Q_j` ((n-1)x(n-1), well scaled), then
//! one eigenvalue solve. (For very unstable orbits the periodic Schur decomposition of
//! the factors would avoid forming the product at all; not needed at these sizes.)

use std::f64::consts::PI;

use integrator::TangentSystem;

use crate::error::Error;
use crate::linalg;
use crate::section::Section;
use crate::shooting::{SectionReturn, ShootSettings, reduce, section_map};

/// A multiple-shooting solution.
#[derive(Clone, Debug)]
pub struct MultiOrbit {
    /// The points `x_j` on the sections.
    pub points: Vec<Vec<f64>>,
    /// The segment returns at the solution.
    pub segments: Vec<SectionReturn>,
    /// The period (sum of segment times).
    pub period: f64,
    /// Floquet multipliers `(re, im)`, decreasing modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// Newton iterations.
    pub iterations: usize,
}

fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI { r - 2.0 * PI } else { r }
}

/// Newton on the multiple-shooting equations from the guesses `x[j]` on `sections[j]`
/// (`set.returns` is ignored: each segment ends at its next section's first crossing).
pub fn find_multi_orbit<S: TangentSystem + Clone>(
    system: &S,
    sections: &[Section],
    guess: &[Vec<f64>],
    set: &ShootSettings,
) -> Result<MultiOrbit, Error> {
    let m = sections.len();
    let n = system.dim();
    if m == 0 || guess.len() != m {
        return Err(Error::StateLength {
            expected: m,
            got: guess.len(),
        });
    }
    let seg = ShootSettings {
        returns: 1,
        ..set.clone()
    };
    let mut xs: Vec<Vec<f64>> = guess.to_vec();
    for (x, s) in xs.iter_mut().zip(sections) {
        s.project(x);
    }
    let mut last = f64::INFINITY;
    for iter in 0..=set.max_iter {
        let mut rets = Vec::with_capacity(m);
        let mut r = vec![0.0; m * n];
        for j in 0..m {
            let next = &sections[(j + 1) % m];
            let ret = section_map(system, next, &xs[j], &seg)?;
            for i in 0..n {
                r[j * n + i] = ret.x[i] - xs[(j + 1) % m][i];
            }
            if let Section::Angle { index, .. } = next {
                r[j * n + index] = wrap(r[j * n + index]);
            }
            rets.push(ret);
        }
        let norm = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if !norm.is_finite() {
            return Err(Error::NonFinite {
                name: "multiple-shooting residual",
                value: norm,
            });
        }
        last = norm;
        if norm <= set.tol {
            let multipliers = cyclic_multipliers(sections, &rets, n)?;
            return Ok(MultiOrbit {
                period: rets.iter().map(|r| r.t).sum(),
                points: xs,
                segments: rets,
                multipliers,
                iterations: iter,
            });
        }
        let dim = m * n;
        let mut a = vec![0.0; dim * dim];
        for j in 0..m {
            let k = (j + 1) % m;
            for i in 0..n {
                for c in 0..n {
                    a[(j * n + i) * dim + j * n + c] += rets[j].dp[i * n + c];
                }
                a[(j * n + i) * dim + k * n + i] -= 1.0;
            }
        }
        let rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        let dx = linalg::solve(&a, &rhs)?;
        for j in 0..m {
            for i in 0..n {
                xs[j][i] += dx[j * n + i];
            }
            sections[j].project(&mut xs[j]);
        }
    }
    Err(Error::NewtonFailed {
        iterations: set.max_iter,
        residual: last,
    })
}

/// Multipliers of the cycle from the segments' projected derivatives: the product of
/// the reduced factors `Q_{j+1}^T DP_j Q_j`.
pub fn cyclic_multipliers(
    sections: &[Section],
    segments: &[SectionReturn],
    n: usize,
) -> Result<Vec<(f64, f64)>, Error> {
    let m = sections.len();
    let r = n - 1;
    let qs: Vec<Vec<f64>> = sections.iter().map(|s| s.tangent_basis(n)).collect();
    let mut prod = vec![0.0; r * r];
    for i in 0..r {
        prod[i * r + i] = 1.0;
    }
    for j in 0..m {
        let f = reduce(&qs[(j + 1) % m], &segments[j].dp, &qs[j], n);
        prod = linalg::matmul(&f, &prod, r);
    }
    linalg::eigenvalues(&prod, r)
}
