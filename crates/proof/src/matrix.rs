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
