//! Periodic impact orbits of the rotor and their branches in one parameter.
//!
//! ```text
//!     section     S = { phi = phi_s (mod 2 pi) },  crossed with phi increasing,
//!     orbit       P^k(x; p) = x + 2 pi k e_phi,    x in S, every contact open at x,
//!     Newton      (DP^k - I) dx = -(P^k(x) - x - 2 pi k e_phi),
//!     Floquet     lambda_i = eig(Q^T DP^k Q)       (5 x 5, saltation-aware DP^k),
//!     peak force  F_j = max { kp delta_j(t) : t in contact interval j }   (delta_j' = 0),
//! ```
//!
//! `p` is the torque ratio `T/Ta`, the clearance `R0` or the pin length `lp`
//! ([`BranchParameter`]). With the non-ideal drive the time of `k` returns (the
//! period) is part of the unknowns through the section; the spin `phi'` is a state.
//! The phase `phi_s` is chosen in the middle of the widest arc of `phi mod 2 pi` that
//! the steady orbit travels without any contact, so that the section point is in free
//! flight and the contact modes of the rotor built at `p` (all open) are the right ones.
//! An orbit is found from the steady part of a run (criteria of [`crate::steady`]):
//! its section points give the period `k` (smallest `k` whose points repeat), then
//! Newton's method on `P^k` (single shooting; multiple shooting through the `k`
//! returns if that fails). Branches are continued by pseudo-arclength
//! ([`continuation::continuation::continue_branch`]) with fold, period-doubling and
//! Neimark-Sacker location; at a period doubling the branch of period `2k` is started
//! from `x_pd +- a v` (`v` the eigenvector of the multiplier `-1`).

use std::f64::consts::PI;

use anyhow::{Context, Result};
use continuation::continuation::continue_branch;
use continuation::multishoot::find_multi_orbit;
use continuation::section::Shot;
use continuation::shooting::{SectionReturn, residual, section_map};
use continuation::{BifurcationKind, ContSettings, Family, Section, ShootSettings};
use integrator::{IntegrateOutcome, Integrator, Method, Settings};
use model::state::PHI;
use model::{ContactLaw, EventKind, Params, Rotor, RotorSystem, Transition};
use poincare::PeriodSettings;
use serde::{Deserialize, Serialize};

use crate::regime::{RegimeSettings, Transient, end_of_transient};
use crate::run::{ContactRecorder, contact_observer};
use crate::steady::SteadyCriteria;

mod explore;
mod serial;
pub use explore::{
    Exploration, ExploreSettings, Seed, explore, explore_with, follow_both_ways, follow_doubling,
    on_branch, seed_orbit, seed_work, seeds_description,
};

/// The continuation parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BranchParameter {
    /// The torque ratio `T/Ta` (`torque_ratio`).
    TorqueRatio,
    /// The radial clearance to the ring `R0`; the pin tips move with it (`g = R0 - lp`).
    R0,
    /// The pin length `lp`; the ring stays (`g = R0 - lp`).
    Lp,
}

impl BranchParameter {
    /// The parameter key (as in the parameter files).
    pub fn key(self) -> &'static str {
        match self {
            BranchParameter::TorqueRatio => "torque_ratio",
            BranchParameter::R0 => "R0",
            BranchParameter::Lp => "lp",
        }
    }

    /// Sets the parameter in `p` to `v` (not validated).
    pub fn set(self, p: &mut Params, v: f64) {
        match self {
            BranchParameter::TorqueRatio => p.torque_ratio = v,
            BranchParameter::R0 => p.r0 = v,
            BranchParameter::Lp => p.lp = v,
        }
    }

    /// Parse a parameter key.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "torque_ratio" => Ok(BranchParameter::TorqueRatio),
            "R0" => Ok(BranchParameter::R0),
            "lp" => Ok(BranchParameter::Lp),
            other => anyhow::bail!(
                "continuation parameter must be torque_ratio, R0 or lp, got {other:?}"
            ),
        }
    }
}

