//! The rotor's circular whirl and its grazing of the bearing, in one and two parameters.
//!
//! The contact-free whirl and its closed-form grazing are [`model::whirl`]'s (re-exported
//! here: [`whirl`], [`whirl_at`], [`whirl_grazing`]): at constant speed `phi' = s` the disk
//! centre whirls on a circle of radius `a = s^2 / sqrt(D)`, `D = (1 - s^2)^2 + (2 zeta s)^2`,
//! sustained by the torque ratio of the drive law, and grazes the nearest obstacle (the
//! pins' tips at `g = R0 - lp`) when `a = g`. This closed form is the oracle of the
//! continuation's grazing location on the rotor ([`locate_whirl_grazing`]), and
//! [`grazing_curve`] follows the grazing in the (`T/Ta`, gap) plane.

use anyhow::{Context, Result, bail};
use continuation::continuation::{
    Bifurcation, BifurcationKind, ContSettings, Family, continue_branch,
};
use continuation::two_param::{Curve, CurveSettings, Family2, follow_curve};
use continuation::{PeriodicOrbit, Section, ShootSettings, find_orbit};
use integrator::Settings;
use model::params::Value;
use model::{Params, RotorSystem};

use crate::run::rotor_system;

pub use model::whirl::{whirl, whirl_at, whirl_grazing};

/// The rotor-angle section `phi = 0 mod 2 pi` (state index 4).
pub const ANGLE_SECTION: Section = Section::Angle {
    index: 4,
    phase: 0.0,
    direction: integrator::Direction::Rising,
};

/// The gap events of the rotor's contacts (`3 j`, one per pin and the ring).
pub fn gap_events(p: &Params) -> Vec<usize> {
    let (sys, _) = rotor_system(p);
    (0..sys.rotor().n_contacts()).map(|j| 3 * j).collect()
}

/// The rotor at `T/Ta = p`.
#[derive(Clone, Debug)]
pub struct InTorque(pub Params);

impl Family for InTorque {
    type System = RotorSystem;
    fn build(&self, p: f64) -> RotorSystem {
        let mut q = self.0.clone();
        q.torque_ratio = p;
        rotor_system(&q).0
    }
}

/// The rotor at `T/Ta = p` and the gap parameter `key = q` (`lp` or `R0`).
#[derive(Clone, Debug)]
pub struct InTorqueAndGap {
    /// The other parameters.
    pub params: Params,
    /// `"lp"` or `"R0"`.
    pub key: &'static str,
}

impl Family2 for InTorqueAndGap {
    type System = RotorSystem;
    fn build(&self, p: f64, q: f64) -> RotorSystem {
        let mut par = self.params.clone();
        par.torque_ratio = p;
        // Validated keys and finite values: setting cannot fail.
        let _ = par.set(self.key, Value::Number(q));
        rotor_system(&par).0
    }
}

/// The value in `p` of the gap parameter `key` (`lp` or `R0`); any other key is an error
/// that names it.
fn gap_value(p: &Params, key: &str) -> Result<f64> {
    match key {
        "lp" => Ok(p.lp),
        "R0" => Ok(p.r0),
        _ => bail!("gap parameter must be lp or R0, got {key:?}"),
    }
}

/// Continuation settings for the rotor's periodic orbits on the angle section.
pub fn rotor_cont_settings(p: &Params, rtol: f64) -> ContSettings {
    ContSettings {
        shoot: ShootSettings {
            integration: Settings::with_tolerances(rtol, rtol * 0.1),
            // One return of the whirl (k = 1): a lost iterate fails after 50 time units.
            t_max: crate::branches::RETURN_TIME_LIMIT,
            ..ShootSettings::default()
        },
        h0: 0.05,
        h_max: 0.2,
        steps: 200,
        gap_events: Some(gap_events(p)),
        ..ContSettings::default()
    }
}

/// The closed-form whirl at speed `s` ([`whirl`]) refined by Newton on [`ANGLE_SECTION`]
/// at the torque ratio that sustains it: the periodic orbit and that `T/Ta`.
pub fn whirl_orbit(p: &Params, s: f64, shoot: &ShootSettings) -> Result<(PeriodicOrbit, f64)> {
    let (x0, r0) = whirl(p, s);
    let orbit = find_orbit(&InTorque(p.clone()).build(r0), &ANGLE_SECTION, &x0, shoot)
        .with_context(|| format!("no whirl at speed {s} (T/Ta = {r0})"))?;
    Ok((orbit, r0))
}

/// Follows the whirl from speed `s0` toward decreasing torque until it grazes the pins;
/// returns the located grazing.
pub fn locate_whirl_grazing(p: &Params, s0: f64, set: &ContSettings) -> Result<Bifurcation> {
    let (orbit, r0) = whirl_orbit(p, s0, &set.shoot)?;
    let fam = InTorque(p.clone());
    // Stop where a branch going round the grazing corner comes back to the start.
    let set = ContSettings {
        p_max: set.p_max.min(r0),
        stop_at: Some(BifurcationKind::Grazing),
        ..set.clone()
    };
    let br = continue_branch(&fam, &ANGLE_SECTION, &orbit.x, r0, -1.0, &set)
        .context("continuing the whirl")?;
    br.bifurcations
        .into_iter()
        .find(|b| b.kind == BifurcationKind::Grazing)
        .with_context(|| {
            format!(
                "the whirl did not graze down to T/Ta = {}",
                br.points.last().map_or(r0, |q| q.p)
            )
        })
}

