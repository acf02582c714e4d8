//! One run from rest of the rotor in one bearing, reduced to what the `bearings` study
//! compares across bearings ([`crate::bearing::Bearing::COMPARED`]).
//!
//! The run is integrated from the parameters' initial state (rest) to `t_end` in chunks
//! of `chunk`; the last `window` of it, `[t_end - window, t_end]`, is the **final window**.
//! Over the accepted steps (and their dense output):
//!
//! ```text
//!     pass_time     the first time phi' reaches 1 (the critical speed, MODEL.md §2: the
//!                   time unit is 1/omega), by bisection on the step's dense output;
//!                   NaN if it never does
//!     first_contact the first contact onset (NaN if none)
//!     passed        phi' > 1 at every step end of the final window (passed and stays)
//!     max_force     the largest normal force of any bearing contact over the whole run,
//!                   at the step ends and at the force peaks (the ball bearing's race
//!                   drag, contact -2, is not a contact force)
//!     max_radius    the largest |B| at the step ends and events
//!     dissipated    D = - integral (friction + contact_damping) dtau over the whole run:
//!                   the contacts' dissipation of the power balance (model::PowerBalance:
//!                   Coulomb friction at every contact and the race drag, the contact and
//!                   ball damping), by the 3-point Gauss-Legendre rule on each step's
//!                   dense output, the contact modes those of the step
//!     drive_work    integral of the drive power, the same way
//!     energy_residual  (E(t_end) - E(0) - integral of the whole power balance) / drive_work:
//!                   how well the quadrature closes the energy balance
//!     final_speed   (phi(t_end) - phi(t_end - window)) / window
//!     race_speed    (psi(t_end) - psi(t_end - window)) / window, the inner race's mean
//!                   speed (NaN without a race)
//!     whirl         the whirl direction and ratio of the final window
//!                   (crate::whirl_direction, every step end)
//!     regime        the orbit signature of the final window's impacts (crate::signature;
//!                   the ball bearing's disk-race contact is contact -1, like the ring)
//!     contact_fraction  the fraction of the final window with a bearing contact closed
//!                   (a disk rolling on the ring or the race has no impacts but 1 here)
//! ```
//!
//! A run whose steps (accepted and rejected) exceed `max_steps` is stopped at the end of
//! the chunk where it does and flagged (`status` 0): a stiff or chattering run cannot hang
//! the study. Its whole-run quantities cover the part run; its final-window quantities
//! are NaN unless the window was reached.

use integrator::{Method, Observer, Settings};
use model::state::{DPHI, PHI, ROTOR_DIM};
use model::{BearingKind, ContactMode, EventKind, Params, RotorSystem};
use serde::{Deserialize, Serialize};

use crate::run::{ContactRecorder, radius, record_contacts, rotor_integrator};
use crate::signature::{OrbitKind, SignatureSettings, classify};
use crate::steady::{Impact, OpenPeaks};
use crate::whirl_direction::{Direction, WhirlAngle, axis_radius};

/// How each run is integrated and how long.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings (dense output is turned on: it carries the quadrature).
    pub settings: Settings,
    /// End of the run `tau`.
    pub t_end: f64,
    /// Length of the final window.
    pub window: f64,
    /// Integration chunk: the step cap is checked at its ends.
    pub chunk: f64,
    /// Step cap of a run (accepted plus rejected steps).
    pub max_steps: u64,
}

