//! Orbit signatures (interim classifier; the full rule set and its tests are in progress).
//!
//! whirl: no impact; ring-rub: a ring contact; otherwise the smallest period `p` of the
//! contact and force sequence, locked to a whole number of revolutions; `lemon`: two
//! opposite pins alternating; `star`: every pin in angular order; else `periodic`; no
//! period: `irregular`.

use crate::steady::{Impact, SteadyResult};
use model::Params;

/// The named orbit types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum OrbitKind {
    /// No contact in the steady part.
    Whirl,
    /// Two opposite pins, alternating.
    Lemon,
    /// Every pin in turn.
    Star,
    /// A ring contact.
    RingRub,
    /// Periodic, none of the above.
    Periodic,
    /// No period.
    Irregular,
}

impl OrbitKind {
    /// Name.
    pub fn name(self) -> &'static str {
        match self {
            OrbitKind::Whirl => "whirl",
            OrbitKind::Lemon => "lemon",
            OrbitKind::Star => "star",
            OrbitKind::RingRub => "ring-rub",
            OrbitKind::Periodic => "periodic",
            OrbitKind::Irregular => "irregular",
        }
    }
    /// Code.
    pub fn code(self) -> i64 {
        self as i64
    }
    /// Mapping.
    pub fn mapping() -> &'static str {
        "-1=failed,0=whirl,1=lemon,2=star,3=ring_rub,4=periodic,5=irregular"
    }
    /// From a name.
    pub fn from_name(s: &str) -> Option<OrbitKind> {
        [
            OrbitKind::Whirl,
            OrbitKind::Lemon,
            OrbitKind::Star,
            OrbitKind::RingRub,
            OrbitKind::Periodic,
            OrbitKind::Irregular,
        ]
        .into_iter()
        .find(|k| k.name() == s)
    }
}

/// Settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignatureSettings {
    /// Force tolerance.
    pub force_rel_tol: f64,
    /// Periods needed.
    pub min_repeats: usize,
    /// Longest period.
    pub max_period_impacts: usize,
    /// Revolution tolerance.
    pub revolution_tol: f64,
}

impl Default for SignatureSettings {
    fn default() -> Self {
        SignatureSettings {
            force_rel_tol: 0.02,
            min_repeats: 3,
            max_period_impacts: 64,
            revolution_tol: 0.05,
        }
    }
}

/// A signature.
#[derive(Clone, Debug, PartialEq)]
pub struct Signature {
    /// Kind.
    pub kind: OrbitKind,
    /// Sequence of one period.
    pub sequence: Vec<i64>,
    /// Impacts per period.
    pub period_impacts: usize,
    /// Revolutions per period.
    pub period_revolutions: u32,
    /// Force levels.
    pub force_levels: usize,
    /// Ring contact.
    pub ring_contact: bool,
    /// Contacts.
    pub contacts: Vec<i64>,
}

impl Signature {
    /// Label.
    pub fn label(&self) -> String {
        format!("{} {:?}", self.kind.name(), self.sequence)
    }
}

/// Classify.
pub fn classify(
    impacts: &[Impact],
    revolutions: f64,
    pin_angles: &[f64],
    s: &SignatureSettings,
) -> Signature {
    let mut contacts: Vec<i64> = impacts.iter().map(|i| i.contact).collect();
    contacts.sort_unstable();
    contacts.dedup();
    let ring = contacts.contains(&-1);
    let mut out = Signature {
        kind: OrbitKind::Irregular,
        sequence: vec![],
        period_impacts: 0,
        period_revolutions: 0,
        force_levels: 0,
        ring_contact: ring,
        contacts,
    };
    let n = impacts.len();
    if n == 0 {
        out.kind = OrbitKind::Whirl;
        return out;
    }
    if ring {
        out.kind = OrbitKind::RingRub;
        return out;
    }
    let fmax = impacts.iter().map(|i| i.force).fold(0.0, f64::max);
    let tol = s.force_rel_tol * fmax;
    let p = (1..=s.max_period_impacts.min(n / s.min_repeats.max(1))).find(|&p| {
        (0..n - p).all(|j| {
            impacts[j].contact == impacts[j + p].contact
                && (impacts[j].force - impacts[j + p].force).abs() <= tol
        })
    });
    let Some(p) = p else { return out };
    let revs = revolutions * p as f64 / n as f64;
    if (revs - revs.round()).abs() > s.revolution_tol || revs.round() < 1.0 {
        return out;
    }
    let seq: Vec<i64> = impacts[..p].iter().map(|i| i.contact).collect();
    let mut f: Vec<f64> = impacts[..p].iter().map(|i| i.force).collect();
    f.sort_by(f64::total_cmp);
    out.force_levels = 1 + f.windows(2).filter(|w| w[1] - w[0] > tol).count();
    out.period_impacts = p;
    out.period_revolutions = revs.round() as u32;
    let np = pin_angles.len();
    let mut set = seq.clone();
    set.sort_unstable();
    set.dedup();
    let alternating = (0..p).all(|j| seq[j] != seq[(j + 1) % p]);
    let opposite = set.len() == 2 && {
        let d = (pin_angles[set[0] as usize] - pin_angles[set[1] as usize])
            .rem_euclid(2.0 * std::f64::consts::PI);
        (d - std::f64::consts::PI).abs() < 1e-9
    };
    let mut order: Vec<usize> = (0..np).collect();
    order.sort_by(|&a, &b| {
        pin_angles[a]
            .rem_euclid(std::f64::consts::TAU)
            .total_cmp(&pin_angles[b].rem_euclid(std::f64::consts::TAU))
    });
    let rank = |c: i64| order.iter().position(|&o| o as i64 == c).unwrap_or(0);
    let star = np >= 3 && set.len() == np && p % np == 0 && {
        let step = |j: usize| (rank(seq[(j + 1) % p]) + np - rank(seq[j])) % np;
        let s0 = step(0);
        (s0 == 1 || s0 == np - 1) && (0..p).all(|j| step(j) == s0)
    };
    out.kind = if opposite && alternating {
        OrbitKind::Lemon
    } else if star {
        OrbitKind::Star
    } else {
        OrbitKind::Periodic
    };
    out.sequence = seq;
    out
}

/// Of a steady run.
pub fn of_steady(r: &SteadyResult, p: &Params, s: &SignatureSettings) -> Signature {
    let revs = r.mean_speed * r.duration / std::f64::consts::TAU;
    classify(&r.impacts, revs, &p.pin_angle_list(), s)
}