/// The rotor as a one-parameter family for the continuation crate.
#[derive(Clone, Debug)]
pub struct RotorFamily {
    /// Every other parameter.
    pub base: Params,
    /// Which parameter varies.
    pub parameter: BranchParameter,
}

impl RotorFamily {
    /// The family through `base` (validated) in `parameter`.
    pub fn new(base: Params, parameter: BranchParameter) -> Result<Self> {
        base.validate()?;
        Ok(RotorFamily { base, parameter })
    }

    /// The parameter value of the base set.
    pub fn value(&self) -> f64 {
        self.base.get(self.parameter.key()).unwrap_or(f64::NAN)
    }

    /// The parameters at `p` (not validated).
    pub fn params_at(&self, p: f64) -> Params {
        let mut q = self.base.clone();
        self.parameter.set(&mut q, p);
        q
    }

    /// The parameters at `p`, validated: an error names the bad value.
    pub fn checked_params_at(&self, p: f64) -> Result<Params> {
        let q = self.params_at(p);
        q.validate().with_context(|| {
            format!(
                "{} = {p} is not a valid parameter set",
                self.parameter.key()
            )
        })?;
        Ok(q)
    }

    /// The rotor at `p` with every contact open (the section points are in free flight).
    pub fn system(&self, p: f64) -> RotorSystem {
        let rotor = Rotor::from_params(&self.params_at(p));
        let open = vec![0.0; rotor.dim()];
        RotorSystem::new(rotor, &open)
    }
}

impl Family for RotorFamily {
    type System = RotorSystem;
    fn build(&self, p: f64) -> RotorSystem {
        self.system(p)
    }
}

/// The section `phi = phase (mod 2 pi)`.
pub fn angle_section(phase: f64) -> Section {
    Section::Angle {
        index: PHI,
        phase,
        direction: integrator::Direction::Rising,
    }
}

/// The phase of an angle section.
pub fn section_phase(s: &Section) -> f64 {
    match s {
        Section::Angle { phase, .. } => *phase,
        Section::Hyperplane { .. } => f64::NAN,
    }
}

/// The smallest gap over every contact at `x` (negative: some contact closed).
pub fn min_gap(sys: &RotorSystem, x: &[f64]) -> f64 {
    let c = &sys.rotor().contacts;
    (0..c.n_contacts())
        .map(|j| c.kinematics(j, x).gap)
        .fold(f64::INFINITY, f64::min)
}

/// One contact interval of an orbit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Contact: pins `0..np-1`, ring `-1`.
    pub contact: i64,
    /// Peak normal force of the interval (unit `k1 eps`).
    pub force: f64,
    /// Time of the release after the section point.
    pub release_time: f64,
    /// Rotor angle at the onset.
    pub phi_onset: f64,
    /// Rotor angle at the release.
    pub phi_release: f64,
}

/// Observer of contact intervals (onset, release with its interval peak) and of stick
/// phases, for the rotor alone or wrapped in a [`Shot`].
#[derive(Clone, Debug, Default)]
struct IntervalObserver {
    onset_phi: Vec<f64>,
    peaks: Vec<Peak>,
    sticks: usize,
    t0: f64,
}

impl ContactRecorder for IntervalObserver {
    fn switching(&mut self, _t: f64, _x_after: &[f64], sys: &RotorSystem) {
        if self.onset_phi.len() < sys.modes().len() {
            self.onset_phi.resize(sys.modes().len(), f64::NAN);
        }
    }

    fn transition(&mut self, t: f64, x: &[f64], tr: &Transition) {
        match tr.kind {
            EventKind::Onset => self.onset_phi[tr.index] = x[PHI],
            EventKind::Release => {
                self.peaks.push(Peak {
                    contact: tr.contact,
                    force: tr.interval_peak,
                    release_time: t - self.t0,
                    phi_onset: self.onset_phi[tr.index],
                    phi_release: x[PHI],
                });
                self.onset_phi[tr.index] = f64::NAN;
            }
            EventKind::Stick => self.sticks += 1,
            _ => {}
        }
    }
}

contact_observer!(IntervalObserver);

