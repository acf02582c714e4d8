//! The one threshold bisection of the crate: a bracket `[lo, hi]` of a parameter whose
//! runs fall on one side of a threshold below it and on the other above, halved until
//! the caller's stopping rule holds. Used by the passage torque (`ta::find_threshold`)
//! and the calibration's thresholds (`calibrate::upper_threshold`, `lower_threshold`).

/// Where the next run of a bisection is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Midpoint {
    /// `(lo + hi) / 2`.
    Arithmetic,
    /// `sqrt(lo hi)`: the middle on a log scale (positive brackets).
    Geometric,
}

impl Midpoint {
    /// The midpoint of `[lo, hi]`.
    pub fn of(self, lo: f64, hi: f64) -> f64 {
        match self {
            Midpoint::Arithmetic => 0.5 * (lo + hi),
            Midpoint::Geometric => (lo * hi).sqrt(),
        }
    }
}

/// One end of a bracket: the parameter value and what its run gave.
pub type End<T> = (f64, T);

/// Bisects the bracket from `lo` to `hi`, each a parameter value and what its run gave.
///
/// While `done(k, lo, hi)` is false (`k` runs made so far), runs `probe` at the midpoint
/// of the bracket: it returns whether the run falls on `lo`'s side of the threshold and
/// what it gave, which replaces that end. An error of `probe` ends the bisection and is
/// returned. Returns the final ends.
pub fn bisect<T, E>(
    mut lo: End<T>,
    mut hi: End<T>,
    midpoint: Midpoint,
    mut done: impl FnMut(usize, f64, f64) -> bool,
    mut probe: impl FnMut(f64) -> Result<(bool, T), E>,
) -> Result<(End<T>, End<T>), E> {
    let mut k = 0;
    while !done(k, lo.0, hi.0) {
        let m = midpoint.of(lo.0, hi.0);
        let (low_side, t) = probe(m)?;
        k += 1;
        if low_side {
            lo = (m, t);
        } else {
            hi = (m, t);
        }
    }
    Ok((lo, hi))
}
