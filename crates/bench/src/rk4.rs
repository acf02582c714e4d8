//! The RK4 peer: classical fixed-step RK4 on the rotor, step `h = 0.02/sqrt(kp)`, the
//! contact modes set from the state at the start of each step (closed while the gap is
//! negative, slipping along `sgn(vt)`, never sticking), four field evaluations a step.
//! Its speed ratio is `rk4 wall / our wall` on the main problem (target >= 10x).

use std::hint::black_box;
use std::time::Instant;

use anyhow::{Context, Result};
use model::state::ROTOR_DIM;
use model::{ContactLaw, ContactMode, Params, Rotor, SlipDir};

/// The peer's step for the parameters `p`: `0.02/sqrt(kp)`.
pub fn step(p: &Params) -> f64 {
    0.02 / p.kp.sqrt()
}

/// The contact modes the RK4 peer (and the SciPy peer's `sgn(vt)`) gives state `x`: each
/// contact closed while its gap is negative, slipping along its slip velocity.
pub fn modes_of(rotor: &Rotor, x: &[f64], modes: &mut [ContactMode], gaps: &mut [f64]) {
    for (j, (m, g)) in modes.iter_mut().zip(gaps).enumerate() {
        let kin = rotor.contacts.kinematics(j, x);
        *m = if kin.gap < 0.0 {
            ContactMode::Slip(SlipDir::of(kin.slip))
        } else {
            ContactMode::Open
        };
        *g = kin.gap;
    }
}

/// One fixed-step RK4 run.
#[derive(Clone, Debug)]
pub struct Rk4Run {
    /// Wall time in seconds.
    pub wall: f64,
    /// Field evaluations (4 a step).
    pub evals: u64,
    /// Steps taken.
    pub steps: u64,
    /// The state at the end.
    pub state: [f64; ROTOR_DIM],
    /// The first pin onset: the root of the linear interpolant of the gap over the step
    /// at whose end it is first negative.
    pub first_pin_onset: Option<f64>,
}

/// Classical RK4 with step `h` from `p.initial` at rest to `t_end` (the last step
/// shortened), timed.
pub fn rk4(p: &Params, h: f64, t_end: f64) -> Rk4Run {
    let rotor = Rotor::from_params(p);
    let nc = rotor.n_contacts();
    let pin = |j: usize| rotor.contacts.id(j) >= 0;
    let mut modes = vec![ContactMode::Open; nc];
    let mut gap_prev = vec![f64::INFINITY; nc];
    let mut gap = vec![0.0; nc];
    let mut first_pin_onset = None;
    let mut x = p.initial;
    let [mut k1, mut k2, mut k3, mut k4, mut y] = [[0.0; ROTOR_DIM]; 5];
    let n_full = (t_end / h).floor() as u64;
    let start = Instant::now();
    let mut steps = 0u64;
    let mut t = 0.0;
    let mut h_prev = h;
    while t < t_end {
        let hs = if steps < n_full { h } else { t_end - t };
        if hs <= 0.0 {
            break;
        }
        modes_of(&rotor, &x, &mut modes, &mut gap);
        for j in 0..nc {
            if first_pin_onset.is_none() && pin(j) && gap_prev[j] >= 0.0 && gap[j] < 0.0 {
                let g0 = gap_prev[j];
                first_pin_onset = Some(t - h_prev + h_prev * g0 / (g0 - gap[j]));
            }
        }
        gap_prev.copy_from_slice(&gap);
        rotor.field(&x, &modes, &mut k1);
        for i in 0..ROTOR_DIM {
            y[i] = x[i] + 0.5 * hs * k1[i];
        }
        rotor.field(&y, &modes, &mut k2);
        for i in 0..ROTOR_DIM {
            y[i] = x[i] + 0.5 * hs * k2[i];
        }
        rotor.field(&y, &modes, &mut k3);
        for i in 0..ROTOR_DIM {
            y[i] = x[i] + hs * k3[i];
        }
        rotor.field(&y, &modes, &mut k4);
        for i in 0..ROTOR_DIM {
            x[i] += hs / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        steps += 1;
        h_prev = hs;
        t = if steps <= n_full {
            steps as f64 * h
        } else {
            t_end
        };
    }
    Rk4Run {
        wall: start.elapsed().as_secs_f64(),
        evals: 4 * steps,
        steps,
        state: x,
        first_pin_onset,
    }
}

/// [`rk4`] `reps` times after a warm-up to a tenth of `t_end`: the last run, with the
/// median wall time.
pub fn time_rk4(p: &Params, h: f64, t_end: f64, reps: usize) -> Result<Rk4Run> {
    black_box(rk4(p, h, t_end / 10.0).state);
    let mut walls = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps {
        let run = rk4(p, h, t_end);
        walls.push(run.wall);
        last = Some(run);
    }
    let mut run = last.context("no repetitions")?;
    run.wall = crate::median(&mut walls);
    Ok(run)
}