/// What a run gives; also the `bearings` sweep's journal record.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BearingRun {
    /// 1 run to `t_end`, 0 stopped at the step cap, -1 failed.
    pub status: i64,
    /// Whether the rotor passed the critical speed and stayed above it.
    pub passed: bool,
    /// First time `phi' = 1` (NaN if never).
    pub pass_time: f64,
    /// First contact onset (NaN if none).
    pub first_contact: f64,
    /// Largest contact normal force.
    pub max_force: f64,
    /// Largest `|B|`.
    pub max_radius: f64,
    /// Energy dissipated in the contacts.
    pub dissipated: f64,
    /// Work of the drive.
    pub drive_work: f64,
    /// Relative residual of the energy balance.
    pub energy_residual: f64,
    /// Mean rotor speed of the final window.
    pub final_speed: f64,
    /// Mean inner-race speed of the final window (NaN without a race).
    pub race_speed: f64,
    /// Whirl direction code ([`Direction::code`]).
    pub whirl: i64,
    /// Whirl ratio `w / W` of the final window.
    pub whirl_ratio: f64,
    /// Orbit signature code of the final window ([`OrbitKind::code`]).
    pub regime: i64,
    /// Impacts in the final window.
    pub impacts: usize,
    /// Fraction of the final window in contact.
    pub contact_fraction: f64,
    /// Whether the rotor touched the bearing at all.
    pub touched: bool,
    /// Time reached.
    pub t_reached: f64,
    /// Steps taken (accepted plus rejected).
    pub steps: u64,
}

impl sweep::Record for BearingRun {
    const NAME: &'static str = "rotor.BearingRun";
    const SCHEMA: u32 = 1;
}

impl BearingRun {
    /// The record of a failed run (`status` -1, every value NaN or zero).
    pub fn failed() -> Self {
        BearingRun {
            status: -1,
            passed: false,
            pass_time: f64::NAN,
            first_contact: f64::NAN,
            max_force: f64::NAN,
            max_radius: f64::NAN,
            dissipated: f64::NAN,
            drive_work: f64::NAN,
            energy_residual: f64::NAN,
            final_speed: f64::NAN,
            race_speed: f64::NAN,
            whirl: -1,
            whirl_ratio: f64::NAN,
            regime: OrbitKind::FAILED_CODE,
            impacts: 0,
            contact_fraction: f64::NAN,
            touched: false,
            t_reached: f64::NAN,
            steps: 0,
        }
    }
}

/// Collects the run's quantities from the integrator's callbacks.
struct RunObserver {
    /// Contact index of the ball bearing's race drag (not a contact force).
    drag: Option<usize>,
    /// The contact modes of the step being integrated (those before its event).
    modes: Vec<ContactMode>,
    pass_time: f64,
    first_contact: f64,
    max_force: f64,
    max_radius: f64,
    dissipated: f64,
    drive_work: f64,
    balance: f64,
    /// Time covered by the quadrature (the dense output of every step).
    covered: f64,
    touched: bool,
    /// The final window: its whirl, lowest speed, contact time, impacts.
    whirl: Option<WhirlAngle>,
    min_speed: f64,
    contact_time: f64,
    impacts: Vec<Impact>,
    open_peak: OpenPeaks,
}

impl RunObserver {
    fn new(sys: &RotorSystem, drag: Option<usize>) -> Self {
        RunObserver {
            drag,
            modes: sys.modes().to_vec(),
            pass_time: f64::NAN,
            first_contact: f64::NAN,
            max_force: 0.0,
            max_radius: 0.0,
            dissipated: 0.0,
            drive_work: 0.0,
            balance: 0.0,
            covered: 0.0,
            touched: false,
            whirl: None,
            min_speed: f64::INFINITY,
            contact_time: 0.0,
            impacts: Vec::new(),
            open_peak: {
                let mut o = OpenPeaks::default();
                o.fit(sys.modes().len());
                o
            },
        }
    }

    fn is_force(&self, index: usize) -> bool {
        Some(index) != self.drag
    }

    /// The largest normal force of the bearing's contacts at `x` in the step's modes.
    fn end_force(&mut self, sys: &RotorSystem, x: &[f64]) {
        let mut f = self.max_force;
        let drag = self.drag;
        sys.rotor().contact_forces(x, &self.modes, |j, _, fn_, _| {
            if Some(j) != drag {
                f = f.max(fn_);
            }
        });
        self.max_force = f;
    }
}

