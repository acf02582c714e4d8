//! Two closed-form checks of what the impact oracles do not cover:
//!
//! * a hyperplane section of an autonomous flow, on the Hopf normal form
//!   `r' = r (mu - r^2)`, `theta' = 1 + b r^2`: the limit cycle `r = sqrt(mu)` crosses
//!   `y = 0` (rising) at `x = sqrt(mu)`, period `T = 2 pi / (1 + b mu)`, non-trivial
//!   multiplier `exp(-2 mu T)`;
//! * a Neimark-Sacker point: the harmonically forced linear oscillator
//!   `x'' + 2 zeta x' + x = cos(omega t)` has the multipliers
//!   `exp((-zeta +- i sqrt(1 - zeta^2)) 2 pi / omega)`, a complex pair that crosses the
//!   unit circle at `zeta = 0`.

use continuation::continuation::continue_branch;
use continuation::problems::ShawHolmes;
use continuation::shooting::multipliers;
use continuation::{BifurcationKind, ContSettings, Family, Section, ShootSettings, find_orbit};
use integrator::{Direction, EventAction, HybridSystem, TangentSystem};
use std::f64::consts::PI;

/// The Hopf normal form in Cartesian coordinates.
#[derive(Clone)]
struct Hopf {
    mu: f64,
    b: f64,
}

impl HybridSystem for Hopf {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, s: &[f64], dx: &mut [f64]) {
        let (x, y) = (s[0], s[1]);
        let r2 = x * x + y * y;
        dx[0] = x * (self.mu - r2) - y * (1.0 + self.b * r2);
        dx[1] = y * (self.mu - r2) + x * (1.0 + self.b * r2);
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for Hopf {
    fn jvp(&self, _t: f64, s: &[f64], v: &[f64], out: &mut [f64]) {
        let (x, y, mu, b) = (s[0], s[1], self.mu, self.b);
        let r2 = x * x + y * y;
        let a11 = mu - r2 - 2.0 * x * x - 2.0 * b * x * y;
        let a12 = -2.0 * x * y - 1.0 - b * r2 - 2.0 * b * y * y;
        let a21 = -2.0 * x * y + 1.0 + b * r2 + 2.0 * b * x * x;
        let a22 = mu - r2 - 2.0 * y * y + 2.0 * b * x * y;
        out[0] = a11 * v[0] + a12 * v[1];
        out[1] = a21 * v[0] + a22 * v[1];
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], _grad: &mut [f64]) {}
}

#[test]
fn hyperplane_section_of_a_limit_cycle() {
    let section = Section::Hyperplane {
        normal: vec![0.0, 1.0],
        offset: 0.0,
        direction: Direction::Rising,
    };
    for &(mu, b) in &[(0.5, 0.0), (0.3, 0.7), (1.2, -0.2)] {
        let sys = Hopf { mu, b };
        let orbit = find_orbit(
            &sys,
            &section,
            &[0.8 * mu.sqrt(), 0.0],
            &ShootSettings::default(),
        )
        .unwrap();
        let period = 2.0 * PI / (1.0 + b * mu);
        let m = multipliers(&section, &orbit.ret.dp, 2).unwrap();
        let exact = (-2.0 * mu * period).exp();
        println!(
            "mu={mu} b={b}: x = {:.14} (exact {:.14}), T = {:.14} (exact {period:.14}), multiplier {:.6e} (exact {exact:.6e})",
            orbit.x[0],
            mu.sqrt(),
            orbit.period,
            m[0].0
        );
        assert!((orbit.x[0] - mu.sqrt()).abs() < 1e-10);
        assert!(orbit.x[1].abs() < 1e-12);
        assert!((orbit.period - period).abs() < 1e-10);
        assert_eq!(m.len(), 1);
        assert!((m[0].0 - exact).abs() < 1e-8 * exact.max(1e-3) && m[0].1 == 0.0);
    }
}

/// The forced oscillator with the stop out of reach, in the damping ratio.
struct InZeta;

const OMEGA: f64 = 1.7;

impl Family for InZeta {
    type System = ShawHolmes;
    fn build(&self, p: f64) -> ShawHolmes {
        ShawHolmes::new(p, OMEGA, 0.8, 1e3)
    }
}

#[test]
fn neimark_sacker_at_zero_damping() {
    let section = ShawHolmes::section();
    let z0 = 0.05;
    let (x0, _) = InZeta.build(z0).free_flight();
    let set = ContSettings {
        h0: 0.01,
        h_max: 0.02,
        steps: 20,
        p_min: -0.05,
        ..ContSettings::default()
    };
    let br = continue_branch(&InZeta, &section, &x0, z0, -1.0, &set).unwrap();
    let ns: Vec<_> = br
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::NeimarkSacker)
        .collect();
    assert_eq!(ns.len(), 1, "one Neimark-Sacker point");
    let pt = &ns[0].point;
    let t = 2.0 * PI / OMEGA;
    let arg = t.rem_euclid(2.0 * PI);
    let arg = if arg > PI { 2.0 * PI - arg } else { arg };
    let m = pt.multipliers[0];
    println!(
        "NS at zeta = {:.3e} (exact 0); multipliers {:?}, modulus {:.3e} - 1, argument {:.12} (exact +-{arg:.12})",
        pt.p,
        pt.multipliers,
        m.0.hypot(m.1) - 1.0,
        m.1.atan2(m.0)
    );
    assert!(pt.p.abs() < 1e-10);
    for m in &pt.multipliers {
        assert!((m.0.hypot(m.1) - 1.0).abs() < 1e-9);
        assert!((m.1.atan2(m.0).abs() - arg).abs() < 1e-9);
    }
    // Every branch point: the closed-form multipliers.
    for p in &br.points {
        let modulus = (-p.p * t).exp();
        let arg = (1.0 - p.p * p.p).sqrt() * t;
        let (re, im) = (modulus * arg.cos(), modulus * arg.sin().abs());
        let m = p.multipliers[0];
        assert!(
            (m.0 - re).abs() < 1e-9 && (m.1.abs() - im).abs() < 1e-9,
            "{p:?}"
        );
    }
}
