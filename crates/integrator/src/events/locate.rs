//! Bracketing root location: Illinois (modified regula falsi) with bisection safeguard.
//!
//! Given `lo < hi` with `far(g(lo)) = false` and `far(g(hi)) = true`, iterate
//!
//! ```text
//!     t = hi - g(hi) (hi - lo) / (g(hi) - g(lo)),    clamped to [lo + tol/4, hi - tol/4],
//! ```
//!
//! replacing the end on the same side and halving the kept end's value when the same end
//! is kept twice (Illinois), until `hi - lo <= tol`. A bisection step is forced whenever
//! three iterations fail to halve the bracket, so the width shrinks at least
//! geometrically. The far end `hi` is returned: the state there lies on the far side of
//! the crossing.

/// A bracket `[lo, hi]` of a predicate with the function values at its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bracket {
    pub(crate) lo: f64,
    pub(crate) g_lo: f64,
    pub(crate) hi: f64,
    pub(crate) g_hi: f64,
}

/// Shrinks `b` (near side at `lo`, far side at `hi`) to width `<= tol`.
pub(crate) fn locate(
    mut g: impl FnMut(f64) -> f64,
    far: impl Fn(f64) -> bool,
    mut b: Bracket,
    tol: f64,
) -> Bracket {
    // Working copies of the end values, modified by the Illinois rule.
    let (mut wlo, mut whi) = (b.g_lo, b.g_hi);
    let mut kept: i8 = 0; // +1: hi kept last time, -1: lo kept last time
    let mut width_check = b.hi - b.lo;
    let mut bisect = false;
    let mut iter = 0usize;
    while b.hi - b.lo > tol && iter < 400 {
        iter += 1;
        let mid = 0.5 * (b.lo + b.hi);
        let mut t = if bisect {
            mid
        } else {
            let d = whi - wlo;
            let s = b.hi - whi * (b.hi - b.lo) / d;
            if s.is_finite() { s } else { mid }
        };
        bisect = false;
        let q = 0.25 * tol;
        t = t.clamp(b.lo + q, b.hi - q);
        let gt = g(t);
        if far(gt) {
            b.hi = t;
            b.g_hi = gt;
            whi = gt;
            if kept == -1 {
                wlo *= 0.5;
            }
            kept = -1;
        } else {
            b.lo = t;
            b.g_lo = gt;
            wlo = gt;
            if kept == 1 {
                whi *= 0.5;
            }
            kept = 1;
        }
        if iter.is_multiple_of(3) {
            let w = b.hi - b.lo;
            if w > 0.5 * width_check {
                bisect = true;
            }
            width_check = w;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_simple_root_to_tolerance() {
        let f = |t: f64| t * t - 2.0;
        let b = Bracket {
            lo: 0.0,
            g_lo: -2.0,
            hi: 2.0,
            g_hi: 2.0,
        };
        let r = locate(f, |g| g >= 0.0, b, 1e-14);
        assert!(r.hi - r.lo <= 1e-14);
        assert!(r.g_hi >= 0.0 && r.g_lo < 0.0);
        assert!((r.hi - 2f64.sqrt()).abs() <= 2e-14);
    }

    #[test]
    fn flat_function_still_converges() {
        // A root of high multiplicity: regula falsi alone stalls, the safeguard bisects.
        let f = |t: f64| (t - 0.3).powi(7);
        let b = Bracket {
            lo: 0.0,
            g_lo: f(0.0),
            hi: 1.0,
            g_hi: f(1.0),
        };
        let r = locate(f, |g| g >= 0.0, b, 1e-12);
        assert!(r.hi - r.lo <= 1e-12);
        assert!((r.hi - 0.3).abs() <= 1e-6, "{r:?}");
    }
}