impl ContactRecorder for RunObserver {
    fn transition(&mut self, t: f64, x_after: &[f64], tr: &model::Transition) {
        if !self.is_force(tr.index) {
            return;
        }
        match tr.kind {
            EventKind::Onset => {
                self.touched = true;
                if self.first_contact.is_nan() {
                    self.first_contact = t;
                }
            }
            EventKind::ForcePeak => self.max_force = self.max_force.max(tr.normal_force),
            _ => {}
        }
        if let Some(imp) = self.open_peak.transition(t, x_after, tr)
            && self.whirl.is_some()
        {
            self.impacts.push(imp);
        }
    }
}

/// Nodes (on `[0, 1]`) and weights of the 3-point Gauss-Legendre rule (exact for
/// polynomials of degree 5).
const GAUSS3: [(f64, f64); 3] = [
    (0.5 - 0.3872983346207417, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.5 + 0.3872983346207417, 5.0 / 18.0),
];

impl Observer<RotorSystem> for RunObserver {
    fn on_step(&mut self, dense: &integrator::DenseOutput, sys: &RotorSystem) {
        let (a, b) = (dense.t_start(), dense.t_end());
        let h = b - a;
        let mut x = vec![0.0; dense.dim()];
        for (c, w) in GAUSS3 {
            if dense.eval(a + c * h, &mut x).is_err() {
                continue;
            }
            let p = sys.rotor().power(&x, &self.modes);
            self.dissipated -= w * h * (p.friction + p.contact_damping);
            self.drive_work += w * h * p.drive;
            self.balance += w * h * p.total();
            self.covered += w * h;
        }
        if self.pass_time.is_nan() {
            self.pass_time = crossing(dense, &mut x);
        }
    }

    fn on_accepted(&mut self, t0: f64, x0: &[f64], t1: f64, x1: &[f64], sys: &RotorSystem) {
        let h = t1 - t0;
        let s1 = x1[DPHI];
        self.max_radius = self.max_radius.max(radius(x1));
        self.end_force(sys, x0);
        self.end_force(sys, x1);
        if let Some(w) = self.whirl.as_mut() {
            w.push(t1, x1);
            self.min_speed = self.min_speed.min(s1);
            let closed =
                (self.modes.iter().enumerate()).any(|(j, m)| m.is_closed() && Some(j) != self.drag);
            if closed {
                self.contact_time += h;
            }
        }
    }

    fn on_event(
        &mut self,
        t: f64,
        _x_before: &[f64],
        x_after: &[f64],
        fired: &[usize],
        sys: &RotorSystem,
    ) {
        record_contacts(self, t, x_after, fired, sys);
        self.modes.clear();
        self.modes.extend_from_slice(sys.modes());
        self.open_peak.fit(self.modes.len());
        self.max_radius = self.max_radius.max(radius(x_after));
    }
}

