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
//! keeps in vector registers. For the methods on offer ([`ConstTableau`]) and states of
//! up to `MAX_FIXED_CHUNKS LANES` components, both the coefficients and the number of
//! chunks are compile-time constants of the whole step ([`Stepper::step`] dispatches once
//! per step): the sums are unrolled, the zero coefficients dropped, and every
//! combination held in registers. When the error estimate uses only the main stages
//! (DOP853) its combinations are summed in the same pass over the stages as `x_new`.
//! Each component is summed in the tableau's order, skipping zero coefficients, on every
//! path, so the result does not depend on the path or the layout.

use crate::system::HybridSystem;
use crate::tableau::{ErrorEstimate, Tableau, dop853, dopri5};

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

/// A tableau known at compile time, for the specialised step.
pub(crate) trait ConstTableau {
    /// The coefficients.
    const TAB: Tableau;
}

/// DOP853 at compile time.
pub(crate) struct Dop853;

impl ConstTableau for Dop853 {
    const TAB: Tableau = dop853::TABLEAU;
}

/// DOPRI5 at compile time.
pub(crate) struct Dopri5;

impl ConstTableau for Dopri5 {
    const TAB: Tableau = dopri5::TABLEAU;
}

/// Which specialised step a stepper takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Dop853,
    Dopri5,
    /// Coefficients read at run time.
    General,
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

/// Stage `STAGE` of `T` over `C` chunks: `k_s = f(t + c_s h, y + h sum_j a_sj k_j)`, the
/// nonzero terms summed in the order of `j`.
#[inline(always)]
fn const_stage<S: HybridSystem + ?Sized, T: ConstTableau, const C: usize, const STAGE: usize>(
    sys: &S,
    k: &mut [[Chunk; C]],
    y: &[Chunk; C],
    t: f64,
    h: f64,
    dim: usize,
) {
    let row = T::TAB.a[STAGE];
    let (before, rest) = k.split_at_mut(STAGE);
    let mut acc = *y;
    for (j, &a) in row.iter().enumerate() {
        if a != 0.0 {
            axpy(&mut acc, h * a, &before[j]);
        }
    }
    sys.rhs(
        t + T::TAB.c[STAGE] * h,
        &acc.as_flattened()[..dim],
        &mut rest[0].as_flattened_mut()[..dim],
    );
}

/// Calls `const_stage::<S, T, C, s>` for every literal `s` with `lo <= s < hi`.
macro_rules! const_stages {
    ($sys:expr, $k:expr, $y:expr, $t:expr, $h:expr, $dim:expr, $lo:expr, $hi:expr; $($s:literal)*) => {
        $(
            if $lo <= $s && $s < $hi {
                const_stage::<S, T, C, $s>($sys, $k, $y, $t, $h, $dim);
            }
        )*
    };
}

/// `out = y + sum_{(j, a) in row} (h a) k_j` for any number of chunks `nc`, one chunk at
/// a time.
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

/// `out = sum_j w_j k_j` over the nonzero weights, from zero, one chunk at a time.
fn weigh_any(w: &[f64], nc: usize, k: &[Chunk], out: &mut [Chunk]) {
    for c in 0..nc {
        let mut acc = [0.0; LANES];
        for (j, &wj) in w.iter().enumerate() {
            if wj != 0.0 {
                let kj = &k[j * nc + c];
                for l in 0..LANES {
                    acc[l] += wj * kj[l];
                }
            }
        }
        out[c] = acc;
    }
}

/// Stage buffers of one method for one state dimension.
#[derive(Clone, Debug)]
pub(crate) struct Stepper {
    pub(crate) tab: &'static Tableau,
    kind: Kind,
    dim: usize,
    nc: usize,
    /// Stage derivatives, stage `j` in chunks `j nc .. (j + 1) nc`.
    k: Vec<Chunk>,
    /// The nonzero coefficients `(j, a_sj)` of every row `s` of the tableau, in order;
    /// row `s` is `coef[row_start[s]..row_start[s + 1]]` (for the general path).
    coef: Vec<(usize, f64)>,
    row_start: Vec<usize>,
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
        if let ErrorEstimate::Dual { e5, e3 } = tab.error {
            assert!(
                e5.len() <= tab.n_main && e3.len() <= tab.n_main,
                "a dual estimate uses the main stages only"
            );
        }
        let kind = if std::ptr::eq(tab, &crate::tableau::DOP853) {
            Kind::Dop853
        } else if std::ptr::eq(tab, &crate::tableau::DOPRI5) {
            Kind::Dopri5
        } else {
            Kind::General
        };
        Stepper {
            tab,
            kind,
            dim,
            nc,
            k: vec![[0.0; LANES]; nc * tab.n_stages()],
            coef,
            row_start,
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
        macro_rules! by_chunks {
            ($T:ty) => {
                match self.nc {
                    1 => self.step_const::<S, $T, 1>(sys, t, h),
                    2 => self.step_const::<S, $T, 2>(sys, t, h),
                    3 => self.step_const::<S, $T, 3>(sys, t, h),
                    4 => self.step_const::<S, $T, 4>(sys, t, h),
                    5 => self.step_const::<S, $T, 5>(sys, t, h),
                    6 => self.step_const::<S, $T, 6>(sys, t, h),
                    7 => self.step_const::<S, $T, 7>(sys, t, h),
                    MAX_FIXED_CHUNKS => self.step_const::<S, $T, MAX_FIXED_CHUNKS>(sys, t, h),
                    _ => self.step_any(sys, t, h),
                }
            };
        }
        match self.kind {
            Kind::Dop853 => by_chunks!(Dop853),
            Kind::Dopri5 => by_chunks!(Dopri5),
            Kind::General => self.step_any(sys, t, h),
        }
        self.rhs_evals += self.tab.n_main as u64;
    }

