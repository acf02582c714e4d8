//! Enclosures of `sin` and `cos`:
//!
//! ```text
//! sin y = Σ_{j=0}^{N} (−1)^j y^{2j+1}/(2j+1)! + R_s,   |R_s| ≤ |y|^{2N+3}/(2N+3)!,
//! cos y = Σ_{j=0}^{N} (−1)^j y^{2j}/(2j)!     + R_c,   |R_c| ≤ |y|^{2N+2}/(2N+2)!,
//! sin x = (sin y, cos y, −sin y, −cos y)[k mod 4],   y = x − k π/2.
//! ```
//!
//! Why each bound holds:
//!
//! - **π/2.** `π/2 = P₁ + P₂ + τ` with `P₁ + P₂ = f64::consts::FRAC_PI_2` split exactly
//!   (`P₁` keeps the top 33 bits of the significand, `P₂` the rest, both floating point
//!   numbers), and the tail `τ = π/2 − FRAC_PI_2 ∈ [6.1232339957367e-17, 6.1232339957368e-17]`
//!   from the decimal expansion of π (`π = 3.14159265358979323846264338327950…`,
//!   `FRAC_PI_2 = 1.5707963267948965579989817342720925807952880859375` exactly), stored
//!   as an interval whose endpoints are widened by one ulp past the decimal bounds. The
//!   reduction `y = ((x − kP₁) − kP₂) − kτ` is done in outward-rounded interval arithmetic
//!   with `k` an integer-valued float, so `y` encloses `x − kπ/2` whatever `k` is (the
//!   split only makes it tight: `kP₁` is exact for `|k| < 2²⁰`).
//! - **Taylor.** The polynomials have a zero coefficient of degree `2N+2` (sin) and `2N+1`
//!   (cos), so Lagrange's remainder is that of the next degree, `f^{(n)}(ξ) yⁿ/n!` with
//!   `|f^{(n)}| ≤ 1`. The coefficients `1/n!` are enclosed by outward-rounded division of
//!   `[1,1]` by the exact integers `1, …, n`, the polynomial is evaluated by interval
//!   Horner, the remainder bound by interval powers; every step is an enclosure.
//! - **Intervals.** For a non-degenerate `X = [a, b]` the image is the hull of `sin a`,
//!   `sin b` and the extreme values `±1` at the critical points `x = nπ/2` (odd `n` for
//!   sin, even `n` for cos) inside `X`; between critical points the function is monotone.
//!   A critical point `nπ/2 ∈ X` implies `n ∈ X ÷ [π/2]` (interval division by the
//!   enclosure of π/2), so checking the integers of that enclosure never misses one. An
//!   interval of width ≥ 6.25 (< 2π), a non-finite one, or one whose reduction index
//!   exceeds `2⁵²`, gets `[−1, 1]`, which is always valid.

use std::sync::OnceLock;

use super::arith::{Interval, down, up};

/// Number of terms after the first in the Taylor polynomials (`N` above).
const N: usize = 13;

/// `1/n!` for `n = 0, …, 2N+3`, each an outward-rounded enclosure.
fn inv_fact() -> &'static [Interval] {
    static T: OnceLock<Vec<Interval>> = OnceLock::new();
    T.get_or_init(|| {
        let mut v = vec![Interval::ONE];
        for n in 1..=(2 * N + 3) {
            let prev = v[n - 1];
            v.push(prev / Interval::point(n as f64));
        }
        v
    })
}

/// The split `(P₁, P₂)` of `FRAC_PI_2` and the enclosure of the tail `π/2 − FRAC_PI_2`.
fn pi_half_parts() -> (f64, f64, Interval) {
    let p = std::f64::consts::FRAC_PI_2;
    let p1 = f64::from_bits(p.to_bits() & !((1u64 << 20) - 1));
    let p2 = p - p1; // exact: the low 20 bits of the significand.
    let tail = Interval::unchecked(down(6.1232339957367e-17), up(6.1232339957368e-17));
    (p1, p2, tail)
}

/// An enclosure of π/2, one ulp wide: `[FRAC_PI_2, up(FRAC_PI_2)]`, since the tail
/// `π/2 − FRAC_PI_2` is positive and below `6.2e-17`, less than the ulp `2.2e-16`.
pub fn pi_half() -> Interval {
    let p = std::f64::consts::FRAC_PI_2;
    let (_, _, tail) = pi_half_parts();
    debug_assert!(tail.lo() > 0.0 && p + tail.hi() < up(p));
    Interval::unchecked(p, up(p))
}