/// What one period of an orbit does at the contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitContacts {
    /// Every contact interval of the period, in time order.
    pub peaks: Vec<Peak>,
    /// Number of stick entries over the period.
    pub sticks: usize,
    /// Contact intervals still open at the end (should be 0 on a contact-free section).
    pub open_at_end: usize,
}

/// What [`run_returns`] gives: contacts, end state, time, recorded section points, the
/// rotor with its contact modes at the end.
type Returns = (OrbitContacts, Vec<f64>, f64, Vec<Vec<f64>>, RotorSystem);

/// Integrates `sys` (in its current contact modes) from `x` through `returns` crossings of
/// `section`; returns the contact intervals, the end state and the time taken.
fn run_returns(
    sys: RotorSystem,
    section: &Section,
    x: &[f64],
    returns: usize,
    settings: &Settings,
    t_max: f64,
    record: bool,
) -> Result<Returns> {
    let mut shot = Shot::new(sys, section.clone(), x, returns);
    shot.record = record;
    let mut it = Integrator::new(shot, Method::Dop853, settings.clone(), 0.0, x)?;
    let mut obs = IntervalObserver::default();
    let out = it.integrate(t_max, &mut obs)?;
    let reached = it.system().crossed();
    match out {
        IntegrateOutcome::Terminated { .. } if reached >= returns => {}
        _ => anyhow::bail!(
            "the section phi = {:.4} (mod 2 pi) was crossed {reached} of {returns} times by tau = {t_max}",
            section_phase(section)
        ),
    }
    let open = it
        .system()
        .inner()
        .modes()
        .iter()
        .filter(|m| m.is_closed())
        .count();
    let t = it.t();
    let x_end = it.state().to_vec();
    let shot = it.into_system();
    let points = shot.points.clone();
    let inner = shot.inner().clone();
    Ok((
        OrbitContacts {
            peaks: obs.peaks,
            sticks: obs.sticks,
            open_at_end: open,
        },
        x_end,
        t,
        points,
        inner,
    ))
}

/// Settings of the orbit search and of the evaluations along branches.
#[derive(Clone, Debug)]
pub struct OrbitSettings {
    /// Criteria of the run to the steady regime that gives the first guess.
    pub criteria: SteadyCriteria,
    /// Relative tolerance of that run (`atol = rtol / 100`).
    pub transient_rtol: f64,
    /// Section returns recorded for the period detection.
    pub record_returns: usize,
    /// Period detection (`k_max`, tolerance, repeats).
    pub period: PeriodSettings,
    /// Shooting (integration tolerances, Newton tolerance and iterations, `t_max`;
    /// `returns` is set from the detected period).
    pub shoot: ShootSettings,
    /// Smallest gap (unit `eps`) the section point must keep from every contact.
    pub min_section_gap: f64,
}

impl Default for OrbitSettings {
    fn default() -> Self {
        OrbitSettings {
            criteria: SteadyCriteria::default(),
            transient_rtol: 1e-10,
            record_returns: 96,
            period: PeriodSettings {
                k_max: 16,
                tol: 1e-4,
                repeats: 4,
                coordinates: None,
                angles: Vec::new(),
            },
            shoot: ShootSettings {
                integration: Settings {
                    max_steps: 200_000,
                    ..Settings::with_tolerances(1e-12, 1e-14)
                },
                returns: 1,
                t_max: 2e4,
                tol: 1e-9,
                max_iter: 25,
                masked: Vec::new(),
            },
            min_section_gap: 1e-3,
        }
    }
}

/// The longest a shooting iterate may take per section return: a revolution takes
/// `2 pi / phi' < 10` here, so an iterate that has not come round `k` times by `50 k` is
/// lost (a Newton or predictor step gone astray, the rotor stalled in contact), not slow.
pub const RETURN_TIME_LIMIT: f64 = 50.0;

/// The most integration steps a shooting iterate may take per section return. A return
/// takes 60 to 80 steps at the shooting tolerance (`rtol 1e-12`: 11 to 30 steps per unit
/// time from `T/Ta = 1.2` to 22, a revolution 2 to 7 time units), and 1,500 at most over
/// [`RETURN_TIME_LIMIT`]; an iterate that needs more than 5,000 crawls (steps collapsing
/// in a chattering or grazing contact) and is lost as surely as a late one.
pub const RETURN_STEP_LIMIT: usize = 5_000;

