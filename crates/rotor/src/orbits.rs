//! The single runs the figures show: a trajectory with every contact event logged
//! (`orbit`), and the steady orbits at chosen parameters (`fig4`, `fig5`).

use anyhow::{Context, Result};
use integrator::observers::Sampler;
use integrator::{IntegrateOutcome, Method, Settings, Stats};
use model::Params;
use model::params::Value;

use crate::regime::{SteadyOrbit, Transient, steady_orbit};
use crate::run::{ContactLog, rotor_integrator};
use crate::steady::SteadyCriteria;

/// A trajectory of the rotor from its initial state (see [`trajectory`]).
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// Every contact onset, release, slip reversal, stick, unstick and force peak.
    pub events: ContactLog,
    /// The samples `(tau, state)` asked for, evenly spaced from 0 to the end time.
    pub samples: Vec<(f64, Vec<f64>)>,
    /// The time reached (the end time unless the system stopped the run).
    pub t_final: f64,
    /// The state at `t_final`.
    pub final_state: Vec<f64>,
    /// The names of the state's columns.
    pub state_names: Vec<String>,
    /// The integrator's work.
    pub stats: Stats,
}

/// Integrates the rotor of `p` from its initial state to `t_end`, logging every contact
/// event; with `samples = Some(n)`, also `n + 1` evenly spaced samples of the state (on
/// dense output, which only then is switched on in `settings`).
pub fn trajectory(
    p: &Params,
    method: Method,
    settings: &Settings,
    t_end: f64,
    samples: Option<usize>,
) -> Result<Trajectory> {
    let mut it =
        rotor_integrator(p, method, settings.clone()).context("setting up the integrator")?;
    let times: Vec<f64> = match samples {
        Some(n) => (0..=n).map(|i| t_end * i as f64 / n as f64).collect(),
        None => Vec::new(),
    };
    let mut rec = (ContactLog::default(), Sampler::new(times));
    let outcome = it
        .integrate(t_end, &mut rec)
        .context("integrating the trajectory")?;
    let t_final = match outcome {
        IntegrateOutcome::Reached { t } | IntegrateOutcome::Terminated { t } => t,
    };
    Ok(Trajectory {
        events: rec.0,
        samples: rec.1.samples,
        t_final,
        final_state: it.state().to_vec(),
        state_names: it.system().state_names(),
        stats: it.stats(),
    })
}

/// How the figures' steady orbits are run: the solver, the transient skipped (to the
/// steady criteria of [`crate::steady`]) and the steady part kept, 20 samples a time unit.
#[derive(Clone, Debug)]
pub struct SteadySettings {
    /// Integration method.
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Length of the steady part (unit `1/omega`).
    pub duration: f64,
}

impl SteadySettings {
    /// Samples of the steady part: 20 a time unit.
    pub fn samples(&self) -> usize {
        (self.duration * 20.0).ceil() as usize
    }

    /// The steady orbit of `p` ([`steady_orbit`] after the steady transient).
    pub fn run(&self, p: &Params) -> Result<SteadyOrbit> {
        let transient = Transient::Steady(SteadyCriteria::default());
        let (method, rtol, samples) = (self.method, self.rtol, self.samples());
        steady_orbit(p, method, rtol, &transient, self.duration, samples)
    }

    /// The steady orbit at each torque ratio of `torques`, every other parameter that of
    /// `base`; an error names the torque.
    pub fn at_torques(&self, base: &Params, torques: &[f64]) -> Result<Vec<(f64, SteadyOrbit)>> {
        torques
            .iter()
            .map(|&r| {
                let mut p = base.clone();
                p.set("torque_ratio", Value::Number(r))?;
                p.validate()?;
                let o = self
                    .run(&p)
                    .with_context(|| format!("orbit at T/Ta = {r}"))?;
                Ok((r, o))
            })
            .collect()
    }
}
