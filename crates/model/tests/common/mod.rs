//! Shared helpers of the model tests: a seeded generator, states in each contact mode,
//! the Jacobian's check against central differences and the integrator of the runs.

#![allow(dead_code)]

use integrator::{HybridSystem, Integrator, Method, Settings, TangentSystem};
use model::state::{DPHI, DU, DV, PHI, ROTOR_DIM, U, V};
use model::{ContactLaw, ContactMode, Params, Rotor, RotorSystem, SlipDir};

/// The seeded generator of the tests (SplitMix64).
pub use poincare::rng::SplitMix64 as Rng;

/// The contact configurations every test runs through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Case {
    Free,
    OnePinSlip,
    OnePinStick,
    TwoPins,
    TwoPinsOneSticking,
    Ring,
    RingStick,
}

pub const CASES: [Case; 7] = [
    Case::Free,
    Case::OnePinSlip,
    Case::OnePinStick,
    Case::TwoPins,
    Case::TwoPinsOneSticking,
    Case::Ring,
    Case::RingStick,
];

/// The modes of a law of one contact (the ring, the turning race): open, slipping either
/// way, sticking.
pub const ONE_CONTACT_MODES: [ContactMode; 4] = [
    ContactMode::Open,
    ContactMode::Slip(SlipDir::Positive),
    ContactMode::Slip(SlipDir::Negative),
    ContactMode::Stick,
];

/// `x` with the disk centre's position and velocity `(u, v)`, `(u', v')` turned by the
/// angle `a` about the bearing axis; the rotor angle and speed as in `x`.
pub fn turn_plane(x: &[f64; 6], a: f64) -> [f64; 6] {
    let (s, c) = a.sin_cos();
    let mut y = *x;
    y[U] = c * x[U] - s * x[V];
    y[V] = s * x[U] + c * x[V];
    y[DU] = c * x[DU] - s * x[DV];
    y[DV] = s * x[DU] + c * x[DV];
    y
}

/// Sets the rotor's six states of `x`: the disk centre at radius `r` and polar angle
/// `angle`, then (drawn in this order) `u', v'` in `[-2, 2]`, `phi` in `[-10, 10]` and
/// `phi'` in `[-1, 3]`.
pub fn set_rotor_state(x: &mut [f64], r: f64, angle: f64, rng: &mut Rng) {
    x[U] = r * angle.cos();
    x[V] = r * angle.sin();
    x[DU] = rng.uniform(-2.0, 2.0);
    x[DV] = rng.uniform(-2.0, 2.0);
    x[PHI] = rng.uniform(-10.0, 10.0);
    x[DPHI] = rng.uniform(-1.0, 3.0);
}

/// A random state of the turning race's rotor (parameters `p`) pressing the ring, the
/// race turning: the disk centre `r0 + [0.001, 0.02]` from the axis at a uniform angle,
/// the rotor's other states as [`set_rotor_state`] draws them, then the race's angle in
/// `[-3, 3]` and speed in `[-1, 1]`.
pub fn pressing_the_race(p: &Params, rng: &mut Rng) -> [f64; 8] {
    let (r, a) = (
        p.r0 + rng.uniform(0.001, 0.02),
        rng.uniform(0.0, std::f64::consts::TAU),
    );
    let mut x = [0.0; 8];
    set_rotor_state(&mut x, r, a, &mut *rng);
    x[ROTOR_DIM] = rng.uniform(-3.0, 3.0);
    x[ROTOR_DIM + 1] = rng.uniform(-1.0, 1.0);
    x
}

