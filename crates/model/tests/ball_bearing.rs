//! The ball bearing (bearing `"ball"`, [`model::BallBearing`]) against the oracles of its
//! statement: Stribeck's load distribution, the varying-compliance frequency, the locked
//! race as the ring, the angular momentum about the axis, the power balance in every
//! mode, rolling without slip inside the friction cone, the exact Jacobian; and the
//! validation of its keys.

mod common;

use common::{
    Rng, angular_momentum, assert_jacobian_columns, dop853, event_times, tight_integrator,
};
use integrator::{EventLog, Observer};
use model::real::{Dual, seed};
use model::state::{DPHI, ROTOR_DIM, U, V};
use model::{BallBearing, ContactLaw, ContactMode, Params, Rotor, RotorSystem, SlipDir};

/// The race's speed.
const W: usize = ROTOR_DIM + 1;
/// The race centre's coordinates.
const XR: usize = ROTOR_DIM + 2;
const YR: usize = ROTOR_DIM + 4;

/// The baseline with the ball bearing and `extra` overrides.
fn ball_params(extra: &[&str]) -> Params {
    let mut p = Params::baseline();
    let mut o = vec!["bearing=ball"];
    o.extend(extra);
    p.apply_overrides(&o).unwrap();
    p
}

fn rotor(p: &Params) -> Rotor<BallBearing> {
    Rotor {
        k: p.k(),
        zeta: p.zeta,
        drive: model::Drive::from_params(p),
        contacts: BallBearing::from_params(p),
        friction: p.friction,
    }
}

/// A 12-state with the race at `(xr, yr)` at rest, angle `psi`; the rotor at rest.
fn race_at(psi: f64, dpsi: f64, xr: f64, yr: f64) -> [f64; 12] {
    let mut x = [0.0; 12];
    x[ROTOR_DIM] = psi;
    x[W] = dpsi;
    x[XR] = xr;
    x[YR] = yr;
    x
}

/// The race displacement `xr` along `+x` at which the balls carry the load `w` along `+x`
/// (race at angle zero, at rest): Newton on the law's ball force, its slope from dual
/// numbers. The damped race settles there (the damping vanishes at rest).
fn settled_displacement(law: &BallBearing, w: f64) -> f64 {
    let z = law.n_balls as f64;
    let mut xr = (4.0 * w / (z * law.balls.stiffness)).powf(2.0 / 3.0);
    for _ in 0..100 {
        let mut xd = [Dual::new(0.0, 0.0); 12];
        for (i, v) in race_at(0.0, 0.0, xr, 0.0).iter().enumerate() {
            xd[i] = Dual::new(*v, if i == XR { 1.0 } else { 0.0 });
        }
        let f = law.ball_force(&xd);
        let step = (f.x.re + w) / f.x.du;
        xr -= step;
        if step.abs() < 1e-15 * xr {
            break;
        }
    }
    xr
}

/// `Z Q_max / W` and the relative error of the load sum at the settled race of `Z` balls.
fn stribeck(z: usize) -> (f64, f64) {
    let n = z.to_string();
    let p = ball_params(&[
        &format!("n_balls={n}"),
        "ball_clearance=0",
        "kb=1000",
        "alpha_b=0.5",
    ]);
    let law = BallBearing::from_params(&p);
    let w = 2.0;
    let delta = settled_displacement(&law, w);
    let x = race_at(0.0, 0.0, delta, 0.0);
    let f = law.ball_force(&x);
    assert!(
        f.y.abs() < 1e-12 * w,
        "Z = {z}: the load is along x, yet F_y = {}",
        f.y
    );
    let sum: f64 = (0..z)
        .map(|j| (std::f64::consts::TAU * j as f64 / z as f64).cos())
        .filter(|c| *c > 0.0)
        .map(|c| c.powf(2.5))
        .sum();
    let load = law.balls.stiffness * delta.powf(1.5) * sum;
    let q_max = law.balls.stiffness * delta.powf(1.5);
    (z as f64 * q_max / w, ((load - w) / w).abs())
}

#[test]
fn stribeck_the_load_sum_at_eight_balls_is_exact() {
    let (_, err) = stribeck(8);
    assert!(
        err < 1e-8,
        "Stribeck, Z = 8: W against kb delta^1.5 sum cos^2.5 off by {err:e}"
    );
}

