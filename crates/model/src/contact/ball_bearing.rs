//! The ball bearing (bearing `"ball"`): the disk runs in the bore of the inner race of a
//! deep-groove ball bearing whose outer race is fixed in a rigid housing.
//!
//! States after the rotor's six: the inner race's angle and speed `(psi, psi')` and, with
//! `race_translation = true` (the default), its centre `C = (x_r, y_r)` and velocity
//! `(x_r', y_r')`; without translation the centre stays on the axis (8 states in all).
//!
//! **Disk - race contact** (contact 0, circle in circle). With `d = B - C`:
//!
//! ```text
//!     h = c - |d|,   n = d/|d|,   t = (-n_y, n_x),   a = |d| + rho,
//!     vt = (B' - C').t + rho phi' - a psi',   lever = rho,   delta' = n.(B' - C'),
//!     fN = max(kc delta^e (1 + 1.5 alpha_c delta'), 0)      (NormalLaw)
//! ```
//!
//! with exact Coulomb friction `mu_c` (slip reversal, stick and unstick as for the pins).
//! The race takes the opposite force `fN n - lambda t` at the contact point: it pushes the
//! centre and spins the race with the lever `a` (torque `-lambda a`), the lever that keeps
//! the angular momentum of rotor and race exact.
//!
//! **Ball set.** `Z` balls, the cage turning with the race without slip; ball `j` at
//!
//! ```text
//!     theta_j = (1 - gamma)/2 psi + 2 pi j/Z,   gamma = D_b/d_m,
//!     delta_j = x_r cos(theta_j) + y_r sin(theta_j) - c_b,
//!     F_b = -sum_j max(kb max(delta_j, 0)^(3/2) (1 + 1.5 alpha_b delta_j'), 0) (cos, sin)(theta_j)
//! ```
//!
//! (the cage angle is counted from the race angle zero: `theta_c0 = 0`, the cage's
//! initial angle is set through `psi0`). The balls also exert the torque
//! `M_b = -sum_j Q_j d(delta_j)/d(psi)` on the race ([`BallBearing::ball_load`]): moving
//! loaded balls round costs work, and without it the varying compliance would create
//! energy. Each ball's loading and unloading (`delta_j = 0`)
//! is an observed event: logged, not a switch (the force is C1 there).
//!
//! **Spin drag** (Palmgren form) `M = -(M0 + mu_b |F_b| d_m/2) sgn(psi')`, exact like
//! Coulomb friction: it is contact 1 of the law, a contact that is always closed, exerts
//! nothing on the disk, slips at `vt = psi'` with friction coefficient 1 and "normal
//! force" `M0 + mu_b |F_b| d_m/2`. So `psi' = 0` is a switching surface handled as a
//! sticking contact is: the race stops and stays while the torque on it cannot overcome
//! the drag, and resumes when it can. Its tangential force `lambda` is the drag torque on
//! the race (unit `k1 eps^2`), its friction power `lambda psi'`.
//!
//! **Units** (BALL-BEARING.md): `psi'' = k M / race_inertia` (the race's inertia in the
//! unit `m eps^2` is `race_inertia / k`, [`BallBearing::inertia`]), `x_r'' = F/race_mass`.
//! Energy of the law's states: `inertia psi'^2/2 + race_mass |C'|^2/2 + sum_j kb
//! delta_j^(5/2)/(5/2)`.
//!
//! With `race_locked = true` the race neither spins nor moves (its rates are zero and it
//! takes no reaction; there is no drag contact): with the linear law, `kc = kw` and
//! `c = R0`, the ring.

use nalgebra::Vector2;

use super::geometry::{centre, centre_velocity, length_and_direction, tangent};
use super::{ContactLaw, Kinematics, NormalLaw, Surface};
use crate::params::{KeyInfo, Params, Problem};
use crate::real::Real;
use crate::rotor::ContactMode;
use crate::state::{DPHI, ROTOR_DIM};

/// Names of the race's states, after the rotor's six (the first two without translation).
pub const STATE_NAMES: [&str; 6] = ["psi", "dpsi", "xr", "dxr", "yr", "dyr"];

/// The keys that take `true` or `false` (stored as 1 and 0).
pub const FLAG_KEYS: [&str; 2] = ["race_translation", "race_locked"];

