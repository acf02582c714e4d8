//! Conversion between dimensional rig data (SI) and the dimensionless parameter set.
//!
//! ```text
//!     omega = sqrt(k1/m),  kappa = eps/Rg,  zeta = c1/(2 m omega),  kp = Kp/k1,
//!     r = T0 / (m Rg^2 omega^2 Ta),  cq_hat = cq / (m Rg^2 Ta),  rho = Rd/eps,
//!     R0 = clearance/eps,  lp = pin length/eps,  kw = Kw/k1
//! ```
//!
//! (the drag `cq thetadot^2` becomes `cq omega^2 phi'^2`, divided by the torque unit
//! `m Rg^2 omega^2`). Going back needs the three scales `m`, `k1`, `eps`, kept in
//! [`Scales`]. [`BallBearingData`] converts a ball bearing's data on such a rotor.

use crate::params::{ParamError, Params, Problem, minimum_torque};

/// Dimensional data of a test rig, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigData {
    /// Disk mass `m` (kg).
    pub mass: f64,
    /// Radius of gyration `Rg` about the centre of mass (m).
    pub gyration_radius: f64,
    /// Unbalance eccentricity `eps` (m).
    pub eccentricity: f64,
    /// Shaft lateral stiffness `k1` (N/m).
    pub shaft_stiffness: f64,
    /// Shaft viscous damping `c1` (N s/m).
    pub shaft_damping: f64,
    /// Pin stiffness `Kp` (N/m).
    pub pin_stiffness: f64,
    /// Ring stiffness `Kw` (N/m).
    pub ring_stiffness: f64,
    /// Constant motor torque `T0` (N m).
    pub torque: f64,
    /// Quadratic drag coefficient `cq` (N m s^2): drag torque `cq thetadot |thetadot|`.
    pub drag: f64,
    /// Disk radius `Rd` (m).
    pub disk_radius: f64,
    /// Radial clearance from the disk rim to the ring (m).
    pub clearance: f64,
    /// Pin length (m).
    pub pin_length: f64,
}

/// The scales that make the model dimensionless: mass, shaft stiffness, eccentricity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    /// Disk mass `m` (kg).
    pub mass: f64,
    /// Shaft stiffness `k1` (N/m).
    pub shaft_stiffness: f64,
    /// Unbalance eccentricity `eps` (m).
    pub eccentricity: f64,
}

impl Scales {
    /// Natural frequency `omega = sqrt(k1/m)` (rad/s).
    pub fn omega(&self) -> f64 {
        (self.shaft_stiffness / self.mass).sqrt()
    }
}

impl RigData {
    /// The scales of this rig.
    pub fn scales(&self) -> Scales {
        Scales {
            mass: self.mass,
            shaft_stiffness: self.shaft_stiffness,
            eccentricity: self.eccentricity,
        }
    }

    fn check(&self) -> Result<(), ParamError> {
        let fields = [
            ("mass", self.mass, true),
            ("gyration_radius", self.gyration_radius, true),
            ("eccentricity", self.eccentricity, true),
            ("shaft_stiffness", self.shaft_stiffness, true),
            ("shaft_damping", self.shaft_damping, false),
            ("pin_stiffness", self.pin_stiffness, true),
            ("ring_stiffness", self.ring_stiffness, true),
            ("drag", self.drag, false),
            ("disk_radius", self.disk_radius, true),
            ("clearance", self.clearance, true),
            ("pin_length", self.pin_length, false),
        ];
        let problems: Vec<Problem> = fields
            .iter()
            .filter(|(_, x, strict)| !(x.is_finite() && (*x > 0.0 || (!strict && *x == 0.0))))
            .map(|(k, x, strict)| Problem {
                key: (*k).into(),
                value: format!("{x}"),
                reason: if *strict {
                    "must be finite and positive".into()
                } else {
                    "must be finite and non-negative".into()
                },
            })
            .collect();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(ParamError::Invalid(problems))
        }
    }

    /// The dimensionless parameters of this rig (friction, pin layout and initial state
    /// taken from `template`), validated.
    pub fn to_dimensionless(&self, template: &Params) -> Result<Params, ParamError> {
        self.check()?;
        let m = self.mass;
        let omega = self.scales().omega();
        let kappa = self.eccentricity / self.gyration_radius;
        let ta = minimum_torque(kappa);
        let torque_unit = m * self.gyration_radius.powi(2) * omega * omega;
        let p = Params {
            kappa,
            zeta: self.shaft_damping / (2.0 * m * omega),
            torque_ratio: self.torque / torque_unit / ta,
            cq_hat: self.drag / (m * self.gyration_radius.powi(2)) / ta,
            rho: Some(self.disk_radius / self.eccentricity),
            r0: self.clearance / self.eccentricity,
            lp: self.pin_length / self.eccentricity,
            kp: self.pin_stiffness / self.shaft_stiffness,
            kw: Some(self.ring_stiffness / self.shaft_stiffness),
            ..template.clone()
        };
        p.validate()?;
        Ok(p)
    }

    /// The rig with dimensionless parameters `p` at the given scales.
    pub fn from_dimensionless(p: &Params, scales: &Scales) -> RigData {
        let m = scales.mass;
        let k1 = scales.shaft_stiffness;
        let eps = scales.eccentricity;
        let omega = scales.omega();
        let rg = eps / p.kappa;
        let ta = p.ta();
        RigData {
            mass: m,
            gyration_radius: rg,
            eccentricity: eps,
            shaft_stiffness: k1,
            shaft_damping: p.zeta * 2.0 * m * omega,
            pin_stiffness: p.kp * k1,
            ring_stiffness: p.ring_stiffness() * k1,
            torque: p.torque_ratio * ta * m * rg * rg * omega * omega,
            drag: p.cq_hat * ta * m * rg * rg,
            disk_radius: p.disk_radius() * eps,
            clearance: p.r0 * eps,
            pin_length: p.lp * eps,
        }
    }
}