    /// [`step`](Self::step) for the tableau `T` and `C` chunks, after `y` is set.
    #[inline(always)]
    fn step_const<S: HybridSystem + ?Sized, T: ConstTableau, const C: usize>(
        &mut self,
        sys: &S,
        t: f64,
        h: f64,
    ) {
        let dim = self.dim;
        let m = T::TAB.n_main;
        let y: &[Chunk; C] = self.y[..].try_into().expect("C chunks");
        let k = self.k.as_chunks_mut::<C>().0;
        const_stages!(sys, k, y, t, h, dim, 1, m; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15);
        // x_new and, for a dual estimate, the error combinations in one pass.
        let b = T::TAB.a[m];
        let mut acc = *y;
        let mut e = [[[0.0; LANES]; C]; 2];
        for (j, &bj) in b.iter().enumerate() {
            if bj != 0.0 {
                axpy(&mut acc, h * bj, &k[j]);
            }
            if let ErrorEstimate::Dual { e5, e3 } = T::TAB.error {
                let w = [e5.get(j), e3.get(j)].map(|w| w.copied().unwrap_or(0.0));
                if w != [0.0; 2] {
                    axpy(&mut e[0], w[0], &k[j]);
                    axpy(&mut e[1], w[1], &k[j]);
                }
            }
        }
        let y_new: &mut [Chunk; C] = (&mut self.y_new[..]).try_into().expect("C chunks");
        *y_new = acc;
        sys.rhs(
            t + h,
            &y_new.as_flattened()[..dim],
            &mut k[m].as_flattened_mut()[..dim],
        );
        if let ErrorEstimate::Single(w) = T::TAB.error {
            // The estimate uses the FSAL stage.
            for (j, &wj) in w.iter().enumerate() {
                if wj != 0.0 {
                    axpy(&mut e[0], wj, &k[j]);
                }
            }
        }
        self.err[..C].copy_from_slice(&e[0]);
        self.err[C..2 * C].copy_from_slice(&e[1]);
    }

    /// [`step`](Self::step) with the coefficients read at run time, after `y` is set.
    fn step_any<S: HybridSystem + ?Sized>(&mut self, sys: &S, t: f64, h: f64) {
        let (nc, dim) = (self.nc, self.dim);
        let m = self.tab.n_main;
        for s in 1..m {
            self.stage(sys, s, t, h);
        }
        let row = &self.coef[self.row_start[m]..self.row_start[m + 1]];
        combine_any(row, nc, &self.k, &self.y, h, &mut self.y_new);
        let (err0, err1) = self.err.split_at_mut(nc);
        if let ErrorEstimate::Dual { e5, e3 } = self.tab.error {
            weigh_any(e5, nc, &self.k, err0);
            weigh_any(e3, nc, &self.k, err1);
        }
        let (_, rest) = self.k.split_at_mut(m * nc);
        sys.rhs(
            t + h,
            &self.y_new.as_flattened()[..dim],
            &mut rest[..nc].as_flattened_mut()[..dim],
        );
        if let ErrorEstimate::Single(w) = self.tab.error {
            weigh_any(w, nc, &self.k, err0);
        }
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
        let (lo, hi) = (self.tab.n_main + 1, self.tab.n_dense_stages());
        macro_rules! by_chunks {
            ($T:ty) => {
                match self.nc {
                    1 => self.extra_const::<S, $T, 1>(sys, t, h, lo, hi),
                    2 => self.extra_const::<S, $T, 2>(sys, t, h, lo, hi),
                    3 => self.extra_const::<S, $T, 3>(sys, t, h, lo, hi),
                    4 => self.extra_const::<S, $T, 4>(sys, t, h, lo, hi),
                    _ => (lo..hi).for_each(|s| self.stage(sys, s, t, h)),
                }
            };
        }
        match self.kind {
            Kind::Dop853 => by_chunks!(Dop853),
            _ => (lo..hi).for_each(|s| self.stage(sys, s, t, h)),
        }
        self.rhs_evals += hi.saturating_sub(lo) as u64;
    }

