//! The signature of a settled run: the name the paper gives its steady orbit, from the
//! impacts of the recorded steady part alone.
//!
//! The rules, applied in this order to the impacts (contact, peak force, in time order)
//! of `R` recorded rotor revolutions, `n` impacts, `F = max force`, on a bearing of pins
//! at angles `theta_0..theta_{np-1}` (settings [`SignatureSettings`]):
//!
//! 1. no impact: `whirl` (an impactless whirl);
//! 2. any ring contact (contact `-1`): `ring-rub`;
//! 3. the period: the smallest `p <= max_period_impacts` with
//!    `contact[j] == contact[j + p]` and `|force[j] - force[j + p]| <= force_rel_tol F`
//!    for every `j`, and at least `min_repeats` full periods recorded (`n >= min_repeats p`).
//!    None: `irregular`;
//! 4. the revolutions per period, `R p / n`, must be within `revolution_tol` of an integer
//!    `>= 1`, else `irregular` (impacts that repeat but are not locked to the rotation);
//! 5. the force levels: the `p` peak forces of one period, sorted; a new level where the
//!    gap between neighbours exceeds `force_rel_tol F` (without a period, over every
//!    impact);
//! 6. `lemon`: the period's contacts are exactly two pins whose angles differ by `pi`
//!    (mod `2 pi`, within `1e-9`), alternating (never the same pin twice in a row, the
//!    period read cyclically); `star`: a bearing of at least three pins, the period's
//!    contacts are every pin, each equally often, and every `np` consecutive impacts
//!    visit the pins in angular order, all in one direction (either sense); otherwise
//!    `periodic`.
//!
//! The fields of a [`Signature`] beside its kind are descriptive and filled whatever the
//! rule that named it: the period (`p`, its contacts, its revolutions, `0` when not locked
//! to the rotation) whenever rule 3 finds one, the force levels, the contacts touched.
//!
//! A run's revolutions come from its record: `mean_speed * duration / (2 pi)` for a
//! [`SteadyResult`] ([`of_steady`]) or a sweep's [`Point`] ([`of_point`]); a logged
//! trajectory's impacts come from its contact log ([`impacts_of`], [`of_log_after`],
//! [`of_second_half`]), a figure's steady orbit's too ([`of_steady_orbit`]); a basins
//! attractor, which records no impacts, is run again from its first section point
//! ([`of_attractor`]).

use std::f64::consts::{PI, TAU};

use model::EventKind;
use model::state::{PHI, U, V};
use serde::{Deserialize, Serialize};

use crate::run::ContactLog;
use crate::steady::{Impact, SteadyResult};
use crate::torque_sweep::{Point, Status};

/// The named orbit types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum OrbitKind {
    /// No impact in the steady part: an impactless circular whirl.
    Whirl,
    /// A biconvex orbit hitting two opposite pins in turn.
    Lemon,
    /// An orbit hitting every pin in turn, in angular order.
    Star,
    /// Any contact with the ring.
    RingRub,
    /// Periodic impacts locked to the rotation, of no other named shape.
    Periodic,
    /// Impacts without a period, or repeating but not locked to the rotation.
    Irregular,
}

impl OrbitKind {
    /// Every kind, in code order.
    pub const ALL: [OrbitKind; 6] = [
        OrbitKind::Whirl,
        OrbitKind::Lemon,
        OrbitKind::Star,
        OrbitKind::RingRub,
        OrbitKind::Periodic,
        OrbitKind::Irregular,
    ];

    /// The code written to datasets for a failed run (no signature).
    pub const FAILED_CODE: i64 = -1;

    /// The kind's name: `whirl`, `lemon`, `star`, `ring-rub`, `periodic`, `irregular`.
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

    /// The integer code written to datasets, `0..=5` in the order of [`OrbitKind::ALL`];
    /// [`OrbitKind::FAILED_CODE`] (`-1`) is a failed run.
    pub fn code(self) -> i64 {
        match self {
            OrbitKind::Whirl => 0,
            OrbitKind::Lemon => 1,
            OrbitKind::Star => 2,
            OrbitKind::RingRub => 3,
            OrbitKind::Periodic => 4,
            OrbitKind::Irregular => 5,
        }
    }