/// `base` for the `k`-th return map, its `t_max` cut to [`RETURN_TIME_LIMIT`]` k` and its
/// step limit to [`RETURN_STEP_LIMIT`]` k`. The iterates that converge are untouched; a
/// lost one fails after `50 k` time units or `5,000 k` steps instead of running to the
/// base limits.
pub fn for_returns(base: &ShootSettings, k: usize) -> ShootSettings {
    let mut integration = base.integration.clone();
    integration.max_steps = integration
        .max_steps
        .min(RETURN_STEP_LIMIT.saturating_mul(k));
    ShootSettings {
        returns: k,
        t_max: base.t_max.min(RETURN_TIME_LIMIT * k as f64),
        integration,
        ..base.clone()
    }
}

/// A periodic orbit of the rotor at one parameter value.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RotorOrbit {
    /// The parameter value.
    pub p: f64,
    /// The section it was found on.
    #[serde(with = "serial::SectionDef")]
    pub section: Section,
    /// The point on the section (`phi` on the section's branch).
    pub x: Vec<f64>,
    /// Section returns per period.
    pub k: usize,
    /// The period (time of `k` returns, unit `1/omega`).
    pub period: f64,
    /// Floquet multipliers `(re, im)`, decreasing modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// The projected, saltation-aware monodromy `DP^k` (row-major `6 x 6`).
    pub monodromy: Vec<f64>,
    /// The contact intervals over one period.
    pub contacts: OrbitContacts,
    /// Final shooting residual `|P^k(x) - x - s|_inf`.
    pub residual: f64,
    /// How it was found (`single shooting`, `multiple shooting`).
    #[serde(with = "serial::method")]
    pub method: MethodName,
}

/// The name of how an orbit was found ([`RotorOrbit::method`]), through an alias: serde
/// would take a field written `&'static str` as borrowed from its input.
type MethodName = &'static str;

impl RotorOrbit {
    /// Largest multiplier modulus.
    pub fn spectral_radius(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max)
    }

    /// Whether every multiplier is inside the unit circle.
    pub fn stable(&self) -> bool {
        self.spectral_radius() < 1.0
    }

    /// The peak forces of the period, in time order.
    pub fn peak_forces(&self) -> Vec<f64> {
        self.contacts.peaks.iter().map(|p| p.force).collect()
    }
}

/// The steady hybrid state of the run of `params` (from its initial state) at the end of
/// its transient: `(state, system with its contact modes, settled)`.
pub fn steady_state(params: &Params, set: &OrbitSettings) -> Result<(Vec<f64>, RotorSystem, bool)> {
    let rs = RegimeSettings {
        transient: Transient::Steady(set.criteria),
        rtol: set.transient_rtol,
        ..RegimeSettings::default()
    };
    let (_, x, sys, settled) = end_of_transient(params, &rs)?;
    Ok((x, sys, settled))
}

