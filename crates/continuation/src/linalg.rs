//! Small dense linear algebra through faer, sequentially: every faer call is given
//! `Par::Seq` (faer's global parallelism setting is never read nor written).
//!
//! `A x = b` by LU with partial pivoting; eigenvalues `A v = lambda v` by the QR algorithm.
//! Matrices are row-major `Vec<f64>` at this crate's boundary.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve as lu_solve};
use faer::perm::PermRef;
use faer::{Conj, Mat, Par};

use crate::error::Error;

/// The parallelism of every faer call of this crate.
const PAR: Par = Par::Seq;

fn to_mat(a: &[f64], n: usize) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| a[i * n + j])
}

/// Solves `A x = b` for a row-major `n x n` matrix `A`.
pub fn solve(a: &[f64], b: &[f64]) -> Result<Vec<f64>, Error> {
    let n = b.len();
    let mut lu = to_mat(a, n);
    let mut fwd = vec![0usize; n];
    let mut bwd = vec![0usize; n];
    factor::lu_in_place(
        lu.as_mut(),
        &mut fwd,
        &mut bwd,
        PAR,
        MemStack::new(&mut MemBuffer::new(
            factor::lu_in_place_scratch::<usize, f64>(n, n, PAR, Default::default()),
        )),
        Default::default(),
    );
    // The factors apart, as faer's own solver keeps them: L unit lower, U upper.
    let l = Mat::from_fn(n, n, |i, j| match i.cmp(&j) {
        std::cmp::Ordering::Greater => lu[(i, j)],
        std::cmp::Ordering::Equal => 1.0,
        std::cmp::Ordering::Less => 0.0,
    });
    let u = Mat::from_fn(n, n, |i, j| if i <= j { lu[(i, j)] } else { 0.0 });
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
    let perm = PermRef::new_checked(&fwd, &bwd, n);
    let mut x = Mat::from_fn(n, 1, |i, _| b[i]);
    lu_solve::solve_in_place_with_conj(
        l.as_ref(),
        u.as_ref(),
        perm,
        Conj::No,
        x.as_mut(),
        PAR,
        MemStack::new(&mut MemBuffer::new(lu_solve::solve_in_place_scratch::<
            usize,
            f64,
        >(n, 1, PAR))),
    );
    Ok((0..n).map(|i| x[(i, 0)]).collect())
}

/// Eigenvalues `(re, im)` of a row-major `n x n` matrix, sorted by decreasing modulus
/// (ties by decreasing imaginary part).
pub fn eigenvalues(a: &[f64], n: usize) -> Result<Vec<(f64, f64)>, Error> {
    if n == 0 {
        return Ok(Vec::new());
    }
    let m = to_mat(a, n);
    let mut re = Diag::<f64>::zeros(n);
    let mut im = Diag::<f64>::zeros(n);
    let no = faer::linalg::evd::ComputeEigenvectors::No;
    faer::linalg::evd::evd_real(
        m.as_ref(),
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        PAR,
        MemStack::new(&mut MemBuffer::new(faer::linalg::evd::evd_scratch::<f64>(
            n,
            no,
            no,
            PAR,
            Default::default(),
        ))),
        Default::default(),
    )
    .map_err(|_| Error::Eigen { dim: n })?;
    let mut out: Vec<(f64, f64)> = re
        .column_vector()
        .iter()
        .zip(im.column_vector().iter())
        .map(|(r, i)| (*r, *i))
        .collect();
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
