//! Rotor acceptance tests of the Lyapunov machinery (run in release mode:
//! `cargo test --release -p rotor --test lyapunov -- --nocapture`).
//!
//! * a chaotic case: the largest exponent of the spectrum with saltation equals the
//!   clone estimate within 2 %;
//! * the contact-free circular whirl: the exponent along the flow is 0 within `1e-3`, the
//!   others are negative;
//! * the sum of the exponents equals the mean phase-space contraction: the time average
//!   of `tr(df/dx)` plus `sum ln |det S|` over the events, divided by the time, within 1 %.

use integrator::{
    Direction, EventAction, HybridSystem, IntegrateOutcome, Integrator, Settings, TangentSystem,
};
use model::{Params, RotorSystem};
use rotor::regime::{RegimeSettings, Transient, analyse, end_of_transient};

fn params(r: f64) -> Params {
    let mut p = Params::baseline();
    p.apply_overrides(&[format!("torque_ratio={r}")])
        .expect("valid override");
    p
}

/// The default regime settings with a fixed transient, total averaging time and
/// alignment time.
fn settings(transient: f64, t_total: f64, t_align: f64) -> RegimeSettings {
    RegimeSettings {
        transient: Transient::Fixed(transient),
        t_total,
        t_align,
        ..RegimeSettings::default()
    }
}

/// Baseline, `T/Ta = 3`: a rubbing chaotic regime below the critical speed (0-1 test
/// `K ~ 0.99`, `lambda_1 ~ 0.12`).
#[test]
fn chaotic_spectrum_and_clone_agree() {
    let s = settings(600.0, 2000.0, 100.0);
    let r = analyse(&params(3.0), &s).expect("analysis runs");
    let clone = r
        .clone
        .as_ref()
        .expect("the clone estimate is on by default");
    let qr = r.spectrum.exponents[0];
    let cl = clone.exponent;
    let k = r.zero_one.as_ref().map(|z| z.k).unwrap_or(f64::NAN);
    println!(
        "T/Ta = 3: spectrum {:?}\n  QR lambda_1 = {qr:.6} +- {:.1e}, clone = {cl:.6} +- {:.1e}, rel. diff {:.3e}, K = {k:.3}, regime {}, clone postponed {} mismatched {}",
        r.spectrum.exponents,
        r.spectrum.std_error[0],
        clone.std_error,
        (qr - cl).abs() / qr.abs(),
        r.regime_name(),
        clone.postponed,
        clone.mismatched
    );
    assert!(k > 0.8, "0-1 test K = {k} does not say chaotic");
    assert!(
        qr > 3.0 * r.spectrum.std_error[0] && qr > 0.01,
        "lambda_1 = {qr} not positive"
    );
    assert!(
        (qr - cl).abs() <= 0.02 * qr.abs(),
        "QR {qr} and clone {cl} differ by more than 2 %"
    );
}

/// Baseline, `T/Ta = 10`: after the last impact (near `tau = 880`) the rotor settles to a
/// contact-free circular whirl at constant speed, a relative equilibrium (`phi` grows
/// linearly). Expected: the exponent along the flow is 0, the four whirl modes decay at
/// about `-zeta = -0.01` and the speed perturbation at about `-0.15`.
#[test]
fn circular_whirl_has_zero_flow_exponent() {
    let s = settings(1500.0, 3000.0, 1000.0);
    let r = analyse(&params(10.0), &s).expect("analysis runs");
    let sp = &r.spectrum;
    let flow = sp.flow_index.expect("autonomous");
    println!(
        "T/Ta = 10: events {}, mean speed {:.6}, spectrum {:?}, flow index {flow}, largest {:.3e}, clone {:.3e}, regime {}",
        sp.events,
        r.mean_speed,
        sp.exponents,
        sp.largest(),
        r.clone.as_ref().map_or(f64::NAN, |c| c.exponent),
        r.regime_name()
    );
    assert_eq!(sp.events, 0, "the whirl should be contact-free");
    assert!(sp.exponents[flow].abs() < 1e-3);
    assert!(
        sp.largest().abs() < 1e-3,
        "largest exponent {}",
        sp.largest()
    );
    for (i, e) in sp.exponents.iter().enumerate() {
        if i != flow {
            assert!(*e < -1e-3, "exponent {i} = {e} is not negative");
        }
    }
}

