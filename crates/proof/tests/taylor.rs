//! The validated Taylor integrator against closed forms.
//!
//! Oracles: the harmonic oscillator `x'' = −x`, whose flow is the rotation
//! `(x, y) ↦ (x cos t + y sin t, −x sin t + y cos t)`, evaluated by astro-float at 512
//! bits; the pendulum `θ'' = −sin θ`, whose energy `ω²/2 − cos θ` is conserved and whose
//! period from rest at `θ₀` is `4K(sin(θ₀/2)) = 2π / AGM(1, cos(θ₀/2))` (the complete
//! elliptic integral by the arithmetic-geometric mean, at 512 bits); after exactly one
//! period the state is back at `(θ₀, 0)`.

use astro_float::{BigFloat, Consts};
use proof::Interval;
use proof::taylor::{C1Set, Integrator, Scalar, VectorField};

mod common;
use common::{P, RM, big, contains_big};

struct Harmonic;

impl VectorField for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn eval<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        vec![u[1].clone(), -u[0].clone()]
    }
}

struct Pendulum;

impl VectorField for Pendulum {
    fn dim(&self) -> usize {
        2
    }
    fn eval<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        vec![u[1].clone(), -u[0].sin()]
    }
}

fn integrator() -> Integrator {
    Integrator {
        order: 20,
        h: 0.125,
        h_min: 1.0 / 1024.0,
    }
}

fn widths(x: &[Interval]) -> Vec<f64> {
    x.iter().map(|v| v.width()).collect()
}

#[test]
fn harmonic_oscillator_encloses_the_rotation() {
    let mut cc = Consts::new().expect("constants");
    let r = 1e-6;
    let x0 = [
        Interval::new(1.0 - r, 1.0 + r).expect("box"),
        Interval::new(-r, r).expect("box"),
    ];
    let integ = integrator();
    for t in [10.0, 100.0] {
        // The point (1, 0) and the box around it.
        let point = integ
            .integrate(
                &Harmonic,
                &C1Set::from_box(&[Interval::ONE, Interval::ZERO], false),
                t,
            )
            .expect("validated integration");
        let boxed = integ
            .integrate(&Harmonic, &C1Set::from_box(&x0, false), t)
            .expect("validated integration");
        assert_eq!(
            (point.t.lo(), point.t.hi()),
            (t, t),
            "dyadic steps land on t"
        );
        let (c, s) = (big(t).cos(P, RM, &mut cc), big(t).sin(P, RM, &mut cc));
        let xp = point.hull();
        assert!(
            contains_big(xp[0], &c),
            "x({t}) = {:?} misses cos {t}",
            xp[0]
        );
        assert!(
            contains_big(xp[1], &s.neg()),
            "y({t}) = {:?} misses -sin {t}",
            xp[1]
        );
        let xb = boxed.hull();
        for (a, b) in [
            (1.0 - r, -r),
            (1.0 - r, r),
            (1.0 + r, -r),
            (1.0 + r, r),
            (1.0, 0.0),
        ] {
            let xe = big(a).mul(&c, P, RM).add(&big(b).mul(&s, P, RM), P, RM);
            let ye = big(b).mul(&c, P, RM).sub(&big(a).mul(&s, P, RM), P, RM);
            assert!(
                contains_big(xb[0], &xe),
                "x({t}) = {:?} misses the corner ({a}, {b})",
                xb[0]
            );
            assert!(
                contains_big(xb[1], &ye),
                "y({t}) = {:?} misses the corner ({a}, {b})",
                xb[1]
            );
        }
        println!(
            "harmonic T = {t}: point widths {:?}, box (radius {r:e}) widths {:?}",
            widths(&xp),
            widths(&xb)
        );
        // Lohner's method: the box's hull stays within a small factor of the exact
        // image's hull (the rotated square, width ≤ 2√2 r), with no exponential wrapping.
        assert!(xb.iter().all(|v| v.width() < 4.0 * r), "wrapping: {xb:?}");
    }
}

/// The pendulum's period from rest at `θ₀`: `2π / AGM(1, cos(θ₀/2))` at 512 bits.
fn pendulum_period(theta0: f64, cc: &mut Consts) -> BigFloat {
    let two = BigFloat::from_i64(2, P);
    let mut a = BigFloat::from_i64(1, P);
    let mut b = big(theta0).div(&two, P, RM).cos(P, RM, cc);
    for _ in 0..40 {
        let an = a.add(&b, P, RM).div(&two, P, RM);
        let bn = a.mul(&b, P, RM).sqrt(P, RM);
        a = an;
        b = bn;
    }
    cc.pi(P, RM).mul(&two, P, RM).div(&a, P, RM)
}

