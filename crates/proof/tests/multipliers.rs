//! The multipliers' bound after a similarity (`krawczyk::similarity_spectral_bound`)
//! against matrices of known spectra.
//!
//! Oracle: `A = S D S⁻¹` with `D` block-diagonal, its blocks `[[a, b], [−b, a]]` (the pair
//! `a ± ib`, modulus `√(a² + b²)`, chosen with `a² + b²` a square: `(0.54, 0.72)` has
//! modulus `0.9`, `(0.606, 0.808)` modulus `1.01`) and real entries, and `S = I + N`,
//! `N` strictly upper triangular with dyadic entries, so that `S⁻¹ = Σ_{k<5} (−N)ᵏ` is
//! exact; `A` is enclosed in interval arithmetic and widened by `±w`. Its spectral radius
//! is the largest modulus in `D` (enclosed in interval arithmetic), and every member of
//! the widened matrix has its spectrum within the bound: a valid bound is never below the
//! largest modulus, and a matrix with a multiplier of modulus `1.01` is never shown
//! inside the unit circle. Sampled members' spectral radii (nalgebra's eigenvalues) must
//! not exceed the bound either.

use nalgebra::DMatrix;
use proof::Interval;
use proof::krawczyk::{similarity_spectral_bound, spectral_radius_bound};
use proof::matrix::{IMat, Mat};

const N: usize = 5;

/// A spectrum: the pairs `(a, b)` of the blocks `[[a, b], [−b, a]]`, then the real entries.
type Spectrum = (&'static [(f64, f64)], &'static [f64]);

