//! One explicit Runge–Kutta step with preallocated stage buffers.
//!
//! ```text
//!     k_i = f(t + c_i h, x + h sum_{j<i} a_ij k_j),     x_new = x + h sum_j b_j k_j,
//!     e_r = sum_j w_rj k_j      (the embedded error combinations, r = 1 or r = 1, 2).
//! ```
//!
//! `k[0]` must hold `f(t, x)` on entry (first-same-as-last: after an accepted step the
//! driver copies the FSAL stage into `k[0]`). Nothing here allocates.
//!
//! Every vector is stored in chunks of [`LANES`] components, the last one padded with
//! zeros, so that the stage combinations run over whole fixed-size chunks the compiler
//! keeps in vector registers. For states of up to `MAX_FIXED_CHUNKS LANES` components
//! the number of chunks is a compile-time constant of the whole step ([`Stepper::step`]
//! dispatches once per step), so every sum is held in registers and the loops over the
//! components are unrolled. When the error estimate uses only the main stages (DOP853)
//! its combinations are summed in the same pass over the stages as `x_new`. Each
//! component is summed in the tableau's order, so the result does not depend on the
//! layout.

use crate::system::HybridSystem;
use crate::tableau::{ErrorEstimate, Tableau};

/// Components per chunk (one SSE2 register of `f64`).
pub(crate) const LANES: usize = 2;

/// Most chunks handled by the fixed-size kernels; larger states take the general path.
const MAX_FIXED_CHUNKS: usize = 8;

/// One chunk of a vector.
pub(crate) type Chunk = [f64; LANES];

/// Chunks needed for `dim` components.
pub(crate) fn n_chunks(dim: usize) -> usize {
    dim.div_ceil(LANES)
}

/// `acc += ha * kj` over `C` chunks.
#[inline(always)]
fn axpy<const C: usize>(acc: &mut [Chunk; C], ha: f64, kj: &[Chunk; C]) {
    for c in 0..C {
        for l in 0..LANES {
            acc[c][l] += ha * kj[c][l];
        }
    }
}

/// `y + sum_{(j, a) in row} (h a) k_j`, summed in the order of `row`, over `C` chunks.
#[inline(always)]
fn combine_fixed<const C: usize>(
    row: &[(usize, f64)],
    k: &[[Chunk; C]],
    y: &[Chunk; C],
    h: f64,
) -> [Chunk; C] {
    let mut acc = *y;
    for &(j, a) in row {
        axpy(&mut acc, h * a, &k[j]);
    }
    acc
}

/// The same for any number of chunks `nc`, one chunk at a time.
fn combine_any(
    row: &[(usize, f64)],
    nc: usize,
    k: &[Chunk],
    y: &[Chunk],
    h: f64,
    out: &mut [Chunk],
) {
    for c in 0..nc {
        let mut acc = y[c];
        for &(j, a) in row {
            let ha = h * a;
            let kj = &k[j * nc + c];
            for l in 0..LANES {
                acc[l] += ha * kj[l];
            }
        }
        out[c] = acc;
    }
}

/// `out = y + h sum_{(j, a) in row} a k_j` over `nc` chunks.
#[cfg(test)]
fn combine(row: &[(usize, f64)], nc: usize, k: &[Chunk], y: &[Chunk], h: f64, out: &mut [Chunk]) {
    fn fixed<const C: usize>(
        row: &[(usize, f64)],
        k: &[Chunk],
        y: &[Chunk],
        h: f64,
        out: &mut [Chunk],
    ) {
        let out: &mut [Chunk; C] = out.try_into().expect("C chunks");
        *out = combine_fixed::<C>(row, k.as_chunks().0, y.try_into().expect("C chunks"), h);
    }
    match nc {
        1 => fixed::<1>(row, k, y, h, out),
        2 => fixed::<2>(row, k, y, h, out),
        3 => fixed::<3>(row, k, y, h, out),
        4 => fixed::<4>(row, k, y, h, out),
        _ => combine_any(row, nc, k, y, h, out),
    }
}

/// One term of the last row: stage `j` with weight `b` in `x_new` and weights `w[r]` in
/// the error combinations (`use_b`, `use_w` say which are summed).
#[derive(Clone, Copy, Debug)]
struct LastTerm {
    j: usize,
    b: f64,
    w: [f64; 2],
    use_b: bool,
    use_w: bool,
}