    /// The dense-output terms `F_{3+r} = h sum_i d_ri k_i` of the last step, term `r`
    /// into `out[r stride..][..dim]` (summed from zero in stage order, then scaled by `h`).
    pub(crate) fn dense_terms(&self, h: f64, out: &mut [f64], stride: usize) {
        macro_rules! by_chunks {
            ($T:ty) => {
                match self.nc {
                    1 => self.dense_terms_const::<$T, 1>(h, out, stride),
                    2 => self.dense_terms_const::<$T, 2>(h, out, stride),
                    3 => self.dense_terms_const::<$T, 3>(h, out, stride),
                    4 => self.dense_terms_const::<$T, 4>(h, out, stride),
                    _ => self.dense_terms_any(h, out, stride),
                }
            };
        }
        match self.kind {
            Kind::Dop853 => by_chunks!(Dop853),
            Kind::Dopri5 => by_chunks!(Dopri5),
            Kind::General => self.dense_terms_any(h, out, stride),
        }
    }

    /// [`dense_terms`](Self::dense_terms) for the tableau `T` and `C` chunks.
    fn dense_terms_const<T: ConstTableau, const C: usize>(
        &self,
        h: f64,
        out: &mut [f64],
        stride: usize,
    ) {
        let dim = self.dim;
        let k = self.k.as_chunks::<C>().0;
        for (r, row) in T::TAB.dense_rows.iter().enumerate() {
            let mut acc = [[0.0; LANES]; C];
            for (j, &d) in row.iter().enumerate() {
                if d != 0.0 {
                    axpy(&mut acc, d, &k[j]);
                }
            }
            let o = &mut out[r * stride..][..dim];
            for (o, &a) in o.iter_mut().zip(acc.as_flattened()) {
                *o = a * h;
            }
        }
    }

    /// [`dense_terms`](Self::dense_terms) with the coefficients read at run time.
    fn dense_terms_any(&self, h: f64, out: &mut [f64], stride: usize) {
        let (nc, dim) = (self.nc, self.dim);
        for (r, row) in self.tab.dense_rows.iter().enumerate() {
            let o = &mut out[r * stride..][..dim];
            for (c, o) in o.chunks_mut(LANES).enumerate() {
                let mut acc = [0.0; LANES];
                for (j, &d) in row.iter().enumerate() {
                    if d != 0.0 {
                        let kj = &self.k[j * nc + c];
                        for l in 0..LANES {
                            acc[l] += d * kj[l];
                        }
                    }
                }
                for (o, &a) in o.iter_mut().zip(&acc) {
                    *o = a * h;
                }
            }
        }
    }

    /// The stages `lo <= s < hi` of `T` over `C` chunks.
    fn extra_const<S: HybridSystem + ?Sized, T: ConstTableau, const C: usize>(
        &mut self,
        sys: &S,
        t: f64,
        h: f64,
        lo: usize,
        hi: usize,
    ) {
        let dim = self.dim;
        let y: &[Chunk; C] = self.y[..].try_into().expect("C chunks");
        let k = self.k.as_chunks_mut::<C>().0;
        const_stages!(sys, k, y, t, h, dim, lo, hi; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::EventAction;

    /// The specialised steps and the general one agree bit for bit, for every method and
    /// every number of chunks up to the general path's.
    #[test]
    fn specialised_and_general_steps_agree() {
        for tab in [&crate::tableau::DOP853, &crate::tableau::DOPRI5] {
            for dim in [1, 2, 3, 6, 7, 16, 17, 21] {
                let sys = Linear(dim);
                let mut fast = Stepper::new(tab, dim);
                let mut slow = Stepper::new(tab, dim);
                slow.kind = Kind::General;
                let y: Vec<f64> = (0..dim).map(|i| (i as f64 * 0.37).sin()).collect();
                for st in [&mut fast, &mut slow] {
                    sys.rhs(0.3, &y, st.k_mut(0));
                    st.step(&sys, 0.3, &y, 0.0123);
                    st.extra_stages(&sys, 0.3, 0.0123);
                }
                assert_eq!(fast.rhs_evals, slow.rhs_evals);
                let bits_of = |v: &[f64]| -> Vec<u64> { v.iter().map(|x| x.to_bits()).collect() };
                let bits = |v: &[Chunk]| bits_of(v.as_flattened());
                assert_eq!(
                    bits(&fast.y_new),
                    bits(&slow.y_new),
                    "{} dim {dim}",
                    tab.name
                );
                assert_eq!(bits(&fast.k), bits(&slow.k), "{} dim {dim}", tab.name);
                assert_eq!(bits(&fast.err), bits(&slow.err), "{} dim {dim}", tab.name);
                let n_terms = tab.dense_rows.len();
                let (mut d_fast, mut d_slow) = (vec![0.0; dim * n_terms], vec![0.0; dim * n_terms]);
                fast.dense_terms(0.0123, &mut d_fast, dim);
                slow.dense_terms(0.0123, &mut d_slow, dim);
                assert_eq!(bits_of(&d_fast), bits_of(&d_slow), "{} dim {dim}", tab.name);
            }
        }
    }

    /// `x_i' = cos(t + i x_{i+1}) - 0.3 x_i`: a field that mixes components and time.
    struct Linear(usize);

    impl HybridSystem for Linear {
        fn dim(&self) -> usize {
            self.0
        }
        fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
            let n = self.0;
            for i in 0..n {
                dx[i] = (t + i as f64 * x[(i + 1) % n]).cos() - 0.3 * x[i];
            }
        }
        fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
            EventAction::Continue
        }
    }
}