/// A random state of the baseline rotor in a configuration, with its modes.
/// Contacts: pins 0..3 at angles 0, pi/2, pi, 3pi/2, then the ring (index 4).
pub fn random_state(
    rotor: &Rotor,
    p: &Params,
    case: Case,
    rng: &mut Rng,
) -> ([f64; 6], Vec<ContactMode>) {
    let mut modes = vec![ContactMode::Open; 5];
    let g = p.pin_gap();
    // Position: depends on the case; velocities and angle random.
    let (r, angle) = match case {
        Case::Free => (
            rng.uniform(0.0, 0.8 * g),
            rng.uniform(0.0, std::f64::consts::TAU),
        ),
        Case::OnePinSlip | Case::OnePinStick => {
            (g + rng.uniform(0.005, 0.1), rng.uniform(-0.05, 0.05))
        }
        // Past both tips of pins 0 and 1 near the diagonal, short of the ring.
        Case::TwoPins | Case::TwoPinsOneSticking => (
            rng.uniform(4.32, 4.42),
            std::f64::consts::FRAC_PI_4 + rng.uniform(-0.003, 0.003),
        ),
        Case::Ring | Case::RingStick => (
            p.r0 + rng.uniform(0.001, 0.02),
            std::f64::consts::FRAC_PI_4 + rng.uniform(-0.05, 0.05),
        ),
    };
    let mut x = [0.0; 6];
    set_rotor_state(&mut x, r, angle, rng);
    let slip = |j: usize| {
        let k = ContactLaw::kinematics(&rotor.contacts, j, &x[..]);
        assert!(
            k.gap < 0.0,
            "case {case:?}: contact {j} is not closed (gap {})",
            k.gap
        );
        ContactMode::Slip(SlipDir::of(k.slip))
    };
    match case {
        Case::Free => {}
        Case::OnePinSlip => modes[0] = slip(0),
        Case::OnePinStick => {
            slip(0);
            modes[0] = ContactMode::Stick;
        }
        Case::TwoPins => {
            modes[0] = slip(0);
            modes[1] = slip(1);
        }
        Case::TwoPinsOneSticking => {
            modes[0] = slip(0);
            slip(1);
            modes[1] = ContactMode::Stick;
        }
        Case::Ring => modes[4] = slip(4),
        Case::RingStick => {
            slip(4);
            modes[4] = ContactMode::Stick;
        }
    }
    (x, modes)
}

/// Central difference of `f` along coordinate `k` at `x`, Richardson-extrapolated from
/// steps `h` and `h/2` (truncation error O(h^4)), with `h = 1e-4 max(1, |x_k|)`: the
/// penalty force `kp (|d| - rho)` loses about 13 digits to cancellation, so the steps
/// must stay large for the rounding error to stay below 1e-8.
pub fn central_difference<const N: usize, const M: usize>(
    x: &[f64; N],
    k: usize,
    mut f: impl FnMut(&[f64; N]) -> [f64; M],
) -> [f64; M] {
    let h = 1e-4 * x[k].abs().max(1.0);
    let mut diff = |h: f64| {
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += h;
        xm[k] -= h;
        let (fp, fm) = (f(&xp), f(&xm));
        let mut d = [0.0; M];
        for i in 0..M {
            d[i] = (fp[i] - fm[i]) / (2.0 * h);
        }
        d
    };
    let (d1, d2) = (diff(h), diff(h / 2.0));
    let mut d = [0.0; M];
    for i in 0..M {
        d[i] = (4.0 * d2[i] - d1[i]) / 3.0;
    }
    d
}

/// Calls `check` at `per_case` random states ([`random_state`]) of each configuration of
/// `cases` in turn, all drawn from one generator seeded with `seed`, with the system of
/// `p`'s rotor set to the state's modes; `check` gets the generator for draws of its own.
pub fn at_random_states(
    p: &Params,
    cases: &[Case],
    per_case: usize,
    seed: u64,
    mut check: impl FnMut(Case, &[f64; 6], &[ContactMode], &RotorSystem, &mut Rng),
) {
    let rotor = Rotor::from_params(p);
    let mut rng = Rng::new(seed);
    for &case in cases {
        for _ in 0..per_case {
            let (x, modes) = random_state(&rotor, p, case, &mut rng);
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&modes);
            check(case, &x, &modes, &sys, &mut rng);
        }
    }
}