#[test]
fn stribeck_z_q_max_over_w_tends_to_4_37() {
    // Stribeck's constant 1/J_r(1/2) = 2 pi / B(1/2, 7/4) = 4.3700...
    let limit = 2.0 * std::f64::consts::PI / 1.437_745_980_798_126;
    let mut last = f64::NAN;
    for z in [8, 20, 50, 200] {
        let (ratio, err) = stribeck(z);
        assert!(err < 1e-8, "Stribeck, Z = {z}: load sum off by {err:e}");
        println!("Z = {z}: Z Q_max / W = {ratio}");
        last = ratio;
    }
    assert!(
        ((last - limit) / limit).abs() < 0.005,
        "Stribeck, Z = 200: Z Q_max / W = {last}, not within 0.5 % of {limit}"
    );
}

/// The frequency in `[lo, hi]` (rad per unit time) of the largest Hann-windowed Fourier
/// amplitude of `samples` (step `dt`), the mean removed: a scan, then a golden-section
/// refinement.
fn dominant_frequency(samples: &[f64], dt: f64, lo: f64, hi: f64) -> f64 {
    let n = samples.len();
    let mean = samples.iter().sum::<f64>() / n as f64;
    let amp = |w: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, s) in samples.iter().enumerate() {
            let hann = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / (n - 1) as f64).cos();
            let (sn, cs) = (w * i as f64 * dt).sin_cos();
            re += (s - mean) * hann * cs;
            im += (s - mean) * hann * sn;
        }
        re * re + im * im
    };
    let m = 400;
    let (mut best, mut best_a) = (lo, 0.0);
    for k in 0..=m {
        let w = lo + (hi - lo) * k as f64 / m as f64;
        let a = amp(w);
        if a > best_a {
            (best, best_a) = (w, a);
        }
    }
    let h = (hi - lo) / m as f64;
    let (mut a, mut b) = (best - h, best + h);
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if amp(c) > amp(d) {
            b = d;
        } else {
            a = c;
        }
    }
    (a + b) / 2.0
}

