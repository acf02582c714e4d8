//! The piecewise-smooth vector field of the rotor in a given contact mode.
//!
//! With `f = (fx, fy)` the sum of contact forces on the disk and `tc` the sum of their
//! torques about `B` (MODEL.md §2):
//!
//! ```text
//!     phi'' = T(phi') + k tc + k [ cos(phi) (v + 2 zeta v' - fy) - sin(phi) (u + 2 zeta u' - fx) ]
//!     u''   =  phi'' sin(phi) + phi'^2 cos(phi) - 2 zeta u' - u + fx
//!     v''   = -phi'' cos(phi) + phi'^2 sin(phi) - 2 zeta v' - v + fy
//! ```
//!
//! Contact `j` closed with normal force `fN` (`K delta` for the pins and the ring, see
//! [`ContactLaw::normal_force`]) and tangential force `lambda`
//! contributes `-fN n + lambda t` to `f` and `lambda l` to `tc`, where
//!
//! ```text
//!     slip (Coulomb)    lambda = -mu fN sgn(vt)           (sgn fixed by the mode)
//!     slip (tanh)       lambda = -mu fN tanh(vt / v0)
//!     stick (Filippov)  lambda solves  d(vt)/dtau = 0  for every sticking contact.
//! ```
//!
//! The stick forces follow from `vt_i' = grad(vt_i) . f(x; lambda)`, affine in `lambda`:
//! the directional derivatives are taken with dual numbers, so the same code serves any
//! contact law and gives an exact Jacobian.
//!
//! Energy (unit `k1 eps^2`) and its balance:
//!
//! ```text
//!     E = 1/2 |G'|^2 + phi'^2/(2k) + 1/2 |B|^2 + sum_closed 1/2 K delta^2,
//!     G' = (u' - phi' sin phi, v' + phi' cos phi),
//!     dE/dtau = T(phi') phi'/k - 2 zeta |B'|^2 + sum_closed lambda vt .
//! ```
//!
//! A law with a normal-force law of its own stores `K delta^(e+1)/(e+1)` instead of
//! `K delta^2/2` ([`ContactLaw::contact_energy`]), its states' energy is
//! [`ContactLaw::extra_energy`], and its damping adds [`ContactLaw::dissipation`] to the
//! balance ([`PowerBalance::contact_damping`]).

use crate::contact::{Bearing, ContactLaw, Kinematics};
use crate::drive::{Drive, DriveLaw};
use crate::params::{FrictionLaw, Params};
use crate::real::{Dual, Real};
use crate::state::{DPHI, DU, DV, MAX_DIM, NAMES, PHI, ROTOR_DIM, U, V, with_scratch};
use nalgebra::{SMatrix, SVector};

/// Most contacts that can stick at the same time.
pub const MAX_STICK: usize = 8;

/// Most contacts of a law with states of its own whose forces the field keeps for the
/// reactions (more take a second pass over the contacts).
const MAX_RECORDED: usize = 8;

/// Direction of slip at a contact: the sign of the slip velocity `vt`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SlipDir {
    /// `vt > 0`.
    Positive,
    /// `vt < 0`.
    Negative,
}

impl SlipDir {
    /// `+1` or `-1`.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            SlipDir::Positive => 1.0,
            SlipDir::Negative => -1.0,
        }
    }
    /// The direction of a velocity's sign (`Positive` for zero).
    pub fn of(v: f64) -> Self {
        if v < 0.0 {
            SlipDir::Negative
        } else {
            SlipDir::Positive
        }
    }
    /// The other direction.
    pub fn reversed(self) -> Self {
        match self {
            SlipDir::Positive => SlipDir::Negative,
            SlipDir::Negative => SlipDir::Positive,
        }
    }
}

/// The discrete state of one contact point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactMode {
    /// Not touching: no force.
    Open,
    /// Touching and slipping in the given direction.
    Slip(SlipDir),
    /// Touching with zero slip velocity (Filippov sliding on `vt = 0`).
    Stick,
}

impl ContactMode {
    /// Whether the contact is closed (touching).
    pub fn is_closed(self) -> bool {
        !matches!(self, ContactMode::Open)
    }
}