/// The centre of the widest arc of `phi mod 2 pi` free of every contact interval, and
/// its width; `None` when the intervals cover the whole circle.
pub fn free_phase(peaks: &[Peak]) -> Option<(f64, f64)> {
    let tau = 2.0 * PI;
    let mut arcs: Vec<(f64, f64)> = Vec::new();
    for p in peaks {
        if !p.phi_onset.is_finite() {
            return None; // a contact open since before the record: no clean arcs
        }
        let len = p.phi_release - p.phi_onset;
        if len >= tau {
            return None;
        }
        let a = p.phi_onset.rem_euclid(tau);
        let b = a + len;
        if b > tau {
            arcs.push((a, tau));
            arcs.push((0.0, b - tau));
        } else {
            arcs.push((a, b));
        }
    }
    if arcs.is_empty() {
        return Some((0.0, tau));
    }
    arcs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in arcs {
        match merged.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    let mut best = (0.0, 0.0);
    for i in 0..merged.len() {
        let end = merged[i].1;
        let next = if i + 1 < merged.len() {
            merged[i + 1].0
        } else {
            merged[0].0 + tau
        };
        let w = next - end;
        if w > best.1 {
            best = ((end + 0.5 * w).rem_euclid(tau), w);
        }
    }
    (best.1 > 0.0).then_some(best)
}

/// The evaluation of an orbit at a point of a branch: multipliers, contacts.
pub fn evaluate(
    fam: &RotorFamily,
    section: &Section,
    x: &[f64],
    p: f64,
    k: usize,
    shoot: &ShootSettings,
) -> Result<RotorOrbit> {
    let set = for_returns(shoot, k);
    let sys = fam.system(p);
    let ret = section_map(&sys, section, x, &set)?;
    orbit_from_return(fam, section, x, p, k, &set, ret, "single shooting")
}

#[allow(clippy::too_many_arguments)]
fn orbit_from_return(
    fam: &RotorFamily,
    section: &Section,
    x: &[f64],
    p: f64,
    k: usize,
    set: &ShootSettings,
    ret: SectionReturn,
    method: &'static str,
) -> Result<RotorOrbit> {
    let n = x.len();
    let res = residual(section, x, &ret, k)
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let multipliers = continuation::multipliers(section, &ret.dp, n)?;
    let (contacts, ..) = run_returns(
        fam.system(p),
        section,
        x,
        k,
        &set.integration,
        set.t_max,
        false,
    )?;
    Ok(RotorOrbit {
        p,
        section: section.clone(),
        x: x.to_vec(),
        k,
        period: ret.t,
        multipliers,
        monodromy: ret.dp,
        contacts,
        residual: res,
        method,
    })
}

/// What the steady run at one parameter value shows on the section.
#[derive(Clone, Debug)]
pub struct SteadyGuess {
    /// The section (phase in the widest contact-free arc).
    pub section: Section,
    /// The `k` consecutive section points of the steady orbit (first guess).
    pub points: Vec<Vec<f64>>,
    /// The period `k` on the phase-0 section.
    pub k: usize,
    /// Whether the steady criterion was met.
    pub settled: bool,
    /// Width of the contact-free arc of `phi` around the phase.
    pub free_arc: f64,
}

/// The period and a first guess from the steady run at `p`.
pub fn steady_guess(fam: &RotorFamily, p: f64, set: &OrbitSettings) -> Result<SteadyGuess> {
    let params = fam.checked_params_at(p)?;
    let (x, sys, settled) = steady_state(&params, set)?;
    let s0 = angle_section(0.0);
    let integ = &set.shoot.integration;
    // Settle onto the section, then record.
    let (_, x1, _, _, sys1) = run_returns(sys, &s0, &x, 1, integ, set.shoot.t_max, false)?;
    let (cont, x2, _, points, sys2) = run_returns(
        sys1,
        &s0,
        &x1,
        set.record_returns,
        integ,
        set.shoot.t_max,
        true,
    )?;
    // The section points without the rotor angle (it grows by 2 pi a return).
    let coords: Vec<Vec<f64>> = points
        .iter()
        .map(|x| {
            let mut c = x.clone();
            c.remove(PHI);
            c
        })
        .collect();
    let period = poincare::detect_period(&coords, &set.period)?.with_context(|| {
        format!(
            "{} = {p}: the steady run repeats with no period up to {} returns (tolerance {:e})",
            fam.parameter.key(),
            set.period.k_max,
            set.period.tol
        )
    })?;
    let k = period.k;
    // The contact arcs of the last k returns (those of the recorded tail).
    let tail_start = x2[PHI] - 2.0 * PI * k as f64 - 1e-9;
    let tail: Vec<Peak> = cont
        .peaks
        .iter()
        .filter(|q| q.phi_onset.is_finite() && q.phi_release >= tail_start)
        .copied()
        .collect();
    let (phase, width) = free_phase(&tail).with_context(|| {
        format!(
            "{} = {p}: the steady orbit is in contact at every rotor angle (no contact-free section)",
            fam.parameter.key()
        )
    })?;
    let section = angle_section(phase);
    let (_, _, _, pts, _) = run_returns(sys2, &section, &x2, k, integ, set.shoot.t_max, true)?;
    Ok(SteadyGuess {
        section,
        points: pts,
        k,
        settled,
        free_arc: width,
    })
}

/// A periodic orbit at `p` from the steady run there: period detection, then Newton
/// (single shooting on `P^k`, else multiple shooting through the `k` returns).
pub fn find_rotor_orbit(fam: &RotorFamily, p: f64, set: &OrbitSettings) -> Result<RotorOrbit> {
    let g = steady_guess(fam, p, set)?;
    orbit_from_guess(fam, p, &g, set)
}

/// Newton from a [`SteadyGuess`].
pub fn orbit_from_guess(
    fam: &RotorFamily,
    p: f64,
    g: &SteadyGuess,
    set: &OrbitSettings,
) -> Result<RotorOrbit> {
    let k = g.k;
    let shoot = for_returns(&set.shoot, k);
    let sys = fam.system(p);
    let x0 = g
        .points
        .last()
        .context("no section point recorded")?
        .clone();
    let single = continuation::find_orbit(&sys, &g.section, &x0, &shoot);
    let orbit = match single {
        Ok(o) => orbit_from_return(
            fam,
            &g.section,
            &o.x,
            p,
            k,
            &shoot,
            o.ret,
            "single shooting",
        )?,
        Err(e1) => {
            let sections = vec![g.section.clone(); k];
            let mut guess = g.points.clone();
            guess.rotate_right(1);
            let m = find_multi_orbit(&sys, &sections, &guess, &shoot).with_context(|| {
                format!(
                    "{} = {p}: Newton on P^{k} failed ({e1}); multiple shooting failed too",
                    fam.parameter.key()
                )
            })?;
            let x = m.points[0].clone();
            let ret = section_map(&sys, &g.section, &x, &shoot)?;
            orbit_from_return(fam, &g.section, &x, p, k, &shoot, ret, "multiple shooting")?
        }
    };
    let gap = min_gap(&sys, &orbit.x);
    anyhow::ensure!(
        gap >= set.min_section_gap,
        "{} = {p}: the orbit's section point touches a contact (gap {gap:e})",
        fam.parameter.key()
    );
    Ok(orbit)
}

/// A located bifurcation of a rotor branch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RotorBifurcation {
    /// Its kind.
    pub kind: BifurcationKind,
    /// The parameter value.
    pub p: f64,
    /// The orbit there.
    pub orbit: RotorOrbit,
    /// Distance of the nearest multiplier to the critical set (`+1`, `-1`, the unit
    /// circle): small for a smooth crossing, large where a multiplier jumped across it
    /// (a change of the contact sequence, not a bifurcation of a smooth map).
    pub critical_distance: f64,
}