const fn key(key: &'static str, unit: &'static str, meaning: &'static str) -> KeyInfo {
    KeyInfo { key, unit, meaning }
}

/// The ball bearing's parameter keys with their defaults (BALL-BEARING.md §4). The
/// default of `bb_clearance` is `R0 - lp` ([`Params::law_value`] derives it; the value
/// listed is the baseline's).
pub const PARAMETER_KEYS: [(KeyInfo, f64); 17] = [
    (
        key(
            "bb_clearance",
            "eps",
            "free radial clearance disk rim to race bore c (default R0 - lp)",
        ),
        4.47 - 1.56,
    ),
    (
        key("race_mass", "m", "mass of the inner race m_r/m"),
        RACE_MASS,
    ),
    (
        key(
            "race_inertia",
            "m Rg^2",
            "polar inertia of the inner race J_r/(m Rg^2)",
        ),
        RACE_INERTIA,
    ),
    (
        key(
            "race_translation",
            "1",
            "whether the inner race translates (true: 12 states, false: 8)",
        ),
        1.0,
    ),
    (
        key(
            "race_locked",
            "1",
            "whether the inner race neither spins nor moves (the ring limit)",
        ),
        0.0,
    ),
    (
        key(
            "kc",
            "k1 eps^(1-e)",
            "disk-race contact stiffness Kc eps^(e-1)/k1",
        ),
        10_000.0,
    ),
    (
        key(
            "kc_exponent",
            "1",
            "exponent e of the disk-race contact law (1 linear, 1.5 Hertz)",
        ),
        1.0,
    ),
    (
        key(
            "alpha_c",
            "1/(eps omega)",
            "Hunt-Crossley damping of the disk-race contact alpha eps omega",
        ),
        0.0,
    ),
    (
        key("mu_c", "1", "Coulomb friction coefficient disk-race"),
        0.1,
    ),
    (key("n_balls", "1", "number of balls Z"), 8.0),
    (
        key(
            "ball_ratio",
            "1",
            "ball diameter over pitch diameter gamma = D_b/d_m",
        ),
        BALL_RATIO,
    ),
    (
        key(
            "kb",
            "k1 eps^(-1/2)",
            "ball contact stiffness Kb eps^(1/2)/k1",
        ),
        1000.0,
    ),
    (
        key(
            "alpha_b",
            "1/(eps omega)",
            "Hunt-Crossley damping of the ball contacts alpha_b eps omega",
        ),
        0.0,
    ),
    (
        key(
            "ball_clearance",
            "eps",
            "half the radial internal clearance c_b/eps",
        ),
        0.0,
    ),
    (
        key(
            "drag_m0",
            "k1 eps^2",
            "load-independent drag torque M0/(k1 eps^2)",
        ),
        0.0,
    ),
    (
        key("drag_mu", "1", "load-dependent drag coefficient mu_b"),
        0.002,
    ),
    (
        key("pitch_diameter", "eps", "ball pitch diameter d_m/eps"),
        300.0,
    ),
];

/// Initial-value keys of the race's states, in the order of [`STATE_NAMES`], with their
/// defaults (the race at rest, centred).
pub const INITIAL_KEYS: [(KeyInfo, f64); 6] = [
    (key("psi0", "rad", "initial race angle"), 0.0),
    (key("dpsi0", "omega", "initial race speed psi'"), 0.0),
    (key("xr0", "eps", "initial race centre x_r/eps"), 0.0),
    (key("dxr0", "eps omega", "initial x_r'"), 0.0),
    (key("yr0", "eps", "initial race centre y_r/eps"), 0.0),
    (key("dyr0", "eps omega", "initial y_r'"), 0.0),
];

/// Default `race_mass`.
pub const RACE_MASS: f64 = 0.05;
/// Default `race_inertia`.
pub const RACE_INERTIA: f64 = 0.05;
/// Default `ball_ratio`: a 6204 bearing, `7.94 mm / 33.5 mm`.
pub const BALL_RATIO: f64 = 7.94 / 33.5;

/// Index of the drag contact (contact 1) among the law's contacts.
pub const DRAG: usize = 1;

fn value(p: &Params, key: &str) -> f64 {
    p.law_value(key)
        .unwrap_or_else(|| panic!("the ball bearing declares `{key}`"))
}

