//! The regime of one run: Lyapunov exponents, the 0-1 test, the period on a section,
//! and the classification that weighs them.
//!
//! From the initial state of the parameters the rotor is integrated through a transient
//! of length `t_s` (fixed, or the settle time of [`steady_run`](crate::steady::steady_run)); the hybrid state at
//! `t_s` (continuous state and contact modes) is the start of every indicator:
//!
//! ```text
//!     spectrum   lambda_i = (1/(K T)) sum_k ln |R_k,ii|      Phi_T Q_{k-1} = Q_k R_k,
//!                (tangent flow with saltation at every switching event)
//!     clone      lambda_1 = (1/(K T)) sum_k ln(d_k / d0)    (perturbed copy, no Jacobian)
//!     section    phi = phi0 (mod 2 pi), phi rising: points p_j = (u, u', v, v', phi')
//!     0-1 test   K on the series phi'_j (the speed on the section)
//!     period     smallest k with |p_{j+k} - p_j| <= tol over the tail
//!     whirl      w / W, the disk centre's unwrapped angle rate over the rotor's mean
//!                speed, on the section run's steps (crate::whirl_direction)
//! ```
//!
//! All three time averages run over the same interval `[t_s, t_s + t_total]` (the
//! spectrum and the clone after a short frame-alignment time `t_align` that is part of
//! the interval). The indicators are kept side by side in [`RegimeReport`] and
//! [`poincare::classify()`] decides; disagreements stay visible in its `dissent`.

use anyhow::{Context, Result};
use integrator::{Direction, IntegrateOutcome, Method, Settings, StepOutcome, TangentSystem};
use model::state::{DPHI, PHI};
use model::{Params, RotorSystem};
use poincare::{
    Classification, ClassifySettings, CloneEstimate, CloneSettings, Indicators, LyapunovEvidence,
    LyapunovSettings, LyapunovSpectrum, Period, PeriodSettings, Regime, ReturnMap, Section,
    SectionPoint, ZeroOneResult, ZeroOneSettings,
};

use crate::run::rotor_integrator;
use crate::steady::{SteadyCriteria, steady_run_settled};
use crate::whirl_direction::{Whirl, WhirlAngle};

/// How the transient is skipped.
#[derive(Clone, Debug, PartialEq)]
pub enum Transient {
    /// A fixed transient length (unit `1/omega`).
    Fixed(f64),
    /// Until the settle time of [`steady_run`](crate::steady::steady_run) with these criteria (the hybrid state
    /// there is the steady run's own).
    Steady(SteadyCriteria),
}

/// Settings of [`analyse`].
#[derive(Clone, Debug, PartialEq)]
pub struct RegimeSettings {
    /// The transient (default: fixed, `600`, which covers the run-up through the
    /// critical speed at the baseline for `T/Ta >= 1.5`).
    pub transient: Transient,
    /// Averaging time of every indicator, after the transient (default `1000`).
    pub t_total: f64,
    /// Part of `t_total` spent aligning the tangent frame (spectrum) and the
    /// perturbation (clone) before averaging (default `200`).
    pub t_align: f64,
    /// Re-orthonormalisation / renormalisation interval `T` (default `1`).
    pub t_renorm: f64,
    /// Separation of the clone (default `1e-8`).
    pub clone_d0: f64,
    /// Integration method (default DOP853).
    pub method: Method,
    /// Relative tolerance (default `1e-10`; `atol = rtol / 100`). Only the state is
    /// error-controlled (`error_dim = n`), also in the tangent run, so that its state
    /// takes the same steps as a plain run of the rotor (bit for bit when restarted at
    /// the same times) and stays close to the clone's reference (which is never
    /// restarted, so rounding differs and a chaotic pair separates after `~ 35 /
    /// lambda_1`; see [`paired_largest_exponent`]).
    pub rtol: f64,
    /// Phase `phi0` of the rotor-angle section (default `0`).
    pub section_phase: f64,
    /// The 0-1 test.
    pub zero_one: ZeroOneSettings,
    /// Period detection on the section points (default: `k_max = 32`, `tol = 1e-5`).
    pub period: PeriodSettings,
    /// The classification thresholds.
    pub classify: ClassifySettings,
    /// Record the running estimates every this many intervals (default `10`).
    pub history_stride: usize,
    /// Whether to compute the clone estimate of the largest exponent as well (default
    /// `true`); the classification does not use it, so grids that store only the
    /// classification and the spectrum turn it off.
    pub clone_estimate: bool,
}

