//! The claims file (`paper/claims.toml`): one `[[claim]]` table per claim of the paper,
//! with the paper's words, where they stand, whether the claim is required, what it
//! costs to check, and the check itself (`check = { kind = "...", ... }`, the kinds of
//! [`Check`]).

use std::path::Path;

use anyhow::{Context, Result, bail, ensure};
use serde::Deserialize;

use crate::signature::OrbitKind;

/// What checking a claim costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Cost {
    /// Seconds: run in CI (`claims --cheap`).
    Cheap,
    /// Minutes: run by `claims` without `--cheap`.
    Expensive,
}

impl Cost {
    /// Its name in the file.
    pub fn name(self) -> &'static str {
        match self {
            Cost::Cheap => "cheap",
            Cost::Expensive => "expensive",
        }
    }
}

/// A check the workbench evaluates (see [`super::checks`] for each rule).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// The least `T/Ta` above which a run from rest never touches a pin, within `rel_tol`
    /// of `target` ([`crate::calibrate::upper_threshold`]).
    UpperThreshold {
        /// The paper's value.
        target: f64,
        /// Relative tolerance.
        rel_tol: f64,
    },
    /// The `T/Ta` below which a run from rest never touches a pin and stays
    /// subcritical, within `rel_tol` of `target` ([`crate::calibrate::lower_threshold`]).
    LowerThreshold {
        /// The paper's value.
        target: f64,
        /// Relative tolerance.
        rel_tol: f64,
    },
    /// The settled run at `torque_ratio` from rest, the disk displaced to `u(0) = u0`,
    /// has the signature `expect`.
    Signature {
        /// Torque ratio.
        torque_ratio: f64,
        /// Initial `u` (0: from rest).
        #[serde(default)]
        u0: f64,
        /// The expected orbit type (a [`OrbitKind`] name).
        expect: String,
    },
    /// Over `n` torques on `range`, runs from rest are mostly `main`, and at some torque
    /// the runs from rest and from `u(0) = u0` end on `main` and `secondary`: two
    /// coexisting orbit types.
    Coexistence {
        /// Torque range.
        range: [f64; 2],
        /// Torques.
        n: usize,
        /// The main evolution from rest.
        main: String,
        /// The secondary orbit type.
        secondary: String,
        /// Initial `u` of the second run at each torque.
        u0: f64,
    },
    /// At least `min_fraction` of `n` torques on `range` are classified chaotic
    /// (Lyapunov spectrum with saltation and a second indicator agreeing).
    ChaosBand {
        /// Torque range.
        range: [f64; 2],
        /// Torques.
        n: usize,
        /// Least fraction classified chaotic.
        min_fraction: f64,
    },
    /// The largest Lyapunov exponent of the steady run at `torque_ratio` exceeds `min`.
    PositiveExponent {
        /// Torque ratio.
        torque_ratio: f64,
        /// Least exponent (unit `omega`).
        min: f64,
    },
    /// At some of `n` torques on `range`, a run from rest touches the pins and then
    /// settles on an impactless orbit.
    ImpactlessAfterImpacts {
        /// Torque range.
        range: [f64; 2],
        /// Torques.
        n: usize,
    },
    /// At `min_count` or more of `n` torques on `range`, a run from rest that touched
    /// the pins ends impactless at the free rotor's final speed (within `rel_tol`).
    FreeSpeed {
        /// Torque range.
        range: [f64; 2],
        /// Torques.
        n: usize,
        /// Relative speed tolerance.
        rel_tol: f64,
        /// Least number of such torques.
        min_count: usize,
    },
    /// Two neighbouring torques of `n` on `range` settle on periodic orbits on the same
    /// contacts whose period in revolutions doubles.
    PeriodDoubling {
        /// Torque range.
        range: [f64; 2],
        /// Torques.
        n: usize,
    },
    /// At `torque_ratio` from rest the rotor passes the critical speed with the pins and
    /// does not with the ring alone.
    RingAloneFails {
        /// Torque ratio.
        torque_ratio: f64,
    },
}

/// One claim of the paper.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Short identifier (letters, digits, `-`).
    pub id: String,
    /// The paper's words.
    pub words: String,
    /// Where the paper states it (section, figure).
    pub source: String,
    /// The paper's value or outcome, as the claims table shows it.
    pub paper: String,
    /// Whether `claims` fails (non-zero exit) when this claim fails.
    pub required: bool,
    /// What checking it costs.
    pub cost: Cost,
    /// Whether the calibration against the claims includes it (default true).
    #[serde(default = "yes")]
    pub fit: bool,
    /// The check.
    pub check: Check,
}

fn yes() -> bool {
    true
}