/// Sum of contact forces on the disk and their torque about `B`.
#[derive(Clone, Copy, Debug)]
pub struct Wrench<R> {
    /// `fx` (unit `k1 eps`).
    pub fx: R,
    /// `fy`.
    pub fy: R,
    /// Torque about `B` (unit `k1 eps^2`).
    pub tc: R,
}

impl<R: Real> Wrench<R> {
    fn zero() -> Self {
        Self {
            fx: R::zero(),
            fy: R::zero(),
            tc: R::zero(),
        }
    }
    #[inline]
    fn add(&mut self, kin: &Kinematics<R>, normal_force: R, tangential: R) {
        self.fx += -(kin.normal[0] * normal_force) + kin.tangent[0] * tangential;
        self.fy += -(kin.normal[1] * normal_force) + kin.tangent[1] * tangential;
        self.tc += kin.lever * tangential;
    }
}

/// The power balance at a state: `dE/dtau = drive + damping + friction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerBalance {
    /// Motor power `T(phi') phi' / k` (drag included).
    pub drive: f64,
    /// Shaft damping `-2 zeta |B'|^2` (non-positive).
    pub damping: f64,
    /// Friction `sum lambda vt` over closed contacts (non-positive while slipping).
    pub friction: f64,
    /// The contact laws' other dissipation ([`ContactLaw::dissipation`]: contact and
    /// ball damping; zero for elastic contacts).
    pub contact_damping: f64,
}

impl PowerBalance {
    /// `drive + damping + friction + contact_damping`.
    pub fn total(&self) -> f64 {
        self.drive + self.damping + self.friction + self.contact_damping
    }
}

/// Energy at a state (unit `k1 eps^2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy<R> {
    /// Kinetic energy of translation and rotation.
    pub kinetic: R,
    /// Elastic energy of the shaft.
    pub shaft: R,
    /// Elastic energy of the closed contacts.
    pub contact: R,
    /// Energy of the contact laws' own states ([`ContactLaw::extra_energy`]; zero for
    /// rigid obstacles).
    pub bearing: R,
}

impl<R: Real> Energy<R> {
    /// The sum.
    pub fn total(&self) -> R {
        self.kinetic + self.shaft + self.contact + self.bearing
    }
}

/// The rotor: shaft, drive and bearing.
#[derive(Clone, Debug)]
pub struct Rotor<C: ContactLaw = Bearing, D: DriveLaw = Drive> {
    /// `k = kappa^2`.
    pub k: f64,
    /// Shaft damping ratio `zeta`.
    pub zeta: f64,
    /// Drive law.
    pub drive: D,
    /// Contact laws.
    pub contacts: C,
    /// Friction law (exact Coulomb or tanh-regularised).
    pub friction: FrictionLaw,
}

impl Rotor {
    /// The rotor of a parameter set: the bearing its key `bearing` (or `ring` and the
    /// pins) selects ([`Bearing::from_params`]).
    pub fn from_params(p: &Params) -> Self {
        Rotor {
            k: p.k(),
            zeta: p.zeta,
            drive: Drive::from_params(p),
            contacts: Bearing::from_params(p),
            friction: p.friction,
        }
    }
}

/// Contacts sticking at one state, kept on the stack.
struct StickSet<R> {
    n: usize,
    index: [usize; MAX_STICK],
    kin: [Option<Kinematics<R>>; MAX_STICK],
    normal_force: [R; MAX_STICK],
}

impl<C: ContactLaw, D: DriveLaw> Rotor<C, D> {
    /// State dimension: the rotor's six plus the contact laws' own.
    pub fn dim(&self) -> usize {
        ROTOR_DIM + self.contacts.extra_dim()
    }

    /// Number of contact points.
    pub fn n_contacts(&self) -> usize {
        self.contacts.n_contacts()
    }

    /// Names of the state's columns: `u, du, v, dv, phi, dphi` (initial-value keys `u0`,
    /// `du0`, ...), then the contact law's own ([`ContactLaw::extra_names`]).
    pub fn state_names(&self) -> Vec<String> {
        let mut names: Vec<String> = NAMES.iter().map(|s| s.to_string()).collect();
        names.extend(self.contacts.extra_names());
        names
    }