#[test]
fn varying_compliance_the_race_vibrates_at_the_ball_pass_frequency() {
    let p = ball_params(&[
        "n_balls=8",
        "ball_clearance=0",
        "kb=1000",
        "alpha_b=1",
        "race_mass=1",
    ]);
    let law = BallBearing::from_params(&p);
    let (w_load, spin) = (1.0, 1.0);
    // The race alone under the load, turning at constant speed: RK4 on (xr, xr', yr, yr').
    let accel = |t: f64, y: &[f64; 4]| {
        let mut x = race_at(spin * t, spin, y[0], y[2]);
        x[XR + 1] = y[1];
        x[YR + 1] = y[3];
        let f = law.ball_force(&x);
        [
            y[1],
            (f.x + w_load) / law.race_mass,
            y[3],
            f.y / law.race_mass,
        ]
    };
    let mut y = [settled_displacement(&law, w_load), 0.0, 0.0, 0.0];
    let dt = 0.002;
    // Z (1 - gamma)/2 psi' from the parameters as given.
    let gamma = p.get("ball_ratio").unwrap();
    let expected = p.get("n_balls").unwrap() * (1.0 - gamma) / 2.0 * spin;
    let period = std::f64::consts::TAU / expected;
    let (settle, record) = (60.0, 200.0 * period);
    let mut samples = Vec::new();
    let mut t = 0.0;
    while t < settle + record {
        let k1 = accel(t, &y);
        let at = |k: &[f64; 4], s: f64| std::array::from_fn(|i| y[i] + s * k[i]);
        let k2 = accel(t + dt / 2.0, &at(&k1, dt / 2.0));
        let k3 = accel(t + dt / 2.0, &at(&k2, dt / 2.0));
        let k4 = accel(t + dt, &at(&k3, dt));
        for i in 0..4 {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += dt;
        if t >= settle {
            samples.push(y[0]);
        }
    }
    let found = dominant_frequency(&samples, dt, 0.3 * expected, 2.5 * expected);
    let err = ((found - expected) / expected).abs();
    println!("varying compliance: {found} against Z (1 - gamma)/2 psi' = {expected} ({err:e})");
    assert!(
        err < 1e-3,
        "varying compliance: dominant frequency {found}, expected {expected} ({err:e})"
    );
}

#[test]
fn a_locked_race_is_the_ring() {
    // From u0 = 3, at rest and whirling backwards.
    for start in [["u0=3", "dv0=0"], ["u0=3", "dv0=-3"]] {
        locked_race_against_ring(&start);
    }
}

fn locked_race_against_ring(start: &[&str]) {
    let mut ring = Params::baseline();
    let mut o = vec!["bearing=ring"];
    o.extend(start);
    ring.apply_overrides(&o).unwrap();
    let kw = ring.ring_stiffness().to_string();
    let r0 = ring.r0.to_string();
    let mu = ring.ring_friction().to_string();
    let (kc, c, mu_c) = (
        format!("kc={kw}"),
        format!("bb_clearance={r0}"),
        format!("mu_c={mu}"),
    );
    let mut o = vec![
        "race_locked=true",
        "kc_exponent=1",
        "alpha_c=0",
        &kc,
        &c,
        &mu_c,
    ];
    o.extend(start);
    let race = ball_params(&o);
    let a = event_times(&ring, 120.0);
    let b = event_times(&race, 120.0);
    let n = 50;
    assert!(a.len() >= n, "only {} ring events", a.len());
    assert!(b.len() >= n, "only {} locked-race events", b.len());
    for (i, (ea, eb)) in a.iter().zip(&b).take(n).enumerate() {
        assert_eq!(
            ea.1, eb.1,
            "{start:?}, event {i}: fired {:?} against {:?}",
            ea.1, eb.1
        );
        assert!(
            (ea.0 - eb.0).abs() < 1e-8,
            "locked race = ring, {start:?}, event {i}: ring at {} and race at {} ({:e})",
            ea.0,
            eb.0,
            ea.0 - eb.0
        );
    }
}

/// The largest change of `L` over the accepted steps, the contact transitions seen, and
/// the worst slip and friction margin of the disk-race contact while it sticks.
struct Watch {
    k: f64,
    inertia: f64,
    l0: f64,
    worst: f64,
    sticks: usize,
    onsets: usize,
    slips: usize,
    stuck_steps: usize,
    stick_slip: f64,
    worst_slip: f64,
    worst_margin: f64,
}

impl Watch {
    fn new(k: f64, inertia: f64, l0: f64) -> Self {
        Watch {
            k,
            inertia,
            l0,
            worst: 0.0,
            sticks: 0,
            onsets: 0,
            slips: 0,
            stuck_steps: 0,
            stick_slip: 0.0,
            worst_slip: 0.0,
            worst_margin: f64::INFINITY,
        }
    }
}

impl Observer<RotorSystem> for Watch {
    fn on_accepted(&mut self, _t0: f64, _x0: &[f64], _t1: f64, x1: &[f64], s: &RotorSystem) {
        let dl = (angular_momentum(self.k, self.inertia, x1) - self.l0).abs();
        self.worst = self.worst.max(dl);
        let modes = s.modes();
        if modes[0] == ContactMode::Stick {
            self.stuck_steps += 1;
            let rotor = s.rotor();
            let kin = rotor.contacts.kinematics(0, x1);
            // Relative to the speed of the disk's rim.
            let rim = (x1[DPHI] * rotor.contacts.kinematics(0, x1).lever).abs();
            self.worst_slip = self
                .worst_slip
                .max((kin.slip - self.stick_slip).abs() / rim);
            rotor.contact_forces(x1, modes, |j, _, f, l| {
                if j == 0 {
                    let mu = rotor.contacts.surface(0).friction;
                    self.worst_margin = self.worst_margin.min((mu * f - l.abs()) / f);
                }
            });
        } else if modes[0].is_closed() {
            self.slips += 1;
        }
    }
    fn on_event(&mut self, _t: f64, _xb: &[f64], xa: &[f64], _f: &[usize], s: &RotorSystem) {
        for tr in s.last_transitions() {
            match tr.kind {
                model::EventKind::Stick if tr.index == 0 => {
                    self.sticks += 1;
                    self.stick_slip = s.rotor().contacts.kinematics(0, xa).slip;
                }
                model::EventKind::Onset => self.onsets += 1,
                _ => {}
            }
        }
    }
}

/// No damping, no drag and no drive torque: what makes `L` a conserved quantity.
const UNDRIVEN_UNDAMPED: [&str; 6] = [
    "zeta=0",
    "cq_hat=0",
    "torque_ratio=0",
    "drag_m0=0",
    "drag_mu=0",
    "alpha_c=0",
];

/// The run of the conservation and rolling oracles: a spinning disk whirling out to the
/// race's bore, the race at rest on the axis.
fn whirling_run(extra: &[&str], t_end: f64) -> (Params, Watch) {
    let mut set = UNDRIVEN_UNDAMPED.to_vec();
    set.extend(["race_translation=false", "race_inertia=0.05", "mu_c=0.3"]);
    set.extend(extra);
    let p = ball_params(&set);
    let inertia = p.get("race_inertia").unwrap();
    let (sys, x0) = RotorSystem::from_params(&p);
    assert_eq!(x0.len(), 8);
    let l0 = angular_momentum(p.k(), inertia, &x0);
    let mut it = tight_integrator(sys, &x0);
    let mut watch = Watch::new(p.k(), inertia, l0);
    it.integrate(t_end, &mut watch).unwrap();
    (p, watch)
}

#[test]
fn conservation_angular_momentum_through_impacts_slip_and_rolling() {
    let (_, watch) = whirling_run(&["dphi0=3", "du0=1"], 300.0);
    println!(
        "L0 = {}, worst |L - L0| = {:e}, {} onsets, {} sticks, {} slipping and {} rolling steps",
        watch.l0, watch.worst, watch.onsets, watch.sticks, watch.slips, watch.stuck_steps
    );
    assert!(
        watch.onsets >= 5,
        "the disk must hit the race ({} onsets)",
        watch.onsets
    );
    assert!(watch.slips > 0, "the disk must slip on the race");
    assert!(watch.sticks > 0, "the disk must roll on the race");
    assert!(
        watch.worst < 1e-9 * watch.l0.abs().max(1.0),
        "conservation: |L - L0| up to {:e} (L0 = {})",
        watch.worst,
        watch.l0
    );
}

#[test]
fn rolling_keeps_the_slip_zero_inside_the_friction_cone() {
    let (p, watch) = whirling_run(&["dphi0=3", "du0=1"], 300.0);
    assert!(watch.stuck_steps > 0, "the disk must roll on the race");
    println!(
        "rolling: {} steps, worst |vt|/|rho phi'| {:e}, least margin (mu fN - |lambda|)/fN {:e}",
        watch.stuck_steps, watch.worst_slip, watch.worst_margin
    );
    assert!(
        watch.worst_slip < 1e-8,
        "rolling: vt moved by {:e} of the rim speed while sticking",
        watch.worst_slip
    );
    assert!(
        watch.worst_margin >= -1e-9,
        "rolling: |lambda| exceeds mu_c fN by {:e} fN",
        -watch.worst_margin
    );
    // Pointwise: the stick force keeps vt' = 0, at states pressing the bore.
    let rotor = rotor(&p);
    let mut rng = Rng::new(71);
    for _ in 0..50 {
        let x = pressing_the_bore(&p, &mut rng, false);
        for drag in [ContactMode::Slip(SlipDir::Positive), ContactMode::Stick] {
            let a = rotor.slip_acceleration(&x[..8], &[ContactMode::Stick, drag], 0);
            assert!(a.abs() < 1e-10, "rolling, drag {drag:?}: vt' = {a:e}");
        }
    }
    // And with every force, the race translating and its drag slipping or stopped too:
    // the stick solve must count the reactions of the forces known before it.
    let p = ball_params(&EVERY_FORCE);
    let rotor = self::rotor(&p);
    for _ in 0..50 {
        let x = pressing_the_bore(&p, &mut rng, true);
        for drag in [
            ContactMode::Slip(SlipDir::Positive),
            ContactMode::Slip(SlipDir::Negative),
            ContactMode::Stick,
        ] {
            let modes = [ContactMode::Stick, drag];
            let scale = x[DPHI].abs() * p.disk_radius();
            let a = rotor.slip_acceleration(&x, &modes, 0);
            assert!(
                a.abs() < 1e-10 * scale.max(1.0),
                "rolling, every force, drag {drag:?}: vt' = {a:e}"
            );
            if drag == ContactMode::Stick {
                let a = rotor.slip_acceleration(&x, &modes, 1);
                assert!(
                    a.abs() < 1e-10,
                    "rolling, every force, the race stopped: psi'' = {a:e}"
                );
            }
        }
    }
}

/// A random state with the disk pressing the race's bore: the race centre (with
/// translation) a distance in `race` from the axis, moving at up to 0.5, the disk
/// `c + pen` from the race centre (`pen` drawn in `depth`); the rotor's velocities,
/// angle and speed and the race's angle and speed drawn as the turning race's tests
/// draw them.
fn pressing(
    p: &Params,
    rng: &mut Rng,
    translation: bool,
    race: (f64, f64),
    depth: (f64, f64),
) -> [f64; 12] {
    let c = p.get("bb_clearance").unwrap();
    let mut x = [0.0; 12];
    let (mut cx, mut cy) = (0.0, 0.0);
    if translation {
        let (r, a) = (
            rng.uniform(race.0, race.1),
            rng.uniform(0.0, std::f64::consts::TAU),
        );
        (cx, cy) = (r * a.cos(), r * a.sin());
        x[XR] = cx;
        x[YR] = cy;
        x[XR + 1] = rng.uniform(-0.5, 0.5);
        x[YR + 1] = rng.uniform(-0.5, 0.5);
    }
    let (r, a) = (
        c + rng.uniform(depth.0, depth.1),
        rng.uniform(0.0, std::f64::consts::TAU),
    );
    common::set_rotor_state(&mut x, r, a, rng);
    x[U] += cx;
    x[V] += cy;
    x[ROTOR_DIM] = rng.uniform(-3.0, 3.0);
    x[W] = rng.uniform(-1.0, 1.0);
    x
}

/// [`pressing`] the bore `[0.002, 0.02]` deep, the race centre `[0.005, 0.05]` from the
/// axis.
fn pressing_the_bore(p: &Params, rng: &mut Rng, translation: bool) -> [f64; 12] {
    pressing(p, rng, translation, (0.005, 0.05), (0.002, 0.02))
}

/// The modes of the disk-race contact and of the drag.
fn every_mode() -> Vec<[ContactMode; 2]> {
    let contact = [
        ContactMode::Open,
        ContactMode::Slip(SlipDir::Positive),
        ContactMode::Slip(SlipDir::Negative),
        ContactMode::Stick,
    ];
    let drag = [
        ContactMode::Slip(SlipDir::Positive),
        ContactMode::Slip(SlipDir::Negative),
        ContactMode::Stick,
    ];
    contact
        .iter()
        .flat_map(|c| drag.iter().map(move |d| [*c, *d]))
        .collect()
}

/// Every force present: drive, shaft damping, drag, contact and ball damping, a Hertz
/// contact, the race translating on loaded balls.
const EVERY_FORCE: [&str; 9] = [
    "kc_exponent=1.5",
    "kc=30000",
    "alpha_c=0.05",
    "alpha_b=0.3",
    "drag_m0=0.02",
    "drag_mu=0.003",
    "race_mass=0.05",
    "race_inertia=0.05",
    "mu_c=0.2",
];

#[test]
fn power_balance_in_every_mode() {
    let p = ball_params(&EVERY_FORCE);
    let rotor = rotor(&p);
    let mut rng = Rng::new(72);
    for modes in every_mode() {
        for _ in 0..30 {
            let x = pressing_the_bore(&p, &mut rng, true);
            let mut f = [0.0; 12];
            rotor.field(&x, &modes, &mut f);
            let mut xd = [Dual::new(0.0, 0.0); 12];
            seed(&x, &f, &mut xd);
            let energy = rotor.energy(&xd, &modes);
            let pb = rotor.power(&x, &modes);
            let scale = pb.drive.abs()
                + pb.damping.abs()
                + pb.friction.abs()
                + pb.contact_damping.abs()
                + energy.bearing.du.abs()
                + energy.contact.du.abs();
            let err = (energy.total().du - pb.total()).abs() / scale;
            assert!(
                err < 1e-10,
                "power balance, {modes:?}: dE/dt {} against {pb:?} ({err:e})",
                energy.total().du
            );
        }
    }
}

#[test]
fn jacobian_against_finite_differences_in_every_mode() {
    // Every force, the contact softer and the race heavier than in the power balance:
    // the rounding of the differences grows with the size of the field.
    let mut set = EVERY_FORCE.to_vec();
    set.extend(["kc=3000", "race_mass=0.5"]);
    let p = ball_params(&set);
    let rotor = rotor(&p);
    let law = &rotor.contacts;
    let mut rng = Rng::new(73);
    for modes in every_mode() {
        let mut done = 0;
        while done < 10 {
            // Deep enough that the difference steps (up to 3e-4) stay far from delta = 0.
            let x = pressing(&p, &mut rng, true, (0.02, 0.1), (0.03, 0.1));
            // Away from delta_j = 0 (where the Hertz law is not twice differentiable) and
            // from the clamp of the damped contact force.
            let near_zero = (0..law.n_balls).any(|j| law.ball(j, &x).0.abs() < 1e-2);
            let kin = law.kinematics(0, &x);
            if near_zero || law.contact.clamp_function(kin.penetration_rate) < 0.05 {
                continue;
            }
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&modes);
            let field = |y: &[f64; 12]| {
                let mut f = [0.0; 12];
                rotor.field(y, &modes, &mut f);
                f
            };
            assert_jacobian_columns(&sys, &x, field, &format!("Jacobian, {modes:?}"));
            done += 1;
        }
    }
}