/// `S = I + N` with a strictly upper triangular dyadic `N`, and its exact inverse.
fn unipotent() -> (Mat, Mat) {
    let mut s = vec![vec![0.0; N]; N];
    let vals = [1.5, -2.0, 0.75, 1.25, -0.5, 2.5, 1.0, -1.75, 0.625, 3.0];
    let mut k = 0;
    for (i, row) in s.iter_mut().enumerate() {
        row[i] = 1.0;
        for x in row.iter_mut().skip(i + 1) {
            *x = vals[k];
            k += 1;
        }
    }
    // (I + N)⁻¹ = I − N + N² − N³ + N⁴ (N⁵ = 0), exact in dyadic arithmetic.
    let nn: Mat = (0..N)
        .map(|i| (0..N).map(|j| if i == j { 0.0 } else { s[i][j] }).collect())
        .collect();
    let mul = |a: &Mat, b: &Mat| -> Mat {
        (0..N)
            .map(|i| {
                (0..N)
                    .map(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum())
                    .collect()
            })
            .collect()
    };
    let mut inv: Mat = (0..N)
        .map(|i| (0..N).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    let mut p = nn.clone();
    let mut sign = -1.0;
    for _ in 1..N {
        for i in 0..N {
            for j in 0..N {
                inv[i][j] += sign * p[i][j];
            }
        }
        p = mul(&p, &nn);
        sign = -sign;
    }
    // The inverse is exact: S S⁻¹ = I in floating point without rounding.
    let id = mul(&s, &inv);
    for (i, r) in id.iter().enumerate() {
        for (j, &x) in r.iter().enumerate() {
            assert_eq!(x, if i == j { 1.0 } else { 0.0 }, "S S⁻¹ at ({i}, {j})");
        }
    }
    (s, inv)
}

/// `D`: the pairs `(a, b)` as blocks `[[a, b], [−b, a]]`, then the real entries.
fn block_diagonal(pairs: &[(f64, f64)], reals: &[f64]) -> Mat {
    let mut d = vec![vec![0.0; N]; N];
    let mut i = 0;
    for &(a, b) in pairs {
        d[i][i] = a;
        d[i][i + 1] = b;
        d[i + 1][i] = -b;
        d[i + 1][i + 1] = a;
        i += 2;
    }
    for &r in reals {
        d[i][i] = r;
        i += 1;
    }
    assert_eq!(i, N);
    d
}

/// An enclosure of `S D S⁻¹`, widened by `±w` in every entry.
fn similar(pairs: &[(f64, f64)], reals: &[f64], w: f64) -> IMat {
    let (s, inv) = unipotent();
    let d = block_diagonal(pairs, reals);
    let pt = |m: &Mat| -> IMat {
        m.iter()
            .map(|r| r.iter().map(|&x| Interval::point(x)).collect())
            .collect()
    };
    let a = proof::matrix::mat_mul(&proof::matrix::mat_mul(&pt(&s), &pt(&d)), &pt(&inv));
    a.into_iter()
        .map(|r| r.into_iter().map(|x| x + Interval::symmetric(w)).collect())
        .collect()
}

/// The largest modulus in `D`, enclosed.
fn largest_modulus(pairs: &[(f64, f64)], reals: &[f64]) -> Interval {
    let moduli = pairs
        .iter()
        .map(|&(a, b)| (Interval::point(a).sqr() + Interval::point(b).sqr()).sqrt())
        .chain(reals.iter().map(|&r| Interval::point(r).abs()));
    moduli
        .reduce(|m, x| if x.hi() > m.hi() { x } else { m })
        .expect("a modulus")
}

fn spectral_radius(m: &Mat) -> f64 {
    let a = DMatrix::from_fn(N, N, |i, j| m[i][j]);
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

#[test]
fn scaled_rotations_are_proved_inside_the_unit_circle_where_gershgorin_is_not() {
    let pairs = [(0.54, 0.72), (0.51, 0.68)];
    let reals = [0.5];
    let lambda = largest_modulus(&pairs, &reals);
    assert!(lambda.contains(0.9), "the oracle's modulus {lambda}");
    let a = similar(&pairs, &reals, 1e-7);
    let gersh = spectral_radius_bound(&a);
    assert!(
        gersh >= 1.0,
        "Gershgorin alone shows {gersh} < 1: not a test"
    );
    let bound = similarity_spectral_bound(&a).expect("a bound");
    println!("largest modulus {lambda}, Gershgorin {gersh}, similarity {bound}");
    assert!(
        bound >= lambda.lo(),
        "bound {bound} below the modulus {lambda}"
    );
    assert!(
        bound < 1.0,
        "bound {bound}: not proved inside the unit circle"
    );
    // The widening 1e-7, amplified by the basis's condition number (~1e2 here) and the
    // dimension, moves the bound far less than 1e-3 above the modulus.
    assert!(
        bound <= 0.9 + 1e-3,
        "bound {bound} far above the modulus 0.9"
    );
}

#[test]
fn a_multiplier_of_modulus_1_01_is_never_shown_inside_the_unit_circle() {
    let cases: [Spectrum; 3] = [
        (&[(0.54, 0.72), (0.0, 0.3)], &[1.01]),
        (&[(0.606, 0.808), (0.51, 0.68)], &[0.5]),
        (&[(0.54, 0.72), (0.51, 0.68)], &[-1.01]),
    ];
    for (pairs, reals) in cases {
        let lambda = largest_modulus(pairs, reals);
        assert!(lambda.contains(1.01), "the oracle's modulus {lambda}");
        for w in [0.0, 1e-9, 1e-6] {
            let a = similar(pairs, reals, w);
            if let Some(bound) = similarity_spectral_bound(&a) {
                assert!(
                    bound >= lambda.lo(),
                    "pairs {pairs:?}, reals {reals:?}, w {w}: bound {bound} below {lambda}"
                );
                assert!(bound >= 1.0, "a multiplier 1.01 shown inside: {bound}");
            }
        }
    }
}

/// xorshift64*: reproducible uniform numbers in `[0, 1)`.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (r >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn sampled_members_have_their_spectral_radius_within_the_bound() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let cases: [Spectrum; 3] = [
        (&[(0.54, 0.72), (0.51, 0.68)], &[0.5]),
        (&[(0.606, 0.808), (0.0, 0.3)], &[-0.2]),
        (&[(0.1, 0.2)], &[0.9, -0.85, 0.3]),
    ];
    for (pairs, reals) in cases {
        for w in [1e-6, 1e-3, 1e-2] {
            let a = similar(pairs, reals, w);
            let Some(bound) = similarity_spectral_bound(&a) else {
                continue;
            };
            // Corners (each entry at an endpoint) and interior points.
            for sample in 0..400 {
                let m: Mat = a
                    .iter()
                    .map(|r| {
                        r.iter()
                            .map(|x| {
                                let u = rng.unit();
                                let t = if sample % 2 == 0 { u.round() } else { u };
                                x.lo() + t * (x.hi() - x.lo())
                            })
                            .collect()
                    })
                    .collect();
                let rho = spectral_radius(&m);
                // nalgebra's eigenvalues are accurate to a few ulps of the matrix's norm.
                assert!(
                    rho <= bound * (1.0 + 1e-12),
                    "pairs {pairs:?}, w {w}: member with spectral radius {rho} > bound {bound}"
                );
            }
        }
    }
}

#[test]
fn a_defective_matrix_gets_a_valid_bound_or_none() {
    let mut a: IMat = vec![vec![Interval::ZERO; N]; N];
    for (i, row) in a.iter_mut().enumerate() {
        row[i] = Interval::point(0.9);
        if i + 1 < N {
            row[i + 1] = Interval::ONE;
        }
    }
    if let Some(bound) = similarity_spectral_bound(&a) {
        assert!(bound >= 0.9, "a Jordan block of 0.9 bounded by {bound}");
    }
}