    /// The rotor accelerations and rates for a given contact wrench (rotor part of `dx`).
    #[inline]
    fn accelerate<R: Real>(&self, x: &[R], (s, c): (R, R), w: &Wrench<R>, dx: &mut [R]) {
        let z2 = 2.0 * self.zeta;
        let dphi = x[DPHI];
        let phidd = self.drive.torque(dphi)
            + w.tc * self.k
            + (c * (x[V] + x[DV] * z2 - w.fy) - s * (x[U] + x[DU] * z2 - w.fx)) * self.k;
        let w2 = dphi * dphi;
        dx[U] = x[DU];
        dx[DU] = phidd * s + w2 * c - x[DU] * z2 - x[U] + w.fx;
        dx[V] = x[DV];
        dx[DV] = -(phidd * c) + w2 * s - x[DV] * z2 - x[V] + w.fy;
        dx[PHI] = dphi;
        dx[DPHI] = phidd;
    }

    /// The change of the rates caused by a unit tangential force at contact `j` (the
    /// linear part of [`Rotor::accelerate`] in the wrench, and the reaction on the contact
    /// law's own states).
    #[inline]
    fn unit_response<R: Real>(&self, j: usize, (s, c): (R, R), kin: &Kinematics<R>, dx: &mut [R]) {
        let (tx, ty) = (kin.tangent[0], kin.tangent[1]);
        let phidd = (kin.lever + s * tx - c * ty) * self.k;
        for d in dx.iter_mut() {
            *d = R::zero();
        }
        dx[DU] = phidd * s + tx;
        dx[DV] = -(phidd * c) + ty;
        dx[DPHI] = phidd;
        if self.contacts.extra_dim() > 0 {
            self.contacts
                .add_reaction(ROTOR_DIM, j, kin, R::zero(), R::cst(1.0), dx);
        }
    }

    /// Directional derivative of contact `j`'s slip velocity: `grad(vt_j) . w`.
    #[inline]
    fn slip_rate<R: Real>(&self, j: usize, x: &[R], w: &[R]) -> R {
        with_scratch(self.dim(), Dual::new(R::zero(), R::zero()), |xd| {
            for (i, d) in xd.iter_mut().enumerate() {
                *d = Dual::new(x[i], w[i]);
            }
            self.contacts.kinematics(j, xd).slip.du
        })
    }

    /// Visit every closed contact with its kinematics, normal force and tangential force
    /// `lambda` (solving the stick conditions when some contacts stick). Returns the total
    /// wrench.
    fn visit_contacts<R: Real>(
        &self,
        x: &[R],
        trig: Option<(R, R)>,
        modes: &[ContactMode],
        mut visit: impl FnMut(usize, &Kinematics<R>, R, R),
    ) -> Wrench<R> {
        let mut w = Wrench::zero();
        let mut stick = StickSet {
            n: 0,
            index: [0; MAX_STICK],
            kin: [None; MAX_STICK],
            normal_force: [R::zero(); MAX_STICK],
        };
        for (j, &mode) in modes.iter().enumerate() {
            if mode == ContactMode::Open {
                continue;
            }
            let kin = self.contacts.kinematics(j, x);
            let surf = self.contacts.surface(j);
            let normal_force = self.contacts.normal_force(j, x, &kin);
            let tangential = match mode {
                ContactMode::Slip(dir) => match self.friction {
                    FrictionLaw::Coulomb => normal_force * (-surf.friction * dir.sign()),
                    FrictionLaw::Tanh { v0 } => {
                        -(normal_force * (kin.slip / v0).tanh() * surf.friction)
                    }
                },
                ContactMode::Stick => {
                    assert!(
                        stick.n < MAX_STICK,
                        "more than {MAX_STICK} contacts stick at once"
                    );
                    stick.index[stick.n] = j;
                    stick.kin[stick.n] = Some(kin);
                    stick.normal_force[stick.n] = normal_force;
                    stick.n += 1;
                    // The normal force is known; the tangential one is solved for below.
                    w.add(&kin, normal_force, R::zero());
                    continue;
                }
                ContactMode::Open => unreachable!(),
            };
            w.add(&kin, normal_force, tangential);
            visit(j, &kin, normal_force, tangential);
        }
        if stick.n > 0 {
            let trig = trig.unwrap_or_else(|| x[PHI].sin_cos());
            // The system sized to the sticking contacts (zeroing an 8 x 8 matrix of dual
            // numbers per evaluation was measurable).
            let mut lambda = [R::zero(); MAX_STICK];
            let out = &mut lambda[..stick.n];
            match stick.n {
                1 => self.solve_stick::<R, 1>(x, trig, modes, &w, &stick, out),
                2 => self.solve_stick::<R, 2>(x, trig, modes, &w, &stick, out),
                3 | 4 => self.solve_stick::<R, 4>(x, trig, modes, &w, &stick, out),
                _ => self.solve_stick::<R, MAX_STICK>(x, trig, modes, &w, &stick, out),
            }
            for s in 0..stick.n {
                let kin = stick.kin[s].as_ref().expect("filled above");
                w.add(kin, R::zero(), lambda[s]);
                visit(stick.index[s], kin, stick.normal_force[s], lambda[s]);
            }
        }
        w
    }