/// The claims of one file, in file order.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimSet {
    /// The claims.
    #[serde(rename = "claim")]
    pub claims: Vec<Claim>,
}

/// An orbit kind named in a claims file.
pub fn orbit_kind(id: &str, field: &str, name: &str) -> Result<OrbitKind> {
    OrbitKind::from_name(name).with_context(|| {
        format!(
            "claim {id:?}: {field} = {name:?} is not an orbit type (whirl, lemon, star, ring-rub, periodic, irregular)"
        )
    })
}

impl ClaimSet {
    /// Parse and check a claims file's text (`origin` names it in errors).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<ClaimSet> {
        let set: ClaimSet =
            toml::from_str(text).map_err(|e| anyhow::anyhow!("{origin}: {}", one_line(&e)))?;
        set.validate().with_context(|| origin.to_string())?;
        Ok(set)
    }

    /// Read and check a claims file.
    pub fn from_file(path: &Path) -> Result<ClaimSet> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read claims file {}", path.display()))?;
        ClaimSet::from_toml_str(&text, &path.display().to_string())
    }

    /// Every claim's identifier unique and well formed, every value in its range.
    pub fn validate(&self) -> Result<()> {
        ensure!(!self.claims.is_empty(), "no [[claim]] in the file");
        for (i, c) in self.claims.iter().enumerate() {
            ensure!(
                !c.id.is_empty()
                    && c.id
                        .chars()
                        .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_'),
                "claim {}: id {:?} must be letters, digits, '-' or '_'",
                i + 1,
                c.id
            );
            if self.claims[..i].iter().any(|d| d.id == c.id) {
                bail!("claim id {:?} appears twice", c.id);
            }
            check_values(&c.id, &c.check)?;
        }
        Ok(())
    }

    /// The claim with identifier `id`.
    pub fn get(&self, id: &str) -> Option<&Claim> {
        self.claims.iter().find(|c| c.id == id)
    }
}

fn one_line(e: &toml::de::Error) -> String {
    e.to_string()
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with('|') && !l.chars().all(|c| c == '^' || c == ' ')
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn check_values(id: &str, c: &Check) -> Result<()> {
    let positive = |name: &str, v: f64| -> Result<()> {
        ensure!(
            v.is_finite() && v > 0.0,
            "claim {id:?}: {name} must be a positive number, got {v}"
        );
        Ok(())
    };
    let range = |r: &[f64; 2], n: usize| -> Result<()> {
        ensure!(
            r[0].is_finite() && r[1].is_finite() && 0.0 < r[0] && r[0] < r[1],
            "claim {id:?}: range must be [lo, hi] with 0 < lo < hi, got [{}, {}]",
            r[0],
            r[1]
        );
        ensure!(n >= 2, "claim {id:?}: n must be at least 2, got {n}");
        Ok(())
    };
    match c {
        Check::UpperThreshold { target, rel_tol } | Check::LowerThreshold { target, rel_tol } => {
            positive("target", *target)?;
            positive("rel_tol", *rel_tol)?;
        }
        Check::Signature {
            torque_ratio,
            u0,
            expect,
        } => {
            positive("torque_ratio", *torque_ratio)?;
            ensure!(u0.is_finite(), "claim {id:?}: u0 must be finite, got {u0}");
            orbit_kind(id, "expect", expect)?;
        }
        Check::Coexistence {
            range: r,
            n,
            main,
            secondary,
            u0,
        } => {
            range(r, *n)?;
            orbit_kind(id, "main", main)?;
            orbit_kind(id, "secondary", secondary)?;
            ensure!(u0.is_finite(), "claim {id:?}: u0 must be finite, got {u0}");
        }
        Check::ChaosBand {
            range: r,
            n,
            min_fraction,
        } => {
            range(r, *n)?;
            ensure!(
                *min_fraction > 0.0 && *min_fraction <= 1.0,
                "claim {id:?}: min_fraction must be in (0, 1], got {min_fraction}"
            );
        }
        Check::PositiveExponent { torque_ratio, min } => {
            positive("torque_ratio", *torque_ratio)?;
            ensure!(
                min.is_finite(),
                "claim {id:?}: min must be finite, got {min}"
            );
        }
        Check::ImpactlessAfterImpacts { range: r, n } | Check::PeriodDoubling { range: r, n } => {
            range(r, *n)?
        }
        Check::FreeSpeed {
            range: r,
            n,
            rel_tol,
            min_count,
        } => {
            range(r, *n)?;
            positive("rel_tol", *rel_tol)?;
            ensure!(
                *min_count >= 1,
                "claim {id:?}: min_count must be at least 1"
            );
        }
        Check::RingAloneFails { torque_ratio } => positive("torque_ratio", *torque_ratio)?,
    }
    Ok(())
}