#[test]
fn the_parameters_select_the_ball_bearing_and_its_states() {
    let p = ball_params(&[]);
    let r = Rotor::from_params(&p);
    assert!(
        matches!(&r.contacts, model::Bearing::Ball(law) if *law == BallBearing::from_params(&p))
    );
    assert_eq!(r.dim(), 12);
    assert_eq!(
        r.state_names(),
        [
            "u", "du", "v", "dv", "phi", "dphi", "psi", "dpsi", "xr", "dxr", "yr", "dyr"
        ]
    );
    assert_eq!(p.initial_state().len(), 12);
    // The default clearance is the pin tips' free area, R0 - lp.
    assert_eq!(p.get("bb_clearance"), Some(p.r0 - p.lp));
    let q = ball_params(&["race_translation=false"]);
    assert_eq!(Rotor::from_params(&q).dim(), 8);
    assert_eq!(q.initial_state().len(), 8);
    // The keys survive a round trip through TOML, flags as booleans.
    let text = q.to_toml();
    assert!(text.contains("race_translation = false"), "{text}");
    let back = Params::from_toml_str(&text, "round trip").unwrap();
    assert_eq!(back.resolved().len(), q.resolved().len());
    for (a, b) in q.resolved().iter().zip(back.resolved()) {
        assert_eq!(a.1, b.1, "{}", a.0.key);
    }
}