    /// Tangential forces `lambda` of the `stick.n <= M` sticking contacts: `grad(vt_i) .
    /// f(x; w0 + sum lambda_s t_s) = 0`.
    fn solve_stick<R: Real, const M: usize>(
        &self,
        x: &[R],
        trig: (R, R),
        modes: &[ContactMode],
        w0: &Wrench<R>,
        stick: &StickSet<R>,
        lambda: &mut [R],
    ) {
        let n = self.dim();
        let m = stick.n;
        let mut a = SMatrix::<R, M, M>::zeros();
        let mut b = SVector::<R, M>::zeros();
        with_scratch(n, R::zero(), |resp| {
            for s in 0..m {
                let kin = stick.kin[s].as_ref().expect("filled");
                self.unit_response(stick.index[s], trig, kin, resp);
                for i in 0..m {
                    a[(i, s)] = self.slip_rate(stick.index[i], x, resp);
                }
            }
        });
        with_scratch(n, R::zero(), |f0| {
            self.rates(x, trig, w0, f0);
            if self.contacts.extra_dim() > 0 {
                self.add_known_reactions(x, modes, f0);
            }
            for i in 0..m {
                b[i] = -self.slip_rate(stick.index[i], x, f0);
            }
        });
        // Gaussian elimination with partial pivoting on the m x m system, written out:
        // nalgebra's LU asks for a `ComplexField` scalar, which the dual numbers are not,
        // and its pivot and update order are not this one (the results would move in
        // their last bits).
        for col in 0..m {
            let piv = (col..m)
                .max_by(|&p, &q| {
                    a[(p, col)]
                        .value()
                        .abs()
                        .total_cmp(&a[(q, col)].value().abs())
                })
                .unwrap_or(col);
            a.swap_rows(col, piv);
            b.swap_rows(col, piv);
            for r in col + 1..m {
                let factor = a[(r, col)] / a[(col, col)];
                for cc in col..m {
                    let t = a[(col, cc)];
                    a[(r, cc)] -= factor * t;
                }
                let t = b[col];
                b[r] -= factor * t;
            }
        }
        for r in (0..m).rev() {
            let mut acc = b[r];
            for cc in r + 1..m {
                acc -= a[(r, cc)] * lambda[cc];
            }
            lambda[r] = acc / a[(r, r)];
        }
    }

    /// Add to `dx` the reactions on the contact law's own states of the forces known
    /// before the stick solve: every closed contact's normal force, and the friction of
    /// the slipping ones (a race's drag slipping while the disk rolls on the race, say).
    fn add_known_reactions<R: Real>(&self, x: &[R], modes: &[ContactMode], dx: &mut [R]) {
        for (j, &mode) in modes.iter().enumerate() {
            let dir = match mode {
                ContactMode::Open => continue,
                ContactMode::Slip(dir) => Some(dir),
                ContactMode::Stick => None,
            };
            let kin = self.contacts.kinematics(j, x);
            let surf = self.contacts.surface(j);
            let normal_force = self.contacts.normal_force(j, x, &kin);
            let tangential = match (dir, self.friction) {
                (None, _) => R::zero(),
                (Some(dir), FrictionLaw::Coulomb) => normal_force * (-surf.friction * dir.sign()),
                (Some(_), FrictionLaw::Tanh { v0 }) => {
                    -(normal_force * (kin.slip / v0).tanh() * surf.friction)
                }
            };
            self.contacts
                .add_reaction(ROTOR_DIM, j, &kin, normal_force, tangential, dx);
        }
    }