/// A continued branch of rotor orbits.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RotorBranch {
    /// Section returns per period.
    pub k: usize,
    /// The section.
    #[serde(with = "serial::SectionDef")]
    pub section: Section,
    /// The orbits in order along the branch.
    pub orbits: Vec<RotorOrbit>,
    /// Located bifurcations, in order.
    pub bifurcations: Vec<RotorBifurcation>,
    /// Why the continuation stopped.
    pub stop: String,
}

impl RotorBranch {
    /// The branch cut where its stability or its number of contact intervals changes:
    /// the index ranges of the pieces, each one ending on the first point of the next.
    pub fn pieces(&self) -> Vec<std::ops::Range<usize>> {
        let n = self.orbits.len();
        let same = |a: &RotorOrbit, b: &RotorOrbit| {
            a.stable() == b.stable() && a.contacts.peaks.len() == b.contacts.peaks.len()
        };
        let (mut out, mut start) = (Vec::new(), 0);
        for j in 1..=n {
            if j == n || !same(&self.orbits[j], &self.orbits[start]) {
                out.push(start..(j + 1).min(n));
                start = j;
            }
        }
        out
    }
}

/// Settings of [`follow_branch`].
#[derive(Clone, Debug)]
pub struct FollowSettings {
    /// Continuation settings (steps are taken in chunks of `chunk`).
    pub cont: ContSettings,
    /// Largest number of branch points.
    pub max_points: usize,
    /// Points per call of the continuation (a failure loses at most one chunk).
    pub chunk: usize,
}