/// Number of the race's states a parameter set gives: 6 with translation, 2 without.
pub fn state_count(p: &Params) -> usize {
    if value(p, "race_translation") != 0.0 {
        6
    } else {
        2
    }
}

/// The ball bearing's checks of its keys, each problem naming key, value and reason.
pub(crate) fn validate(p: &Params, problems: &mut Vec<Problem>) {
    let mut bad = |key: &str, v: f64, reason: &str| {
        problems.push(Problem {
            key: key.into(),
            value: format!("{v}"),
            reason: reason.into(),
        })
    };
    let v = |k: &str| value(p, k);
    let z = v("n_balls");
    if !(z >= 1.0 && z.fract() == 0.0 && z <= 10_000.0) {
        bad(
            "n_balls",
            z,
            "the bearing needs a whole number of balls from 1 to 10000",
        );
    }
    for (k, why) in [
        ("kc", "the disk-race contact stiffness must be positive"),
        ("race_mass", "the race's mass must be positive"),
        ("pitch_diameter", "the pitch diameter must be positive"),
    ] {
        if v(k) <= 0.0 {
            bad(k, v(k), why);
        }
    }
    if v("kb") < 0.0 {
        bad("kb", v("kb"), "the ball stiffness must not be negative");
    }
    let g = v("ball_ratio");
    if !(0.0..1.0).contains(&g) {
        bad(
            "ball_ratio",
            g,
            "the ball diameter must be smaller than the pitch diameter (0 <= gamma < 1)",
        );
    }
    if v("bb_clearance") <= 0.0 {
        bad(
            "bb_clearance",
            v("bb_clearance"),
            "the free clearance rim to bore must be positive",
        );
    }
    if v("ball_clearance") < 0.0 {
        bad(
            "ball_clearance",
            v("ball_clearance"),
            "the internal clearance must not be negative",
        );
    }
    if v("kc_exponent") < 1.0 {
        bad(
            "kc_exponent",
            v("kc_exponent"),
            "the contact law's exponent must be at least 1",
        );
    }
    for k in ["alpha_c", "alpha_b", "mu_c", "drag_m0", "drag_mu"] {
        if v(k) < 0.0 {
            bad(k, v(k), "must not be negative");
        }
    }
}

/// The ball bearing: the disk in the bore of an inner race carried by a set of balls.
#[derive(Clone, Debug, PartialEq)]
pub struct BallBearing {
    /// Free radial clearance `c` from the rim to the bore.
    pub clearance: f64,
    /// Disk radius `rho`.
    pub rho: f64,
    /// Normal-force law of the disk-race contact.
    pub contact: NormalLaw,
    /// Friction coefficient disk-race `mu_c`.
    pub friction: f64,
    /// The race's mass `m_r/m`.
    pub race_mass: f64,
    /// The race's polar inertia in the unit `m eps^2`: `race_inertia / k`.
    pub inertia: f64,
    /// Whether the race translates.
    pub translation: bool,
    /// Whether the race is locked (neither spins nor moves).
    pub locked: bool,
    /// Number of balls `Z`.
    pub n_balls: usize,
    /// The cage's speed over the race's, `(1 - gamma)/2`.
    pub cage_ratio: f64,
    /// Normal-force law of a ball (`kb`, exponent 3/2, `alpha_b`).
    pub balls: NormalLaw,
    /// Half the radial internal clearance `c_b`.
    pub ball_clearance: f64,
    /// Load-independent drag torque `M0`.
    pub drag_m0: f64,
    /// Load-dependent drag: `mu_b d_m / 2`.
    pub drag_arm: f64,
    /// The number of balls and the `(sin, cos)` of its pitch `2 pi/Z`, computed once (the
    /// ball loop recomputes them if `n_balls` has changed since).
    pitch: (usize, f64, f64),
}

