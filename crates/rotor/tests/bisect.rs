//! The threshold bisection (`rotor::bisect`) against a threshold known exactly.

use rotor::bisect::{Midpoint, bisect};

/// The threshold of these tests.
const THRESHOLD: f64 = std::f64::consts::SQRT_2;

/// A run at `x`: below the threshold is `lo`'s side; what it gives is `x` itself.
fn probe(x: f64) -> Result<(bool, f64), String> {
    Ok((x < THRESHOLD, x))
}

#[test]
fn an_arithmetic_bisection_brackets_the_threshold_to_the_tolerance() {
    let tol = 1e-9;
    let mut runs = 0;
    let ((lo, at_lo), (hi, at_hi)) = bisect(
        (1.0, 1.0),
        (2.0, 2.0),
        Midpoint::Arithmetic,
        |k, lo, hi| {
            runs = k;
            hi - lo < tol
        },
        probe,
    )
    .unwrap();
    assert!(lo < THRESHOLD && THRESHOLD <= hi, "[{lo}, {hi}]");
    assert!(hi - lo < tol);
    // Each end carries what its own run gave.
    assert_eq!((at_lo, at_hi), (lo, hi));
    // The width halves with each run: ceil(log2(1 / tol)) runs.
    assert_eq!(runs, (1.0 / tol).log2().ceil() as usize);
}

#[test]
fn a_geometric_bisection_halves_the_log_width() {
    let ((lo, _), (hi, _)) = bisect(
        (1.0, 0.0),
        (16.0, 0.0),
        Midpoint::Geometric,
        |k, _, _| k >= 10,
        probe,
    )
    .unwrap();
    assert!(lo < THRESHOLD && THRESHOLD <= hi, "[{lo}, {hi}]");
    let expected = 16f64.ln() / 1024.0;
    assert!(((hi / lo).ln() - expected).abs() < 1e-12 * expected.max(1.0));
}

#[test]
fn an_error_of_a_run_ends_the_bisection() {
    let mut calls = 0;
    let r = bisect(
        (1.0, ()),
        (2.0, ()),
        Midpoint::Arithmetic,
        |_, _, _| false,
        |x| {
            calls += 1;
            if calls == 3 {
                Err(format!("failed at {x}"))
            } else {
                Ok((x < THRESHOLD, ()))
            }
        },
    );
    // 1.5 (above), 1.25 (below), then 1.375 fails.
    assert_eq!(r.unwrap_err(), "failed at 1.375");
    assert_eq!(calls, 3);
}