impl Default for FollowSettings {
    fn default() -> Self {
        FollowSettings {
            cont: ContSettings {
                shoot: OrbitSettings::default().shoot,
                h0: 0.02,
                h_min: 1e-5,
                h_max: 0.2,
                steps: 10,
                p_min: 1.0,
                p_max: 30.0,
                fd_step: 1e-6,
                locate_tol: 1e-7,
                graze_stop: 0.0,
                // Grazing detection needs the rotor's gap events
                // (`curves::gap_events`); off by default here.
                gap_events: Some(Vec::new()),
                grazing: false,
                stop_at: None,
            },
            max_points: 400,
            chunk: 10,
        }
    }
}

fn critical_distance(kind: BifurcationKind, mu: &[(f64, f64)]) -> f64 {
    let d = |f: &dyn Fn(&(f64, f64)) -> f64| mu.iter().map(f).fold(f64::INFINITY, f64::min);
    match kind {
        BifurcationKind::Fold => d(&|l| (l.0 - 1.0).hypot(l.1)),
        BifurcationKind::PeriodDoubling => d(&|l| (l.0 + 1.0).hypot(l.1)),
        BifurcationKind::NeimarkSacker => d(&|l| {
            if l.1.abs() > 1e-12 {
                (l.0.hypot(l.1) - 1.0).abs()
            } else {
                f64::INFINITY
            }
        }),
        BifurcationKind::Grazing => 0.0,
    }
}

/// Follows the branch of `start` in the direction of increasing (`direction > 0`) or
/// decreasing parameter; every point is evaluated ([`evaluate`]); `progress` is called
/// after each chunk with the last parameter value.
pub fn follow_branch(
    fam: &RotorFamily,
    start: &RotorOrbit,
    direction: f64,
    set: &FollowSettings,
    mut progress: impl FnMut(f64),
) -> Result<RotorBranch> {
    let k = start.k;
    let section = start.section.clone();
    let shoot = for_returns(&set.cont.shoot, k);
    let mut branch = RotorBranch {
        k,
        section: section.clone(),
        orbits: vec![start.clone()],
        bifurcations: Vec::new(),
        stop: String::new(),
    };
    let mut x = start.x.clone();
    let mut p = start.p;
    let mut dir = direction.signum();
    let mut h0 = set.cont.h0;
    while branch.orbits.len() < set.max_points {
        let cs = ContSettings {
            shoot: shoot.clone(),
            h0,
            steps: set.chunk.min(set.max_points - branch.orbits.len()),
            ..set.cont.clone()
        };
        match continue_branch(fam, &section, &x, p, dir, &cs) {
            Ok(b) => {
                for bif in &b.bifurcations {
                    let o = evaluate(fam, &section, &bif.point.x, bif.point.p, k, &shoot)?;
                    branch.bifurcations.push(RotorBifurcation {
                        kind: bif.kind,
                        p: bif.point.p,
                        critical_distance: critical_distance(bif.kind, &o.multipliers),
                        orbit: o,
                    });
                }
                let new = &b.points[1..];
                if new.is_empty() {
                    branch.stop = "no step taken".into();
                    break;
                }
                for pt in new {
                    let o = evaluate(fam, &section, &pt.x, pt.p, k, &shoot)?;
                    branch.orbits.push(o);
                }
                if let Some(why) = &b.stopped {
                    branch.stop = why.clone();
                    break;
                }
                let end = b.points.last().cloned().context("empty branch")?;
                let prev = &b.points[b.points.len() - 2];
                let dist = end
                    .x
                    .iter()
                    .chain(std::iter::once(&end.p))
                    .zip(prev.x.iter().chain(std::iter::once(&prev.p)))
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt();
                h0 = dist.clamp(set.cont.h_min, set.cont.h_max);
                x = end.x.clone();
                p = end.p;
                dir = if end.tangent[end.tangent.len() - 1] >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                progress(p);
                if p < set.cont.p_min || p > set.cont.p_max {
                    branch.stop = format!("left the range at {} = {p}", fam.parameter.key());
                    break;
                }
                if new.len() < cs.steps {
                    branch.stop = format!("stopped at {} = {p}", fam.parameter.key());
                    break;
                }
            }
            Err(e) => {
                branch.stop = format!("{e}");
                break;
            }
        }
    }
    if branch.stop.is_empty() {
        branch.stop = format!("{} points", branch.orbits.len());
    }
    Ok(branch)
}

