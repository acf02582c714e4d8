//! Small dense linear algebra through faer, sequentially (`Par::Seq`).
//!
//! `A x = b` by LU with partial pivoting; eigenvalues `A v = lambda v` by the QR algorithm.
//! Matrices are row-major `Vec<f64>` at this crate's boundary.

use faer::{Mat, Par};

use crate::error::Error;

fn seq() {
    faer::set_global_parallelism(Par::Seq);
}

fn to_mat(a: &[f64], n: usize) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| a[i * n + j])
}

/// Solves `A x = b` for a row-major `n x n` matrix `A`.
pub fn solve(a: &[f64], b: &[f64]) -> Result<Vec<f64>, Error> {
    seq();
    let n = b.len();
    let m = to_mat(a, n);
    let lu = m.partial_piv_lu();
    let u = lu.U();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        let d = u[(i, i)].abs();
        lo = lo.min(d);
        hi = hi.max(d);
    }
    let ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    if ratio.is_nan() || ratio <= 1e-14 {
        return Err(Error::Singular { ratio });
    }
    let rhs = Mat::from_fn(n, 1, |i, _| b[i]);
    use faer::linalg::solvers::Solve;
    let x = lu.solve(&rhs);
    Ok((0..n).map(|i| x[(i, 0)]).collect())
}

/// Eigenvalues `(re, im)` of a row-major `n x n` matrix, sorted by decreasing modulus
/// (ties by decreasing imaginary part).
pub fn eigenvalues(a: &[f64], n: usize) -> Result<Vec<(f64, f64)>, Error> {
    seq();
    if n == 0 {
        return Ok(Vec::new());
    }
    let m = to_mat(a, n);
    let ev = m.eigenvalues().map_err(|_| Error::Eigen { dim: n })?;
    let mut out: Vec<(f64, f64)> = ev.iter().map(|c| (c.re, c.im)).collect();
    out.sort_by(|p, q| {
        let (mp, mq) = (p.0.hypot(p.1), q.0.hypot(q.1));
        mq.total_cmp(&mp).then(q.1.total_cmp(&p.1))
    });
    Ok(out)
}

/// `C = A B` for row-major `n x n` matrices.
pub fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            for j in 0..n {
                c[i * n + j] += aik * b[k * n + j];
            }
        }
    }
    c
}