/// The rotor with two accumulators: `x[n] = int tr(df/dx) dt` (a state component, the
/// trace from `n` Jacobian-vector products with unit vectors) and `ln |det S|` summed
/// over the events (`det S = (grad g . f+) / (grad g . f-)` without reset, `g` the
/// event function in the mode before the event), events handled one at a time in
/// index order as `Variational` does.
#[derive(Clone)]
struct Contraction {
    inner: RotorSystem,
    log_det: f64,
    stick_events: usize,
}

impl HybridSystem for Contraction {
    fn dim(&self) -> usize {
        self.inner.dim() + 1
    }
    fn n_events(&self) -> usize {
        self.inner.n_events()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.inner.dim();
        self.inner.rhs(t, &x[..n], &mut dx[..n]);
        let mut e = vec![0.0; n];
        let mut out = vec![0.0; n];
        let mut tr = 0.0;
        for j in 0..n {
            e.fill(0.0);
            e[j] = 1.0;
            self.inner.jvp(t, &x[..n], &e, &mut out);
            tr += out[j];
        }
        dx[n] = tr;
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.inner.events(t, &x[..self.inner.dim()], g);
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        let n = self.inner.dim();
        self.inner.event_rates(t, &x[..n], &dx[..n], dg);
    }
    fn direction(&self, i: usize) -> Direction {
        self.inner.direction(i)
    }
    fn switches(&self, i: usize) -> bool {
        self.inner.switches(i)
    }
    fn mode_key(&self) -> u64 {
        self.inner.mode_key()
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        let n = self.inner.dim();
        let mut action = EventAction::Continue;
        let (mut grad, mut fm, mut fp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for &i in fired {
            let xs = &mut x[..n];
            self.inner.rhs(t, xs, &mut fm);
            self.inner.event_gradient(i, t, xs, &mut grad);
            if self.inner.on_events(t, xs, &[i]) == EventAction::Stop {
                action = EventAction::Stop;
            }
            if self
                .inner
                .last_transitions()
                .iter()
                .any(|tr| tr.kind == model::EventKind::Stick)
            {
                self.stick_events += 1;
            }
            self.inner.rhs(t, xs, &mut fp);
            let dot = |a: &[f64]| grad.iter().zip(a).map(|(g, v)| g * v).sum::<f64>();
            let ratio = dot(&fp) / dot(&fm);
            self.log_det += ratio.abs().ln();
        }
        action
    }
}

/// `(sum of exponents, mean divergence, mean ln |det S|, tangent events, stick events)`
/// at torque ratio `ratio` over `[600 + 100, 1600]`.
fn contraction(ratio: f64) -> (f64, f64, f64, u64, usize) {
    let s = settings(600.0, 1000.0, 100.0);
    let p = params(ratio);
    let (t0, x0, sys, _) = end_of_transient(&p, &s).expect("transient");
    let r = rotor::regime::analyse_from(t0, &x0, sys.clone(), true, &s).expect("analysis");
    let sum = r.spectrum.sum();

    let n = x0.len();
    let mut z0 = x0.clone();
    z0.push(0.0);
    let probe = Contraction {
        inner: sys,
        log_det: 0.0,
        stick_events: 0,
    };
    let settings = Settings {
        error_dim: Some(n),
        ..s.integrator()
    };
    let mut it = Integrator::new(probe, s.method, settings, t0, &z0).expect("integrator");
    // Restart at every re-orthonormalisation time, as the tangent run does, so that
    // both take the same steps.
    let n_align = (s.t_align / s.t_renorm).ceil() as usize;
    let (mut tr_a, mut ld_a) = (0.0, 0.0);
    for k in 1..=(n_align + r.spectrum.intervals) {
        let t_k = t0 + k as f64 * s.t_renorm;
        assert!(matches!(
            it.integrate(t_k, &mut ()).expect("integrates"),
            IntegrateOutcome::Reached { .. }
        ));
        let z = it.state().to_vec();
        it.restart(t_k, &z).expect("restart");
        if k == n_align {
            (tr_a, ld_a) = (it.state()[n], it.system().log_det);
        }
    }
    let (tr_b, ld_b) = (it.state()[n], it.system().log_det);
    let t = r.spectrum.averaging_time;
    let div = (tr_b - tr_a) / t;
    let salt = (ld_b - ld_a) / t;
    let drift: f64 = it.state()[..n]
        .iter()
        .zip(&r.spectrum.final_state)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "T/Ta = {ratio}: sum of exponents {sum:.8}, mean divergence {div:.8} + saltation {salt:.3e} = {:.8}, rel. diff {:.3e}, events {}, stick events {}, state difference to the tangent run {drift:.1e}",
        div + salt,
        ((div + salt) - sum).abs() / sum.abs(),
        r.spectrum.events,
        it.system().stick_events
    );
    (sum, div, salt, r.spectrum.events, it.system().stick_events)
}

