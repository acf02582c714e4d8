//! Run-ups through the critical speed: one trajectory from rest per bearing (pins and
//! ring, the ring alone, no bearing) at one torque, sampled as time histories of
//!
//! ```text
//!     r(tau) = |B(tau)| = sqrt(u^2 + v^2)      (lateral displacement, unit eps)
//!     phi'(tau)                                (rotor speed, unit omega; critical at 1)
//! ```
//!
//! the simulated counterpart of the paper's experimental Figure 9. The passage time is
//! the first sample at which the speed exceeds the critical speed; whether the rotor
//! stays past it shows in the mean speed over the last quarter of the run.

use anyhow::{Context, Result};
use integrator::observers::Sampler;
use integrator::{Method, Settings};
use model::state::{DPHI, U, V};
use model::{EventKind, Params};
use rayon::prelude::*;
use store::FileWriter;

use crate::fig6::Bearing;
use rotor::run::{ContactLog, rotor_integrator};

/// What one run-up records.
#[derive(Clone, Debug)]
pub struct RunUpConfig {
    /// End time `tau` of every run.
    pub t_end: f64,
    /// Samples per run: `samples + 1` evenly spaced times over `[0, t_end]`.
    pub samples: usize,
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings (dense output is switched on for the samples).
    pub settings: Settings,
}

/// One bearing's run-up.
#[derive(Clone, Debug, PartialEq)]
pub struct RunUp {
    /// Which bearing.
    pub bearing: Bearing,
    /// Sample times.
    pub time: Vec<f64>,
    /// The state at each sample time (columns [`RunUp::columns`]).
    pub states: Vec<Vec<f64>>,
    /// Times of the contact onsets.
    pub onsets: Vec<f64>,
    /// The state at `t_end`.
    pub final_state: Vec<f64>,
    /// Names of the state's columns (`u, du, v, dv, phi, dphi`, then the bearing law's).
    pub columns: Vec<String>,
}

impl RunUp {
    /// `|B|` at each sample.
    pub fn radius(&self) -> Vec<f64> {
        self.states.iter().map(|x| x[U].hypot(x[V])).collect()
    }

    /// `phi'` at each sample.
    pub fn speed(&self) -> Vec<f64> {
        self.states.iter().map(|x| x[DPHI]).collect()
    }

    /// The first sample time at which the speed exceeds the critical speed (1), or
    /// `None` when it never does.
    pub fn passage_time(&self) -> Option<f64> {
        let i = self.states.iter().position(|x| x[DPHI] > 1.0)?;
        Some(self.time[i])
    }

    /// The mean speed over the last quarter of the samples (the speed the run settles
    /// at; an impacting run's speed oscillates about it).
    pub fn late_mean_speed(&self) -> f64 {
        let n = self.states.len();
        let tail = &self.states[n - n.div_ceil(4)..];
        tail.iter().map(|x| x[DPHI]).sum::<f64>() / tail.len() as f64
    }
}

/// The run-up from the initial state of `p` (rest by default) with `bearing`.
pub fn run_up(p: &Params, bearing: Bearing, c: &RunUpConfig) -> Result<RunUp> {
    let q = bearing.apply(p);
    let settings = Settings {
        dense_output: true,
        ..c.settings.clone()
    };
    let mut it = rotor_integrator(&q, c.method, settings)
        .with_context(|| format!("setting up the {} run", bearing.name()))?;
    let n = c.samples;
    let times = (0..=n).map(|i| c.t_end * i as f64 / n as f64).collect();
    let mut rec = (ContactLog::default(), Sampler::new(times));
    it.integrate(c.t_end, &mut rec)
        .with_context(|| format!("integrating the {} run", bearing.name()))?;
    let (log, sampler) = rec;
    let onsets = log
        .time
        .iter()
        .zip(&log.kind)
        .filter(|&(_, &k)| k == EventKind::Onset.code())
        .map(|(&t, _)| t)
        .collect();
    Ok(RunUp {
        bearing,
        time: sampler.samples.iter().map(|(t, _)| *t).collect(),
        states: sampler.samples.into_iter().map(|(_, x)| x).collect(),
        onsets,
        final_state: it.state().to_vec(),
        columns: it.system().state_names(),
    })
}

/// The run-ups of every bearing compared ([`Bearing::compared`] order), run in parallel.
pub fn run_all(p: &Params, c: &RunUpConfig) -> Result<Vec<RunUp>> {
    Bearing::compared(p)
        .par_iter()
        .map(|&b| run_up(p, b, c))
        .collect()
}

/// Writes each run under `/<bearing name>`: `time`, `radius`, `speed` (`f64[n]`),
/// `samples` (`f64[n, 1 + dim]`: tau and the state), `onsets` (`f64[m]`), `final_state`, and the
/// attributes `impacts`, `final_speed`, `late_mean_speed` (mean over the last quarter),
/// `passage_time` (NaN if the speed never exceeds the critical speed).
pub fn write(w: &mut FileWriter, runs: &[RunUp]) -> Result<()> {
    for r in runs {
        let g = format!("/{}", r.bearing.name());
        let n = r.time.len();
        let ds = |name: &str| format!("{g}/{name}");
        w.write_f64(&ds("time"), &r.time, &[n])?;
        w.set_unit(&ds("time"), "1/omega", "sample time tau")?;
        w.write_f64(&ds("radius"), &r.radius(), &[n])?;
        w.set_unit(
            &ds("radius"),
            "eps",
            "lateral displacement |B| = sqrt(u^2 + v^2)",
        )?;
        w.write_f64(&ds("speed"), &r.speed(), &[n])?;
        w.set_unit(&ds("speed"), "omega", "rotor speed phi' (critical speed 1)")?;
        let rows: Vec<f64> = r
            .time
            .iter()
            .zip(&r.states)
            .flat_map(|(t, x)| std::iter::once(*t).chain(x.iter().copied()))
            .collect();
        crate::output::write_samples(w, &ds("samples"), &rows, &r.columns)?;
        w.write_f64(&ds("onsets"), &r.onsets, &[r.onsets.len()])?;
        w.set_unit(&ds("onsets"), "1/omega", "times of the contact onsets")?;
        w.write_f64(&ds("final_state"), &r.final_state, &[r.final_state.len()])?;
        crate::output::set_state_columns(w, &ds("final_state"), &r.columns)?;
        w.set_unit(
            &ds("final_state"),
            "eps, eps omega, rad, omega",
            "state at the end time",
        )?;
        w.set_attr(&g, "impacts", r.onsets.len() as i64)?;
        w.set_attr(&g, "final_speed", r.final_state[DPHI])?;
        w.set_attr(&g, "late_mean_speed", r.late_mean_speed())?;
        w.set_attr(&g, "passage_time", r.passage_time().unwrap_or(f64::NAN))?;
    }
    Ok(())
}
