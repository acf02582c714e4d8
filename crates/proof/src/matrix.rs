//! Small dense interval matrices: `(AB)ᵢⱼ ∈ Σₖ [A]ᵢₖ[B]ₖⱼ` in interval arithmetic, and
//! the enclosure of an inverse,
//!
//! ```text
//! A⁻¹ ∈ (I + [−ε, ε]) C,   E = I − C A,   δ = ‖E‖∞ < 1,   ε = δ/(1 − δ),
//! ```
//!
//! for any approximate inverse `C`: `A⁻¹ = (CA)⁻¹C = (I − E)⁻¹C` and
//! `(I − E)⁻¹ = I + Σ_{k≥1} Eᵏ`, whose tail has `‖·‖∞ ≤ δ/(1 − δ)`, which bounds every
//! entry. The floating point routines (`inverse`, `qr_q`) only choose bases and
//! preconditioners; no enclosure depends on their accuracy.

use crate::interval::Interval;
use crate::interval::arith::up;

/// An interval vector.
pub type IVec = Vec<Interval>;
/// An interval matrix, row-major.
pub type IMat = Vec<Vec<Interval>>;
/// A floating point matrix, row-major.
pub type Mat = Vec<Vec<f64>>;

/// The `n × n` identity as floating point numbers.
pub fn identity(n: usize) -> Mat {
    (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect()
}

/// The point interval matrix of `m`.
pub fn point(m: &Mat) -> IMat {
    m.iter()
        .map(|r| r.iter().map(|&x| Interval::point(x)).collect())
        .collect()
}

/// The midpoint matrix.
pub fn mid(m: &IMat) -> Mat {
    m.iter()
        .map(|r| r.iter().map(|x| x.mid()).collect())
        .collect()
}

/// `A x` in interval arithmetic.
pub fn mat_vec(a: &IMat, x: &[Interval]) -> IVec {
    a.iter()
        .map(|row| {
            row.iter()
                .zip(x)
                .fold(Interval::ZERO, |s, (&aij, &xj)| s + aij * xj)
        })
        .collect()
}

/// `A B` in interval arithmetic.
pub fn mat_mul(a: &IMat, b: &IMat) -> IMat {
    let m = b.first().map_or(0, |r| r.len());
    a.iter()
        .map(|row| {
            (0..m)
                .map(|j| {
                    row.iter()
                        .zip(b)
                        .fold(Interval::ZERO, |s, (&aik, bk)| s + aik * bk[j])
                })
                .collect()
        })
        .collect()
}

/// `A + B` in interval arithmetic.
pub fn mat_add(a: &IMat, b: &IMat) -> IMat {
    a.iter()
        .zip(b)
        .map(|(ra, rb)| ra.iter().zip(rb).map(|(&x, &y)| x + y).collect())
        .collect()
}

/// `x + y` in interval arithmetic.
pub fn vec_add(x: &[Interval], y: &[Interval]) -> IVec {
    x.iter().zip(y).map(|(&a, &b)| a + b).collect()
}

/// `x − y` in interval arithmetic.
pub fn vec_sub(x: &[Interval], y: &[Interval]) -> IVec {
    x.iter().zip(y).map(|(&a, &b)| a - b).collect()
}

/// An upper bound of `‖A‖∞ = maxᵢ Σⱼ max |Aᵢⱼ|`.
pub fn norm_inf(a: &IMat) -> f64 {
    a.iter()
        .map(|r| r.iter().fold(0.0_f64, |s, x| up(s + x.mag())))
        .fold(0.0, f64::max)
}

/// An approximate inverse by Gauss-Jordan elimination with partial pivoting; `None` for
/// a (numerically) singular matrix.
pub fn inverse(a: &Mat) -> Option<Mat> {
    let n = a.len();
    let mut m: Mat = a.clone();
    let mut inv = identity(n);
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[piv][col] == 0.0 || m[piv][col].is_nan() {
            return None;
        }
        m.swap(col, piv);
        inv.swap(col, piv);
        let p = m[col][col];
        for j in 0..n {
            m[col][j] /= p;
            inv[col][j] /= p;
        }
        for i in 0..n {
            if i != col {
                let f = m[i][col];
                for j in 0..n {
                    m[i][j] -= f * m[col][j];
                    inv[i][j] -= f * inv[col][j];
                }
            }
        }
    }
    inv.iter()
        .all(|r| r.iter().all(|x| x.is_finite()))
        .then_some(inv)
}

/// `A − C` entrywise, `C` a point matrix of the same shape.
pub fn sub_point(a: &IMat, c: &Mat) -> IMat {
    a.iter()
        .zip(c)
        .map(|(ar, cr)| {
            ar.iter()
                .zip(cr)
                .map(|(&x, &y)| x - Interval::point(y))
                .collect()
        })
        .collect()
}

/// `I − A` for a square `A`, with the identity's entries as point intervals.
pub fn identity_minus(a: &IMat) -> IMat {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| Interval::point(if i == j { 1.0 } else { 0.0 }) - a[i][j])
                .collect()
        })
        .collect()
}

/// `I + A` for a square `A`, every entry computed as `I_ij + A_ij` in interval arithmetic
/// (the off-diagonal ones as `0 + A_ij`, outward rounded like the rest).
pub fn identity_plus(a: &IMat) -> IMat {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let id = if i == j {
                        Interval::ONE
                    } else {
                        Interval::ZERO
                    };
                    id + a[i][j]
                })
                .collect()
        })
        .collect()
}

