//! Lyapunov exponents against oracles: the published Lorenz spectrum and the Liouville
//! identity for its sum, the clone (two-trajectory) estimate against the QR one, and
//! the closed-form Floquet exponents of the vibrating-table ball's period-one orbit,
//! with saltation (right) and without (measurably wrong).

use integrator::{EventAction, HybridSystem, Integrator, Method, Settings};
use poincare::problems::{Lorenz, VanDerPol};
use poincare::{
    CloneSettings, LyapunovSettings, NoSaltation, largest_exponent_clone, lyapunov_spectrum,
};

mod common;
use common::table_ball;

/// Sprott's value of the largest exponent at (10, 28, 8/3) (Chaos and Time-Series
/// Analysis, 2003): 0.9056; the spectrum is (0.9056, 0, -14.5723).
const LORENZ_L1: f64 = 0.9056;

fn lorenz_settings() -> LyapunovSettings {
    LyapunovSettings {
        t_transient: 100.0,
        t_total: 10_000.0,
        t_renorm: 1.0,
        integrator: Settings::with_tolerances(1e-9, 1e-11),
        ..Default::default()
    }
}

/// The clone method's settings of the QR run `s`: its transient, renormalisation
/// interval, method, integrator settings, blocks and history stride, over `t_total`.
fn clone_of(s: &LyapunovSettings, t_total: f64) -> CloneSettings {
    CloneSettings {
        t_transient: s.t_transient,
        t_total,
        t_renorm: s.t_renorm,
        method: s.method,
        integrator: s.integrator.clone(),
        blocks: s.blocks,
        history_stride: s.history_stride,
        ..Default::default()
    }
}

#[test]
fn lorenz_spectrum_and_clone() {
    let lor = Lorenz::default();
    let s = lorenz_settings();
    let r = lyapunov_spectrum(lor, 0.0, &[1.0, 1.0, 1.0], &s).unwrap();
    let trace = -(lor.sigma + 1.0 + lor.beta);
    println!(
        "Lorenz QR: exponents {:?}, std errors {:?}, spread {:?}, sum {} (exact {trace}), flow index {:?}",
        r.exponents,
        r.std_error,
        r.spread,
        r.sum(),
        r.flow_index
    );
    assert!(
        (r.largest() - LORENZ_L1).abs() < 0.005,
        "lambda_1 = {}",
        r.largest()
    );
    assert!((r.sum() - trace).abs() < 1e-3, "sum = {}", r.sum());
    assert_eq!(r.flow_index, Some(1));
    assert!(
        r.exponents[1].abs() < 0.005,
        "lambda_2 = {}",
        r.exponents[1]
    );
    assert!(
        (r.exponents[2] + 14.5723).abs() < 0.01,
        "lambda_3 = {}",
        r.exponents[2]
    );
    assert!(r.std_error[0] < 0.005 && r.std_error[0] > 0.0);
    assert_eq!(r.history.len(), 10_000);
    // The clone method: no Jacobian, independent of the tangent integration.
    let e = largest_exponent_clone(lor, 0.0, &[1.0, 1.0, 1.0], &clone_of(&s, s.t_total)).unwrap();
    let rel = (e.exponent - r.largest()).abs() / r.largest();
    println!(
        "Lorenz clone: {} +- {} (relative difference to QR {rel:.2e}), postponed {}",
        e.exponent, e.std_error, e.postponed
    );
    assert!(rel < 0.02, "clone {} vs QR {}", e.exponent, r.largest());
    assert_eq!(e.postponed, 0);
}

/// The period-one orbit of the ball on the vibrating table: exponents
/// `ln |mu_i| / T` from the closed-form impact-map Jacobian, and `0` along the flow.
#[test]
fn table_ball_floquet_exponents_with_and_without_saltation() {
    let orbit = table_ball().period_one_orbit(true).unwrap();
    println!("period-one orbit: {orbit:?}");
    assert!(orbit.real_multipliers && orbit.multiplier_moduli[0] < 1.0);
    // 60 periods of transient align the frame (0.8^60 ~ 1e-6), then 200 periods.
    let s = LyapunovSettings {
        t_transient: 60.0 * orbit.period,
        t_total: 200.0 * orbit.period,
        t_renorm: orbit.period,
        ..Default::default()
    };
    let r = lyapunov_spectrum(table_ball(), 0.0, &orbit.state, &s).unwrap();
    println!(
        "ball QR: {:?} (closed form {:?} and 0), std errors {:?}, {} impacts",
        r.exponents, orbit.exponents, r.std_error, r.events
    );
    assert_eq!(r.events, 200);
    let fi = r.flow_index.unwrap();
    assert!(
        r.exponents[fi].abs() < 1e-6,
        "flow exponent {}",
        r.exponents[fi]
    );
    let mut transverse: Vec<f64> = (0..3)
        .filter(|&i| i != fi)
        .map(|i| r.exponents[i])
        .collect();
    transverse.sort_by(|a, b| b.total_cmp(a));
    for (got, exact) in transverse.iter().zip(orbit.exponents) {
        assert!((got - exact).abs() < 1e-6, "{got} vs {exact}");
    }
    assert!(
        (r.sum() - (orbit.exponents[0] + orbit.exponents[1])).abs() < 1e-6,
        "sum {} vs ln|det J|/T {}",
        r.sum(),
        orbit.exponents[0] + orbit.exponents[1]
    );
    // Without saltation the tangent flow is the free flight's shear: every exponent 0,
    // the orbit's stability is lost entirely.
    let wrong = lyapunov_spectrum(NoSaltation(table_ball()), 0.0, &orbit.state, &s).unwrap();
    println!("ball QR without saltation: {:?}", wrong.exponents);
    assert!(
        wrong.exponents.iter().all(|e| e.abs() < 0.01),
        "{:?}",
        wrong.exponents
    );
    assert!((wrong.sum() - r.sum()).abs() > 0.2);
    // The clone estimate sees the flow's zero exponent (the largest one). Renormalising
    // at impacts postpones some renormalisations, which shifts where along the orbit the
    // separation (|f| times the time shift) is measured: a bias of order
    // ln(max |f| / min |f|) / T_avg ~ 1e-3 at most here.
    let c = clone_of(&s, 100.0 * orbit.period);
    let e = largest_exponent_clone(table_ball(), 0.0, &orbit.state, &c).unwrap();
    println!(
        "ball clone: {} (postponed {}, mismatched {})",
        e.exponent, e.postponed, e.mismatched
    );
    assert!(e.exponent.abs() < 1e-3, "{}", e.exponent);
    assert_eq!(e.mismatched, 0);
}