/// Calls `check` at `per_mode` states [`pressing_the_race`] in each of the
/// [`ONE_CONTACT_MODES`] in turn, all drawn from one generator seeded with `seed`, with
/// the system of `rotor` (the turning race's, parameters `p`) set to that mode; `check`
/// gets the generator for draws of its own.
pub fn at_race_states<C: ContactLaw>(
    rotor: &Rotor<C>,
    p: &Params,
    per_mode: usize,
    seed: u64,
    mut check: impl FnMut(ContactMode, &[f64; 8], &RotorSystem<C>, &mut Rng),
) {
    let mut rng = Rng::new(seed);
    for mode in ONE_CONTACT_MODES {
        for _ in 0..per_mode {
            let x = pressing_the_race(p, &mut rng);
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&[mode]);
            check(mode, &x, &sys, &mut rng);
        }
    }
}

/// Asserts that each column `k` of the exact Jacobian, `sys.jvp` at `x` along the unit
/// vector `e_k`, is the [`central_difference`] of `field` along `k`: every component
/// within `1e-7` of the column's largest entry (at least 1). `what` names the case.
pub fn assert_jacobian_columns<const N: usize>(
    sys: &impl TangentSystem,
    x: &[f64; N],
    mut field: impl FnMut(&[f64; N]) -> [f64; N],
    what: &str,
) {
    for k in 0..N {
        let mut e = [0.0; N];
        e[k] = 1.0;
        let mut jcol = [0.0; N];
        sys.jvp(0.0, x, &e, &mut jcol);
        let fd = central_difference(x, k, &mut field);
        let scale = jcol.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        for i in 0..N {
            let err = (fd[i] - jcol[i]).abs() / scale;
            assert!(
                err < 1e-7,
                "{what}: dF{i}/dx{k}: exact {} vs fd {} (rel err {err:e}) at {x:?}",
                jcol[i],
                fd[i]
            );
        }
    }
}

/// An integrator of `sys` from `x0` at `t = 0`: DOP853 with tolerances `rtol`, `atol`.
pub fn dop853<S: HybridSystem>(sys: S, rtol: f64, atol: f64, x0: &[f64]) -> Integrator<S> {
    let settings = Settings::with_tolerances(rtol, atol);
    Integrator::new(sys, Method::Dop853, settings, 0.0, x0).unwrap()
}

/// `L` of the disk and the race about the bearing's axis (the race's speed the second
/// law state, `x[ROTOR_DIM + 1]`), with the race's inertia as the key `race_inertia`
/// gives it (unit `m Rg^2`).
pub fn angular_momentum(k: f64, race_inertia: f64, x: &[f64]) -> f64 {
    let (s, c) = x[PHI].sin_cos();
    let (gx, gy) = (x[U] + c, x[V] + s);
    let (dgx, dgy) = (x[DU] - x[DPHI] * s, x[DV] + x[DPHI] * c);
    gx * dgy - gy * dgx + x[DPHI] / k + race_inertia * x[ROTOR_DIM + 1] / k
}

/// An integrator of `sys` from `x0` at `t = 0` (DOP853, tolerances `1e-12`, `1e-14`).
pub fn tight_integrator(sys: RotorSystem, x0: &[f64]) -> Integrator<RotorSystem> {
    dop853(sys, 1e-12, 1e-14, x0)
}

/// Event times and fired events of a run of `p`'s system up to `t_end`.
pub fn event_times(p: &Params, t_end: f64) -> Vec<(f64, Vec<usize>)> {
    let (sys, x0) = RotorSystem::from_params(p);
    let mut it = tight_integrator(sys, &x0);
    let mut log = integrator::EventLog::default();
    it.integrate(t_end, &mut log).unwrap();
    log.records.into_iter().map(|r| (r.t, r.fired)).collect()
}