    /// Full rates for a given contact wrench, contact-law states without reactions.
    fn rates<R: Real>(&self, x: &[R], trig: (R, R), w: &Wrench<R>, dx: &mut [R]) {
        self.accelerate(x, trig, w, dx);
        if self.contacts.extra_dim() > 0 {
            self.contacts.extra_rhs(ROTOR_DIM, x, dx);
        }
    }

    /// The vector field `dx = f(x)` with the contacts in `modes`.
    pub fn field<R: Real>(&self, x: &[R], modes: &[ContactMode], dx: &mut [R]) {
        debug_assert_eq!(modes.len(), self.n_contacts());
        // sin and cos of the angle once per evaluation, shared with the stick solve.
        let trig = x[PHI].sin_cos();
        if self.contacts.extra_dim() > 0 && modes.len() <= MAX_RECORDED {
            // A law with states of its own (a race): one pass over the contacts, their
            // forces kept for the reactions (the same values, added in the same order, as
            // a second pass would give; the stick solve and the ball set run once).
            let mut seen = [None; MAX_RECORDED];
            let mut n = 0;
            let w = self.visit_contacts(x, Some(trig), modes, |j, kin, f, t| {
                seen[n] = Some((j, *kin, f, t));
                n += 1;
            });
            self.rates(x, trig, &w, dx);
            for (j, kin, f, t) in seen[..n].iter().flatten() {
                self.contacts.add_reaction(ROTOR_DIM, *j, kin, *f, *t, dx);
            }
            return;
        }
        let w = self.visit_contacts(x, Some(trig), modes, |_, _, _, _| {});
        self.rates(x, trig, &w, dx);
        if self.contacts.extra_dim() > 0 {
            self.visit_contacts(x, Some(trig), modes, |j, kin, f, t| {
                self.contacts.add_reaction(ROTOR_DIM, j, kin, f, t, dx)
            });
        }
    }

    /// The slip acceleration `d(vt_j)/dtau` of contact `j` with the contacts in `modes`.
    pub fn slip_acceleration(&self, x: &[f64], modes: &[ContactMode], j: usize) -> f64 {
        let n = self.dim();
        let mut f = [0.0; MAX_DIM];
        self.field(x, modes, &mut f[..n]);
        self.slip_rate(j, x, &f[..n])
    }

    /// Normal force `K delta` and tangential force `lambda` of every closed contact, in
    /// index order, with its kinematics.
    pub fn contact_forces(
        &self,
        x: &[f64],
        modes: &[ContactMode],
        mut visit: impl FnMut(usize, &Kinematics<f64>, f64, f64),
    ) {
        self.visit_contacts(x, None, modes, |j, k, f, t| visit(j, k, f, t));
    }

    /// The energy at a state with the contacts in `modes`.
    pub fn energy<R: Real>(&self, x: &[R], modes: &[ContactMode]) -> Energy<R> {
        let (s, c) = x[PHI].sin_cos();
        let gx = x[DU] - x[DPHI] * s;
        let gy = x[DV] + x[DPHI] * c;
        let kinetic = (gx * gx + gy * gy) * 0.5 + x[DPHI] * x[DPHI] / (2.0 * self.k);
        let shaft = (x[U] * x[U] + x[V] * x[V]) * 0.5;
        let mut contact = R::zero();
        for (j, mode) in modes.iter().enumerate() {
            if mode.is_closed() {
                let kin = self.contacts.kinematics(j, x);
                contact += self.contacts.contact_energy(j, x, &kin);
            }
        }
        Energy {
            kinetic,
            shaft,
            contact,
            bearing: self.contacts.extra_energy(ROTOR_DIM, x),
        }
    }

