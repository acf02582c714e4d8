//! The paper's claims as data (`paper/claims.toml`), and their evaluation on a parameter
//! set: the claims table of the `claims` study and the objective of the calibration
//! against the claims ([`fit`]).
//!
//! ```text
//!     claim   = words + source + paper's value + required? + cost + check
//!     finding = check(params) -> (ours, margin);  holds <=> margin >= 0
//! ```
//!
//! The checks and their margins are in [`checks`]; the file format in [`file`](mod@file).

pub mod checks;
pub mod file;
pub mod fit;

pub use file::{Check, Claim, ClaimSet, Cost};

use integrator::{Method, Settings};
use model::Params;
use rayon::prelude::*;

use crate::calibrate::ThresholdOptions;
use crate::signature::SignatureSettings;
use crate::steady::SteadyCriteria;
use crate::torque_sweep::RunSettings;

/// How the claims' runs are made.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimSettings {
    /// The settled runs (the criteria and tolerance of `fig3`: DOP853, rtol 1e-9).
    pub run: RunSettings,
    /// The thresholds' method (DOP853).
    pub threshold_method: Method,
    /// The thresholds' integrator settings (rtol 1e-8, as `calibrate`).
    pub threshold_settings: Settings,
    /// The thresholds' scans (as `calibrate`).
    pub thresholds: ThresholdOptions,
    /// The orbit signatures' rules.
    pub signature: SignatureSettings,
}

impl Default for ClaimSettings {
    fn default() -> Self {
        let rtol = crate::DEFAULT_RTOL;
        let t = crate::calibrate::DEFAULT_RTOL;
        ClaimSettings {
            run: RunSettings {
                method: Method::Dop853,
                settings: Settings::with_tolerances(rtol, rtol * 1e-2),
                criteria: SteadyCriteria::default(),
            },
            threshold_method: Method::Dop853,
            threshold_settings: Settings::with_tolerances(t, t * 1e-2),
            thresholds: ThresholdOptions::default(),
            signature: SignatureSettings::default(),
        }
    }
}

/// What one claim's check found.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// The claim's identifier.
    pub id: String,
    /// What the workbench finds, one line.
    pub ours: String,
    /// Margin: `>= 0` when the claim holds ([`checks`]).
    pub margin: f64,
    /// Whether the claim holds.
    pub pass: bool,
    /// Runs made.
    pub runs: usize,
}

impl Finding {
    /// The verdict's word.
    pub fn verdict(&self) -> &'static str {
        if self.pass { "holds" } else { "fails" }
    }

    /// A failed check (its run could not be set up): margin `-1`.
    pub fn failed(id: &str, why: &anyhow::Error) -> Finding {
        Finding {
            id: id.to_string(),
            ours: format!("not evaluated: {why:#}"),
            margin: -1.0,
            pass: false,
            runs: 0,
        }
    }
}

/// Evaluate the claims `which` (indices into `set.claims`) on `p`, in parallel; the
/// findings in the order of `which`. Never fails: a check that cannot run is a failed
/// finding that says why.
pub fn evaluate(set: &ClaimSet, which: &[usize], p: &Params, s: &ClaimSettings) -> Vec<Finding> {
    which
        .par_iter()
        .map(|&i| {
            let c = &set.claims[i];
            checks::evaluate(&c.id, &c.check, p, s).unwrap_or_else(|e| Finding::failed(&c.id, &e))
        })
        .collect()
}

/// The claims table in Markdown: claim, source, paper, ours, verdict, one row per finding
/// (`findings[k]` is the check of `set.claims[which[k]]`).
pub fn markdown_table(set: &ClaimSet, which: &[usize], findings: &[Finding]) -> String {
    let cell = |s: &str| s.replace('|', "\\|").replace('\n', " ");
    let mut out = String::from(
        "| claim | where | required | paper | ours | verdict |\n|---|---|---|---|---|---|\n",
    );
    for (&i, f) in which.iter().zip(findings) {
        let c = &set.claims[i];
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | **{}** (margin {:.3}) |\n",
            c.id,
            cell(&c.source),
            if c.required { "yes" } else { "no" },
            cell(&c.paper),
            cell(&f.ours),
            f.verdict(),
            f.margin
        ));
    }
    out
}