/// The whirl's grazing curve in the (`T/Ta`, gap) plane through the gap values `qs` of
/// `key` (`lp` or `R0`), starting from the grazing at the parameters `p`.
pub fn grazing_curve(
    p: &Params,
    key: &'static str,
    qs: &[f64],
    cont: &ContSettings,
) -> Result<Curve> {
    let q0 = gap_value(p, key)?;
    let (s_g, _) = whirl_grazing(p)?;
    let start = locate_whirl_grazing(p, s_g + 0.2, cont)?;
    let fam = InTorqueAndGap {
        params: p.clone(),
        key,
    };
    let set = CurveSettings {
        cont: ContSettings {
            h0: 0.02,
            h_max: 0.05,
            steps: 60,
            ..cont.clone()
        },
        backoff: 0.15,
        reach: 1.0,
    };
    Ok(follow_curve(
        &fam,
        &ANGLE_SECTION,
        &start,
        q0,
        -1.0,
        qs,
        &set,
    )?)
}

/// Largest step in the gap parameter between two slices of [`grazing_curve_through`].
pub const MAX_GAP_STEP: f64 = 0.05;

/// The whirl's grazing curve sampled at given gap values, with the closed form beside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GrazingCurve {
    /// The gap parameter's key (`lp` or `R0`).
    pub key: String,
    /// Gap values reached, increasing (the parameters' own value included).
    pub gap: Vec<f64>,
    /// `T/Ta` of the grazing located by the continuation at each gap value.
    pub torque_ratio: Vec<f64>,
    /// Speed `phi'` of the grazing whirl.
    pub speed: Vec<f64>,
    /// The closed form's `T/Ta` at each gap value.
    pub closed_form: Vec<f64>,
    /// Why the curve does not reach every requested gap value, if it does not.
    pub stopped: Vec<String>,
}

/// The whirl's grazing curve through the gap values `qs` of `key` (any order; those on
/// either side of the parameters' own value are followed outwards from it, with
/// intermediate slices every [`MAX_GAP_STEP`] at most, all kept).
pub fn grazing_curve_through(
    p: &Params,
    key: &'static str,
    qs: &[f64],
    cont: &ContSettings,
) -> Result<GrazingCurve> {
    let q0 = gap_value(p, key)?;
    // Outwards from q0 on each side, through every requested value, in steps of at most
    // MAX_GAP_STEP (a slice restarts from the previous slice's whirl, which must still
    // clear the pins).
    let side = |target: Option<f64>| -> Vec<f64> {
        let Some(t) = target else {
            return Vec::new();
        };
        let n = ((t - q0).abs() / MAX_GAP_STEP).ceil().max(1.0) as usize;
        let mut v: Vec<f64> = (1..=n)
            .map(|i| q0 + (t - q0) * i as f64 / n as f64)
            .collect();
        v.extend(qs.iter().copied().filter(|&q| (q - q0) * (t - q0) > 0.0));
        v.sort_by(|a, b| ((a - q0).abs()).total_cmp(&(b - q0).abs()));
        v.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        v
    };
    let hi = qs
        .iter()
        .copied()
        .filter(|&q| q > q0)
        .fold(None, |m: Option<f64>, q| Some(m.map_or(q, |m| m.max(q))));
    let lo = qs
        .iter()
        .copied()
        .filter(|&q| q < q0)
        .fold(None, |m: Option<f64>, q| Some(m.map_or(q, |m| m.min(q))));
    let (up, down) = (side(hi), side(lo));
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    let mut out = GrazingCurve {
        key: key.to_string(),
        ..GrazingCurve::default()
    };
    for side in [up, down] {
        if side.is_empty() {
            continue;
        }
        let curve = grazing_curve(p, key, &side, cont)?;
        pts.extend(curve.points.iter().map(|c| (c.q, c.point.p, c.point.x[5])));
        out.stopped.extend(curve.stopped);
    }
    if pts.is_empty() {
        let (s_g, _) = whirl_grazing(p)?;
        let b = locate_whirl_grazing(p, s_g + 0.2, cont)?;
        pts.push((q0, b.point.p, b.point.x[5]));
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.dedup_by(|a, b| a.0 == b.0);
    for (q, r, s) in pts {
        let mut pq = p.clone();
        let _ = pq.set(key, Value::Number(q));
        out.closed_form
            .push(whirl_grazing(&pq).map_or(f64::NAN, |g| g.1));
        out.gap.push(q);
        out.torque_ratio.push(r);
        out.speed.push(s);
    }
    Ok(out)
}
