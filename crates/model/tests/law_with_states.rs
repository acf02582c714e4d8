//! A contact law with degrees of freedom of its own, as a ball-bearing back-up will have:
//! the ring of the bearing mounted on a race that turns freely about the bearing's axis
//! (inertia `J`, states `theta, w` after the rotor's six). Friction at the ring spins the
//! race; the disk may roll on it without slip (stick).
//!
//! Oracles: the stick mode keeps the slip against the moving race constant; the energy
//! rate equals the power balance with the race's kinetic energy counted; and without
//! drive and damping the angular momentum about the bearing's axis,
//!
//! ```text
//!     L = G x G' + phi'/k + J w,     G = B + (cos phi, sin phi),
//! ```
//!
//! is conserved through impacts, slip and stick (the shaft force is central, the contact
//! forces are internal).

mod common;

use common::Rng;
use integrator::{Integrator, Method, Observer, Settings};
use model::real::{Dual, Real, seed};
use model::state::{DPHI, DU, DV, PHI, U, V};
use model::{
    ContactLaw, ContactMode, Drive, Kinematics, Params, Rotor, RotorSystem, SlipDir, Surface,
};

/// Race angle and speed.
const THETA: usize = 6;
const W: usize = 7;

/// A ring of clearance `R0` on a freely turning race.
#[derive(Clone, Debug)]
struct SpinningRing {
    clearance: f64,
    rho: f64,
    inertia: f64,
    surface: Surface,
}

impl SpinningRing {
    /// Distance from the axis of the disk's contact point, `|B| + rho = R0 - h + rho`: the
    /// race's material point there moves at `w` times it, and the friction force acts on
    /// the race there. (At the race's own radius `R0 + rho` instead, the penalty
    /// contact's penetration would make the two tangential forces a couple `lambda delta`
    /// and `L` would drift.)
    fn arm<R: Real>(&self, gap: R) -> R {
        -gap + (self.clearance + self.rho)
    }
}

impl ContactLaw for SpinningRing {
    fn n_contacts(&self) -> usize {
        1
    }
    fn id(&self, _j: usize) -> i64 {
        -1
    }
    fn surface(&self, _j: usize) -> Surface {
        self.surface
    }
    fn kinematics<R: Real>(&self, _j: usize, x: &[R]) -> Kinematics<R> {
        let r = (x[U] * x[U] + x[V] * x[V]).sqrt();
        let n = [x[U] / r, x[V] / r];
        let t = [-n[1], n[0]];
        let gap = -r + self.clearance;
        Kinematics {
            gap,
            normal: n,
            tangent: t,
            lever: R::cst(self.rho),
            // The disk material's velocity along t, less the race surface's.
            slip: x[DU] * t[0] + x[DV] * t[1] + x[DPHI] * self.rho - x[W] * self.arm(gap),
            penetration_rate: n[0] * x[DU] + n[1] * x[DV],
        }
    }
    fn contact_point(&self, _j: usize, x: &[f64]) -> [f64; 2] {
        let r = x[U].hypot(x[V]);
        [x[U] * (r + self.rho) / r, x[V] * (r + self.rho) / r]
    }
    fn extra_dim(&self) -> usize {
        2
    }
    fn extra_rhs<R: Real>(&self, offset: usize, x: &[R], dx: &mut [R]) {
        dx[offset] = x[offset + 1];
        dx[offset + 1] = R::cst(0.0);
    }
    /// The race takes `-tangential t` at the contact point: torque `-tangential arm`.
    fn add_reaction<R: Real>(
        &self,
        offset: usize,
        _j: usize,
        kin: &Kinematics<R>,
        _normal_force: R,
        tangential: R,
        dx: &mut [R],
    ) {
        dx[offset + 1] -= tangential * self.arm(kin.gap) / self.inertia;
    }
    fn extra_energy<R: Real>(&self, offset: usize, x: &[R]) -> R {
        x[offset + 1] * x[offset + 1] * (0.5 * self.inertia)
    }
}

fn rotor(p: &Params, inertia: f64) -> Rotor<SpinningRing> {
    Rotor {
        k: p.k(),
        zeta: p.zeta,
        drive: Drive::from_params(p),
        contacts: SpinningRing {
            clearance: p.r0,
            rho: p.disk_radius(),
            inertia,
            surface: Surface {
                stiffness: p.kp,
                friction: p.mu,
            },
        },
        friction: p.friction,
    }
}

/// A random state pressing the ring, with the race turning.
fn pressing(p: &Params, rng: &mut Rng) -> [f64; 8] {
    let (r, a) = (
        p.r0 + rng.uniform(0.001, 0.02),
        rng.uniform(0.0, std::f64::consts::TAU),
    );
    let mut x = [0.0; 8];
    x[U] = r * a.cos();
    x[V] = r * a.sin();
    x[DU] = rng.uniform(-2.0, 2.0);
    x[DV] = rng.uniform(-2.0, 2.0);
    x[PHI] = rng.uniform(-10.0, 10.0);
    x[DPHI] = rng.uniform(-1.0, 3.0);
    x[THETA] = rng.uniform(-3.0, 3.0);
    x[W] = rng.uniform(-1.0, 1.0);
    x
}