/// An enclosure of π, one ulp wide: `[PI, up(PI)]` (`PI = 2 FRAC_PI_2` exactly and
/// `π − PI = 2 (π/2 − FRAC_PI_2) ∈ (0, 1.3e-16)`, less than the ulp `4.4e-16`).
pub fn pi() -> Interval {
    let p = std::f64::consts::PI;
    Interval::unchecked(p, up(p))
}

/// `sin y` on the reduced argument by the Taylor polynomial and its remainder.
fn sin_taylor(y: Interval) -> Interval {
    let f = inv_fact();
    let y2 = y.sqr();
    let coef = |j: usize| {
        if j.is_multiple_of(2) {
            f[2 * j + 1]
        } else {
            -f[2 * j + 1]
        }
    };
    let mut p = coef(N);
    for j in (0..N).rev() {
        p = coef(j) + y2 * p;
    }
    let r = Interval::point(y.mag()).powi((2 * N + 3) as u32) * f[2 * N + 3];
    y * p + Interval::symmetric(r.hi())
}

/// `cos y` on the reduced argument by the Taylor polynomial and its remainder.
fn cos_taylor(y: Interval) -> Interval {
    let f = inv_fact();
    let y2 = y.sqr();
    let coef = |j: usize| {
        if j.is_multiple_of(2) {
            f[2 * j]
        } else {
            -f[2 * j]
        }
    };
    let mut p = coef(N);
    for j in (0..N).rev() {
        p = coef(j) + y2 * p;
    }
    let r = Interval::point(y.mag()).powi((2 * N + 2) as u32) * f[2 * N + 2];
    p + Interval::symmetric(r.hi())
}

/// `(k mod 4, y)` with `y ∋ x − kπ/2` for all `x ∈ X`; `None` when `X` is too wide or too
/// large for a useful reduction.
fn reduce(x: Interval) -> Option<(u8, Interval)> {
    if !(x.lo().is_finite() && x.hi().is_finite()) {
        return None;
    }
    let k = (x.mid() / std::f64::consts::FRAC_PI_2).round();
    if k.abs() >= 4_503_599_627_370_496.0 {
        return None;
    }
    let (p1, p2, tail) = pi_half_parts();
    let ki = Interval::point(k);
    let y = ((x - ki * p1) - ki * p2) - ki * tail;
    if y.rad() > 1.0 {
        return None;
    }
    Some((k.rem_euclid(4.0) as u8, y))
}

/// Which function: `sin` (`phase = 0`) or `cos` (`phase = 1`), as `sin(x + phase·π/2)`.
fn eval_point(x: Interval, phase: u8) -> Interval {
    match reduce(x) {
        None => Interval::unchecked(-1.0, 1.0),
        Some((q, y)) => {
            let r = match (q + phase) % 4 {
                0 => sin_taylor(y),
                1 => cos_taylor(y),
                2 => -sin_taylor(y),
                _ => -cos_taylor(y),
            };
            clamp_unit(r)
        }
    }
}

fn clamp_unit(r: Interval) -> Interval {
    r.intersect(Interval::unchecked(-1.0, 1.0))
        .unwrap_or(Interval::unchecked(-1.0, 1.0))
}

/// `sin(x + phase·π/2)` over an interval: endpoints and the extrema inside.
fn eval(x: Interval, phase: u8) -> Interval {
    let unit = Interval::unchecked(-1.0, 1.0);
    if !(x.lo().is_finite() && x.hi().is_finite()) || x.hi() - x.lo() >= 6.25 {
        return unit;
    }
    if x.lo() == x.hi() {
        return eval_point(x, phase);
    }
    let mut r =
        eval_point(Interval::point(x.lo()), phase).hull(eval_point(Interval::point(x.hi()), phase));
    // Critical points of sin(x + phase π/2): x = nπ/2 with n + phase odd; the value there
    // is +1 for n + phase ≡ 1 (mod 4) and −1 for n + phase ≡ 3 (mod 4).
    let t = x / pi_half();
    let (n0, n1) = (t.lo().ceil(), t.hi().floor());
    if !(n0.abs() < 4.5e15 && n1.abs() < 4.5e15) || n1 - n0 > 8.0 {
        return unit;
    }
    let mut n = n0;
    while n <= n1 {
        match ((n.rem_euclid(4.0) as u8) + phase) % 4 {
            1 => r = r.hull(Interval::ONE),
            3 => r = r.hull(-Interval::ONE),
            _ => {}
        }
        n += 1.0;
    }
    clamp_unit(r)
}

impl Interval {
    /// An enclosure of `{sin x : x ∈ X}` (see the module docs for why it holds).
    pub fn sin(self) -> Interval {
        eval(self, 0)
    }

    /// An enclosure of `{cos x : x ∈ X}` (see the module docs for why it holds).
    pub fn cos(self) -> Interval {
        eval(self, 1)
    }
}