impl BallBearing {
    /// The ball bearing of a parameter set (the keys of BALL-BEARING.md §4).
    pub fn from_params(p: &Params) -> Self {
        let v = |k: &str| value(p, k);
        let n_balls = v("n_balls") as usize;
        let (sp, cp) = Self::pitch_of(n_balls);
        BallBearing {
            clearance: v("bb_clearance"),
            rho: p.disk_radius(),
            contact: NormalLaw {
                stiffness: v("kc"),
                exponent: v("kc_exponent"),
                damping: v("alpha_c"),
            },
            friction: v("mu_c"),
            race_mass: v("race_mass"),
            inertia: v("race_inertia") / p.k(),
            translation: v("race_translation") != 0.0,
            locked: v("race_locked") != 0.0,
            n_balls,
            cage_ratio: (1.0 - v("ball_ratio")) / 2.0,
            balls: NormalLaw {
                stiffness: v("kb"),
                exponent: 1.5,
                damping: v("alpha_b"),
            },
            ball_clearance: v("ball_clearance"),
            drag_m0: v("drag_m0"),
            drag_arm: v("drag_mu") * v("pitch_diameter") / 2.0,
            pitch: (n_balls, sp, cp),
        }
    }

    /// `(sin, cos)` of the pitch `2 pi/Z` of `Z` balls.
    fn pitch_of(n_balls: usize) -> (f64, f64) {
        (std::f64::consts::TAU / n_balls as f64).sin_cos()
    }

    /// The race centre `C` and its velocity `C'` (zero without translation).
    #[inline]
    fn race<R: Real>(&self, x: &[R]) -> (Vector2<R>, Vector2<R>) {
        if self.translation {
            let o = ROTOR_DIM;
            (
                Vector2::new(x[o + 2], x[o + 4]),
                Vector2::new(x[o + 3], x[o + 5]),
            )
        } else {
            (Vector2::zeros(), Vector2::zeros())
        }
    }

    /// `d = B - C` and `B' - C'`.
    #[inline]
    fn relative<R: Real>(&self, x: &[R]) -> (Vector2<R>, Vector2<R>) {
        let (b, db) = (centre(x), centre_velocity(x));
        if self.translation {
            let (c, dc) = self.race(x);
            (b - c, db - dc)
        } else {
            (b, db)
        }
    }

    /// Angle of ball `j`, `(1 - gamma)/2 psi + 2 pi j/Z`, and its rate.
    #[inline]
    fn ball_angle<R: Real>(&self, j: usize, x: &[R]) -> (R, R) {
        let pitch = std::f64::consts::TAU * j as f64 / self.n_balls as f64;
        (
            x[ROTOR_DIM] * self.cage_ratio + pitch,
            x[ROTOR_DIM + 1] * self.cage_ratio,
        )
    }

    /// Deflection `delta_j`, its rate and the direction `(cos, sin)(theta_j)` of ball `j`.
    #[inline]
    pub fn ball<R: Real>(&self, j: usize, x: &[R]) -> (R, R, Vector2<R>) {
        let (theta, dtheta) = self.ball_angle(j, x);
        let (s, c) = theta.sin_cos();
        let (pos, vel) = self.race(x);
        let delta = pos.x * c + pos.y * s - self.ball_clearance;
        let rate = vel.x * c + vel.y * s + (pos.y * c - pos.x * s) * dtheta;
        (delta, rate, Vector2::new(c, s))
    }

    /// Visit every ball with its deflection `delta_j`, its rate and its direction
    /// `(cos, sin)(theta_j)`, in the order `j = 0, 1, ...`: the same quantities as
    /// [`BallBearing::ball`], the directions by one `sin_cos` of the cage angle and a
    /// rotation by the pitch `2 pi/Z` from ball to ball (instead of one `sin_cos` per
    /// ball; the directions agree to a few units of the last place per ball).
    #[inline]
    fn for_each_ball<R: Real>(&self, x: &[R], mut visit: impl FnMut(R, R, Vector2<R>)) {
        let (theta, dtheta) = self.ball_angle(0, x);
        let (mut s, mut c) = theta.sin_cos();
        let (sp, cp) = match self.pitch {
            (n, sp, cp) if n == self.n_balls => (sp, cp),
            _ => Self::pitch_of(self.n_balls),
        };
        let (pos, vel) = self.race(x);
        for _ in 0..self.n_balls {
            let delta = pos.x * c + pos.y * s - self.ball_clearance;
            let rate = vel.x * c + vel.y * s + (pos.y * c - pos.x * s) * dtheta;
            visit(delta, rate, Vector2::new(c, s));
            (c, s) = (c * cp - s * sp, s * cp + c * sp);
        }
    }