/// Baseline, `T/Ta = 2`: a chaotic impacting regime with compliant impacts only (no
/// stick phase in the steady part): the identity holds within 1 %.
///
/// With stick phases (`T/Ta = 3`) the identity degenerates, and what is asserted is the
/// degeneration: at a stick one direction collapses onto the sliding surface, so
/// `det S = 0` exactly (the sliding velocity's rate vanishes in the stick mode, `ln |det
/// S| = -inf`), and the spectrum, computed in floating point, keeps that direction only
/// at rounding level: its sum is finite but far below the smooth part (the divergence,
/// about `-0.1`), each stick costing that exponent about `ln(1e-16) ~ -37` before
/// rounding rebuilds it; at least one unit below the divergence is asserted.
#[test]
fn exponent_sum_equals_mean_contraction() {
    let (sum, div, salt, events, sticks) = contraction(2.0);
    assert!(events > 100, "the regime should be impacting");
    assert_eq!(sticks, 0);
    assert!(
        ((div + salt) - sum).abs() <= 0.01 * sum.abs(),
        "sum {sum} vs contraction {}",
        div + salt
    );
    let (sum, div, salt, _, sticks) = contraction(3.0);
    assert!(sticks > 10, "T/Ta = 3 should stick: {sticks} stick events");
    assert_eq!(
        salt,
        f64::NEG_INFINITY,
        "det S at a stick must be exactly 0"
    );
    assert!(
        sum.is_finite() && sum < div - 1.0,
        "with {sticks} sticks the sum of exponents {sum} should lie far below the divergence {div}"
    );
}

/// Baseline, `T/Ta = 4.5`: over one long run the clone postpones renormalisations, its
/// reference leaves the tangent run's trajectory and the two estimates differ by their
/// statistical errors; restarted segment by segment from common states they agree.
#[test]
fn paired_segments_agree_where_one_long_run_does_not() {
    let s = RegimeSettings {
        transient: Transient::Fixed(600.0),
        t_align: 20.0,
        ..RegimeSettings::default()
    };
    let (t0, x0, sys, _) = end_of_transient(&params(4.5), &s).expect("transient");
    let e = rotor::regime::paired_largest_exponent(t0, &x0, sys, 40, 60.0, &s)
        .expect("paired estimate");
    let rel = (e.qr - e.clone).abs() / e.qr.abs();
    println!(
        "T/Ta = 4.5, 40 segments of 20 + 60: QR {:.6}, clone {:.6}, rel. diff {rel:.3e}, postponed {}, mismatched {}",
        e.qr, e.clone, e.postponed, e.mismatched
    );
    assert!(e.qr > 0.05);
    assert!(rel <= 0.02, "paired estimates differ by {rel}");
}