#[test]
fn bad_ball_bearing_values_are_refused_naming_key_value_and_why() {
    for (o, needles) in [
        ("n_balls=0", &["n_balls = 0", "whole number of balls"][..]),
        (
            "n_balls=2.5",
            &["n_balls = 2.5", "whole number of balls"][..],
        ),
        ("kb=-1", &["kb = -1", "must not be negative"][..]),
        ("kc=-5", &["kc = -5", "must be positive"][..]),
        (
            "ball_ratio=1",
            &["ball_ratio = 1", "smaller than the pitch diameter"][..],
        ),
        (
            "ball_ratio=1.5",
            &["ball_ratio = 1.5", "smaller than the pitch diameter"][..],
        ),
        (
            "bb_clearance=-0.1",
            &["bb_clearance = -0.1", "must be positive"][..],
        ),
        (
            "ball_clearance=-0.01",
            &["ball_clearance = -0.01", "must not be negative"][..],
        ),
        (
            "race_mass=0",
            &["race_mass = 0", "mass must be positive"][..],
        ),
        (
            "race_inertia=-1",
            &["race_inertia = -1", "inertia must be positive"][..],
        ),
        (
            "race_translation=2",
            &["race_translation", "true or false"][..],
        ),
    ] {
        let e = Params::baseline()
            .apply_overrides(&["bearing=ball", o])
            .map(|_| ())
            .expect_err(&format!("{o} accepted"))
            .to_string();
        for n in needles {
            assert!(e.contains(n), "{o}: {n:?} missing in {e}");
        }
    }
}

