//! Each check's rule and its margin.
//!
//! A check returns what the workbench finds (`ours`, one line) and a **margin**: positive
//! when the claim holds, negative when it fails, about 1 in size when the verdict is not
//! close. The margins are what the calibration against the claims minimises over
//! ([`super::fit`]):
//!
//! ```text
//!     threshold       m = 1 - |ln(r / target)| / ln(1 + rel_tol)     (m >= 0: within rel_tol)
//!     orbit type      m = +1 (the expected type) or -1
//!     coexistence     m = min(f_main - max_other f, +-1 for a torque with both types)
//!     chaos band      m = clamp((f_chaotic - min_fraction) / min_fraction, -1, 1)
//!     exponent        m = clamp((lambda_1 - min) / 0.01, -1, 1)
//!     counts          m = +1 if at least one (or min_count) torque qualifies, else -1
//! ```
//!
//! Every run starts from the parameters' initial state with the torque ratio (and `u0`)
//! of the check set, and settles by the criteria of `fig3` ([`ClaimSettings::run`]); the
//! orbit type is the run's [`crate::signature`].

use rayon::prelude::*;

use model::Params;
use model::params::Value;

use super::file::{Check, orbit_kind};
use super::{ClaimSettings, Finding};
use crate::bearing::Bearing;
use crate::calibrate::{Bracket, Threshold, lower_threshold, upper_threshold};
use crate::signature::{OrbitKind, Signature, classify};
use crate::torque_sweep::{Point, Status, sweep_point};

/// What a run at one torque gives a check.
struct Run {
    r: f64,
    point: Point,
    signature: Option<Signature>,
}

/// The parameters of a run: `p` at torque ratio `r`, the disk displaced to `u0`.
fn at(p: &Params, r: f64, u0: f64) -> anyhow::Result<Params> {
    let mut q = p.clone();
    q.torque_ratio = r;
    if u0 != 0.0 {
        q.set("u0", Value::Number(u0))?;
    }
    q.validate()?;
    Ok(q)
}

fn run(p: &Params, r: f64, u0: f64, s: &ClaimSettings, regimes: bool) -> anyhow::Result<Run> {
    let q = at(p, r, u0)?;
    let point = sweep_point(&q, &s.run, regimes, "claims");
    let signature = (point.status != Status::Failed).then(|| {
        let revolutions = point.mean_speed * point.duration / std::f64::consts::TAU;
        classify(
            &point.impacts,
            revolutions,
            &q.pin_angle_list(),
            &s.signature,
        )
    });
    Ok(Run {
        r,
        point,
        signature,
    })
}

/// Runs at every `(r, u0)`, in parallel, in input order.
fn runs(
    p: &Params,
    cases: &[(f64, f64)],
    s: &ClaimSettings,
    regimes: bool,
) -> anyhow::Result<Vec<Run>> {
    cases
        .par_iter()
        .map(|&(r, u0)| run(p, r, u0, s, regimes))
        .collect()
}

fn kind_of(r: &Run) -> Option<OrbitKind> {
    r.signature.as_ref().map(|s| s.kind)
}

fn name_of(k: Option<OrbitKind>) -> &'static str {
    k.map_or("failed", OrbitKind::name)
}

/// The run's signature if it is a periodic orbit type.
fn periodic(r: &Run) -> Option<&Signature> {
    r.signature.as_ref().filter(|g| {
        matches!(
            g.kind,
            OrbitKind::Lemon | OrbitKind::Star | OrbitKind::Periodic
        )
    })
}

fn pm(ok: bool) -> f64 {
    if ok { 1.0 } else { -1.0 }
}

fn threshold_finding(t: &Threshold, target: f64, rel_tol: f64) -> (String, f64) {
    let note = match t.status {
        Bracket::Found => String::new(),
        Bracket::BelowRange => " (below the scan range)".into(),
        Bracket::AboveRange => " (above the scan range)".into(),
        Bracket::Failed => return ("a run failed".into(), -1.0),
    };
    let m = 1.0 - (t.value / target).ln().abs() / rel_tol.ln_1p();
    (format!("{:.4}{note}", t.value), m.max(-1e3))
}

fn list(rs: &[f64]) -> String {
    if rs.is_empty() {
        return "none".into();
    }
    let shown: Vec<String> = rs.iter().take(6).map(|r| format!("{r:.3}")).collect();
    let more = if rs.len() > 6 {
        format!(" and {} more", rs.len() - 6)
    } else {
        String::new()
    };
    format!("{}{more}", shown.join(", "))
}