/// Stage buffers of one method for one state dimension.
#[derive(Clone, Debug)]
pub(crate) struct Stepper {
    pub(crate) tab: &'static Tableau,
    dim: usize,
    nc: usize,
    /// Stage derivatives, stage `j` in chunks `j nc .. (j + 1) nc`.
    k: Vec<Chunk>,
    /// The nonzero coefficients `(j, a_sj)` of every row `s` of the tableau, in order;
    /// row `s` is `coef[row_start[s]..row_start[s + 1]]`.
    coef: Vec<(usize, f64)>,
    row_start: Vec<usize>,
    /// The weights `b` of `x_new` and of the error combinations, when these use only the
    /// main stages and are summed with `x_new`.
    last: Vec<LastTerm>,
    /// The error weights over all stages (FSAL included), when summed after the step.
    err_after: Vec<(usize, f64)>,
    /// Number of error combinations (1 or 2).
    n_err_rows: usize,
    /// The start state of the step.
    y: Vec<Chunk>,
    y_stage: Vec<Chunk>,
    /// The solution at the end of the last attempted step.
    y_new: Vec<Chunk>,
    /// The error combinations of the last attempted step, `e_r` in chunks
    /// `r nc .. (r + 1) nc`.
    err: Vec<Chunk>,
    /// Number of calls of `rhs` made here.
    pub(crate) rhs_evals: u64,
}

impl Stepper {
    pub(crate) fn new(tab: &'static Tableau, dim: usize) -> Self {
        let nc = n_chunks(dim);
        let mut coef = Vec::new();
        let mut row_start = vec![0];
        for row in tab.a {
            coef.extend(
                row.iter()
                    .enumerate()
                    .filter(|(_, a)| **a != 0.0)
                    .map(|(j, &a)| (j, a)),
            );
            row_start.push(coef.len());
        }
        let m = tab.n_main;
        let b = tab.a[m];
        let (mut last, mut err_after, n_err_rows) = (Vec::new(), Vec::new(), tab.error.rows());
        match tab.error {
            ErrorEstimate::Single(e) => {
                last.extend(
                    b.iter()
                        .enumerate()
                        .filter(|(_, b)| **b != 0.0)
                        .map(|(j, &b)| LastTerm {
                            j,
                            b,
                            w: [0.0; 2],
                            use_b: true,
                            use_w: false,
                        }),
                );
                err_after.extend(
                    e.iter()
                        .enumerate()
                        .filter(|(_, e)| **e != 0.0)
                        .map(|(j, &e)| (j, e)),
                );
            }
            ErrorEstimate::Dual { e5, e3 } => {
                assert!(
                    e5.len() <= m && e3.len() <= m,
                    "DOP853's estimate uses the main stages"
                );
                for j in 0..m {
                    let bj = b.get(j).copied().unwrap_or(0.0);
                    let w = [
                        e5.get(j).copied().unwrap_or(0.0),
                        e3.get(j).copied().unwrap_or(0.0),
                    ];
                    let term = LastTerm {
                        j,
                        b: bj,
                        w,
                        use_b: bj != 0.0,
                        // A stage with no weight in either estimate adds exact zeros (a
                        // non-finite stage reaches the weighted ones through the later
                        // stages).
                        use_w: w != [0.0; 2],
                    };
                    if term.use_b || term.use_w {
                        last.push(term);
                    }
                }
            }
        }
        Stepper {
            tab,
            dim,
            nc,
            k: vec![[0.0; LANES]; nc * tab.n_stages()],
            coef,
            row_start,
            last,
            err_after,
            n_err_rows,
            y: vec![[0.0; LANES]; nc],
            y_stage: vec![[0.0; LANES]; nc],
            y_new: vec![[0.0; LANES]; nc],
            err: vec![[0.0; LANES]; 2 * nc],
            rhs_evals: 0,
        }
    }

    /// Stage `j`.
    pub(crate) fn k(&self, j: usize) -> &[f64] {
        &self.k[j * self.nc..(j + 1) * self.nc].as_flattened()[..self.dim]
    }

