//! Accuracy at `r = 14.45` against our DOP853 at `rtol 1e-13`, `atol 1e-14`: the error of
//! the first pin onset time and the largest component error of the state at each time of
//! [`crate::T_CHECK`], for ours at `rtol 1e-10` and `1e-12` and for the RK4 peer at its
//! step `h` and at `h/4` (for its convergence).

use anyhow::Result;
use model::Params;

use crate::rk4::rk4;
use crate::run::{OurRun, run_ours};
use crate::{T_CHECK, max_diff};

/// The reference tolerances.
pub const TOL_REF: (f64, f64) = (1e-13, 1e-14);

/// One solver's errors against the reference.
#[derive(Clone, Debug)]
pub struct Row {
    /// The solver and its setting.
    pub name: String,
    /// `|error|` of the first pin onset time, if both runs have one.
    pub onset_error: Option<f64>,
    /// The largest component error at each time of [`T_CHECK`].
    pub state_errors: Vec<f64>,
}

/// The reference's first pin onset and every solver's errors.
#[derive(Clone, Debug)]
pub struct Accuracy {
    /// The reference's first pin onset time.
    pub reference_onset: Option<f64>,
    /// One row a solver.
    pub rows: Vec<Row>,
}

/// The accuracy table for `p`, the RK4 peer at step `h`.
pub fn accuracy(p: &Params, h: f64) -> Result<Accuracy> {
    let ours_at =
        |tol| -> Result<Vec<OurRun>> { T_CHECK.iter().map(|&t| run_ours(p, tol, t)).collect() };
    let reference = ours_at(TOL_REF)?;
    let reference_onset = reference[0].log.first_pin_onset();
    let row = |name: String, onset: Option<f64>, states: Vec<&[f64]>| Row {
        name,
        onset_error: onset.zip(reference_onset).map(|(a, b)| (a - b).abs()),
        state_errors: states
            .iter()
            .zip(&reference)
            .map(|(s, r)| max_diff(s, &r.state))
            .collect(),
    };
    let mut rows = Vec::new();
    for (rtol, atol) in [crate::TOL_MAIN, (1e-12, 1e-14)] {
        let runs = ours_at((rtol, atol))?;
        rows.push(row(
            format!("ours rtol {rtol:e} atol {atol:e}"),
            runs[0].log.first_pin_onset(),
            runs.iter().map(|r| &r.state[..]).collect(),
        ));
    }
    for (name, step) in [
        ("rk4 h = 0.02/sqrt(kp)", h),
        ("rk4 h/4 (for its convergence)", h / 4.0),
    ] {
        let runs: Vec<_> = T_CHECK.iter().map(|&t| rk4(p, step, t)).collect();
        rows.push(row(
            name.to_string(),
            runs[0].first_pin_onset,
            runs.iter().map(|r| &r.state[..]).collect(),
        ));
    }
    Ok(Accuracy {
        reference_onset,
        rows,
    })
}
