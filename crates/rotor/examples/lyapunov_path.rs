//! The cost of the rotor's tangent flow, old path against new, in one process.
//!
//! ```text
//!     cargo run --release -p rotor --example lyapunov_path [-- TORQUE_RATIO [REPS]]
//! ```
//!
//! From the state after a transient of 600 at `T/Ta = TORQUE_RATIO` (default `5`, the
//! baseline: impacting, chaotic), the Lyapunov spectrum of the regime analysis (`t_align 200`,
//! `t_total 800`, `rtol 1e-10`, state-only error control) is computed with
//!
//! * old: one dual-number field evaluation per tangent column (`jvp` column by column,
//!   the `TangentSystem::jvp_columns` default), and the dense output of every step;
//! * new: all columns in one evaluation over `model::real::Duals`, no dense output but
//!   where an event may lie inside a step.
//!
//! The old path's dense output is what `lyapunov_spectrum` no longer builds, so it is
//! reproduced here by the same loop with `dense_output: true`. Both must give the same
//! exponents, events and final state bit for bit (the example fails otherwise); the
//! median time of `REPS` (default 3) alternating runs of each is printed with the ratio.

use std::time::Instant;

use anyhow::{Result, ensure};
use integrator::{
    IntegrateOutcome, Integrator, Method, Observer, Settings, TangentSystem, Variational,
};
use model::Params;
use rotor::regime::{RegimeSettings, Transient, end_of_transient};

/// A tangent system whose `jvp_columns` is the default, `jvp` column by column.
#[derive(Clone, Debug)]
struct PerColumn<S>(S);

integrator::forward_hybrid_system!(PerColumn);

impl<S: TangentSystem> TangentSystem for PerColumn<S> {
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        self.0.jvp(t, x, v, out);
    }
    fn event_gradient(&self, i: usize, t: f64, x: &[f64], grad: &mut [f64]) {
        self.0.event_gradient(i, t, x, grad);
    }
    fn reset_jacobian(&self, t: f64, x: &[f64], fired: &[usize], jac: &mut [f64]) -> bool {
        self.0.reset_jacobian(t, x, fired, jac)
    }
}

/// Counts events.
struct Count(u64);

impl<S: ?Sized> Observer<S> for Count {
    fn on_event(&mut self, _t: f64, _xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        self.0 += 1;
    }
}

/// The QR loop of `poincare::lyapunov_spectrum` (modified Gram-Schmidt, one
/// re-orthogonalisation, every `T = 1`), with the dense output on or off; returns the
/// exponents, the events and the final state.
fn spectrum<S: TangentSystem>(
    sys: S,
    t0: f64,
    x0: &[f64],
    dense: bool,
    s: &RegimeSettings,
) -> Result<(Vec<f64>, u64, Vec<f64>)> {
    let n = x0.len();
    let var = Variational::new(sys);
    let mut z = var.initial_state(x0)?;
    let settings = Settings {
        error_dim: Some(n),
        dense_output: dense,
        ..s.integrator()
    };
    let mut it = Integrator::new(var, s.method, settings, t0, &z)?;
    let (n_align, n_avg) = (s.t_align as usize, (s.t_total - s.t_align) as usize);
    let mut sums = vec![0.0; n];
    let mut count = Count(0);
    for k in 1..=(n_align + n_avg) {
        let t_k = t0 + k as f64;
        if let IntegrateOutcome::Terminated { t } = it.integrate(t_k, &mut count)? {
            anyhow::bail!("stopped at {t}");
        }
        z.copy_from_slice(it.state());
        let phi = &mut z[n..];
        for j in 0..n {
            let (done, rest) = phi.split_at_mut(j * n);
            let col = &mut rest[..n];
            for _pass in 0..2 {
                for q in done.chunks_exact(n) {
                    let r: f64 = q.iter().zip(col.iter()).map(|(a, b)| a * b).sum();
                    for (c, qv) in col.iter_mut().zip(q) {
                        *c -= r * qv;
                    }
                }
            }
            let norm = col.iter().map(|a| a * a).sum::<f64>().sqrt();
            for c in col.iter_mut() {
                *c /= norm;
            }
            if k > n_align {
                sums[j] += norm.ln();
            }
        }
        it.restart(t_k, &z)?;
    }
    let exponents = sums.iter().map(|s| s / n_avg as f64).collect();
    Ok((exponents, count.0, z[..n].to_vec()))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // A bad argument is one line on stderr and exit status 2, never a backtrace.
    if let Err(e) = run() {
        eprintln!("lyapunov_path: {e:#}");
        std::process::exit(2);
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let torque: f64 = match args.first() {
        Some(a) => a
            .parse()
            .map_err(|e| anyhow::anyhow!("bad torque ratio {a:?}: {e}"))?,
        None => 5.0,
    };
    let reps: usize = match args.get(1) {
        Some(a) => a
            .parse()
            .map_err(|e| anyhow::anyhow!("bad repetition count {a:?}: {e}"))?,
        None => 3,
    };
    ensure!(
        torque.is_finite() && torque > 0.0,
        "the torque ratio must be positive, got {torque}"
    );
    ensure!(reps >= 1, "need at least one repetition");
    let mut p = Params::baseline();
    p.torque_ratio = torque;
    let s = RegimeSettings {
        transient: Transient::Fixed(600.0),
        method: Method::Dop853,
        ..RegimeSettings::default()
    };
    let (t0, x0, sys, _) = end_of_transient(&p, &s)?;
    let (mut t_old, mut t_new) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        let start = Instant::now();
        let old = spectrum(PerColumn(sys.clone()), t0, &x0, true, &s)?;
        t_old.push(start.elapsed().as_secs_f64());
        let start = Instant::now();
        let new = spectrum(sys.clone(), t0, &x0, false, &s)?;
        t_new.push(start.elapsed().as_secs_f64());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        ensure!(
            bits(&old.0) == bits(&new.0) && old.1 == new.1 && bits(&old.2) == bits(&new.2),
            "the paths differ: exponents {:?} vs {:?}, events {} vs {}",
            old.0,
            new.0,
            old.1,
            new.1
        );
        println!("exponents {:?}, {} events (both paths)", new.0, new.1);
    }
    let (a, b) = (median(t_old), median(t_new));
    println!(
        "T/Ta = {torque}: tangent flow over {} time units: old {a:.3} s, new {b:.3} s, ratio {:.2}",
        s.t_total,
        a / b
    );
    Ok(())
}