    /// The terms of the power balance `dE/dtau = drive + damping + friction`.
    pub fn power(&self, x: &[f64], modes: &[ContactMode]) -> PowerBalance {
        let mut friction = 0.0;
        self.contact_forces(x, modes, |_, kin, _, lambda| friction += lambda * kin.slip);
        PowerBalance {
            drive: self.drive.torque(x[DPHI]) * x[DPHI] / self.k,
            damping: -2.0 * self.zeta * (x[DU] * x[DU] + x[DV] * x[DV]),
            friction,
            contact_damping: self.contacts.dissipation(ROTOR_DIM, x, modes),
        }
    }

    /// Event functions, three per contact `j`, handed to `sink(index, value)`:
    ///
    /// - `3j`: the gap (onset while open, release while closed);
    /// - `3j+1`: `sgn * vt` while slipping (slip reversal or stick), `mu fN - |lambda|`
    ///   while sticking (unstick), `1` otherwise;
    /// - `3j+2`: the penetration rate `delta'` while closed (its fall through zero is the
    ///   force peak), `1` while open.
    ///
    /// An index may be handed over twice; the last value counts.
    pub fn event_functions<R: Real>(
        &self,
        x: &[R],
        modes: &[ContactMode],
        mut sink: impl FnMut(usize, R),
    ) {
        for j in 0..modes.len() {
            sink(3 * j, self.contacts.event_gap(j, x));
            sink(3 * j + 1, R::cst(1.0));
            sink(3 * j + 2, R::cst(1.0));
        }
        for i in 0..self.contacts.n_law_events() {
            sink(3 * modes.len() + i, self.contacts.law_event(i, x, modes));
        }
        self.visit_contacts(x, None, modes, |j, kin, normal_force, lambda| {
            sink(3 * j + 2, kin.penetration_rate);
            let slip = match (modes[j], self.friction) {
                (ContactMode::Slip(dir), FrictionLaw::Coulomb) => {
                    self.off_zero(kin.slip * dir.sign())
                }
                (ContactMode::Stick, _) => {
                    normal_force * self.contacts.surface(j).friction - lambda.abs()
                }
                _ => R::cst(1.0),
            };
            sink(3 * j + 1, slip);
        });
    }

    /// A slip event function `sgn vt` that is exactly zero (a contact that entered its
    /// slip mode at rest with nothing to choose its direction: a race at rest, its drag
    /// zero) moved to the smallest positive number, for the laws that ask for it
    /// ([`ContactLaw::nudges_zero_slip`]), so that leaving zero the wrong way is a
    /// crossing the integrator sees (it reports crossings from a strict side only). The
    /// pins and the ring keep theirs unchanged.
    #[inline]
    fn off_zero<R: Real>(&self, g: R) -> R {
        if g.value() == 0.0 && self.contacts.nudges_zero_slip() {
            g + f64::MIN_POSITIVE
        } else {
            g
        }
    }

    /// Event function `i` of [`event_functions`](Self::event_functions) alone: the same
    /// operations on the same inputs, so the same value bit for bit. A sticking contact's
    /// friction margin needs the tangential forces of every sticking contact; that one is
    /// taken from the full pass.
    pub fn event_function<R: Real>(&self, i: usize, x: &[R], modes: &[ContactMode]) -> R {
        if i >= 3 * modes.len() {
            return self.contacts.law_event(i - 3 * modes.len(), x, modes);
        }
        let j = i / 3;
        match (i % 3, modes[j], self.friction) {
            (0, _, _) => self.contacts.event_gap(j, x),
            (_, ContactMode::Open, _) => R::cst(1.0),
            (2, _, _) => self.contacts.kinematics(j, x).penetration_rate,
            (_, ContactMode::Slip(dir), FrictionLaw::Coulomb) => {
                self.off_zero(self.contacts.kinematics(j, x).slip * dir.sign())
            }
            (_, ContactMode::Slip(_), _) => R::cst(1.0),
            (_, ContactMode::Stick, _) => {
                let mut value = R::cst(1.0);
                self.event_functions(x, modes, |k, v| {
                    if k == i {
                        value = v;
                    }
                });
                value
            }
        }
    }
}
