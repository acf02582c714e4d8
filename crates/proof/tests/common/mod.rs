//! Shared oracle helpers: 512-bit references by astro-float and the containment check.

use astro_float::{BigFloat, RoundingMode};
use proof::Interval;

/// The references' precision in bits.
pub const P: usize = 512;
/// The references' rounding.
pub const RM: RoundingMode = RoundingMode::ToEven;

/// `x` exactly, at `P` bits.
pub fn big(x: f64) -> BigFloat {
    BigFloat::from_f64(x, P)
}

/// `lo < r < hi` with a margin of `2⁻⁴⁰⁰` (far above the reference's error).
pub fn contains_big(iv: Interval, r: &BigFloat) -> bool {
    let d = big(2f64.powi(-400));
    big(iv.lo()).cmp(&r.sub(&d, P, RM)).is_some_and(|c| c <= 0)
        && big(iv.hi()).cmp(&r.add(&d, P, RM)).is_some_and(|c| c >= 0)
}