/// `I + [−r, r]ⁿˣⁿ`: the `n × n` identity with every entry widened by `±r`.
pub fn identity_ball(n: usize, r: f64) -> IMat {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let d = Interval::symmetric(r);
                    if i == j { Interval::ONE + d } else { d }
                })
                .collect()
        })
        .collect()
}

/// An enclosure of `A⁻¹` from the approximate inverse `c` (module docs); `None` unless
/// `‖I − C A‖∞ < 1` is proved.
pub fn inverse_enclosure(a: &Mat, c: &Mat) -> Option<IMat> {
    let n = a.len();
    let ci = point(c);
    let ca = mat_mul(&ci, &point(a));
    let e = identity_minus(&ca);
    let delta = norm_inf(&e);
    if delta.is_nan() || delta >= 1.0 {
        return None;
    }
    let eps = (Interval::point(delta) / (Interval::ONE - Interval::point(delta))).hi();
    let s = identity_ball(n, eps);
    Some(mat_mul(&s, &ci))
}

/// The orthogonal factor `Q` of `A = QR` by modified Gram-Schmidt on the columns; the
/// identity if a column is (numerically) dependent on the previous ones.
pub fn qr_q(a: &Mat) -> Mat {
    let n = a.len();
    let mut q: Vec<Vec<f64>> = (0..n).map(|j| (0..n).map(|i| a[i][j]).collect()).collect();
    for j in 0..n {
        for k in 0..j {
            let d: f64 = (0..n).map(|i| q[k][i] * q[j][i]).sum();
            for i in 0..n {
                q[j][i] -= d * q[k][i];
            }
        }
        let norm = q[j].iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 1e-300 || !norm.is_finite() {
            return identity(n);
        }
        for i in 0..n {
            q[j][i] /= norm;
        }
    }
    (0..n).map(|i| (0..n).map(|j| q[j][i]).collect()).collect()
}

/// A real block-diagonalising basis of `m` from its floating point eigenvectors: the
/// columns of `Q` are, for each real eigenvalue, its eigenvector, and for each pair
/// `a ± ib`, the real and imaginary parts `p, q` of the eigenvector of `a + ib`, so that
/// `m Q ≈ Q D` with `D` block-diagonal, its `2 × 2` blocks `[[a, b], [−b, a]]` (from
/// `m (p + iq) = (a + ib)(p + iq)`). Returns `Q` and the block sizes (1 or 2, in column
/// order); `None` if an eigenvector is not found. A preconditioner only: no enclosure
/// depends on its accuracy.
pub fn real_eigenbasis(m: &Mat) -> Option<(Mat, Vec<usize>)> {
    use nalgebra::{Complex, DMatrix, DVector};
    let n = m.len();
    if n == 0
        || m.iter()
            .any(|r| r.len() != n || r.iter().any(|x| !x.is_finite()))
    {
        return None;
    }
    let a = DMatrix::from_fn(n, n, |i, j| m[i][j]);
    let lambdas = a.clone().complex_eigenvalues();
    let scale = lambdas.iter().map(|l| l.norm()).fold(0.0_f64, f64::max);
    let tiny = 1e-9 * scale.max(f64::MIN_POSITIVE);
    let ac = a.map(|x| Complex::new(x, 0.0));
    let mut cols: Vec<Vec<f64>> = Vec::new();
    let mut blocks = Vec::new();
    for l in lambdas.iter() {
        if l.im < -tiny {
            continue;
        }
        let lam = if l.im.abs() <= tiny {
            Complex::new(l.re, 0.0)
        } else {
            *l
        };
        // Inverse iteration with a slightly shifted eigenvalue (an exact one is singular).
        let shift = lam + Complex::new(1e-10 * (1.0 + scale), 0.0);
        let lu = (&ac - DMatrix::identity(n, n) * shift).lu();
        let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.0));
        for _ in 0..3 {
            v = lu.solve(&v)?;
            let nv = v.norm();
            if !nv.is_finite() || nv == 0.0 {
                return None;
            }
            v /= Complex::new(nv, 0.0);
        }
        if lam.im == 0.0 {
            // A real eigenvector: rotate the phase onto the real axis.
            let k = (0..n).max_by(|&i, &j| v[i].norm().total_cmp(&v[j].norm()))?;
            let ph = v[k].conj() / Complex::new(v[k].norm(), 0.0);
            let col: Vec<f64> = (0..n).map(|i| (v[i] * ph).re).collect();
            let nc = col.iter().map(|x| x * x).sum::<f64>().sqrt();
            cols.push(col.iter().map(|x| x / nc).collect());
            blocks.push(1);
        } else {
            // Choose the phase that makes p and q orthogonal (better conditioned Q).
            let p: Vec<f64> = v.iter().map(|z| z.re).collect();
            let q: Vec<f64> = v.iter().map(|z| z.im).collect();
            let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
            let th = 0.5 * (-2.0 * dot(&p, &q)).atan2(dot(&p, &p) - dot(&q, &q));
            let (s, c) = th.sin_cos();
            let p2: Vec<f64> = (0..n).map(|i| c * p[i] - s * q[i]).collect();
            let q2: Vec<f64> = (0..n).map(|i| s * p[i] + c * q[i]).collect();
            cols.push(p2);
            cols.push(q2);
            blocks.push(2);
        }
    }
    if cols.len() != n {
        return None;
    }
    let qm: Mat = (0..n)
        .map(|i| (0..n).map(|j| cols[j][i]).collect())
        .collect();
    qm.iter()
        .all(|r| r.iter().all(|x| x.is_finite()))
        .then_some((qm, blocks))
}