/// The first time in the step of `dense` where `phi'` reaches 1, by bisection on the
/// interpolant (NaN if it stays below 1 in the step).
fn crossing(dense: &integrator::DenseOutput, x: &mut [f64]) -> f64 {
    let (mut a, mut b) = (dense.t_start(), dense.t_end());
    let mut speed = |t: f64| dense.eval(t, x).map_or(f64::NAN, |_| x[DPHI]);
    if speed(a) >= 1.0 {
        return a;
    }
    let at_end = speed(b);
    if at_end.is_nan() || at_end < 1.0 {
        return f64::NAN;
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if speed(m) >= 1.0 {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

/// The run of `p` from its initial state by `spec` (see the module docs).
pub fn run_from_rest(p: &Params, spec: &RunSpec) -> anyhow::Result<BearingRun> {
    anyhow::ensure!(
        spec.window > 0.0 && spec.t_end >= spec.window && spec.chunk > 0.0,
        "bad run length: t_end {}, window {}, chunk {}",
        spec.t_end,
        spec.window,
        spec.chunk
    );
    // The dense output of every step carries the quadrature of the power balance.
    let settings = Settings {
        dense_output: true,
        ..spec.settings.clone()
    };
    let mut it = rotor_integrator(p, spec.method, settings)?;
    let ball = p.bearing_kind() == BearingKind::Ball;
    let drag = ball.then_some(model::contact::ball_bearing::DRAG);
    let mut obs = RunObserver::new(it.system(), drag);
    let e0 = energy(it.system(), it.state());
    let t_window = spec.t_end - spec.window;
    let steps = |it: &integrator::Integrator<RotorSystem>| {
        let s = it.stats();
        s.accepted_steps + s.rejected_steps
    };
    let mut at_window: Option<(f64, Vec<f64>)> = None;
    let mut capped = false;
    while it.t() < spec.t_end {
        if at_window.is_none() && it.t() >= t_window {
            let x = it.state().to_vec();
            obs.whirl = Some(WhirlAngle::new(it.t(), &x, axis_radius(it.system(), &x)));
            at_window = Some((it.t(), x));
        }
        let stop = (it.t() + spec.chunk).min(spec.t_end);
        let stop = if at_window.is_none() {
            stop.min(t_window)
        } else {
            stop
        };
        it.integrate(stop, &mut obs)?;
        if steps(&it) > spec.max_steps && it.t() < spec.t_end {
            capped = true;
            break;
        }
    }
    let x = it.state();
    let t_reached = it.t();
    anyhow::ensure!(
        (obs.covered - t_reached).abs() <= 1e-9 * t_reached.max(1.0),
        "the quadrature covered {} of the run's {t_reached}",
        obs.covered
    );
    let balance = energy(it.system(), x) - e0 - obs.balance;
    let mut r = BearingRun {
        status: if capped { 0 } else { 1 },
        passed: false,
        pass_time: obs.pass_time,
        first_contact: obs.first_contact,
        max_force: obs.max_force,
        max_radius: obs.max_radius,
        dissipated: obs.dissipated,
        drive_work: obs.drive_work,
        energy_residual: balance / obs.drive_work.abs().max(f64::MIN_POSITIVE),
        final_speed: f64::NAN,
        race_speed: f64::NAN,
        whirl: -1,
        whirl_ratio: f64::NAN,
        regime: OrbitKind::FAILED_CODE,
        impacts: 0,
        contact_fraction: f64::NAN,
        touched: obs.touched,
        t_reached,
        steps: steps(&it),
    };
    if let (false, Some((t0, x0)), Some(w)) = (capped, at_window, obs.whirl.as_ref()) {
        let span = t_reached - t0;
        r.final_speed = (x[PHI] - x0[PHI]) / span;
        if ball {
            r.race_speed = (x[ROTOR_DIM] - x0[ROTOR_DIM]) / span;
        }
        r.passed = obs.min_speed > 1.0;
        let whirl = w.whirl();
        r.whirl = whirl.direction.code();
        r.whirl_ratio = whirl.ratio;
        let revolutions = r.final_speed * span / std::f64::consts::TAU;
        let sig = classify(
            &obs.impacts,
            revolutions,
            &p.pin_angle_list(),
            &SignatureSettings::default(),
        );
        r.regime = sig.kind.code();
        r.impacts = obs.impacts.len();
        r.contact_fraction = obs.contact_time / span;
    }
    Ok(r)
}

/// The total energy of the system at `x` in its current modes.
fn energy(sys: &RotorSystem, x: &[f64]) -> f64 {
    sys.rotor().energy(x, sys.modes()).total()
}

/// The name of a whirl code as stored ([`Direction`]'s, `failed` for -1).
pub fn whirl_name(code: i64) -> &'static str {
    [Direction::None, Direction::Forward, Direction::Backward]
        .into_iter()
        .find(|d| d.code() == code)
        .map_or("failed", Direction::name)
}