/// The system's law events seen in a run: per transition, its label, whether it rose,
/// whether the event switches, and the law's event function at the located state.
#[derive(Default)]
struct LawEvents {
    seen: Vec<(&'static str, bool, bool, f64)>,
    drag_sticks: Vec<f64>,
}

impl Observer<RotorSystem> for LawEvents {
    fn on_event(&mut self, t: f64, _xb: &[f64], xa: &[f64], _f: &[usize], s: &RotorSystem) {
        let nc = s.modes().len();
        for tr in s.last_law_transitions() {
            let i = 3 * nc + tr.event;
            let g = s.rotor().event_function(i, xa, s.modes());
            use integrator::HybridSystem;
            self.seen.push((tr.label, tr.rising, s.switches(i), g));
        }
        for tr in s.last_transitions() {
            if tr.index == model::contact::ball_bearing::DRAG && tr.kind == model::EventKind::Stick
            {
                self.drag_sticks.push(t);
            }
        }
    }
}

#[test]
fn drag_the_race_stops_and_stays() {
    // The race spun up alone (the disk at rest, clear of the bore), the drag M0 constant:
    // psi' falls linearly to zero at t* = J psi'0 / M0, and the race stays stopped.
    let p = ball_params(&[
        "race_translation=false",
        "torque_ratio=0",
        "drag_m0=0.01",
        "dpsi0=1",
    ]);
    let law = BallBearing::from_params(&p);
    let t_stop = law.inertia * 1.0 / 0.01;
    let (sys, x0) = RotorSystem::from_params(&p);
    let mut it = tight_integrator(sys, &x0);
    let mut events = LawEvents::default();
    it.integrate(2.0 * t_stop, &mut events).unwrap();
    let x = it.state();
    println!("drag: stop at {:?}, expected {t_stop}", events.drag_sticks);
    assert_eq!(events.drag_sticks.len(), 1, "{:?}", events.drag_sticks);
    assert!(
        ((events.drag_sticks[0] - t_stop) / t_stop).abs() < 1e-9,
        "drag: the race stopped at {} instead of {t_stop}",
        events.drag_sticks[0]
    );
    assert!(
        x[W].abs() < 1e-12,
        "drag: the race moves again, psi' = {}",
        x[W]
    );
    let angle = t_stop / 2.0;
    assert!(
        ((x[ROTOR_DIM] - angle) / angle).abs() < 1e-9,
        "drag: the race turned {} instead of {angle}",
        x[ROTOR_DIM]
    );
}

#[test]
fn each_ball_loading_and_unloading_is_an_observed_event() {
    let p = ball_params(&[
        "ball_clearance=0.001",
        "zeta=0",
        "torque_ratio=0",
        "cq_hat=0",
        "dphi0=3",
        "du0=1",
    ]);
    let (sys, x0) = RotorSystem::from_params(&p);
    let mut it = tight_integrator(sys, &x0);
    let mut events = LawEvents::default();
    it.integrate(100.0, &mut events).unwrap();
    let balls: Vec<_> = events.seen.iter().filter(|e| e.0 == "ball").collect();
    let loads = balls.iter().filter(|e| e.1).count();
    println!("{loads} loadings, {} unloadings", balls.len() - loads);
    assert!(
        loads > 0 && balls.len() > loads,
        "balls must load and unload: {balls:?}"
    );
    for (_, rising, switches, g) in balls {
        assert!(!switches, "a ball's event must be observed, not switch");
        assert!(
            g.abs() < 1e-9,
            "a ball event located at delta_j = {g:e} ({rising})"
        );
    }
}

#[test]
fn hunt_crossley_the_force_is_clamped_at_zero_and_the_clamp_is_an_event() {
    let law = model::NormalLaw {
        stiffness: 100.0,
        exponent: 1.5,
        damping: 2.0,
    };
    // Continuous at onset, K delta^e (1 + 1.5 alpha delta') inside, zero past the clamp.
    assert_eq!(law.force(0.0, 3.0), 0.0);
    let (d, r) = (0.04_f64, 0.1);
    let f = law.force(d, r);
    let expected = 100.0 * d.powf(1.5) * (1.0 + 1.5 * 2.0 * r);
    assert!(
        (f - expected).abs() < 1e-15 * expected,
        "{f} against {expected}"
    );
    assert_eq!(law.force(d, -1.0 / 3.0 - 1e-9), 0.0);
    assert!(law.force(d, -1.0 / 3.0 + 1e-6) > 0.0);
    // In a run the clamp of the disk-race force is a switching event at 1 + 1.5 alpha delta' = 0.
    let p = ball_params(&[
        "race_translation=false",
        "alpha_c=2",
        "kc_exponent=1.5",
        "kc=30000",
        "zeta=0",
        "torque_ratio=0",
        "cq_hat=0",
        "dphi0=3",
        "du0=2",
    ]);
    let (sys, x0) = RotorSystem::from_params(&p);
    let mut it = tight_integrator(sys, &x0);
    let mut events = LawEvents::default();
    it.integrate(100.0, &mut events).unwrap();
    let clamps: Vec<_> = events.seen.iter().filter(|e| e.0 == "clamp").collect();
    println!("{} clamp events", clamps.len());
    assert!(!clamps.is_empty(), "the damped force must clamp");
    for (_, _, switches, g) in clamps {
        assert!(switches, "the clamp must switch");
        assert!(
            g.abs() < 1e-9,
            "a clamp located at 1 + 1.5 alpha delta' = {g:e}"
        );
    }
}

/// The parameters directory of the repository.
fn params_file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/params")
        .join(name)
}

