//! Outward-rounded arithmetic: for `X = [a, b]`, `Y = [c, d]` and `∘ ∈ {+, −, ×, ÷}`,
//!
//! ```text
//! X ∘ Y ⊆ [down(min E), up(max E)],   E = {fl(a∘c), fl(a∘d), fl(b∘c), fl(b∘d)},
//! ```
//!
//! where `fl` is the correctly rounded (round-to-nearest) IEEE 754 operation and
//! `down = f64::next_down`, `up = f64::next_up`.
//!
//! Why the bound holds: IEEE 754 (and Rust, which forbids changing the rounding mode and
//! guarantees the correctly rounded result for `+ − × ÷` and `sqrt`) returns the floating
//! point number nearest to the exact result `r`. Let `q = fl(r)`. If `q` is finite, `r`
//! lies within half a spacing of the floating point grid around `q` (at a binade boundary
//! `q = 2^k`, within half of the smaller spacing below it), so `down(q) < r < up(q)` unless
//! `r = q`. Gradual underflow keeps this on the subnormal grid (`up(0)` is the least
//! subnormal). If `q = +∞`, `r` exceeds `f64::MAX`, which is `down(+∞)`; symmetrically for
//! `−∞`. Real `x ∘ y` over the box is attained (for `÷` with `0 ∉ Y`) on the corners, so
//! the hull of the widened corner values encloses it. A `NaN` corner (`0 × ∞`) is read as
//! the limit `0`; division by an interval that contains zero returns the whole line.
//!
//! Tighter where the rounding error is known exactly: for `+ −` the error of `fl(a + b)`
//! is computed exactly by TwoSum (Knuth; exact in round-to-nearest without overflow),
//! and for `×` by `fma(a, b, −fl(ab))` (exact when the product does not underflow, which
//! is ensured by `|fl(ab)| ≥ 2⁻⁹⁰⁰`, far above the bound `2^(emin + p − 1) = 2⁻⁹⁷⁰` on the
//! exponents; Rust's `mul_add` rounds once). The endpoint then moves one ulp outward only
//! if the exact result lies on that side (`r = fl + err`), and not at all if `err = 0`.
//! Otherwise (overflow, tiny products, `÷`, `√`) the one-ulp widening above applies.

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A closed interval `[lo, hi]` of the extended reals with `lo ≤ hi`, `lo < +∞`, `hi > −∞`.
#[derive(Clone, Copy, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
}

/// The largest floating point number below `x` (outward rounding downwards).
#[inline]
pub(crate) fn down(x: f64) -> f64 {
    x.next_down()
}

/// The smallest floating point number above `x` (outward rounding upwards).
#[inline]
pub(crate) fn up(x: f64) -> f64 {
    x.next_up()
}

/// A lower bound of `a + b`: `fl(a + b)`, moved down one ulp unless TwoSum proves the
/// exact sum is not below it.
#[inline]
fn add_down(a: f64, b: f64) -> f64 {
    let s = a + b;
    if !s.is_finite() {
        return down(s);
    }
    if two_sum_err(a, b, s) < 0.0 {
        down(s)
    } else {
        s
    }
}

/// An upper bound of `a + b` (see [`add_down`]).
#[inline]
fn add_up(a: f64, b: f64) -> f64 {
    let s = a + b;
    if !s.is_finite() {
        return up(s);
    }
    if two_sum_err(a, b, s) > 0.0 { up(s) } else { s }
}

/// TwoSum: the exact `a + b − fl(a + b)` when `fl(a + b)` is finite.
#[inline]
fn two_sum_err(a: f64, b: f64, s: f64) -> f64 {
    let bb = s - a;
    (a - (s - bb)) + (b - bb)
}

/// `a × b` rounded to nearest, with the sign of the exact error (`None` if unknown).
#[inline]
fn mul_err(a: f64, b: f64) -> (f64, Option<f64>) {
    if a == 0.0 || b == 0.0 {
        return (0.0, Some(0.0));
    }
    let p = a * b;
    if p.is_finite() && p.abs() >= 2f64.powi(-900) {
        (p, Some(a.mul_add(b, -p)))
    } else {
        (p, None)
    }
}