impl Default for RegimeSettings {
    fn default() -> Self {
        RegimeSettings {
            transient: Transient::Fixed(600.0),
            t_total: 1000.0,
            t_align: 200.0,
            t_renorm: 1.0,
            clone_d0: 1e-8,
            method: Method::Dop853,
            rtol: 1e-10,
            section_phase: 0.0,
            zero_one: ZeroOneSettings::default(),
            period: PeriodSettings {
                tol: 1e-5,
                ..PeriodSettings::default()
            },
            classify: ClassifySettings::default(),
            history_stride: 10,
            clone_estimate: true,
        }
    }
}

impl RegimeSettings {
    /// The integrator settings (`rtol`, `atol = rtol / 100`).
    pub fn integrator(&self) -> Settings {
        Settings::with_tolerances(self.rtol, self.rtol * 1e-2)
    }
}

/// Everything [`analyse`] measured.
#[derive(Clone, Debug)]
pub struct RegimeReport {
    /// End of the transient, `t_s`.
    pub t_start: f64,
    /// State at `t_s`.
    pub x_start: Vec<f64>,
    /// Whether the steady criterion was met (always `true` for a fixed transient).
    pub settled: bool,
    /// The Lyapunov spectrum with saltation.
    pub spectrum: LyapunovSpectrum,
    /// The clone estimate of the largest exponent (`None` unless
    /// [`RegimeSettings::clone_estimate`]).
    pub clone: Option<CloneEstimate>,
    /// Section points `(t, u, u', v, v', phi, phi')`, one row per crossing.
    pub section_points: Vec<(f64, Vec<f64>)>,
    /// The 0-1 test on the speed at the section, if enough points.
    pub zero_one: Option<ZeroOneResult>,
    /// The period on the section, if enough points (`Some(None)`: none up to `k_max`).
    pub period: Option<Option<Period>>,
    /// Mean speed over the steady part.
    pub mean_speed: f64,
    /// The cyclic coordinates of the state ([`cyclic_coordinates`] at `t_s`), left out
    /// of the period and with a zero exponent each set aside (none for the pins).
    pub cyclic: Vec<usize>,
    /// The classification (from the spectrum's largest transverse exponent, `K`, the
    /// period).
    pub classification: Classification,
    /// The whirl direction and ratio of the disk centre over the same steady part, from
    /// the section run's steps ([`crate::whirl_direction`]).
    pub whirl: Whirl,
}

impl RegimeReport {
    /// The regime as a short string: `periodic(k)`, `quasi-periodic`, `chaotic`,
    /// `undetermined`.
    pub fn regime_name(&self) -> String {
        regime_name(self.classification.regime)
    }
}

/// The regime as a short string: `periodic(k)`, `quasi-periodic`, `chaotic`,
/// `undetermined`.
pub fn regime_name(r: Regime) -> String {
    r.to_string()
}

/// The hybrid state (time, state, system with its contact modes) at the end of the
/// transient, and whether the steady criterion was met.
pub fn end_of_transient(
    p: &Params,
    s: &RegimeSettings,
) -> Result<(f64, Vec<f64>, RotorSystem, bool)> {
    let settings = Settings {
        dense_output: false,
        ..s.integrator()
    };
    match &s.transient {
        Transient::Fixed(t_s) => {
            let t_s = *t_s;
            anyhow::ensure!(
                t_s.is_finite() && t_s >= 0.0,
                "transient must be non-negative, got {t_s}"
            );
            let mut it =
                rotor_integrator(p, s.method, settings).context("setting up the integrator")?;
            if let IntegrateOutcome::Terminated { t } = it.integrate(t_s, &mut ())? {
                anyhow::bail!(
                    "integration stopped at tau = {t} before the end of the transient {t_s}"
                );
            }
            Ok((it.t(), it.state().to_vec(), it.system().clone(), true))
        }
        Transient::Steady(c) => {
            let (r, at) =
                steady_run_settled(p, s.method, &settings, c).context("finding the settle time")?;
            Ok((at.t, at.x, at.system, r.settled))
        }
    }
}

/// Analyse the regime of the run of `p` (see the module docs).
pub fn analyse(p: &Params, s: &RegimeSettings) -> Result<RegimeReport> {
    anyhow::ensure!(
        s.t_total.is_finite() && s.t_total > s.t_align && s.t_align >= 0.0,
        "need 0 <= t_align < t_total, got t_align = {}, t_total = {}",
        s.t_align,
        s.t_total
    );
    let (t0, x0, sys, settled) = end_of_transient(p, s)?;
    analyse_from(t0, &x0, sys, settled, s)
}

