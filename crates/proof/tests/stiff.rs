//! The validated integrator on a stiff linear oscillator, against its closed form.
//!
//! Oracle: `x'' = −ω² x` with `ω = 32` (a spring as stiff as a pin's, `kp = 1024`) beside
//! `y'' = −y`, whose flow is `Φ(t) = diag(R_ω(t), R_1(t))`,
//! `R_ω(t) = [[cos ωt, sin ωt / ω], [−ω sin ωt, cos ωt]]` (evaluated by astro-float at 512
//! bits). A box `x₀ ± r` maps onto the parallelepiped `Φ(t) x₀ + Φ(t) [−r, r]⁴`, whose
//! interval hull has the radius `Σⱼ |Φᵢⱼ| rⱼ` in coordinate `i` (the true spread). The
//! enclosure must contain the image of every corner of the box, and its radius must stay
//! within a stated factor of the true spread; likewise the derivative started on an
//! interval matrix `V₀` (as after a switching) must contain `Φ(t) V₀` for the corners of
//! `V₀` and stay within a factor of the spread `Σₖ |Φᵢₖ| rad V₀ₖⱼ`. In this basis the
//! rotation of the stiff spring is far from orthogonal (`R_ω` has condition number `ω²`),
//! which is what makes a plain Lohner set `c + B r` wrap over many short steps.

use astro_float::{BigFloat, Consts};
use proof::Interval;
use proof::taylor::lohner::LohnerSet;
use proof::taylor::{C1Set, Integrator, Scalar, VectorField};

mod common;
use common::{P, RM, big, contains_big};

/// `ω² = 1024`.
const W: f64 = 32.0;

struct Stiff;

impl VectorField for Stiff {
    fn dim(&self) -> usize {
        4
    }
    fn eval<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        vec![
            u[1].clone(),
            -u[0].scale(Interval::point(W * W)),
            u[3].clone(),
            -u[2].clone(),
        ]
    }
}

fn integrator() -> Integrator {
    Integrator {
        order: 16,
        h: 0.03125,
        h_min: 0.03125 / 1024.0,
    }
}

/// `Φ(t)` at 512 bits.
fn flow(t: f64, cc: &mut Consts) -> Vec<Vec<BigFloat>> {
    let wt = big(W * t);
    let (cw, sw) = (wt.cos(P, RM, cc), wt.sin(P, RM, cc));
    let (c1, s1) = (big(t).cos(P, RM, cc), big(t).sin(P, RM, cc));
    let z = big(0.0);
    vec![
        vec![cw.clone(), sw.div(&big(W), P, RM), z.clone(), z.clone()],
        vec![sw.mul(&big(-W), P, RM), cw, z.clone(), z.clone()],
        vec![z.clone(), z.clone(), c1.clone(), s1.clone()],
        vec![z.clone(), z, s1.neg(), c1],
    ]
}

/// `Φ x` at 512 bits.
fn apply(phi: &[Vec<BigFloat>], x: &[f64]) -> Vec<BigFloat> {
    phi.iter()
        .map(|row| {
            row.iter().zip(x).fold(big(0.0), |s, (p, &xj)| {
                s.add(&p.mul(&big(xj), P, RM), P, RM)
            })
        })
        .collect()
}

/// `Σⱼ |Φᵢⱼ| rⱼ` (the true spread, in floating point: only its ratio is asserted).
fn spread(phi: &[Vec<BigFloat>], r: &[f64]) -> Vec<f64> {
    let f = |b: &BigFloat| -> f64 { b.to_string().parse::<f64>().unwrap_or(f64::NAN).abs() };
    phi.iter()
        .map(|row| row.iter().zip(r).map(|(p, &rj)| f(p) * rj).sum())
        .collect()
}

/// The sixteen corners of `c ± r`.
fn corners(c: &[f64], r: f64) -> Vec<Vec<f64>> {
    (0..16)
        .map(|k: usize| {
            (0..4)
                .map(|i| if k >> i & 1 == 1 { c[i] + r } else { c[i] - r })
                .collect()
        })
        .collect()
}