/// A lower bound of the endpoint product `a × b`.
#[inline]
fn mul_down(a: f64, b: f64) -> f64 {
    match mul_err(a, b) {
        (p, Some(e)) if e >= 0.0 => p,
        (p, _) => down(p),
    }
}

/// An upper bound of the endpoint product `a × b`.
#[inline]
fn mul_up(a: f64, b: f64) -> f64 {
    match mul_err(a, b) {
        (p, Some(e)) if e <= 0.0 => p,
        (p, _) => up(p),
    }
}

impl Interval {
    /// The whole real line `[−∞, +∞]`.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
    /// `[0, 0]`.
    pub const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };
    /// `[1, 1]`.
    pub const ONE: Interval = Interval { lo: 1.0, hi: 1.0 };

    /// `[lo, hi]`; `None` if `lo > hi`, either is NaN, `lo = +∞` or `hi = −∞`.
    pub fn new(lo: f64, hi: f64) -> Option<Interval> {
        if lo.is_nan() || hi.is_nan() || lo > hi || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
            None
        } else {
            Some(Interval { lo, hi })
        }
    }

    /// The point interval `[x, x]` (exact: `x` is a floating point number); the whole line
    /// for a non-finite `x`.
    pub fn point(x: f64) -> Interval {
        if x.is_finite() {
            Interval { lo: x, hi: x }
        } else {
            Interval::ENTIRE
        }
    }

    /// An interval from endpoints that may be NaN (then the whole line).
    #[inline]
    fn raw(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            Interval::ENTIRE
        } else {
            Interval { lo, hi }
        }
    }

    /// The lower endpoint.
    pub fn lo(self) -> f64 {
        self.lo
    }

    /// The upper endpoint.
    pub fn hi(self) -> f64 {
        self.hi
    }

    /// An approximate midpoint (a floating point number inside the interval).
    pub fn mid(self) -> f64 {
        if self.lo == f64::NEG_INFINITY && self.hi == f64::INFINITY {
            0.0
        } else if self.lo == f64::NEG_INFINITY {
            f64::MIN
        } else if self.hi == f64::INFINITY {
            f64::MAX
        } else {
            let m = 0.5 * self.lo + 0.5 * self.hi;
            m.clamp(self.lo, self.hi)
        }
    }

    /// An upper bound of the width `hi − lo`.
    pub fn width(self) -> f64 {
        up(self.hi - self.lo)
    }

    /// An upper bound of the radius about [`Interval::mid`].
    pub fn rad(self) -> f64 {
        let m = self.mid();
        up((m - self.lo).max(self.hi - m))
    }

    /// The magnitude `max |x|` over the interval.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// The mignitude `min |x|` over the interval.
    pub fn mig(self) -> f64 {
        if self.lo > 0.0 {
            self.lo
        } else if self.hi < 0.0 {
            -self.hi
        } else {
            0.0
        }
    }

    /// Whether `x` lies in the interval.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Whether `self ⊆ other`.
    pub fn subset(self, other: Interval) -> bool {
        other.lo <= self.lo && self.hi <= other.hi
    }

    /// Whether `self` lies in the interior of `other`.
    pub fn interior(self, other: Interval) -> bool {
        other.lo < self.lo && self.hi < other.hi
    }

    /// The intersection, `None` if empty.
    pub fn intersect(self, other: Interval) -> Option<Interval> {
        Interval::new(self.lo.max(other.lo), self.hi.min(other.hi))
    }

    /// The interval hull `[min lo, max hi]`.
    pub fn hull(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Whether every point is strictly positive.
    pub fn is_positive(self) -> bool {
        self.lo > 0.0
    }

    /// Whether every point is strictly negative.
    pub fn is_negative(self) -> bool {
        self.hi < 0.0
    }

    /// `{x²}`: tighter than `X × X` when `0 ∈ X`.
    pub fn sqr(self) -> Interval {
        let (a, b) = (self.mig(), self.mag());
        let lo = if a == 0.0 { 0.0 } else { down(a * a).max(0.0) };
        Interval::raw(lo, up(b * b))
    }

    /// `{xⁿ}` by repeated squaring (each step outward rounded).
    pub fn powi(self, n: u32) -> Interval {
        match n {
            0 => Interval::ONE,
            1 => self,
            _ => {
                let h = self.powi(n / 2).sqr();
                if n.is_multiple_of(2) { h } else { h * self }
            }
        }
    }

    /// `{|x|}`.
    pub fn abs(self) -> Interval {
        Interval {
            lo: self.mig(),
            hi: self.mag(),
        }
    }

    /// `{√x : x ∈ X, x ≥ 0}` (the domain is intersected; an interval below zero, whose image
    /// is empty, returns the whole line, which contains it). `sqrt` is correctly rounded in
    /// IEEE 754, so the one-ulp widening of the module docs applies.
    pub fn sqrt(self) -> Interval {
        if self.hi < 0.0 {
            return Interval::ENTIRE;
        }
        let lo = if self.lo <= 0.0 {
            0.0
        } else {
            down(self.lo.sqrt()).max(0.0)
        };
        Interval::raw(lo, up(self.hi.sqrt()))
    }

    /// `[−1, 1] × r`: the symmetric interval of radius `r ≥ 0`.
    pub fn symmetric(r: f64) -> Interval {
        Interval::raw(-r, r)
    }

    /// `[0, h]` for `h ≥ 0`.
    pub fn from_zero(h: f64) -> Interval {
        Interval::raw(0.0_f64.min(h), h.max(0.0))
    }

    /// The interval `[lo, hi]` for endpoints known to be ordered (crate use).
    pub(crate) fn unchecked(lo: f64, hi: f64) -> Interval {
        Interval::raw(lo, hi)
    }
}