/// Analyse from a given hybrid state (the transient already skipped).
pub fn analyse_from(
    t0: f64,
    x0: &[f64],
    sys: RotorSystem,
    settled: bool,
    s: &RegimeSettings,
) -> Result<RegimeReport> {
    let averaging = s.t_total - s.t_align;
    let ls = LyapunovSettings {
        t_transient: s.t_align,
        t_total: averaging,
        t_renorm: s.t_renorm,
        method: s.method,
        integrator: Settings {
            error_dim: Some(x0.len()),
            ..s.integrator()
        },
        history_stride: s.history_stride,
        ..LyapunovSettings::default()
    };
    let section = Section::angle(PHI, s.section_phase, Direction::Rising)?;
    let section_settings = Settings {
        dense_output: false,
        ..s.integrator()
    };
    // The three runs are independent and each is deterministic: side by side on the
    // pool (a long cell is split between threads once the others are done).
    let (spectrum, (clone, section_points)) = rayon::join(
        || {
            poincare::lyapunov_spectrum(sys.clone(), t0, x0, &ls)
                .context("computing the Lyapunov spectrum")
        },
        || {
            rayon::join(
                || -> Result<Option<CloneEstimate>> {
                    if !s.clone_estimate {
                        return Ok(None);
                    }
                    let cs = CloneSettings {
                        t_transient: s.t_align,
                        t_total: averaging,
                        t_renorm: s.t_renorm,
                        d0: s.clone_d0,
                        method: s.method,
                        integrator: s.integrator(),
                        history_stride: s.history_stride,
                        ..CloneSettings::default()
                    };
                    poincare::largest_exponent_clone(sys.clone(), t0, x0, &cs)
                        .map(Some)
                        .context("computing the clone estimate")
                },
                || -> Result<(SectionPoints, Whirl)> {
                    // The rotor-angle section, and the whirl on the same steps.
                    section_run(&sys, section, s, section_settings, t0, x0)
                },
            )
        },
    );
    let (spectrum, clone, (section_points, whirl)) = (spectrum?, clone?, section_points?);
    let speeds: Vec<f64> = section_points.iter().map(|(_, x)| x[DPHI]).collect();
    let zero_one = if speeds.len() >= poincare::zero_one::MIN_SAMPLES {
        Some(poincare::zero_one_test(&speeds, &s.zero_one)?)
    } else {
        None
    };
    // The period is looked for without the section's own angle and without the
    // coordinates nothing depends on (the turning race's angle), which drift on.
    let cyclic = cyclic_coordinates(&sys, t0, x0);
    let coords: Vec<Vec<f64>> = section_points
        .iter()
        .map(|(_, x)| {
            x.iter()
                .enumerate()
                .filter(|(i, _)| *i != PHI && !cyclic.contains(i))
                .map(|(_, v)| *v)
                .collect()
        })
        .collect();
    let period = if coords.len() >= 2 * (s.period.repeats + 1) {
        Some(poincare::detect_period(&coords, &s.period)?)
    } else {
        None
    };
    let mean_speed = (spectrum.final_state[PHI] - x0[PHI]) / (spectrum.final_time - t0);
    let indicators = Indicators {
        lyapunov: Some(LyapunovEvidence::from_spectrum_besides(
            &spectrum,
            cyclic.len(),
        )),
        zero_one_k: zero_one.as_ref().map(|z| z.k),
        period,
    };
    let classification = poincare::classify(&indicators, &s.classify);
    Ok(RegimeReport {
        t_start: t0,
        x_start: x0.to_vec(),
        settled,
        spectrum,
        clone,
        section_points,
        zero_one,
        period,
        mean_speed,
        cyclic,
        classification,
        whirl,
    })
}

/// Section points `(t, state)`, in time order.
type SectionPoints = Vec<(f64, Vec<f64>)>;

/// The crossings of section 0 among `crossings`, as `(t, x)`.
fn on_section_zero(crossings: Vec<SectionPoint>) -> impl Iterator<Item = (f64, Vec<f64>)> {
    crossings
        .into_iter()
        .filter(|p| p.section == 0)
        .map(|p| (p.t, p.x))
}