/// Van der Pol with an accumulator of its divergence: `z' = tr(df/dx) = mu (1 - x^2)`.
struct VanDerPolDivergence(VanDerPol);

impl HybridSystem for VanDerPolDivergence {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, &x[..2], &mut dx[..2]);
        dx[2] = self.0.mu * (1.0 - x[0] * x[0]);
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

/// A limit cycle: the flow exponent is zero, the other is its Floquet exponent
/// (negative); the sum is the mean of the divergence `mu (1 - x^2)` over the averaging
/// window `[100, 2100]` (Liouville: `det Phi = exp(int tr J)`, and the QR steps keep
/// `prod |R_ii| = |det Phi|`).
///
/// The oracle is that integral, accumulated along an independent run of the flow (no
/// tangent vectors, no QR) with the same tolerances (`rtol 1e-10`, `atol 1e-12`). Both
/// sides carry the integration error only: the accumulator's relative `1e-10` on
/// `|int div| ~ 2200`, and `ln det Phi`'s relative `1e-10` per interval summed over 2000
/// intervals, each `2e-7` absolute, `1e-10` once divided by the window's length; the two
/// runs' phase difference along the cycle (their step sequences differ) enters at the
/// same order. `1e-8` allows a hundred times that, while one interval's `ln |R_ii|`
/// dropped or a wrong Jacobian entry moves the sum by `1e-3` or more.
#[test]
fn van_der_pol_limit_cycle() {
    let s = LyapunovSettings {
        t_transient: 100.0,
        t_total: 2000.0,
        t_renorm: 1.0,
        ..Default::default()
    };
    let vdp = VanDerPol { mu: 1.0 };
    let r = lyapunov_spectrum(vdp, 0.0, &[2.0, 0.0], &s).unwrap();
    println!("Van der Pol: {:?} +- {:?}", r.exponents, r.std_error);
    assert_eq!(r.flow_index, Some(0));
    assert!(r.exponents[0].abs() < 2e-3);
    let (_, lt) = r.largest_transverse();
    assert!(lt < -0.5, "transverse exponent {lt}");

    let (t_a, t_b) = (s.t_transient, s.t_transient + r.averaging_time);
    assert_eq!((t_a, t_b), (100.0, 2100.0));
    let mut it = Integrator::new(
        VanDerPolDivergence(vdp),
        Method::Dop853,
        Settings::with_tolerances(1e-10, 1e-12),
        0.0,
        &[2.0, 0.0, 0.0],
    )
    .unwrap();
    it.integrate(t_a, &mut ()).unwrap();
    let z_a = it.state()[2];
    it.integrate(t_b, &mut ()).unwrap();
    let mean_div = (it.state()[2] - z_a) / (t_b - t_a);
    println!(
        "Van der Pol: sum of exponents {:.12}, mean divergence {mean_div:.12}, difference {:.1e}",
        r.sum(),
        r.sum() - mean_div
    );
    assert!(
        (r.sum() - mean_div).abs() < 1e-8,
        "sum {} vs mean divergence {mean_div}",
        r.sum()
    );
}

#[test]
fn settings_errors_name_values() {
    let s = LyapunovSettings {
        t_renorm: -1.0,
        ..Default::default()
    };
    let e = lyapunov_spectrum(Lorenz::default(), 0.0, &[1.0, 1.0, 1.0], &s).unwrap_err();
    assert!(e.to_string().contains("t_renorm = -1"), "{e}");
    let e = lyapunov_spectrum(
        Lorenz::default(),
        0.0,
        &[1.0, 1.0],
        &LyapunovSettings::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("2 components"), "{e}");
}
