//! The Van der Pol limit cycle (μ = 1) proved to exist by the Krawczyk test on the
//! Poincaré map of the section `x = 0` (crossed upwards, `x' = y > 0`), its period and
//! multiplier enclosed.
//!
//! Oracles: the literature period `T = 6.6632868593…` (e.g. Strogatz, *Nonlinear Dynamics
//! and Chaos*; high-precision shooting values agree to these digits): the enclosure must
//! meet `[6.6632868593, 6.6632868594]`; the multiplier of a planar periodic orbit is
//! `exp ∮ div f dt` with `div f = μ(1 − x²)`, a positive number, and the limit cycle is
//! attracting, so the enclosure must lie in `(0, 1)`; a candidate box shifted by 100
//! radii contains no fixed point, so the test must not prove one there.

use proof::Interval;
use proof::events::{Direction, Section, first_crossing};
use proof::krawczyk::{krawczyk_fixed_point, spectral_radius_bound};
use proof::taylor::{C1Set, Integrator, ProofError, Scalar, VectorField};

struct VanDerPol {
    mu: Interval,
}

impl VectorField for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn eval<S: Scalar>(&self, u: &[S]) -> Vec<S> {
        let (x, y) = (u[0].clone(), u[1].clone());
        let one = x.konst(Interval::ONE);
        vec![
            y.clone(),
            ((one - x.clone() * x.clone()) * y).scale(self.mu) - x,
        ]
    }
}

fn setup() -> (VanDerPol, Integrator, Section) {
    (
        VanDerPol { mu: Interval::ONE },
        Integrator {
            order: 16,
            h: 1.0 / 32.0,
            h_min: 1.0 / 4096.0,
        },
        Section {
            normal: vec![1.0, 0.0],
            offset: 0.0,
            direction: Direction::Increasing,
        },
    )
}

/// The return to `x = 0` from `(0, y)` for `y ∈ Y`: the time, `P(Y)` and `P'(Y)`.
fn poincare(
    y: Interval,
    variational: bool,
) -> Result<(Interval, Interval, Option<Interval>), ProofError> {
    let (f, integ, section) = setup();
    let start = C1Set::from_box(&[Interval::ZERO, y], variational);
    let c = first_crossing(&f, &integ, &start, &section, 1.0, 20.0)?;
    Ok((c.t, c.x[1], c.dp.map(|dp| dp[1][1])))
}

/// The Krawczyk test on `[y − r, y + r]`: whether proved, `K`, the period and `P'`.
fn prove(y: f64, r: f64) -> Result<(bool, Interval, Interval, Interval), ProofError> {
    let x = Interval::new(y - r, y + r).expect("box");
    let (_, pm, _) = poincare(Interval::point(x.mid()), false)?;
    let (t, _, dp) = poincare(x, true)?;
    let dp = dp.expect("derivative carried");
    let k = krawczyk_fixed_point(&[x], &[pm], &vec![vec![dp]]);
    Ok((k.proved, k.k[0], t, dp))
}

/// The candidate: a few iterations of the (contracting) map from a rough guess, midpoints
/// only; the proofs do not depend on how it was found.
fn candidate() -> f64 {
    let mut y = 2.17;
    for _ in 0..4 {
        let (_, p, _) = poincare(Interval::point(y), false).expect("return");
        y = p.mid();
    }
    y
}

#[test]
fn van_der_pol_limit_cycle_is_proved_with_its_period_and_multiplier() {
    let y = candidate();
    let r = 1e-7;
    let (proved, k, t, dp) = prove(y, r).expect("validated return map");
    println!("candidate y* = {y:.15}, box radius {r:e}");
    println!(
        "Krawczyk K = {k:?} (width {:e}), proved: {proved}",
        k.width()
    );
    println!("period ∈ {t} (width {:e})", t.width());
    println!("multiplier ∈ {dp} (width {:e})", dp.width());
    assert!(
        proved,
        "Krawczyk failed: K = {k:?} not inside the box of radius {r:e} about {y}"
    );
    let literature = Interval::new(6.6632868593, 6.6632868594).expect("interval");
    assert!(
        t.intersect(literature).is_some(),
        "period enclosure {t} misses the literature value 6.6632868593…"
    );
    assert!(
        dp.is_positive() && dp.hi() < 1.0,
        "multiplier {dp} not inside (0, 1)"
    );
    assert!(spectral_radius_bound(&vec![vec![dp]]) < 1.0);

    // The fixed point lies in K: a second, tighter proof on a box around K.
    let y2 = k.mid();
    let r2 = (k.rad() * 4.0).max(1e-10);
    let (proved2, k2, t2, _) = prove(y2, r2).expect("validated return map");
    println!(
        "second box radius {r2:e}: K = {k2:?}, proved: {proved2}, period ∈ {t2} (width {:e})",
        t2.width()
    );
    assert!(proved2, "second Krawczyk test failed on radius {r2:e}");
    assert!(
        t2.intersect(literature).is_some(),
        "period enclosure {t2} misses the literature value"
    );
}

#[test]
fn a_box_shifted_by_100_radii_is_not_proved() {
    let y = candidate();
    let r = 1e-7;
    match prove(y + 100.0 * r, r) {
        Ok((proved, k, _, _)) => {
            println!("shifted box: K = {k:?}, proved: {proved}");
            assert!(
                !proved,
                "a box without a fixed point was 'proved': K = {k:?}"
            );
        }
        Err(e) => println!("shifted box: not proved ({e})"),
    }
}