    /// Stage `j`, mutably.
    pub(crate) fn k_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.k[j * self.nc..(j + 1) * self.nc].as_flattened_mut()[..self.dim]
    }

    /// The solution at the end of the last attempted step.
    pub(crate) fn y_new(&self) -> &[f64] {
        &self.y_new.as_flattened()[..self.dim]
    }

    /// The same in chunks.
    pub(crate) fn y_new_chunks(&self) -> &[Chunk] {
        &self.y_new
    }

    /// The start state of the last attempted step in chunks.
    pub(crate) fn y_chunks(&self) -> &[Chunk] {
        &self.y
    }

    /// Error combination `r` of the last attempted step in chunks (`r < 2` for the dual
    /// estimate, `r = 0` otherwise).
    pub(crate) fn err_chunks(&self, r: usize) -> &[Chunk] {
        debug_assert!(r < self.n_err_rows);
        &self.err[r * self.nc..(r + 1) * self.nc]
    }

    /// First same as last: the FSAL stage of the accepted step becomes `k[0]`.
    pub(crate) fn fsal(&mut self) {
        let nc = self.nc;
        let m = self.tab.n_main;
        self.k.copy_within(m * nc..(m + 1) * nc, 0);
    }

    /// Main stages, `y_new`, the FSAL stage `k[n_main] = f(t + h, y_new)` and the error
    /// combinations.
    pub(crate) fn step<S: HybridSystem + ?Sized>(&mut self, sys: &S, t: f64, y: &[f64], h: f64) {
        let dim = self.dim;
        self.y.as_flattened_mut()[..dim].copy_from_slice(y);
        match self.nc {
            1 => self.step_fixed::<S, 1>(sys, t, h),
            2 => self.step_fixed::<S, 2>(sys, t, h),
            3 => self.step_fixed::<S, 3>(sys, t, h),
            4 => self.step_fixed::<S, 4>(sys, t, h),
            5 => self.step_fixed::<S, 5>(sys, t, h),
            6 => self.step_fixed::<S, 6>(sys, t, h),
            7 => self.step_fixed::<S, 7>(sys, t, h),
            MAX_FIXED_CHUNKS => self.step_fixed::<S, MAX_FIXED_CHUNKS>(sys, t, h),
            _ => self.step_any(sys, t, h),
        }
        let nc = self.nc;
        if !self.err_after.is_empty() {
            // The estimate uses the FSAL stage: summed now, from zero, in stage order.
            for c in 0..nc {
                let mut e = [0.0; LANES];
                for &(j, w) in &self.err_after {
                    let kj = &self.k[j * nc + c];
                    for l in 0..LANES {
                        e[l] += w * kj[l];
                    }
                }
                self.err[c] = e;
            }
        }
        self.rhs_evals += self.tab.n_main as u64;
    }

    /// [`step`](Self::step) for `C` chunks, after `y` is set.
    #[inline(always)]
    fn step_fixed<S: HybridSystem + ?Sized, const C: usize>(&mut self, sys: &S, t: f64, h: f64) {
        let dim = self.dim;
        let tab = self.tab;
        let m = tab.n_main;
        let y: &[Chunk; C] = self.y[..].try_into().expect("C chunks");
        let k = self.k.as_chunks_mut::<C>().0;
        let y_stage: &mut [Chunk; C] = (&mut self.y_stage[..]).try_into().expect("C chunks");
        for s in 1..m {
            let row = &self.coef[self.row_start[s]..self.row_start[s + 1]];
            let (before, rest) = k.split_at_mut(s);
            *y_stage = combine_fixed::<C>(row, before, y, h);
            sys.rhs(
                t + tab.c[s] * h,
                &y_stage.as_flattened()[..dim],
                &mut rest[0].as_flattened_mut()[..dim],
            );
        }
        // x_new and the error combinations in one pass over the stages.
        let mut acc = *y;
        let mut e = [[[0.0; LANES]; C]; 2];
        for term in &self.last {
            let kj = &k[term.j];
            if term.use_b {
                axpy(&mut acc, h * term.b, kj);
            }
            if term.use_w {
                axpy(&mut e[0], term.w[0], kj);
                axpy(&mut e[1], term.w[1], kj);
            }
        }
        let y_new: &mut [Chunk; C] = (&mut self.y_new[..]).try_into().expect("C chunks");
        *y_new = acc;
        self.err[..C].copy_from_slice(&e[0]);
        self.err[C..2 * C].copy_from_slice(&e[1]);
        sys.rhs(
            t + h,
            &y_new.as_flattened()[..dim],
            &mut k[m].as_flattened_mut()[..dim],
        );
    }

    /// [`step`](Self::step) for any number of chunks, after `y` is set.
    fn step_any<S: HybridSystem + ?Sized>(&mut self, sys: &S, t: f64, h: f64) {
        let (nc, dim) = (self.nc, self.dim);
        let m = self.tab.n_main;
        for s in 1..m {
            self.stage(sys, s, t, h);
        }
        for c in 0..nc {
            let mut acc = self.y[c];
            let mut e = [[0.0; LANES]; 2];
            for term in &self.last {
                let kj = &self.k[term.j * nc + c];
                for l in 0..LANES {
                    if term.use_b {
                        acc[l] += (h * term.b) * kj[l];
                    }
                    if term.use_w {
                        e[0][l] += term.w[0] * kj[l];
                        e[1][l] += term.w[1] * kj[l];
                    }
                }
            }
            self.y_new[c] = acc;
            self.err[c] = e[0];
            self.err[nc + c] = e[1];
        }
        let (_, rest) = self.k.split_at_mut(m * nc);
        sys.rhs(
            t + h,
            &self.y_new.as_flattened()[..dim],
            &mut rest[..nc].as_flattened_mut()[..dim],
        );
    }

    /// Stage `s` from the stages before it: `k_s = f(t + c_s h, y + h sum_j a_sj k_j)`.
    fn stage<S: HybridSystem + ?Sized>(&mut self, sys: &S, s: usize, t: f64, h: f64) {
        let (nc, dim) = (self.nc, self.dim);
        let row = &self.coef[self.row_start[s]..self.row_start[s + 1]];
        let (before, rest) = self.k.split_at_mut(s * nc);
        combine_any(row, nc, before, &self.y, h, &mut self.y_stage);
        sys.rhs(
            t + self.tab.c[s] * h,
            &self.y_stage.as_flattened()[..dim],
            &mut rest[..nc].as_flattened_mut()[..dim],
        );
    }

    /// The extra stages needed by the dense output (none for DOPRI5), after
    /// [`step`](Self::step) from the same start.
    pub(crate) fn extra_stages<S: HybridSystem + ?Sized>(&mut self, sys: &S, t: f64, h: f64) {
        for s in self.tab.n_main + 1..self.tab.n_dense_stages() {
            self.stage(sys, s, t, h);
            self.rhs_evals += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed-size kernels and the general one agree bit for bit with the plain sum.
    #[test]
    fn kernels_agree_with_the_plain_sum() {
        for dim in 1..=21 {
            let nc = n_chunks(dim);
            let n_stages = 5;
            let mut k = vec![[0.0; LANES]; nc * n_stages];
            let mut y = vec![[0.0; LANES]; nc];
            for i in 0..dim {
                y[i / LANES][i % LANES] = (i as f64 * 0.37).sin();
                for j in 0..n_stages {
                    k[j * nc + i / LANES][i % LANES] = ((i * 7 + j * 3) as f64 * 0.11).cos();
                }
            }
            let row = [(0, 0.3), (2, -1.7), (3, 1e-3), (4, 2.5)];
            let h = 0.0123;
            let mut out = vec![[0.0; LANES]; nc];
            combine(&row, nc, &k, &y, h, &mut out);
            let mut any = vec![[0.0; LANES]; nc];
            combine_any(&row, nc, &k, &y, h, &mut any);
            for i in 0..dim {
                let mut v = y[i / LANES][i % LANES];
                for &(j, a) in &row {
                    v += (h * a) * k[j * nc + i / LANES][i % LANES];
                }
                assert_eq!(
                    out[i / LANES][i % LANES].to_bits(),
                    v.to_bits(),
                    "dim {dim}"
                );
                assert_eq!(
                    any[i / LANES][i % LANES].to_bits(),
                    v.to_bits(),
                    "dim {dim}"
                );
            }
        }
    }
}