/// The SI scales of the example: the bore of a 6204 bearing (radius 10 mm) is the disk's
/// rim plus the free clearance `R0 - lp` of the calibrated rotor, `(rho + R0 - lp) eps`.
fn example_scales(p: &Params) -> model::Scales {
    model::Scales {
        mass: 0.6,
        shaft_stiffness: 2.4e5,
        eccentricity: 0.010 / (p.disk_radius() + p.pin_gap()),
    }
}

/// A 6204-size deep-groove ball bearing (BALL-BEARING.md §4) on the rotor `rig`, the
/// disk-race contact as stiff as the ring.
fn bearing_6204(rig: &model::RigData, p: &Params) -> model::BallBearingData {
    model::BallBearingData {
        clearance: p.pin_gap() * rig.eccentricity,
        race_mass: 0.04,
        race_inertia: 5e-6,
        contact_stiffness: p.ring_stiffness() * rig.shaft_stiffness,
        contact_exponent: 1.0,
        contact_damping: 0.0,
        contact_friction: 0.2,
        n_balls: 8,
        ball_diameter: 7.94e-3,
        pitch_diameter: 33.5e-3,
        ball_stiffness: 1e10,
        ball_damping: 0.2,
        radial_clearance: 10e-6,
        drag_torque: 0.01,
        drag_coefficient: 0.002,
    }
}