    /// The kind of a code (`None` for `-1` or any other code).
    pub fn from_code(code: i64) -> Option<OrbitKind> {
        OrbitKind::ALL.into_iter().find(|k| k.code() == code)
    }

    /// The enum mapping of the signature datasets (attribute `kinds`).
    pub fn mapping() -> &'static str {
        "-1=failed,0=whirl,1=lemon,2=star,3=ring_rub,4=periodic,5=irregular"
    }

    /// The kind of a name as [`OrbitKind::name`] gives it (`ring_rub` also accepted, as in
    /// [`OrbitKind::mapping`]).
    pub fn from_name(s: &str) -> Option<OrbitKind> {
        let s = s.trim();
        if s == "ring_rub" {
            return Some(OrbitKind::RingRub);
        }
        OrbitKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// Settings of the rules (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignatureSettings {
    /// Forces agree (one period to the next; one level) within this fraction of the
    /// largest peak force.
    pub force_rel_tol: f64,
    /// Full periods that must be recorded for a period to count.
    pub min_repeats: usize,
    /// Longest period tried, in impacts.
    pub max_period_impacts: usize,
    /// Revolutions per period must be within this of an integer `>= 1`.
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

/// A settled run's signature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Signature {
    /// The orbit's kind.
    pub kind: OrbitKind,
    /// Contacts of one period in time order (pins `0..np-1`, ring `-1`); empty if no
    /// period was found.
    pub sequence: Vec<i64>,
    /// Impacts per period (0 none).
    pub period_impacts: usize,
    /// Rotor revolutions per period (0 none, or a period not locked to the rotation).
    pub period_revolutions: u32,
    /// Distinct peak-force levels in one period (over every impact if no period).
    pub force_levels: usize,
    /// Whether the ring was touched.
    pub ring_contact: bool,
    /// Contacts touched, sorted.
    pub contacts: Vec<i64>,
}

impl Signature {
    /// A one-line description, e.g. `star: pins 0,1,2,3 per 1 rev, 1 force level`.
    pub fn label(&self) -> String {
        let kind = self.kind.name();
        if self.contacts.is_empty() {
            return format!("{kind}: no impact");
        }
        let names: Vec<String> = self
            .contacts
            .iter()
            .filter(|&&c| c >= 0)
            .map(|c| c.to_string())
            .collect();
        let mut what = Vec::new();
        if !names.is_empty() {
            let pins = if names.len() == 1 { "pin" } else { "pins" };
            what.push(format!("{pins} {}", names.join(",")));
        }
        if self.ring_contact {
            what.push("ring".to_string());
        }
        let mut s = format!("{kind}: {}", what.join(" + "));
        if self.period_revolutions > 0 {
            let revs = if self.period_revolutions == 1 {
                "rev"
            } else {
                "revs"
            };
            s.push_str(&format!(" per {} {revs}", self.period_revolutions));
        }
        let levels = if self.force_levels == 1 {
            "level"
        } else {
            "levels"
        };
        s.push_str(&format!(", {} force {levels}", self.force_levels));
        s
    }
}

/// The smallest period of the impacts by rule 3 of the module docs.
fn period(impacts: &[Impact], fmax: f64, s: &SignatureSettings) -> Option<usize> {
    let n = impacts.len();
    let tol = s.force_rel_tol * fmax;
    (1..=s.max_period_impacts)
        .take_while(|&p| n >= s.min_repeats.max(1) * p)
        .find(|&p| {
            (0..n - p).all(|j| {
                let (a, b) = (&impacts[j], &impacts[j + p]);
                a.contact == b.contact && (a.force - b.force).abs() <= tol
            })
        })
}

