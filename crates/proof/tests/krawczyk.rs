//! The Krawczyk test and the multiplier bounds in two dimensions, on the Hénon map.
//!
//! Oracle: the Hénon map `P(x, y) = (1 − a x² + y, b x)` has the fixed points
//! `x* = (−(1 − b) ± √((1 − b)² + 4a)) / (2a)`, `y* = b x*`, with multipliers the roots of
//! `λ² + 2a x* λ − b = 0` (closed forms, evaluated here in interval arithmetic, which
//! encloses them). For `a = 1.4`, `b = 0.3` the positive fixed point is a saddle with
//! `|λ| ≈ 1.92`: every valid bound on the spectral radius must exceed it.

use proof::Interval;
use proof::krawczyk::{gershgorin, krawczyk_fixed_point, spectral_radius_bound};

fn henon(x: &[Interval], a: Interval, b: Interval) -> Vec<Interval> {
    vec![Interval::ONE - a * x[0].sqr() + x[1], b * x[0]]
}

fn henon_derivative(x: &[Interval], a: Interval, b: Interval) -> Vec<Vec<Interval>> {
    vec![
        vec![-(a * x[0] * 2.0), Interval::ONE],
        vec![b, Interval::ZERO],
    ]
}

#[test]
fn henon_fixed_point_is_proved_and_a_shifted_box_is_not() {
    let (a, b) = (Interval::point(1.4), Interval::point(0.3));
    let one_b = Interval::ONE - b;
    let xs = (-one_b + (one_b.sqr() + a * 4.0).sqrt()) / (a * 2.0);
    let ys = b * xs;
    let r = 1e-6;
    let boxed = |cx: f64, cy: f64| {
        vec![
            Interval::new(cx - r, cx + r).expect("box"),
            Interval::new(cy - r, cy + r).expect("box"),
        ]
    };
    let (cx, cy) = (xs.mid() + 0.3 * r, ys.mid() - 0.2 * r);
    let x = boxed(cx, cy);
    let m: Vec<Interval> = x.iter().map(|v| Interval::point(v.mid())).collect();
    let k = krawczyk_fixed_point(&x, &henon(&m, a, b), &henon_derivative(&x, a, b));
    println!("Hénon: K = {:?}, proved {}", k.k, k.proved);
    assert!(
        k.proved,
        "Krawczyk failed on the Hénon fixed point: K = {:?}",
        k.k
    );
    assert!(
        k.k[0].intersect(xs).is_some() && k.k[1].intersect(ys).is_some(),
        "K = {:?} misses the closed form ({xs:?}, {ys:?})",
        k.k
    );
    // The multipliers: the closed form's largest |λ| lies below the bound.
    let dp = henon_derivative(&x, a, b);
    let ax = a * xs;
    let lam = -ax - (ax.sqr() + b).sqrt();
    let bound = spectral_radius_bound(&dp);
    println!(
        "Hénon: |λ| ∈ {:?}, spectral radius bound {bound}",
        lam.abs()
    );
    assert!(
        bound >= lam.abs().hi(),
        "bound {bound} below |λ| = {:?}",
        lam.abs()
    );
    assert_eq!(gershgorin(&dp).len(), 2);
    // Shifted by 100 radii: no fixed point there, nothing proved.
    let x2 = boxed(cx + 100.0 * r, cy);
    let m2: Vec<Interval> = x2.iter().map(|v| Interval::point(v.mid())).collect();
    let k2 = krawczyk_fixed_point(&x2, &henon(&m2, a, b), &henon_derivative(&x2, a, b));
    assert!(
        !k2.proved,
        "a box without a fixed point was 'proved': K = {:?}",
        k2.k
    );
}
