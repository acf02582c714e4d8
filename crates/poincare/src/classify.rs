//! Regime classification from independent indicators that must agree.
//!
//! Each indicator gives a verdict, the set of regimes it is compatible with:
//!
//! ```text
//!     Lyapunov (largest transverse exponent l, standard error s, threshold z, floor e):
//!         l - z s > e            -> {Chaotic}
//!         l + z s < -e           -> {Periodic}           (transverse exponents all negative)
//!         |l| <= max(z s, e)      -> {QuasiPeriodic}      (a second zero exponent), or
//!                                    {Periodic, QuasiPeriodic} when the flow exponent
//!                                    could not be removed
//!     0-1 test K:  K >= k_chaotic -> {Chaotic},  K <= k_regular -> {Periodic, QuasiPeriodic}
//!     period:      Some(k)        -> {Periodic(k)},  None -> {QuasiPeriodic, Chaotic}
//! ```
//!
//! A regime is decided when at least two verdicts support it and no other regime has
//! that much support; otherwise the result is [`Regime::Undetermined`]. The verdicts and
//! the raw indicator values are always kept in the [`Classification`], and the
//! indicators whose verdict excludes the decided regime are listed as dissenting:
//! a disagreement is reported, never hidden.

use crate::lyapunov::{CloneEstimate, LyapunovSpectrum};
use crate::period::Period;

/// The dynamical regime.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Regime {
    /// Periodic with `k` returns to the section per period.
    Periodic(usize),
    /// Quasi-periodic (regular, not periodic up to the largest period looked for).
    QuasiPeriodic,
    /// Chaotic.
    Chaotic,
    /// The indicators do not agree (or are inconclusive).
    Undetermined,
}

impl Regime {
    /// The regime as two integers, as datasets store it: `(0, 0)` undetermined,
    /// `(1, k)` periodic with `k` returns, `(2, 0)` quasi-periodic, `(3, 0)` chaotic.
    /// (A period beyond `i64::MAX`, which no detection reaches, is stored as `i64::MAX`.)
    pub fn code(&self) -> (i64, i64) {
        match *self {
            Regime::Undetermined => (0, 0),
            Regime::Periodic(k) => (1, i64::try_from(k).unwrap_or(i64::MAX)),
            Regime::QuasiPeriodic => (2, 0),
            Regime::Chaotic => (3, 0),
        }
    }

    /// The regime of a [`Regime::code`], `None` for a pair no regime has (a period
    /// that is negative or does not fit a `usize`, or a second number beside a code
    /// other than periodic).
    pub fn from_code(code: i64, period: i64) -> Option<Regime> {
        match (code, period) {
            (0, 0) => Some(Regime::Undetermined),
            (1, k) => usize::try_from(k).ok().map(Regime::Periodic),
            (2, 0) => Some(Regime::QuasiPeriodic),
            (3, 0) => Some(Regime::Chaotic),
            _ => None,
        }
    }
}

/// The regime as a short name: `periodic(k)`, `quasi-periodic`, `chaotic`,
/// `undetermined`.
impl std::fmt::Display for Regime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Regime::Periodic(k) => write!(f, "periodic({k})"),
            Regime::QuasiPeriodic => f.write_str("quasi-periodic"),
            Regime::Chaotic => f.write_str("chaotic"),
            Regime::Undetermined => f.write_str("undetermined"),
        }
    }
}

/// The Lyapunov evidence: the largest exponent that decides, with its uncertainty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LyapunovEvidence {
    /// The largest exponent transverse to the flow (or the largest exponent).
    pub exponent: f64,
    /// Its standard error.
    pub std_error: f64,
    /// Whether a zero value means quasi-periodic (`true`: the flow's own zero exponent
    /// has been removed, or the system is non-autonomous) or only "regular" (`false`:
    /// e.g. the clone estimate of an autonomous flow, where a periodic orbit also gives
    /// zero).
    pub zero_is_quasi_periodic: bool,
}

impl LyapunovEvidence {
    /// From a QR spectrum: the largest transverse exponent (the flow's exponent removed
    /// when identified).
    pub fn from_spectrum(s: &LyapunovSpectrum) -> Self {
        Self::from_spectrum_besides(s, 0)
    }

    /// From a QR spectrum with `neutral` zero exponents besides the flow's set aside
    /// ([`LyapunovSpectrum::largest_transverse_besides`]).
    pub fn from_spectrum_besides(s: &LyapunovSpectrum, neutral: usize) -> Self {
        let (i, exponent) = s.largest_transverse_besides(neutral);
        LyapunovEvidence {
            exponent,
            std_error: s.std_error[i],
            zero_is_quasi_periodic: true,
        }
    }