/// Evaluate one check on `p`: what we find, the margin, the runs made.
pub fn evaluate(id: &str, c: &Check, p: &Params, s: &ClaimSettings) -> anyhow::Result<Finding> {
    let finding = |ours: String, margin: f64, runs: usize| Finding {
        id: id.to_string(),
        ours,
        margin,
        pass: margin >= 0.0,
        runs,
    };
    Ok(match c {
        Check::UpperThreshold { target, rel_tol } => {
            let t = upper_threshold(p, s.threshold_method, &s.threshold_settings, &s.thresholds);
            let (ours, m) = threshold_finding(&t, *target, *rel_tol);
            finding(ours, m, t.runs.len())
        }
        Check::LowerThreshold { target, rel_tol } => {
            let t = lower_threshold(p, s.threshold_method, &s.threshold_settings, &s.thresholds);
            let (ours, m) = threshold_finding(&t, *target, *rel_tol);
            finding(ours, m, t.runs.len())
        }
        Check::Signature {
            torque_ratio,
            u0,
            expect,
        } => {
            let want = orbit_kind(id, "expect", expect)?;
            let r = run(p, *torque_ratio, *u0, s, false)?;
            let ours = r
                .signature
                .as_ref()
                .map_or_else(|| "run failed".to_string(), Signature::label);
            finding(ours, pm(kind_of(&r) == Some(want)), 1)
        }
        Check::Coexistence {
            range,
            n,
            main,
            secondary,
            u0,
        } => {
            let (main, secondary) = (
                orbit_kind(id, "main", main)?,
                orbit_kind(id, "secondary", secondary)?,
            );
            let grid = crate::linspace((range[0], range[1]), *n);
            let cases: Vec<(f64, f64)> = grid.iter().flat_map(|&r| [(r, 0.0), (r, *u0)]).collect();
            let rs = runs(p, &cases, s, false)?;
            let rest: Vec<Option<OrbitKind>> = rs.iter().step_by(2).map(kind_of).collect();
            let moved: Vec<Option<OrbitKind>> = rs.iter().skip(1).step_by(2).map(kind_of).collect();
            let count = |k: Option<OrbitKind>| rest.iter().filter(|&&x| x == k).count();
            let mut kinds: Vec<Option<OrbitKind>> = rest.clone();
            kinds.sort_by_key(|k| k.map_or(-1, OrbitKind::code));
            kinds.dedup();
            let n_main = count(Some(main));
            let other = kinds
                .iter()
                .filter(|&&k| k != Some(main))
                .map(|&k| (count(k), k))
                .max_by_key(|&(c, k)| (c, std::cmp::Reverse(k.map_or(-1, OrbitKind::code))));
            let n_other = other.map_or(0, |o| o.0);
            let both: Vec<f64> = grid
                .iter()
                .zip(rest.iter().zip(&moved))
                .filter(|(_, (a, b))| {
                    (**a == Some(main) && **b == Some(secondary))
                        || (**a == Some(secondary) && **b == Some(main))
                })
                .map(|(&r, _)| r)
                .collect();
            let m1 = (n_main as f64 - n_other as f64) / *n as f64;
            let m = m1.min(pm(!both.is_empty()));
            let ours = format!(
                "from rest {} {}/{n}, next {} {}/{n}; {} and {} together at T/Ta {}",
                main.name(),
                n_main,
                other.map_or("none", |o| name_of(o.1)),
                n_other,
                main.name(),
                secondary.name(),
                list(&both)
            );
            finding(ours, if m == 0.0 { -1e-3 } else { m }, rs.len())
        }
        Check::ChaosBand {
            range,
            n,
            min_fraction,
        } => {
            let grid = crate::linspace((range[0], range[1]), *n);
            let cases: Vec<(f64, f64)> = grid.iter().map(|&r| (r, 0.0)).collect();
            let rs = runs(p, &cases, s, true)?;
            let chaotic: Vec<f64> = rs
                .iter()
                .filter(|r| r.point.regime.as_ref().is_some_and(|g| g.code == 3))
                .map(|r| r.r)
                .collect();
            let f = chaotic.len() as f64 / *n as f64;
            let m = ((f - min_fraction) / min_fraction).clamp(-1.0, 1.0);
            let ours = format!(
                "chaotic at {} of {n}: T/Ta {}",
                chaotic.len(),
                list(&chaotic)
            );
            finding(ours, m, rs.len())
        }
        Check::PositiveExponent { torque_ratio, min } => {
            let r = run(p, *torque_ratio, 0.0, s, true)?;
            let (l, code) = r
                .point
                .regime
                .as_ref()
                .map_or((f64::NAN, -1), |g| (g.largest_exponent, g.code));
            let m = if l.is_finite() {
                ((l - min) / 0.01).clamp(-1.0, 1.0)
            } else {
                -1.0
            };
            let regime = match code {
                1 => "periodic",
                2 => "quasi-periodic",
                3 => "chaotic",
                0 => "undetermined",
                _ => "failed",
            };
            finding(format!("lambda_1 = {l:.4} ({regime})"), m, 1)
        }
        Check::ImpactlessAfterImpacts { range, n } => {
            let grid = crate::linspace((range[0], range[1]), *n);
            let cases: Vec<(f64, f64)> = grid.iter().map(|&r| (r, 0.0)).collect();
            let rs = runs(p, &cases, s, false)?;
            let hits: Vec<f64> = rs
                .iter()
                .filter(|r| {
                    r.point.status == Status::Settled
                        && r.point.touched
                        && r.point.impacts.is_empty()
                })
                .map(|r| r.r)
                .collect();
            let ours = format!("impactless after impacts at T/Ta {}", list(&hits));
            finding(ours, pm(!hits.is_empty()), rs.len())
        }
        Check::FreeSpeed {
            range,
            n,
            rel_tol,
            min_count,
        } => {
            let grid = crate::linspace((range[0], range[1]), *n);
            let free = Bearing::Free.apply(p);
            let cases: Vec<(f64, f64)> = grid.iter().map(|&r| (r, 0.0)).collect();
            let (pinned, alone) = rayon::join(
                || runs(p, &cases, s, false),
                || runs(&free, &cases, s, false),
            );
            let (pinned, alone) = (pinned?, alone?);
            let hits: Vec<f64> = pinned
                .iter()
                .zip(&alone)
                .filter(|(a, b)| {
                    let (x, y) = (a.point.mean_speed, b.point.mean_speed);
                    a.point.touched
                        && a.point.impacts.is_empty()
                        && (x - y).abs() <= rel_tol * y.abs().max(0.1)
                })
                .map(|(a, _)| a.r)
                .collect();
            let ours = format!(
                "{} runs end at the free rotor's speed: T/Ta {}",
                hits.len(),
                list(&hits)
            );
            finding(ours, pm(hits.len() >= *min_count), 2 * grid.len())
        }
        Check::PeriodDoubling { range, n } => {
            let grid = crate::linspace((range[0], range[1]), *n);
            let cases: Vec<(f64, f64)> = grid.iter().map(|&r| (r, 0.0)).collect();
            let rs = runs(p, &cases, s, false)?;
            let mut found = Vec::new();
            for w in rs.windows(2) {
                if let (Some(a), Some(b)) = (periodic(&w[0]), periodic(&w[1]))
                    && a.contacts == b.contacts
                    && (b.period_revolutions == 2 * a.period_revolutions
                        || a.period_revolutions == 2 * b.period_revolutions)
                {
                    found.push(format!(
                        "{:.3}-{:.3} ({} rev to {} rev)",
                        w[0].r, w[1].r, a.period_revolutions, b.period_revolutions
                    ));
                }
            }
            let ours = if found.is_empty() {
                "no doubling between neighbouring torques".to_string()
            } else {
                let more = found.len().saturating_sub(4);
                let shown = found[..found.len() - more].join(", ");
                if more > 0 {
                    format!("doubling at T/Ta {shown} and {more} more")
                } else {
                    format!("doubling at T/Ta {shown}")
                }
            };
            finding(ours, pm(!found.is_empty()), rs.len())
        }
        Check::RingAloneFails { torque_ratio } => {
            let ring = Bearing::RingOnly.apply(p);
            let (a, b) = rayon::join(
                || run(p, *torque_ratio, 0.0, s, false),
                || run(&ring, *torque_ratio, 0.0, s, false),
            );
            let (a, b) = (a?, b?);
            let (x, y) = (a.point.mean_speed, b.point.mean_speed);
            let ok = x > 1.0 && y < 1.0;
            let ours = format!("final speed with pins {x:.3}, ring alone {y:.3} (critical 1)");
            finding(ours, pm(ok), 2)
        }
    })
}