/// The section run of [`analyse_from`]: the crossings of `section` over `[t0, t0 +
/// t_total]`, stepped as [`ReturnMap`] steps them (one [`integrator::Integrator::step`]
/// at a time towards the end, the crossings drained after each), and the whirl of the
/// disk centre ([`crate::whirl_direction`]) from the state at the end of every step.
fn section_run(
    sys: &RotorSystem,
    section: Section,
    s: &RegimeSettings,
    settings: Settings,
    t0: f64,
    x0: &[f64],
) -> Result<(SectionPoints, Whirl)> {
    let t_end = t0 + s.t_total;
    let mut angle = WhirlAngle::new(t0, x0, crate::whirl_direction::axis_radius(sys, x0));
    // ReturnMap's own setup and checks.
    let map = ReturnMap::new(sys.clone(), section, s.method, settings, t0, x0, t_end)?;
    let mut it = map.into_integrator();
    let mut points = Vec::new();
    loop {
        points.extend(on_section_zero(it.system_mut().take_crossings()));
        if it.t() >= t_end {
            break;
        }
        let outcome = it
            .step(t_end)
            .map_err(poincare::Error::from)
            .context("integrating the section run")?;
        angle.push(it.t(), it.state());
        match outcome {
            StepOutcome::Step { .. } | StepOutcome::Events { .. } => {}
            StepOutcome::ReachedStop { .. } | StepOutcome::Terminated { .. } => {
                points.extend(on_section_zero(it.system_mut().take_crossings()));
                break;
            }
        }
    }
    Ok((points, angle.whirl()))
}

/// The cyclic coordinates of the state at `(t, x)` in the system's contact modes: the
/// largest set `C` of indices, the rotor angle's excepted, on which nothing outside `C`
/// depends, `J e_i` in the span of `C` and `grad g_j . e_i = 0` for every event `j` and
/// `i` in `C`, and which is a chain of integrators (`J` restricted to `C` nilpotent).
/// The turning race's angle `psi` always is one, its speed `psi'` too while the race
/// is free of the disk; the pins and the ring have none. The tangent flow of such a
/// block grows at most polynomially, zero exponents that are no sign of a torus, and
/// the coordinates drift without returning, so they have no place in a period.
pub fn cyclic_coordinates<S: TangentSystem>(sys: &S, t: f64, x: &[f64]) -> Vec<usize> {
    let n = x.len();
    let mut e = vec![0.0; n];
    let mut grad = vec![0.0; n];
    // Column i of the Jacobian, and whether an event depends on coordinate i.
    let mut cols = vec![vec![0.0; n]; n];
    for (i, col) in cols.iter_mut().enumerate() {
        e.fill(0.0);
        e[i] = 1.0;
        sys.jvp(t, x, &e, col);
    }
    let mut in_event = vec![false; n];
    for j in 0..sys.n_events() {
        sys.event_gradient(j, t, x, &mut grad);
        for (f, g) in in_event.iter_mut().zip(&grad) {
            *f |= *g != 0.0;
        }
    }
    let mut set: Vec<usize> = (0..n).filter(|&i| i != PHI && !in_event[i]).collect();
    loop {
        let keep: Vec<usize> = set
            .iter()
            .copied()
            .filter(|&i| (0..n).all(|r| cols[i][r] == 0.0 || set.contains(&r)))
            .collect();
        if keep.len() == set.len() {
            break;
        }
        set = keep;
    }
    // Nilpotent: |C| applications of J to each e_i of C vanish.
    let nilpotent = set.iter().all(|&i| {
        let mut v = vec![0.0; n];
        v[i] = 1.0;
        for _ in 0..set.len() {
            let mut w = vec![0.0; n];
            for (c, &a) in v.iter().enumerate().filter(|(_, a)| **a != 0.0) {
                for (wr, jr) in w.iter_mut().zip(&cols[c]) {
                    *wr += jr * a;
                }
            }
            v = w;
        }
        v.iter().all(|&a| a == 0.0)
    });
    if nilpotent { set } else { Vec::new() }
}