/// Distinct force levels of `forces` (rule 5).
fn force_levels(forces: &[f64], fmax: f64, s: &SignatureSettings) -> usize {
    if forces.is_empty() {
        return 0;
    }
    let mut f = forces.to_vec();
    f.sort_by(f64::total_cmp);
    1 + f
        .windows(2)
        .filter(|w| w[1] - w[0] > s.force_rel_tol * fmax)
        .count()
}

/// The angle of `pin` (NaN if the bearing has no such pin).
fn pin_angle(pin: i64, pin_angles: &[f64]) -> f64 {
    usize::try_from(pin)
        .ok()
        .and_then(|i| pin_angles.get(i).copied())
        .unwrap_or(f64::NAN)
}

/// Whether the period's contacts `seq` make a lemon (rule 6).
fn is_lemon(seq: &[i64], pin_angles: &[f64]) -> bool {
    let mut pins = seq.to_vec();
    pins.sort_unstable();
    pins.dedup();
    let [a, b] = pins[..] else {
        return false;
    };
    if a < 0 || b < 0 {
        return false;
    }
    let d = (pin_angle(b, pin_angles) - pin_angle(a, pin_angles)).rem_euclid(TAU);
    let opposite = (d - PI).abs() <= 1e-9;
    let alternating = (0..seq.len()).all(|j| seq[j] != seq[(j + 1) % seq.len()]);
    opposite && alternating
}

/// Whether the period's contacts `seq` make a star (rule 6).
fn is_star(seq: &[i64], pin_angles: &[f64]) -> bool {
    let np = pin_angles.len();
    if np < 3 || seq.is_empty() {
        return false;
    }
    let Some(idx) = seq
        .iter()
        .map(|&c| usize::try_from(c).ok().filter(|&i| i < np))
        .collect::<Option<Vec<usize>>>()
    else {
        return false;
    };
    let counts = (0..np).map(|i| idx.iter().filter(|&&j| j == i).count());
    let counts: Vec<usize> = counts.collect();
    if counts[0] == 0 || counts.iter().any(|&c| c != counts[0]) {
        return false;
    }
    // Each pin's rank in angular order.
    let mut order: Vec<usize> = (0..np).collect();
    order.sort_by(|&i, &j| {
        let a = pin_angles[i].rem_euclid(TAU);
        a.total_cmp(&pin_angles[j].rem_euclid(TAU))
    });
    let mut rank = vec![0; np];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    let step = |j: usize| (rank[idx[(j + 1) % idx.len()]] + np - rank[idx[j]]) % np;
    let first = step(0);
    (first == 1 || first == np - 1) && (0..idx.len()).all(|j| step(j) == first)
}

/// The signature of the `impacts` (in time order) of `revolutions` rotor revolutions on
/// a bearing of pins at `pin_angles`, by the rules of the module docs.
pub fn classify(
    impacts: &[Impact],
    revolutions: f64,
    pin_angles: &[f64],
    s: &SignatureSettings,
) -> Signature {
    let n = impacts.len();
    let mut contacts: Vec<i64> = impacts.iter().map(|i| i.contact).collect();
    contacts.sort_unstable();
    contacts.dedup();
    let ring_contact = contacts.contains(&-1);
    let fmax = impacts.iter().map(|i| i.force).fold(0.0, f64::max);
    let forces: Vec<f64> = impacts.iter().map(|i| i.force).collect();
    let mut sig = Signature {
        kind: OrbitKind::Irregular,
        sequence: Vec::new(),
        period_impacts: 0,
        period_revolutions: 0,
        force_levels: force_levels(&forces, fmax, s),
        ring_contact,
        contacts,
    };
    if n == 0 {
        sig.kind = OrbitKind::Whirl;
        return sig;
    }
    let period = period(impacts, fmax, s);
    let mut locked = false;
    if let Some(p) = period {
        sig.period_impacts = p;
        sig.sequence = impacts[..p].iter().map(|i| i.contact).collect();
        sig.force_levels = force_levels(&forces[..p], fmax, s);
        let per = revolutions * p as f64 / n as f64;
        let k = per.round();
        locked = k >= 1.0 && (per - k).abs() <= s.revolution_tol;
        if locked {
            sig.period_revolutions = k as u32;
        }
    }
    sig.kind = if ring_contact {
        OrbitKind::RingRub
    } else if !locked {
        OrbitKind::Irregular
    } else if is_lemon(&sig.sequence, pin_angles) {
        OrbitKind::Lemon
    } else if is_star(&sig.sequence, pin_angles) {
        OrbitKind::Star
    } else {
        OrbitKind::Periodic
    };
    sig
}