#[test]
fn a_box_through_a_stiff_spring_stays_within_a_small_factor_of_its_true_spread() {
    let mut cc = Consts::new().expect("constants");
    let r = 1e-6;
    let c = [1e-2, 0.3, 1.0, -0.5];
    let x0: Vec<Interval> = c
        .iter()
        .map(|&ci| Interval::point(ci) + Interval::symmetric(r))
        .collect();
    let integ = integrator();
    let t = 1.0;
    let end = integ
        .integrate(&Stiff, &C1Set::from_box(&x0, false), t)
        .expect("validated integration");
    assert_eq!((end.t.lo(), end.t.hi()), (t, t), "dyadic steps land on t");
    let phi = flow(t, &mut cc);
    let xb = end.hull();
    for corner in corners(&c, r).into_iter().chain([c.to_vec()]) {
        let exact = apply(&phi, &corner);
        for i in 0..4 {
            assert!(
                contains_big(xb[i], &exact[i]),
                "x({t})[{i}] = {:?} misses the corner {corner:?}",
                xb[i]
            );
        }
    }
    let true_rad = spread(&phi, &[r; 4]);
    let ratio: Vec<f64> = xb.iter().zip(&true_rad).map(|(x, s)| x.rad() / s).collect();
    println!("stiff spring, T = {t}: enclosure radius / true spread {ratio:?}");
    // The linear image C r₀ of the box is carried exactly; only rounding and the
    // remainders wrap.
    for (i, q) in ratio.iter().enumerate() {
        assert!(
            *q < 1.05,
            "coordinate {i}: radius {q} times the true spread"
        );
    }
}

#[test]
fn a_boxed_derivative_through_a_stiff_spring_stays_within_a_small_factor_of_its_spread() {
    let mut cc = Consts::new().expect("constants");
    let w0 = 1e-3;
    let x0: Vec<Interval> = [1e-2, 0.3, 1.0, -0.5].map(Interval::point).to_vec();
    // V₀ = I + [−w₀, w₀]: the derivative just after a switching, as an interval matrix.
    let v0: Vec<Vec<Interval>> = (0..4)
        .map(|i| {
            (0..4)
                .map(|j| Interval::point(if i == j { 1.0 } else { 0.0 }) + Interval::symmetric(w0))
                .collect()
        })
        .collect();
    let mut start = C1Set::from_box(&x0, true);
    start.v = Some(LohnerSet::boxed_initial(&v0));
    let integ = integrator();
    let t = 0.25;
    let end = integ
        .integrate(&Stiff, &start, t)
        .expect("validated integration");
    let phi = flow(t, &mut cc);
    let v = end.derivative().expect("derivative carried");
    // Every member Φ V₀ is linear in V₀: its corners column by column.
    for j in 0..4 {
        let centre: Vec<f64> = (0..4).map(|i| if i == j { 1.0 } else { 0.0 }).collect();
        for corner in corners(&centre, w0).into_iter().chain([centre.clone()]) {
            let exact = apply(&phi, &corner);
            for i in 0..4 {
                assert!(
                    contains_big(v[i][j], &exact[i]),
                    "V({t})[{i}][{j}] = {:?} misses the corner {corner:?}",
                    v[i][j]
                );
            }
        }
    }
    let true_rad = spread(&phi, &[w0; 4]);
    let ratio: Vec<f64> = (0..4)
        .flat_map(|i| (0..4).map(move |j| (i, j)))
        .map(|(i, j)| v[i][j].rad() / true_rad[i])
        .collect();
    let worst = ratio.iter().copied().fold(0.0, f64::max);
    println!("stiff spring, T = {t}: derivative radius / true spread, worst {worst}");
    // The box V₀ − mid V₀ is carried by its linear image: no wrapping over the 1,024
    // steps that h ‖Df‖∞ < 1/2 allows.
    assert!(
        worst < 1.05,
        "derivative radius {worst} times the true spread"
    );
}