/// Dimensional data of a ball bearing (SI units), for bearing `"ball"`
/// ([`crate::contact::BallBearing`]).
///
/// ```text
///     bb_clearance = c/eps,  race_mass = m_r/m,  race_inertia = J_r/(m Rg^2),
///     kc = Kc eps^(e-1)/k1,  alpha_c = alpha eps omega,  ball_ratio = D_b/d_m,
///     kb = Kb eps^(1/2)/k1,  alpha_b = alpha_b eps omega,  ball_clearance = c_r/(2 eps),
///     drag_m0 = M0/(k1 eps^2),  pitch_diameter = d_m/eps
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallBearingData {
    /// Free radial clearance from the disk rim to the inner race's bore `c` (m).
    pub clearance: f64,
    /// Inner race mass `m_r` (kg).
    pub race_mass: f64,
    /// Inner race polar inertia `J_r` (kg m^2).
    pub race_inertia: f64,
    /// Disk-race contact stiffness `Kc` (N/m^e).
    pub contact_stiffness: f64,
    /// Exponent `e` of the disk-race contact law (1 linear, 1.5 Hertz).
    pub contact_exponent: f64,
    /// Hunt-Crossley damping of the disk-race contact `alpha` (s/m).
    pub contact_damping: f64,
    /// Disk-race friction coefficient.
    pub contact_friction: f64,
    /// Number of balls `Z`.
    pub n_balls: usize,
    /// Ball diameter `D_b` (m).
    pub ball_diameter: f64,
    /// Pitch diameter `d_m` (m).
    pub pitch_diameter: f64,
    /// Ball contact stiffness `Kb`, inner and outer contacts in series (N/m^1.5).
    pub ball_stiffness: f64,
    /// Hunt-Crossley damping of the ball contacts `alpha_b` (s/m).
    pub ball_damping: f64,
    /// Radial internal clearance `c_r` (m); `c_b` is half of it.
    pub radial_clearance: f64,
    /// Load-independent drag torque `M0` (N m).
    pub drag_torque: f64,
    /// Load-dependent drag coefficient `mu_b`.
    pub drag_coefficient: f64,
}

impl BallBearingData {
    /// The bearing's dimensionless keys (BALL-BEARING.md §4) on the rotor `rig`.
    pub fn keys(&self, rig: &RigData) -> Vec<(&'static str, f64)> {
        let (m, k1, eps) = (rig.mass, rig.shaft_stiffness, rig.eccentricity);
        let omega = rig.scales().omega();
        let e = self.contact_exponent;
        vec![
            ("bb_clearance", self.clearance / eps),
            ("race_mass", self.race_mass / m),
            (
                "race_inertia",
                self.race_inertia / (m * rig.gyration_radius.powi(2)),
            ),
            ("kc", self.contact_stiffness * eps.powf(e - 1.0) / k1),
            ("kc_exponent", e),
            ("alpha_c", self.contact_damping * eps * omega),
            ("mu_c", self.contact_friction),
            ("n_balls", self.n_balls as f64),
            ("ball_ratio", self.ball_diameter / self.pitch_diameter),
            ("kb", self.ball_stiffness * eps.sqrt() / k1),
            ("alpha_b", self.ball_damping * eps * omega),
            ("ball_clearance", self.radial_clearance / 2.0 / eps),
            ("drag_m0", self.drag_torque / (k1 * eps * eps)),
            ("drag_mu", self.drag_coefficient),
            ("pitch_diameter", self.pitch_diameter / eps),
        ]
    }

    /// The dimensionless parameters of the rotor `rig` in this bearing: `rig`'s
    /// ([`RigData::to_dimensionless`] of `template`) with bearing `"ball"` and
    /// [`keys`](Self::keys), validated.
    pub fn to_dimensionless(&self, rig: &RigData, template: &Params) -> Result<Params, ParamError> {
        let mut p = rig.to_dimensionless(template)?;
        p.set("bearing", crate::params::Value::Text("ball".into()))?;
        for (key, value) in self.keys(rig) {
            p.set(key, crate::params::Value::Number(value))?;
        }
        p.validate()?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_rig_value_is_named() {
        let rig = RigData {
            mass: -2.0,
            gyration_radius: 0.05,
            eccentricity: 1e-4,
            shaft_stiffness: f64::NAN,
            shaft_damping: 1.0,
            pin_stiffness: 1e6,
            ring_stiffness: 1e7,
            torque: 0.1,
            drag: 1e-6,
            disk_radius: 0.05,
            clearance: 4e-4,
            pin_length: 1e-4,
        };
        let e = rig
            .to_dimensionless(&Params::baseline())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("mass = -2") && e.contains("shaft_stiffness = NaN"),
            "{e}"
        );
    }
}