/// The signature of a steady run: its recorded impacts over
/// `mean_speed * duration / (2 pi)` revolutions, pins of `p`.
pub fn of_steady(r: &SteadyResult, p: &model::Params, s: &SignatureSettings) -> Signature {
    let revolutions = r.mean_speed * r.duration / TAU;
    classify(&r.impacts, revolutions, &p.pin_angle_list(), s)
}

/// The signature of a torque sweep's point, as [`of_steady`] of its run; `None` for a
/// failed run.
pub fn of_point(pt: &Point, p: &model::Params, s: &SignatureSettings) -> Option<Signature> {
    (pt.status != Status::Failed).then(|| {
        let revolutions = pt.mean_speed * pt.duration / TAU;
        classify(&pt.impacts, revolutions, &p.pin_angle_list(), s)
    })
}

/// The dataset code of an optional signature: its kind's code, `-1` for none (a failed
/// run).
pub fn code_of(sig: Option<&Signature>) -> i64 {
    sig.map_or(OrbitKind::FAILED_CODE, |s| s.kind.code())
}

/// The impacts of a contact log, as a steady run records them: a contact interval (onset
/// to release of one contact) is an impact at its largest force peak (time, force, disk
/// centre there); an interval without a force peak, or not closed by a release in the
/// log, is none. In the order of the releases.
pub fn impacts_of(log: &ContactLog) -> Vec<Impact> {
    let dim = log.dim.max(1);
    let mut open: Vec<(i64, Option<Impact>)> = Vec::new();
    let mut out = Vec::new();
    let (onset, peak, release) = (
        EventKind::Onset.code(),
        EventKind::ForcePeak.code(),
        EventKind::Release.code(),
    );
    for i in 0..log.len() {
        let c = log.contact[i];
        let slot = match open.iter().position(|(k, _)| *k == c) {
            Some(j) => j,
            None => {
                open.push((c, None));
                open.len() - 1
            }
        };
        let k = log.kind[i];
        if k == onset {
            open[slot].1 = None;
        } else if k == peak {
            let f = log.normal_force[i];
            if open[slot].1.is_none_or(|p| f > p.force) {
                let x = log.state.get(i * dim..(i + 1) * dim);
                let (u, v) = x.map_or((f64::NAN, f64::NAN), |x| {
                    (
                        x.get(U).copied().unwrap_or(f64::NAN),
                        x.get(V).copied().unwrap_or(f64::NAN),
                    )
                });
                open[slot].1 = Some(Impact {
                    time: log.time[i],
                    force: f,
                    u,
                    v,
                    contact: c,
                });
            }
        } else if k == release
            && let Some(imp) = open[slot].1.take()
        {
            out.push(imp);
        }
    }
    out
}