    /// The force of the balls on the race, `F_b` (zero without translation).
    #[inline]
    pub fn ball_force<R: Real>(&self, x: &[R]) -> Vector2<R> {
        self.ball_load(x).0
    }

    /// The force `F_b` of the balls on the race and their torque on it,
    /// `-sum_j Q_j d(delta_j)/d(psi) = -sum_j Q_j (1 - gamma)/2 (y_r cos - x_r sin)(theta_j)`:
    /// the cage carries the loaded balls round with the race, and the torque is what the
    /// race spends to move them (it makes the ball forces derive from their elastic
    /// energy, so the energy balance is exact).
    #[inline]
    pub fn ball_load<R: Real>(&self, x: &[R]) -> (Vector2<R>, R) {
        let mut f = Vector2::zeros();
        let mut torque = R::zero();
        if !self.translation {
            return (f, torque);
        }
        let pos = self.race(x).0;
        self.for_each_ball(x, |delta, rate, e| {
            if delta.value() > 0.0 {
                let q = self.balls.force(delta, rate);
                f -= e * q;
                torque -= q * (pos.y * e.x - pos.x * e.y) * self.cage_ratio;
            }
        });
        (f, torque)
    }

    /// The drag's limit `M0 + mu_b |F_b| d_m/2`.
    #[inline]
    pub fn drag_limit<R: Real>(&self, x: &[R]) -> R {
        let f = self.ball_force(x);
        let f2 = f.dot(&f);
        let load = if f2.value() > 0.0 {
            f2.sqrt()
        } else {
            R::zero()
        };
        load * self.drag_arm + self.drag_m0
    }

    /// Distance from the race centre of the disk's contact point, `|d| + rho`.
    #[inline]
    fn arm<R: Real>(&self, gap: R) -> R {
        -gap + (self.clearance + self.rho)
    }
}

