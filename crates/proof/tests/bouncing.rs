//! Validated impacts: the bouncing ball, and a grazing section reported as an error.
//!
//! Oracles: the bouncing ball `x'' = −g`, impact at `x = 0` with `v⁺ = −e v⁻`, dropped
//! from rest at height `h₀`, has the closed-form impact times `t₁ = √(2h₀/g)`,
//! `t_{k+1} = t_k + 2 eᵏ v₁ / g`, `v₁ = √(2 g h₀)` (evaluated by astro-float at 512 bits
//! with the floating point parameters exactly), so `∂t_k/∂h₀ = t_k/(2h₀)`, and, from
//! `t₁ = (v₀ + √(v₀² + 2gh₀))/g` at `v₀ = 0`, `∂t_k/∂v₀ = 1/g` (the derivatives through
//! the impacts' saltation matrices); the harmonic oscillator started at its
//! maximum `x = 1` touches `x = 1` again tangentially after `2π`, where transversality is
//! false, so the crossing must be reported as
//! [`ProofError::Transversality`], never passed over.

use astro_float::BigFloat;
use proof::Interval;
use proof::events::{Direction, Reset, Section, first_crossing, impacts};
use proof::taylor::{C1Set, Integrator, ProofError, Scalar, VectorField};

mod common;
use common::{P, RM, big, contains_big};

struct FreeFall {
    g: f64,
}

impl VectorField for FreeFall {
    fn dim(&self) -> usize {
        2
    }
    fn eval<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        vec![u[1].clone(), u[0].konst(Interval::point(-self.g))]
    }
}

struct Bounce {
    e: f64,
}

impl Reset for Bounce {
    fn apply<S: Scalar>(&self, x: &[S]) -> Vec<S> {
        vec![x[0].clone(), x[1].scale(Interval::point(-self.e))]
    }
}

#[test]
fn bouncing_ball_impact_times_contain_the_closed_form() {
    let (g, e, h0) = (9.81, 0.75, 1.0);
    let ball = FreeFall { g };
    let integ = Integrator {
        order: 8,
        h: 1.0 / 16.0,
        h_min: 1.0 / 4096.0,
    };
    let ground = Section {
        normal: vec![1.0, 0.0],
        offset: 0.0,
        direction: Direction::Decreasing,
    };
    let start = C1Set::from_box(&[Interval::point(h0), Interval::ZERO], true);
    let n = 6;
    let hits =
        impacts(&ball, &integ, &start, &ground, &Bounce { e }, n, 10.0).expect("validated impacts");
    // The closed form.
    let two = BigFloat::from_i64(2, P);
    let t1 = two.mul(&big(h0), P, RM).div(&big(g), P, RM).sqrt(P, RM);
    let v1 = big(g).mul(&t1, P, RM);
    let mut t = t1.clone();
    let mut ek = BigFloat::from_i64(1, P);
    for (k, hit) in hits.iter().enumerate() {
        println!(
            "impact {}: t ∈ {} (width {:e}), v ∈ {}",
            k + 1,
            hit.t,
            hit.t.width(),
            hit.x[1]
        );
        assert!(
            contains_big(hit.t, &t),
            "impact {}: t ∈ {} misses the closed form",
            k + 1,
            hit.t
        );
        let vk = ek.mul(&v1, P, RM).neg();
        assert!(
            contains_big(hit.x[1], &vk),
            "impact {}: v ∈ {} misses -e^k v1",
            k + 1,
            hit.x[1]
        );
        let dt = hit.dt.as_ref().expect("derivative carried");
        let dth = t.div(&big(2.0 * h0), P, RM);
        let dtv = BigFloat::from_i64(1, P).div(&big(g), P, RM);
        assert!(
            contains_big(dt[0], &dth),
            "impact {}: dt/dh0 ∈ {} misses t_k/(2 h0)",
            k + 1,
            dt[0]
        );
        assert!(
            contains_big(dt[1], &dtv),
            "impact {}: dt/dv0 ∈ {} misses 1/g",
            k + 1,
            dt[1]
        );
        println!("   dt/dh0 ∈ {} dt/dv0 ∈ {}", dt[0], dt[1]);
        ek = ek.mul(&big(e), P, RM);
        t = t.add(
            &two.mul(&ek, P, RM).mul(&v1, P, RM).div(&big(g), P, RM),
            P,
            RM,
        );
    }
    assert_eq!(hits.len(), n);
}

struct Harmonic;

impl VectorField for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn eval<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        vec![u[1].clone(), -u[0].clone()]
    }
}

#[test]
fn a_grazing_section_is_reported_not_passed_over() {
    let integ = Integrator {
        order: 16,
        h: 1.0 / 8.0,
        h_min: 1.0 / 1024.0,
    };
    let top = Section {
        normal: vec![1.0, 0.0],
        offset: 1.0,
        direction: Direction::Increasing,
    };
    let start = C1Set::from_box(&[Interval::ONE, Interval::ZERO], false);
    let r = first_crossing(&Harmonic, &integ, &start, &top, 1.0, 10.0);
    match r {
        Err(ProofError::Transversality { t, dg }) => {
            println!("grazing reported at t ∈ {t}, g' f ∈ {dg}");
            assert!(
                t.lo() <= 2.0 * std::f64::consts::PI + 0.2
                    && t.hi() >= 2.0 * std::f64::consts::PI - 0.2
            );
        }
        other => panic!("grazing not reported: {other:?}"),
    }
}
