//! One explicit Runge–Kutta step with preallocated stage buffers.
//!
//! ```text
//!     k_i = f(t + c_i h, x + h sum_{j<i} a_ij k_j),     x_new = x + h sum_j b_j k_j.
//! ```
//!
//! `k[0]` must hold `f(t, x)` on entry (first-same-as-last: after an accepted step the
//! driver swaps the FSAL stage into `k[0]`). Nothing here allocates.

use crate::system::HybridSystem;
use crate::tableau::Tableau;

/// Stage buffers of one method for one state dimension.
#[derive(Clone, Debug)]
pub(crate) struct Stepper {
    pub(crate) tab: &'static Tableau,
    /// Stage derivatives, `k[i][component]`.
    pub(crate) k: Vec<Vec<f64>>,
    y_stage: Vec<f64>,
    /// The solution at the end of the last attempted step.
    pub(crate) y_new: Vec<f64>,
    /// Number of calls of `rhs` made here.
    pub(crate) rhs_evals: u64,
}

impl Stepper {
    pub(crate) fn new(tab: &'static Tableau, dim: usize) -> Self {
        Stepper {
            tab,
            k: vec![vec![0.0; dim]; tab.n_stages()],
            y_stage: vec![0.0; dim],
            y_new: vec![0.0; dim],
            rhs_evals: 0,
        }
    }

    /// `out = y + h sum_{j<s} a_sj k_j`.
    fn combine(tab: &Tableau, k: &[Vec<f64>], s: usize, y: &[f64], h: f64, out: &mut [f64]) {
        out.copy_from_slice(y);
        for (j, &a) in tab.a[s].iter().enumerate() {
            if a != 0.0 {
                let ha = h * a;
                for (o, kj) in out.iter_mut().zip(&k[j]) {
                    *o += ha * kj;
                }
            }
        }
    }

    /// Main stages, `y_new`, and the FSAL stage `k[n_main] = f(t + h, y_new)`.
    pub(crate) fn step<S: HybridSystem + ?Sized>(&mut self, sys: &S, t: f64, y: &[f64], h: f64) {
        let tab = self.tab;
        for s in 1..tab.n_main {
            Self::combine(tab, &self.k, s, y, h, &mut self.y_stage);
            sys.rhs(t + tab.c[s] * h, &self.y_stage, &mut self.k[s]);
        }
        let m = tab.n_main;
        Self::combine(tab, &self.k, m, y, h, &mut self.y_new);
        sys.rhs(t + h, &self.y_new, &mut self.k[m]);
        self.rhs_evals += m as u64;
    }

    /// The extra stages needed by the dense output (none for DOPRI5).
    pub(crate) fn extra_stages<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
    ) {
        let tab = self.tab;
        for s in tab.n_main + 1..tab.n_dense_stages() {
            Self::combine(tab, &self.k, s, y, h, &mut self.y_stage);
            sys.rhs(t + tab.c[s] * h, &self.y_stage, &mut self.k[s]);
            self.rhs_evals += 1;
        }
    }
}