impl ContactLaw for BallBearing {
    fn n_contacts(&self) -> usize {
        if self.locked { 1 } else { 2 }
    }
    fn id(&self, j: usize) -> i64 {
        -1 - j as i64
    }
    fn surface(&self, j: usize) -> Surface {
        if j == DRAG {
            Surface {
                stiffness: 0.0,
                friction: 1.0,
            }
        } else {
            Surface {
                stiffness: self.contact.stiffness,
                friction: self.friction,
            }
        }
    }
    #[inline]
    fn kinematics<R: Real>(&self, j: usize, x: &[R]) -> Kinematics<R> {
        if j == DRAG {
            return Kinematics {
                gap: R::cst(-1.0),
                normal: [R::zero(); 2],
                tangent: [R::zero(); 2],
                lever: R::zero(),
                slip: x[ROTOR_DIM + 1],
                penetration_rate: R::cst(1.0),
            };
        }
        let (d, w) = self.relative(x);
        let (r, n) = if d.dot(&d).value() > 0.0 {
            length_and_direction(&d)
        } else {
            (R::zero(), Vector2::new(R::cst(1.0), R::zero()))
        };
        let t = tangent(&n);
        let mut slip = w.dot(&t) + x[DPHI] * self.rho;
        if !self.locked {
            slip -= x[ROTOR_DIM + 1] * (r + self.rho);
        }
        Kinematics {
            gap: -r + self.clearance,
            normal: n.into(),
            tangent: t.into(),
            lever: R::cst(self.rho),
            slip,
            penetration_rate: n.dot(&w),
        }
    }
    /// The smooth equivalent gap `(c^2 - |d|^2) / (2c)`; the drag contact never opens.
    #[inline]
    fn event_gap<R: Real>(&self, j: usize, x: &[R]) -> R {
        if j == DRAG {
            return R::cst(-1.0);
        }
        let (d, _) = self.relative(x);
        (-d.dot(&d) + self.clearance * self.clearance) / (2.0 * self.clearance)
    }
    fn contact_point(&self, j: usize, x: &[f64]) -> [f64; 2] {
        if j == DRAG {
            return [f64::NAN; 2];
        }
        let (c, _) = self.race(x);
        let (d, _) = self.relative(x);
        let r = d.x.hypot(d.y);
        if r > 0.0 {
            (c + d.map(|v| (r + self.rho) * v / r)).into()
        } else {
            [c.x + self.rho, c.y]
        }
    }
    fn extra_dim(&self) -> usize {
        if self.translation { 6 } else { 2 }
    }
    fn extra_names(&self) -> Vec<String> {
        STATE_NAMES[..self.extra_dim()]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }
    fn extra_rhs<R: Real>(&self, offset: usize, x: &[R], dx: &mut [R]) {
        if self.locked {
            for d in &mut dx[offset..offset + self.extra_dim()] {
                *d = R::zero();
            }
            return;
        }
        dx[offset] = x[offset + 1];
        dx[offset + 1] = R::zero();
        if self.translation {
            let (f, torque) = self.ball_load(x);
            dx[offset + 1] = torque / self.inertia;
            dx[offset + 2] = x[offset + 3];
            dx[offset + 3] = f.x / self.race_mass;
            dx[offset + 4] = x[offset + 5];
            dx[offset + 5] = f.y / self.race_mass;
        }
    }
    /// The race takes `fN n - lambda t` at the contact point (torque `-lambda a`), and
    /// the drag torque `lambda` of contact 1.
    fn add_reaction<R: Real>(
        &self,
        offset: usize,
        j: usize,
        kin: &Kinematics<R>,
        normal_force: R,
        tangential: R,
        dx: &mut [R],
    ) {
        if self.locked {
            return;
        }
        if j == DRAG {
            dx[offset + 1] += tangential / self.inertia;
            return;
        }
        dx[offset + 1] -= tangential * self.arm(kin.gap) / self.inertia;
        if self.translation {
            let (n, t) = (kin.normal, kin.tangent);
            dx[offset + 3] += (n[0] * normal_force - t[0] * tangential) / self.race_mass;
            dx[offset + 5] += (n[1] * normal_force - t[1] * tangential) / self.race_mass;
        }
    }
    fn extra_energy<R: Real>(&self, offset: usize, x: &[R]) -> R {
        let mut e = x[offset + 1] * x[offset + 1] * (0.5 * self.inertia);
        if self.translation {
            let (_, vel) = self.race(x);
            e += vel.dot(&vel) * (0.5 * self.race_mass);
            self.for_each_ball(x, |delta, _, _| {
                if delta.value() > 0.0 {
                    e += self.balls.energy(delta);
                }
            });
        }
        e
    }
    #[inline]
    fn normal_force<R: Real>(&self, j: usize, x: &[R], kin: &Kinematics<R>) -> R {
        if j == DRAG {
            self.drag_limit(x)
        } else {
            self.contact.force(-kin.gap, kin.penetration_rate)
        }
    }
    #[inline]
    fn contact_energy<R: Real>(&self, j: usize, _x: &[R], kin: &Kinematics<R>) -> R {
        if j == DRAG {
            R::zero()
        } else {
            self.contact.energy(-kin.gap)
        }
    }
    fn dissipation(&self, _offset: usize, x: &[f64], modes: &[ContactMode]) -> f64 {
        let mut p = 0.0;
        if modes[0].is_closed() {
            let kin = self.kinematics(0, x);
            p += self.contact.dissipation(-kin.gap, kin.penetration_rate);
        }
        if self.translation && !self.locked {
            self.for_each_ball(x, |delta, rate, _| {
                if delta > 0.0 {
                    p += self.balls.dissipation(delta, rate);
                }
            });
        }
        p
    }
    /// Event 0: the disk-race force's clamp `1 + 1.5 alpha_c delta'` while closed
    /// (switching); events `1 + j`: ball `j`'s deflection `delta_j` (observed).
    fn n_law_events(&self) -> usize {
        1 + if self.translation { self.n_balls } else { 0 }
    }
    fn nudges_zero_slip(&self) -> bool {
        true
    }
    fn law_event<R: Real>(&self, i: usize, x: &[R], modes: &[ContactMode]) -> R {
        if i == 0 {
            if self.contact.damping > 0.0 && modes[0].is_closed() {
                let kin = self.kinematics(0, x);
                self.contact.clamp_function(kin.penetration_rate)
            } else {
                R::cst(1.0)
            }
        } else {
            self.ball(i - 1, x).0
        }
    }
    fn law_event_switches(&self, i: usize) -> bool {
        i == 0
    }
    fn law_event_label(&self, i: usize) -> (&'static str, i64) {
        if i == 0 {
            ("clamp", -1)
        } else {
            ("ball", i as i64 - 1)
        }
    }
}