/// The largest exponent by both methods on the same trajectory, segment by segment.
///
/// Over a long chaotic run the tangent run and the clone's reference separate (at the
/// first renormalisation the clone postpones, their steps differ and the rounding
/// difference grows like `exp(lambda_1 t)`), so the two long-run estimates differ by
/// their statistical errors (~ 10 % over `tau = 3000` at the baseline). Here the run is
/// cut into `segments` pieces of `t_align + t_segment`; each piece restarts both
/// methods from the same hybrid state, so their trajectories stay within
/// `~ 1e-16 exp(lambda_1 (t_align + t_segment))` of each other (keep that small:
/// `lambda_1 (t_align + t_segment) < ~ 20`), and the estimates are the time-weighted
/// means over the pieces:
///
/// ```text
///     lambda_qr    = sum_s lambda_1,s^qr T_s / sum_s T_s,
///     lambda_clone = sum_s lambda_s^clone T'_s / sum_s T'_s.
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairedEstimate {
    /// Largest exponent of the QR spectrum with saltation.
    pub qr: f64,
    /// Clone estimate.
    pub clone: f64,
    /// Total averaging time (QR).
    pub averaging_time: f64,
    /// Renormalisations the clone postponed, over all segments.
    pub postponed: usize,
    /// Renormalisations the clone made with different event counts.
    pub mismatched: usize,
}

/// Computes a [`PairedEstimate`] from the hybrid state `(t0, x0, sys)` (see there):
/// `segments` pieces, each aligned for `s.t_align` then averaged over `t_segment`.
pub fn paired_largest_exponent(
    t0: f64,
    x0: &[f64],
    sys: RotorSystem,
    segments: usize,
    t_segment: f64,
    s: &RegimeSettings,
) -> Result<PairedEstimate> {
    anyhow::ensure!(segments >= 1, "need at least one segment");
    let ls = LyapunovSettings {
        t_transient: s.t_align,
        t_total: t_segment,
        t_renorm: s.t_renorm,
        method: s.method,
        integrator: Settings {
            error_dim: Some(x0.len()),
            ..s.integrator()
        },
        history_stride: 0,
        ..LyapunovSettings::default()
    };
    let cs = CloneSettings {
        t_transient: s.t_align,
        t_total: t_segment,
        t_renorm: s.t_renorm,
        d0: s.clone_d0,
        method: s.method,
        integrator: s.integrator(),
        history_stride: 0,
        ..CloneSettings::default()
    };
    let mut it = integrator::Integrator::new(sys, s.method, s.integrator(), t0, x0)?;
    let mut out = PairedEstimate {
        qr: 0.0,
        clone: 0.0,
        averaging_time: 0.0,
        postponed: 0,
        mismatched: 0,
    };
    let mut clone_time = 0.0;
    for _ in 0..segments {
        let (t, x, sys) = (it.t(), it.state().to_vec(), it.system().clone());
        let sp = poincare::lyapunov_spectrum(sys.clone(), t, &x, &ls)?;
        let cl = poincare::largest_exponent_clone(sys, t, &x, &cs)?;
        out.qr += sp.exponents[0] * sp.averaging_time;
        out.averaging_time += sp.averaging_time;
        out.clone += cl.exponent * cl.averaging_time;
        clone_time += cl.averaging_time;
        out.postponed += cl.postponed;
        out.mismatched += cl.mismatched;
        let t_next = sp.final_time;
        if let IntegrateOutcome::Terminated { t } = it.integrate(t_next, &mut ())? {
            anyhow::bail!("integration stopped at tau = {t}");
        }
    }
    out.qr /= out.averaging_time;
    out.clone /= clone_time;
    Ok(out)
}

/// The steady orbit of one run: the disk-centre path and the contacts over the steady
/// part (the orbit figures 4 and 5).
#[derive(Clone, Debug)]
pub struct SteadyOrbit {
    /// End of the transient.
    pub t_start: f64,
    /// Whether the transient criterion was met.
    pub settled: bool,
    /// Samples `(tau, u, v)` of the steady part, evenly spaced.
    pub path: Vec<[f64; 3]>,
    /// Contact events of the steady part.
    pub events: crate::run::ContactLog,
    /// Impacts (contact onsets) of the steady part.
    pub impacts: usize,
    /// Revolutions of the disk over the steady part, `(phi_end - phi_start) / 2 pi`.
    pub revolutions: f64,
    /// Mean speed over the steady part.
    pub mean_speed: f64,
    /// The contacts touched over the steady part (pins `0..np-1`, ring `-1`), sorted.
    pub contacts_hit: Vec<i64>,
    /// Disk centre `(u, v)` at every contact onset of the steady part.
    pub impact_points: Vec<(f64, f64)>,
}

impl SteadyOrbit {
    /// Impacts per revolution.
    pub fn impacts_per_revolution(&self) -> f64 {
        if self.revolutions > 0.0 {
            self.impacts as f64 / self.revolutions
        } else {
            f64::NAN
        }
    }