#[test]
fn the_6204_example_file_is_its_rig_data() {
    let calibrated = Params::from_toml_file(&params_file("calibrated.toml")).unwrap();
    let rig = model::RigData::from_dimensionless(&calibrated, &example_scales(&calibrated));
    let bearing = bearing_6204(&rig, &calibrated);
    let expected = bearing.to_dimensionless(&rig, &calibrated).unwrap();
    println!("{rig:#?}");
    println!("{}", expected.to_toml());
    let file = Params::from_toml_file(&params_file("ball-bearing.toml")).unwrap();
    assert_eq!(file.bearing_kind(), model::BearingKind::Ball);
    assert_eq!(file.resolved().len(), expected.resolved().len());
    for ((k, a), (_, b)) in file.resolved().iter().zip(expected.resolved()) {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs(),
            "ball-bearing.toml: {} = {a}, the rig data give {b}",
            k.key
        );
    }
    // The rotor is the calibrated one.
    for key in [
        "kappa",
        "zeta",
        "torque_ratio",
        "cq_hat",
        "R0",
        "lp",
        "kp",
        "kw",
        "mu",
    ] {
        let (a, b) = (file.get(key).unwrap(), calibrated.get(key).unwrap());
        assert!(
            (a - b).abs() <= 1e-12 * b.abs(),
            "ball-bearing.toml: {key} = {a}, calibrated.toml {b}"
        );
    }
}

#[test]
fn the_6204_example_runs_through_its_impacts() {
    let mut p = Params::from_toml_file(&params_file("ball-bearing.toml")).unwrap();
    p.apply_overrides(&["u0=2.5", "dphi0=1"]).unwrap();
    let (sys, x0) = RotorSystem::from_params(&p);
    let mut it = dop853(sys, 1e-9, 1e-12, &x0);
    let mut log = EventLog::default();
    it.integrate(60.0, &mut log).unwrap();
    let x = it.state();
    println!("{} event records, state {x:?}", log.records.len());
    assert!(!log.records.is_empty(), "the disk must hit the race");
    assert!(x.iter().all(|v| v.is_finite()), "{x:?}");
}

/// The drag's largest power over the accepted steps while the race turns: the drag must
/// never drive the race.
#[derive(Default)]
struct DragPower {
    worst: f64,
    slipping: usize,
    stopped: usize,
}

impl Observer<RotorSystem> for DragPower {
    fn on_accepted(&mut self, _t0: f64, _x0: &[f64], _t1: f64, x1: &[f64], s: &RotorSystem) {
        let drag = model::contact::ball_bearing::DRAG;
        match s.modes()[drag] {
            ContactMode::Stick => self.stopped += 1,
            _ => self.slipping += 1,
        }
        s.rotor()
            .contact_forces(x1, s.modes(), |j, kin, _, lambda| {
                // While turning: stopped, or leaving the stop (|psi'| up to the stick's
                // drift, 1e-9), the power is that drift times lambda.
                if j == drag && s.modes()[drag] != ContactMode::Stick && kin.slip.abs() > 1e-8 {
                    self.worst = self.worst.max(lambda * kin.slip);
                }
            });
    }
}

#[test]
fn drag_never_drives_the_race() {
    // The race starts at rest with its balls unloaded and no load-independent drag, so
    // the drag is zero until the disk loads the balls.
    for m0 in ["drag_m0=0", "drag_m0=0.05"] {
        let p = ball_params(&[
            m0,
            "drag_mu=0.005",
            "ball_clearance=0.001",
            "mu_c=0.3",
            "dphi0=3",
            "du0=1",
        ]);
        let (sys, x0) = RotorSystem::from_params(&p);
        let mut it = tight_integrator(sys, &x0);
        let mut watch = DragPower::default();
        it.integrate(40.0, &mut watch).unwrap();
        println!(
            "{m0}: {} slipping and {} stopped steps, largest drag power {:e}",
            watch.slipping, watch.stopped, watch.worst
        );
        assert!(watch.slipping > 0, "{m0}: the race must turn");
        assert!(
            watch.worst <= 0.0,
            "{m0}: the drag drove the race, power {:e}",
            watch.worst
        );
    }
}