#[test]
fn stick_keeps_the_slip_against_the_race_constant() {
    let p = Params::baseline();
    let mut rng = Rng::new(41);
    for inertia in [0.05, 1.0, 20.0] {
        let rotor = rotor(&p, inertia);
        for _ in 0..50 {
            let x = pressing(&p, &mut rng);
            let a = rotor.slip_acceleration(&x, &[ContactMode::Stick], 0);
            assert!(
                a.abs() < 1e-11,
                "J = {inertia}: slip acceleration {a:e} while sticking"
            );
        }
    }
}

#[test]
fn energy_rate_equals_the_power_balance_with_the_race() {
    let p = Params::baseline();
    let mut rng = Rng::new(42);
    let rotor = rotor(&p, 0.7);
    for mode in [
        ContactMode::Slip(SlipDir::Positive),
        ContactMode::Slip(SlipDir::Negative),
        ContactMode::Stick,
    ] {
        for _ in 0..50 {
            let x = pressing(&p, &mut rng);
            let mut f = [0.0; 8];
            rotor.field(&x, &[mode], &mut f);
            let mut xd = [Dual::new(0.0, 0.0); 8];
            seed(&x, &f, &mut xd);
            let energy = rotor.energy(&xd, &[mode]);
            let pb = rotor.power(&x, &[mode]);
            let scale =
                pb.drive.abs() + pb.damping.abs() + pb.friction.abs() + energy.bearing.du.abs();
            let err = (energy.total().du - pb.total()).abs() / scale;
            assert!(
                err < 1e-10,
                "{mode:?}: dE/dt {} against {pb:?} ({err:e})",
                energy.total().du
            );
            assert!(energy.bearing.du != 0.0, "{mode:?}: the race took no power");
        }
    }
}

/// `L` of the disk and the race about the bearing's axis.
fn angular_momentum(k: f64, inertia: f64, x: &[f64]) -> f64 {
    let (s, c) = x[PHI].sin_cos();
    let (gx, gy) = (x[U] + c, x[V] + s);
    let (dgx, dgy) = (x[DU] - x[DPHI] * s, x[DV] + x[DPHI] * c);
    gx * dgy - gy * dgx + x[DPHI] / k + inertia * x[W]
}

/// The largest change of `L` over the accepted steps, and the contact transitions seen.
struct Watch {
    k: f64,
    inertia: f64,
    l0: f64,
    worst: f64,
    sticks: usize,
    onsets: usize,
}

impl<D: model::DriveLaw> Observer<RotorSystem<SpinningRing, D>> for Watch {
    fn on_accepted(
        &mut self,
        _t0: f64,
        _x0: &[f64],
        _t1: f64,
        x1: &[f64],
        _s: &RotorSystem<SpinningRing, D>,
    ) {
        let dl = (angular_momentum(self.k, self.inertia, x1) - self.l0).abs();
        self.worst = self.worst.max(dl);
    }
    fn on_event(
        &mut self,
        _t: f64,
        _xb: &[f64],
        _xa: &[f64],
        _f: &[usize],
        s: &RotorSystem<SpinningRing, D>,
    ) {
        for tr in s.last_transitions() {
            match tr.kind {
                model::EventKind::Stick => self.sticks += 1,
                model::EventKind::Onset => self.onsets += 1,
                _ => {}
            }
        }
    }
}

#[test]
fn angular_momentum_is_conserved_through_impacts_slip_and_stick() {
    let mut p = Params::baseline();
    p.apply_overrides(&["zeta=0", "cq_hat=0", "torque_ratio=0", "mu=0.3"])
        .unwrap();
    let inertia = 2.0;
    let rotor = rotor(&p, inertia);
    // A spinning disk whirling out to the ring, the race at rest.
    let mut x0 = [0.0; 8];
    x0[DPHI] = 3.0;
    x0[DU] = 1.0;
    let l0 = angular_momentum(p.k(), inertia, &x0);
    let sys = RotorSystem::new(rotor, &x0);
    let mut it = Integrator::new(
        sys,
        Method::Dop853,
        Settings::with_tolerances(1e-12, 1e-14),
        0.0,
        &x0,
    )
    .unwrap();
    let mut watch = Watch {
        k: p.k(),
        inertia,
        l0,
        worst: 0.0,
        sticks: 0,
        onsets: 0,
    };
    it.integrate(300.0, &mut watch).unwrap();
    let x = it.state();
    println!(
        "L0 = {l0}, worst |L - L0| = {:e}, {} onsets, {} sticks, race speed {}",
        watch.worst, watch.onsets, watch.sticks, x[W]
    );
    assert!(
        watch.onsets >= 5,
        "the disk must hit the ring ({} onsets)",
        watch.onsets
    );
    assert!(
        x[W].abs() > 1e-3,
        "friction must spin the race, speed {}",
        x[W]
    );
    assert!(
        watch.worst < 1e-11 * l0.abs().max(1.0),
        "|L - L0| up to {:e}",
        watch.worst
    );
}