impl fmt::Debug for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:e}, {:e}]", self.lo, self.hi)
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:.17e}, {:.17e}]", self.lo, self.hi)
    }
}

impl From<f64> for Interval {
    fn from(x: f64) -> Interval {
        Interval::point(x)
    }
}

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Interval) -> Interval {
        Interval::raw(add_down(self.lo, o.lo), add_up(self.hi, o.hi))
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Interval) -> Interval {
        Interval::raw(add_down(self.lo, -o.hi), add_up(self.hi, -o.lo))
    }
}

impl Mul for Interval {
    type Output = Interval;
    fn mul(self, o: Interval) -> Interval {
        let corners = [
            (self.lo, o.lo),
            (self.lo, o.hi),
            (self.hi, o.lo),
            (self.hi, o.hi),
        ];
        // A zero factor gives an exact zero (no `0 · ∞ = NaN`).
        let products = |mul: fn(f64, f64) -> f64| {
            corners
                .iter()
                .map(move |&(a, b)| if a == 0.0 || b == 0.0 { 0.0 } else { mul(a, b) })
        };
        let lo = products(mul_down).fold(f64::INFINITY, f64::min);
        let hi = products(mul_up).fold(f64::NEG_INFINITY, f64::max);
        Interval::raw(lo, hi)
    }
}

impl Div for Interval {
    type Output = Interval;
    fn div(self, o: Interval) -> Interval {
        if o.lo <= 0.0 && o.hi >= 0.0 {
            return Interval::ENTIRE;
        }
        let q = [
            self.lo / o.lo,
            self.lo / o.hi,
            self.hi / o.lo,
            self.hi / o.hi,
        ];
        // A NaN corner is ∞/∞: the quotients near it fill the range between 0 and ±∞,
        // which reading it as 0 keeps inside the hull with the other corners.
        let lo = q
            .iter()
            .map(|&x| if x.is_nan() { 0.0 } else { x })
            .fold(f64::INFINITY, f64::min);
        let hi = q
            .iter()
            .map(|&x| if x.is_nan() { 0.0 } else { x })
            .fold(f64::NEG_INFINITY, f64::max);
        Interval::raw(down(lo), up(hi))
    }
}

macro_rules! with_f64 {
    ($tr:ident, $m:ident) => {
        impl $tr<f64> for Interval {
            type Output = Interval;
            fn $m(self, o: f64) -> Interval {
                $tr::$m(self, Interval::point(o))
            }
        }
        impl $tr<Interval> for f64 {
            type Output = Interval;
            fn $m(self, o: Interval) -> Interval {
                $tr::$m(Interval::point(self), o)
            }
        }
    };
}
with_f64!(Add, add);
with_f64!(Sub, sub);
with_f64!(Mul, mul);
with_f64!(Div, div);