    /// From a clone estimate; `autonomous` says whether the flow direction's zero
    /// exponent is included in what the clone measures.
    pub fn from_clone(c: &CloneEstimate, autonomous: bool) -> Self {
        LyapunovEvidence {
            exponent: c.exponent,
            std_error: c.std_error,
            zero_is_quasi_periodic: !autonomous,
        }
    }
}

/// The raw indicator values fed to [`classify`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Indicators {
    /// Largest (transverse) Lyapunov exponent, if computed.
    pub lyapunov: Option<LyapunovEvidence>,
    /// The 0-1 test's `K`, if computed.
    pub zero_one_k: Option<f64>,
    /// Period detection on section points, if run: `Some(None)` means "no period up to
    /// `k_max`".
    pub period: Option<Option<Period>>,
}

/// Thresholds of [`classify`].
#[derive(Clone, Debug, PartialEq)]
pub struct ClassifySettings {
    /// Number of standard errors an exponent must stay away from zero (default `3`).
    pub z: f64,
    /// Absolute floor below which an exponent counts as zero (default `1e-3`). A zero
    /// exponent converges only as `O(1/T)` (bounded growth divided by the averaging
    /// time), which the block standard error does not capture.
    pub exponent_floor: f64,
    /// `K` at or above which the 0-1 test says chaotic (default `0.8`).
    pub k_chaotic: f64,
    /// `K` at or below which the 0-1 test says regular (default `0.2`).
    pub k_regular: f64,
}

impl Default for ClassifySettings {
    fn default() -> Self {
        ClassifySettings {
            z: 3.0,
            exponent_floor: 1e-3,
            k_chaotic: 0.8,
            k_regular: 0.2,
        }
    }
}

/// Which indicator a verdict comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Indicator {
    /// The Lyapunov exponent.
    Lyapunov,
    /// The 0-1 test.
    ZeroOne,
    /// Period detection.
    Period,
}

/// What one indicator says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Chaotic.
    Chaotic,
    /// Regular: periodic or quasi-periodic.
    Regular,
    /// Periodic, of the given period if known.
    Periodic(Option<usize>),
    /// Quasi-periodic.
    QuasiPeriodic,
    /// Not periodic: quasi-periodic or chaotic.
    NotPeriodic,
    /// No conclusion (value inside the uncertainty band).
    Inconclusive,
}

impl Verdict {
    /// Whether this verdict is compatible with `regime`.
    pub fn supports(self, regime: Regime) -> bool {
        match (self, regime) {
            (_, Regime::Undetermined) | (Verdict::Inconclusive, _) => false,
            (Verdict::Chaotic, r) => r == Regime::Chaotic,
            (Verdict::Regular, r) => matches!(r, Regime::Periodic(_) | Regime::QuasiPeriodic),
            (Verdict::Periodic(None), r) => matches!(r, Regime::Periodic(_)),
            (Verdict::Periodic(Some(k)), r) => r == Regime::Periodic(k),
            (Verdict::QuasiPeriodic, r) => r == Regime::QuasiPeriodic,
            (Verdict::NotPeriodic, r) => matches!(r, Regime::QuasiPeriodic | Regime::Chaotic),
        }
    }
}

/// The outcome of [`classify`]: the regime and everything it was decided from.
#[derive(Clone, Debug, PartialEq)]
pub struct Classification {
    /// The decided regime.
    pub regime: Regime,
    /// The indicator values.
    pub indicators: Indicators,
    /// Every indicator's verdict.
    pub verdicts: Vec<(Indicator, Verdict)>,
    /// Number of verdicts supporting the decided regime.
    pub support: usize,
    /// Indicators whose (conclusive) verdict excludes the decided regime; for an
    /// undetermined regime, every conclusive indicator.
    pub dissent: Vec<Indicator>,
}

impl Classification {
    /// Whether every conclusive indicator agrees with the decision.
    pub fn unanimous(&self) -> bool {
        self.regime != Regime::Undetermined && self.dissent.is_empty()
    }
}