/// The signature of the part of a logged trajectory after `t_from`, up to `t_end`, whose
/// rotor angle is `phi_end` there: the impacts of the events at `t >= t_from`
/// ([`impacts_of`]), over the revolutions from `t_from` to `t_end`. The angle at `t_from`
/// is interpolated linearly between the events around it (before the first event, from
/// `(0, phi_start)`; after the last, to `(t_end, phi_end)`).
pub fn of_log_after(
    log: &ContactLog,
    t_from: f64,
    (phi_start, t_end, phi_end): (f64, f64, f64),
    pin_angles: &[f64],
    s: &SignatureSettings,
) -> Signature {
    let dim = log.dim.max(1);
    let phi_at = |i: usize| log.state.get(i * dim + PHI).copied().unwrap_or(f64::NAN);
    let first = log.time.iter().position(|&t| t >= t_from);
    let from = first.unwrap_or(log.len());
    // The events around `t_from`: the last before it and the first at or after it.
    let (t0, p0) = match from {
        0 => (0.0, phi_start),
        i => (log.time[i - 1], phi_at(i - 1)),
    };
    let (t1, p1) = match first {
        Some(i) => (log.time[i], phi_at(i)),
        None => (t_end, phi_end),
    };
    let phi_from = if t1 > t0 {
        p0 + (p1 - p0) * (t_from - t0) / (t1 - t0)
    } else {
        p1
    };
    let tail = ContactLog {
        time: log.time[from..].to_vec(),
        kind: log.kind[from..].to_vec(),
        contact: log.contact[from..].to_vec(),
        state: log.state[(from * dim).min(log.state.len())..].to_vec(),
        normal_force: log.normal_force[from..].to_vec(),
        dim: log.dim,
    };
    let revolutions = (phi_end - phi_from) / TAU;
    classify(&impacts_of(&tail), revolutions, pin_angles, s)
}

/// The signatures of a torque sweep's points ([`of_point`]), in grid order.
pub fn of_points(
    points: &[Point],
    p: &model::Params,
    s: &SignatureSettings,
) -> Vec<Option<Signature>> {
    points.iter().map(|pt| of_point(pt, p, s)).collect()
}

/// The signature of a figure's steady orbit: the impacts of its contact log
/// ([`impacts_of`]) over its revolutions, pins of `p`.
pub fn of_steady_orbit(
    o: &crate::regime::SteadyOrbit,
    p: &model::Params,
    s: &SignatureSettings,
) -> Signature {
    classify(
        &impacts_of(&o.events),
        o.revolutions,
        &p.pin_angle_list(),
        s,
    )
}

/// The signature of a basins attractor: the steady run ([`crate::steady::steady_run`],
/// criteria `c`) of the rotor of `p` started on the attractor's first section point
/// (the rotor's `u, u', v, v', phi'` from the point, `phi = 0`, every other initial
/// state from `p`), classified by [`of_steady`]. An attractor without section points has
/// none.
pub fn of_attractor(
    a: &crate::basins::Endpoint,
    p: &model::Params,
    method: integrator::Method,
    settings: &integrator::Settings,
    c: &crate::steady::SteadyCriteria,
    s: &SignatureSettings,
) -> anyhow::Result<Signature> {
    use model::params::Value;
    let point = a
        .points
        .first()
        .ok_or_else(|| anyhow::anyhow!("the attractor has no section point"))?;
    let mut q = p.clone();
    let keys = ["u0", "du0", "v0", "dv0", "dphi0"];
    anyhow::ensure!(
        point.len() >= keys.len(),
        "a section point of {} states, not at least {}",
        point.len(),
        keys.len()
    );
    for (k, &x) in keys.iter().zip(point) {
        q.set(k, Value::Number(x))?;
    }
    q.set("phi0", Value::Number(0.0))?;
    q.validate()?;
    let r = crate::steady::steady_run(&q, method, settings, c)?;
    Ok(of_steady(&r, &q, s))
}

/// The signature of a logged trajectory's second half: [`of_log_after`] from
/// `t_final / 2` to `t_final`, the angle at the start from the initial state of `p`.
pub fn of_second_half(
    tr: &crate::orbits::Trajectory,
    p: &model::Params,
    s: &SignatureSettings,
) -> Signature {
    let phi_start = crate::run::rotor_system(p).1[PHI];
    let phi_end = tr.final_state.get(PHI).copied().unwrap_or(f64::NAN);
    let ends = (phi_start, tr.t_final, phi_end);
    of_log_after(&tr.events, tr.t_final / 2.0, ends, &p.pin_angle_list(), s)
}
