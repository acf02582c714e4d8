//! One explicit Runge–Kutta step with preallocated stage buffers.
//!
//! ```text
//!     k_i = f(t + c_i h, x + h sum_{j<i} a_ij k_j),     x_new = x + h sum_j b_j k_j.
//! ```
//!
//! `k[0]` must hold `f(t, x)` on entry (first-same-as-last: after an accepted step the
//! driver copies the FSAL stage into `k[0]`). Nothing here allocates.
//!
//! Every vector is stored in chunks of [`LANES`] components, the last one padded with
//! zeros, so that the stage combinations run over whole fixed-size chunks the compiler
//! keeps in vector registers. For states of up to `4 LANES` components the number of
//! chunks is a compile-time constant of the kernel ([`combine`]), which then holds the
//! whole sum in registers. Each component is summed in the tableau's order, so the
//! result does not depend on the layout.

use crate::system::HybridSystem;
use crate::tableau::Tableau;

/// Components per chunk.
pub(crate) const LANES: usize = 4;

/// One chunk of a vector.
pub(crate) type Chunk = [f64; LANES];

/// Chunks needed for `dim` components.
pub(crate) fn n_chunks(dim: usize) -> usize {
    dim.div_ceil(LANES)
}

/// `out = y + sum_{(j, a) in row} (h a) k_j`, summed in the order of `row`, over `C`
/// chunks (`k` holds the stages `C` chunks apart).
#[inline(always)]
fn combine_fixed<const C: usize>(
    row: &[(usize, f64)],
    k: &[Chunk],
    y: &[Chunk],
    h: f64,
    out: &mut [Chunk],
) {
    let y: &[Chunk; C] = y.try_into().expect("C chunks");
    let mut acc = *y;
    for &(j, a) in row {
        let ha = h * a;
        let kj: &[Chunk; C] = k[j * C..(j + 1) * C].try_into().expect("C chunks");
        for c in 0..C {
            for l in 0..LANES {
                acc[c][l] += ha * kj[c][l];
            }
        }
    }
    let out: &mut [Chunk; C] = out.try_into().expect("C chunks");
    *out = acc;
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
#[inline]
pub(crate) fn combine(
    row: &[(usize, f64)],
    nc: usize,
    k: &[Chunk],
    y: &[Chunk],
    h: f64,
    out: &mut [Chunk],
) {
    match nc {
        1 => combine_fixed::<1>(row, k, y, h, out),
        2 => combine_fixed::<2>(row, k, y, h, out),
        3 => combine_fixed::<3>(row, k, y, h, out),
        4 => combine_fixed::<4>(row, k, y, h, out),
        _ => combine_any(row, nc, k, y, h, out),
    }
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
    /// The start state of the step.
    y: Vec<Chunk>,
    y_stage: Vec<Chunk>,
    /// The solution at the end of the last attempted step.
    y_new: Vec<Chunk>,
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
        Stepper {
            tab,
            dim,
            nc,
            k: vec![[0.0; LANES]; nc * tab.n_stages()],
            coef,
            row_start,
            y: vec![[0.0; LANES]; nc],
            y_stage: vec![[0.0; LANES]; nc],
            y_new: vec![[0.0; LANES]; nc],
            rhs_evals: 0,
        }
    }

    /// Chunks per vector.
    pub(crate) fn n_chunks(&self) -> usize {
        self.nc
    }

    /// Stage `j`.
    pub(crate) fn k(&self, j: usize) -> &[f64] {
        &self.k[j * self.nc..(j + 1) * self.nc].as_flattened()[..self.dim]
    }

    /// Stage `j`, mutably.
    pub(crate) fn k_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.k[j * self.nc..(j + 1) * self.nc].as_flattened_mut()[..self.dim]
    }

    /// All stages in chunks, stage `j` from chunk `j n_chunks()`.
    pub(crate) fn k_chunks(&self) -> &[Chunk] {
        &self.k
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

    /// First same as last: the FSAL stage of the accepted step becomes `k[0]`.
    pub(crate) fn fsal(&mut self) {
        let nc = self.nc;
        let m = self.tab.n_main;
        self.k.copy_within(m * nc..(m + 1) * nc, 0);
    }

    /// Stage `s` from the stages before it: `k_s = f(t + c_s h, y + h sum_j a_sj k_j)`.
    fn stage<S: HybridSystem + ?Sized>(&mut self, sys: &S, s: usize, t: f64, h: f64) {
        let (nc, dim) = (self.nc, self.dim);
        let row = &self.coef[self.row_start[s]..self.row_start[s + 1]];
        let (before, rest) = self.k.split_at_mut(s * nc);
        combine(row, nc, before, &self.y, h, &mut self.y_stage);
        sys.rhs(
            t + self.tab.c[s] * h,
            &self.y_stage.as_flattened()[..dim],
            &mut rest[..nc].as_flattened_mut()[..dim],
        );
    }

    /// Main stages, `y_new`, and the FSAL stage `k[n_main] = f(t + h, y_new)`.
    pub(crate) fn step<S: HybridSystem + ?Sized>(&mut self, sys: &S, t: f64, y: &[f64], h: f64) {
        let (nc, dim) = (self.nc, self.dim);
        self.y.as_flattened_mut()[..dim].copy_from_slice(y);
        let tab = self.tab;
        for s in 1..tab.n_main {
            self.stage(sys, s, t, h);
        }
        let m = tab.n_main;
        let row = &self.coef[self.row_start[m]..self.row_start[m + 1]];
        let (before, rest) = self.k.split_at_mut(m * nc);
        combine(row, nc, before, &self.y, h, &mut self.y_new);
        sys.rhs(
            t + h,
            &self.y_new.as_flattened()[..dim],
            &mut rest[..nc].as_flattened_mut()[..dim],
        );
        self.rhs_evals += m as u64;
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