/// The verdict of the Lyapunov evidence.
pub fn lyapunov_verdict(e: &LyapunovEvidence, s: &ClassifySettings) -> Verdict {
    let band = if e.std_error.is_finite() {
        s.z * e.std_error
    } else {
        0.0
    };
    if !e.exponent.is_finite() {
        Verdict::Inconclusive
    } else if e.exponent - band > s.exponent_floor {
        Verdict::Chaotic
    } else if e.exponent + band < -s.exponent_floor {
        Verdict::Periodic(None)
    } else if e.exponent.abs() <= band.max(s.exponent_floor) {
        if e.zero_is_quasi_periodic {
            Verdict::QuasiPeriodic
        } else {
            Verdict::Regular
        }
    } else {
        Verdict::Inconclusive
    }
}

/// The verdict of the 0-1 test.
pub fn zero_one_verdict(k: f64, s: &ClassifySettings) -> Verdict {
    if k >= s.k_chaotic {
        Verdict::Chaotic
    } else if k <= s.k_regular {
        Verdict::Regular
    } else {
        Verdict::Inconclusive
    }
}

/// Decides the regime from the indicators (see the module docs).
pub fn classify(indicators: &Indicators, settings: &ClassifySettings) -> Classification {
    let mut verdicts = Vec::new();
    if let Some(e) = &indicators.lyapunov {
        verdicts.push((Indicator::Lyapunov, lyapunov_verdict(e, settings)));
    }
    if let Some(k) = indicators.zero_one_k {
        verdicts.push((Indicator::ZeroOne, zero_one_verdict(k, settings)));
    }
    if let Some(p) = indicators.period {
        let v = match p {
            Some(p) => Verdict::Periodic(Some(p.k)),
            None => Verdict::NotPeriodic,
        };
        verdicts.push((Indicator::Period, v));
    }
    let mut candidates = vec![Regime::Chaotic, Regime::QuasiPeriodic];
    for (_, v) in &verdicts {
        if let Verdict::Periodic(Some(k)) = v {
            candidates.push(Regime::Periodic(*k));
        }
    }
    let count = |r: Regime| verdicts.iter().filter(|(_, v)| v.supports(r)).count();
    let best = candidates.iter().map(|&r| count(r)).max().unwrap_or(0);
    let leaders: Vec<Regime> = candidates
        .iter()
        .copied()
        .filter(|&r| count(r) == best)
        .collect();
    let regime = if best >= 2 && leaders.len() == 1 {
        leaders[0]
    } else {
        Regime::Undetermined
    };
    let dissent = verdicts
        .iter()
        .filter(|(_, v)| *v != Verdict::Inconclusive && !v.supports(regime))
        .map(|(i, _)| *i)
        .collect();
    Classification {
        regime,
        indicators: indicators.clone(),
        support: if regime == Regime::Undetermined {
            0
        } else {
            best
        },
        verdicts,
        dissent,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lyap(exponent: f64) -> Option<LyapunovEvidence> {
        Some(LyapunovEvidence {
            exponent,
            std_error: 0.01,
            zero_is_quasi_periodic: true,
        })
    }

    #[test]
    fn agreement_decides_and_dissent_is_kept() {
        let s = ClassifySettings::default();
        let per = Some(Some(Period {
            k: 3,
            mismatch: 0.0,
        }));
        let c = classify(
            &Indicators {
                lyapunov: lyap(-0.5),
                zero_one_k: Some(0.01),
                period: per,
            },
            &s,
        );
        assert_eq!(c.regime, Regime::Periodic(3));
        assert!(c.unanimous());
        let c = classify(
            &Indicators {
                lyapunov: lyap(0.9),
                zero_one_k: Some(0.99),
                period: per,
            },
            &s,
        );
        assert_eq!(c.regime, Regime::Chaotic);
        assert_eq!(c.dissent, vec![Indicator::Period]);
        // One indicator alone decides nothing.
        let c = classify(
            &Indicators {
                lyapunov: lyap(0.9),
                ..Default::default()
            },
            &s,
        );
        assert_eq!(c.regime, Regime::Undetermined);
        // Tie: chaos (Lyapunov, no period) against quasi-periodic (0-1, no period).
        let c = classify(
            &Indicators {
                lyapunov: lyap(0.9),
                zero_one_k: Some(0.0),
                period: Some(None),
            },
            &s,
        );
        assert_eq!(c.regime, Regime::Undetermined);
        assert_eq!(c.dissent.len(), 3);
        let c = classify(
            &Indicators {
                lyapunov: lyap(0.0),
                zero_one_k: Some(0.05),
                period: Some(None),
            },
            &s,
        );
        assert_eq!(c.regime, Regime::QuasiPeriodic);
    }
}