#[test]
fn pendulum_conserves_energy_and_returns_after_the_elliptic_period() {
    let mut cc = Consts::new().expect("constants");
    let theta0 = 1.0;
    let start = C1Set::from_box(&[Interval::point(theta0), Interval::ZERO], false);
    let energy = |x: &[Interval]| x[1].sqr() * 0.5 - x[0].cos();
    let e0 = energy(&[Interval::point(theta0), Interval::ZERO]);
    let integ = integrator();
    for t in [10.0, 100.0] {
        let end = integ
            .integrate(&Pendulum, &start, t)
            .expect("validated integration");
        let x = end.hull();
        let e = energy(&x);
        assert!(
            e.intersect(e0).is_some(),
            "energy at T = {t}: {e:?} excludes the initial {e0:?}"
        );
        println!(
            "pendulum T = {t}: widths {:?}, energy enclosure width {:e}",
            widths(&x),
            e.width()
        );
    }
    // One period: integrate to the dyadic time below it, then enclose the state at the
    // exact period inside the last step.
    let period = pendulum_period(theta0, &mut cc);
    let approx = 2.0 * std::f64::consts::PI / {
        let (mut a, mut b) = (1.0_f64, (theta0 / 2.0).cos());
        for _ in 0..10 {
            (a, b) = (0.5 * (a + b), (a * b).sqrt());
        }
        a
    };
    let (lo, hi) = (approx.next_down().next_down(), approx.next_up().next_up());
    assert!(
        big(lo).cmp(&period).is_some_and(|c| c < 0) && big(hi).cmp(&period).is_some_and(|c| c > 0),
        "the f64 bracket [{lo}, {hi}] misses the period"
    );
    let t0 = (lo * 8.0).floor() / 8.0;
    let before = integ
        .integrate(&Pendulum, &start, t0)
        .expect("validated integration");
    let step = integ
        .step(&Pendulum, &before, 0.125)
        .expect("validated step");
    let s = Interval::new(lo, hi).expect("bracket") - t0;
    let x = step.hull_at(s).expect("the period lies in the last step");
    assert!(
        x[0].contains(theta0),
        "θ(T) = {:?} misses θ₀ = {theta0}",
        x[0]
    );
    assert!(x[1].contains(0.0), "ω(T) = {:?} misses 0", x[1]);
    println!(
        "pendulum after one period T ∈ [{lo}, {hi}]: θ {:?}, ω {:?}",
        x[0], x[1]
    );
}

#[test]
fn low_order_enclosures_carry_the_truncation_error() {
    // Order 3 with h = 1/8: the Lagrange remainder (about h⁴/4! a step) is far above the
    // rounding errors, so the closed form is contained only if it is accounted for.
    let mut cc = Consts::new().expect("constants");
    let integ = Integrator {
        order: 3,
        h: 0.125,
        h_min: 1.0 / 1024.0,
    };
    let t = 10.0;
    let end = integ
        .integrate(
            &Harmonic,
            &C1Set::from_box(&[Interval::ONE, Interval::ZERO], false),
            t,
        )
        .expect("validated integration");
    let x = end.hull();
    let (c, s) = (big(t).cos(P, RM, &mut cc), big(t).sin(P, RM, &mut cc));
    assert!(contains_big(x[0], &c), "x({t}) = {:?} misses cos {t}", x[0]);
    assert!(
        contains_big(x[1], &s.neg()),
        "y({t}) = {:?} misses -sin {t}",
        x[1]
    );
    println!("harmonic order 3, T = {t}: widths {:?}", widths(&x));
}

#[test]
fn variational_equations_enclose_the_rotation_matrix() {
    // Oracle: the derivative of the harmonic oscillator's flow is the rotation
    // [[cos t, sin t], [−sin t, cos t]] whatever the initial state.
    let mut cc = Consts::new().expect("constants");
    let integ = integrator();
    let r = 1e-6;
    let x0 = [
        Interval::new(1.0 - r, 1.0 + r).expect("box"),
        Interval::new(-r, r).expect("box"),
    ];
    for t in [10.0, 100.0] {
        let end = integ
            .integrate(&Harmonic, &C1Set::from_box(&x0, true), t)
            .expect("validated integration");
        let v = end.derivative().expect("derivative carried");
        let (c, s) = (big(t).cos(P, RM, &mut cc), big(t).sin(P, RM, &mut cc));
        let exact = [[c.clone(), s.clone()], [s.neg(), c]];
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    contains_big(v[i][j], &exact[i][j]),
                    "V({t})[{i}][{j}] = {:?} misses the rotation",
                    v[i][j]
                );
            }
        }
        let w = v.iter().flatten().map(|x| x.width()).fold(0.0, f64::max);
        println!("harmonic T = {t}: derivative enclosure, largest width {w:e}");
    }
}