    /// A label such as `"4.00 impacts/rev, pins 0,1,2,3"` or `"no contact"`.
    pub fn label(&self) -> String {
        if self.impacts == 0 {
            return "no contact".into();
        }
        let pins: Vec<String> = self
            .contacts_hit
            .iter()
            .map(|&c| {
                if c < 0 {
                    "ring".to_string()
                } else {
                    c.to_string()
                }
            })
            .collect();
        format!(
            "{:.2} impacts/rev, contacts {}",
            self.impacts_per_revolution(),
            pins.join(",")
        )
    }
}

/// Integrates the run of `p` through `transient`, then records `duration` of steady
/// motion with `samples + 1` evenly spaced samples and every contact event.
pub fn steady_orbit(
    p: &Params,
    method: Method,
    rtol: f64,
    transient: &Transient,
    duration: f64,
    samples: usize,
) -> Result<SteadyOrbit> {
    use integrator::observers::Sampler;
    use model::EventKind;
    use model::state::{U, V};
    anyhow::ensure!(
        duration.is_finite() && duration > 0.0 && samples >= 1,
        "need a positive duration and at least one sample"
    );
    let s = RegimeSettings {
        transient: transient.clone(),
        method,
        rtol,
        ..RegimeSettings::default()
    };
    let (t0, x0, sys, settled) = end_of_transient(p, &s)?;
    let settings = Settings {
        dense_output: true,
        ..s.integrator()
    };
    let mut it = integrator::Integrator::new(sys, method, settings, t0, &x0)?;
    let times: Vec<f64> = (0..=samples)
        .map(|i| t0 + duration * i as f64 / samples as f64)
        .collect();
    let mut rec = (crate::run::ContactLog::default(), Sampler::new(times));
    if let IntegrateOutcome::Terminated { t } = it.integrate(t0 + duration, &mut rec)? {
        anyhow::bail!("integration stopped at tau = {t}");
    }
    let (events, sampler) = rec;
    let path = sampler
        .samples
        .iter()
        .map(|(t, x)| [*t, x[U], x[V]])
        .collect();
    let onset = EventKind::Onset.code();
    let mut contacts_hit: Vec<i64> = Vec::new();
    let mut impact_points = Vec::new();
    let dim = events.dim.max(1);
    for (i, (&k, &c)) in events.kind.iter().zip(&events.contact).enumerate() {
        if k == onset {
            if !contacts_hit.contains(&c) {
                contacts_hit.push(c);
            }
            let x = &events.state[i * dim..(i + 1) * dim];
            impact_points.push((x[U], x[V]));
        }
    }
    contacts_hit.sort_unstable();
    let dphi = it.state()[PHI] - x0[PHI];
    Ok(SteadyOrbit {
        t_start: t0,
        settled,
        path,
        impacts: impact_points.len(),
        revolutions: dphi / (2.0 * std::f64::consts::PI),
        mean_speed: dphi / duration,
        contacts_hit,
        impact_points,
        events,
    })
}

/// The bearing seen by the disk centre `B = (u, v)`: the ring `|B| = R0` and, for each
/// pin `i`, the arc of `|P_i - B| = rho` (`P_i = (rho + g) e_i`) inside `|B| <= R0`,
/// beyond which pin `i` is in contact. Each curve is a polyline of `(u, v)` points.
pub fn bearing_outline(p: &Params) -> Vec<Vec<(f64, f64)>> {
    use std::f64::consts::PI;
    let r0 = p.get("R0").unwrap_or(f64::NAN);
    let rho = p.disk_radius();
    let g = p.pin_gap();
    let mut out = vec![
        (0..=360)
            .map(|i| {
                let a = 2.0 * PI * i as f64 / 360.0;
                (r0 * a.cos(), r0 * a.sin())
            })
            .collect::<Vec<_>>(),
    ];
    for a in p.pin_angle_list() {
        let (pc, ps) = ((rho + g) * a.cos(), (rho + g) * a.sin());
        // Half-angle of the arc inside |B| <= R0: the law of cosines on the triangle
        // origin, P_i, B with |B| = R0.
        let d = rho + g;
        let c = ((d * d + rho * rho - r0 * r0) / (2.0 * d * rho)).clamp(-1.0, 1.0);
        let half = c.acos();
        let arc: Vec<(f64, f64)> = (0..=100)
            .map(|i| {
                let th = a + PI - half + 2.0 * half * i as f64 / 100.0;
                (pc + rho * th.cos(), ps + rho * th.sin())
            })
            .collect();
        out.push(arc);
    }
    out
}