/// The unit eigenvector (in the state, length 6, tangent to the section) of the reduced
/// monodromy for its real multiplier nearest `target`, by inverse iteration.
pub fn critical_direction(
    section: &Section,
    dp: &[f64],
    n: usize,
    target: f64,
) -> Result<Vec<f64>> {
    let m = n - 1;
    let red = continuation::shooting::reduced_monodromy(section, dp, n);
    let mu = continuation::linalg::eigenvalues(&red, m)?;
    let lam = mu
        .iter()
        .filter(|l| l.1.abs() < 1e-9)
        .map(|l| l.0)
        .min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs()))
        .context("no real multiplier")?;
    let shift = lam + 1e-7 * (1.0 + lam.abs());
    let mut a = red.clone();
    for i in 0..m {
        a[i * m + i] -= shift;
    }
    let mut v = vec![1.0 / (m as f64).sqrt(); m];
    for _ in 0..8 {
        let w = continuation::linalg::solve(&a, &v)?;
        let nw = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        v = w.iter().map(|x| x / nw).collect();
    }
    let q = section.tangent_basis(n);
    Ok((0..n)
        .map(|i| (0..m).map(|j| q[i * m + j] * v[j]).sum())
        .collect())
}

/// Switches at a period doubling of a branch of period `k` to the branch of period `2k`:
/// Newton on `P^{2k}` at `p_pd + dp` from `x_pd +- a v` for a few offsets `dp` (both
/// sides) and amplitudes `a`, keeping the first solution that is not the period-`k`
/// orbit. Returns the doubled orbit.
pub fn switch_period_doubling(
    fam: &RotorFamily,
    bif: &RotorBifurcation,
    shoot: &ShootSettings,
) -> Result<RotorOrbit> {
    let o = &bif.orbit;
    let n = o.x.len();
    let v = critical_direction(&o.section, &o.monodromy, n, -1.0)?;
    let k2 = 2 * o.k;
    let set = for_returns(shoot, k2);
    let scale = 1.0 + bif.p.abs();
    let mut last_err = None;
    for dp in [1e-4, 3e-4, 1e-3, 3e-3, 1e-2] {
        for side in [1.0, -1.0] {
            let p = bif.p + side * dp * scale;
            let sys = fam.system(p);
            for a in [1e-3, 3e-3, 1e-2, 3e-2, 1e-1] {
                let x0: Vec<f64> = o.x.iter().zip(&v).map(|(x, d)| x + a * d).collect();
                match continuation::find_orbit(&sys, &o.section, &x0, &set) {
                    Ok(orb) => {
                        // Distinct from the period-k orbit: P^k(x) != x + s.
                        let half = for_returns(shoot, o.k);
                        let r1 = section_map(&sys, &o.section, &orb.x, &half)?;
                        let d = residual(&o.section, &orb.x, &r1, o.k)
                            .iter()
                            .fold(0.0f64, |m, v| m.max(v.abs()));
                        if d > 1e3 * set.tol {
                            return orbit_from_return(
                                fam,
                                &o.section,
                                &orb.x,
                                p,
                                k2,
                                &set,
                                orb.ret,
                                "single shooting",
                            );
                        }
                    }
                    Err(e) => last_err = Some(e),
                }
            }
        }
    }
    anyhow::bail!(
        "no period-{k2} orbit found near the period doubling at {} = {} (last error: {})",
        fam.parameter.key(),
        bif.p,
        last_err.map_or("none".to_string(), |e| e.to_string())
    )
}
