//! The cubic Hermite interpolant of a scalar on one step, from its end values and rates:
//!
//! ```text
//!     p(s) = (2s^3 - 3s^2 + 1) g_a + (s^3 - 2s^2 + s) h r_a + (-2s^3 + 3s^2) g_b + (s^3 - s^2) h r_b,
//!     s = (t - t_a)/h in [0, 1],
//! ```
//!
//! whose interior extrema are the roots of the quadratic `p'(s)`. The event scan uses it
//! to clear steps no event can lie in; observers use it for extremes of quantities
//! between step ends, with no dense output.

/// A cubic Hermite interpolant on `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicHermite {
    /// Value at `s = 0`.
    pub ga: f64,
    /// Value at `s = 1`.
    pub gb: f64,
    /// Slope at `s = 0` in `s` (the rate times the step).
    pub ma: f64,
    /// Slope at `s = 1` in `s`.
    pub mb: f64,
}

impl CubicHermite {
    /// The interpolant of values `ga`, `gb` and rates `ra`, `rb` on a step of length `h`.
    #[inline]
    pub fn new(ga: f64, ra: f64, gb: f64, rb: f64, h: f64) -> Self {
        CubicHermite {
            ga,
            gb,
            ma: ra * h,
            mb: rb * h,
        }
    }

    /// `p(s)`.
    pub fn value(&self, s: f64) -> f64 {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * self.ga
            + (s3 - 2.0 * s2 + s) * self.ma
            + (-2.0 * s3 + 3.0 * s2) * self.gb
            + (s3 - s2) * self.mb
    }

    /// The interior stationary points `s` in `(0, 1)` (at most two), as `NaN` when absent.
    pub fn interior_extrema(&self) -> [f64; 2] {
        let (ga, gb, ma, mb) = (self.ga, self.gb, self.ma, self.mb);
        // p'(s) = a s^2 + b s + c.
        let a = 6.0 * (ga - gb) + 3.0 * (ma + mb);
        let b = -6.0 * (ga - gb) - 4.0 * ma - 2.0 * mb;
        let c = ma;
        let mut roots = [f64::NAN; 2];
        if a.abs() <= 1e-300 {
            if b != 0.0 {
                roots[0] = -c / b;
            }
        } else {
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                // Numerically stable quadratic roots.
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                roots[0] = q / a;
                if q != 0.0 {
                    roots[1] = c / q;
                }
            }
        }
        roots.map(|s| if s > 0.0 && s < 1.0 { s } else { f64::NAN })
    }

    /// The largest value on `[0, 1]`.
    pub fn max(&self) -> f64 {
        self.interior_extrema()
            .iter()
            .filter(|s| !s.is_nan())
            .fold(self.ga.max(self.gb), |m, &s| m.max(self.value(s)))
    }

    /// Whether the cubic keeps the sign of its end values with a margin of half the
    /// smaller one. The Hermite basis functions of the slopes are bounded by 4/27, so a
    /// small slope term settles it without solving for the extrema.
    #[inline]
    pub fn keeps_sign(&self) -> bool {
        let (ga, gb) = (self.ga, self.gb);
        if ga == 0.0 || gb == 0.0 || (ga > 0.0) != (gb > 0.0) {
            return false;
        }
        let margin = 0.5 * ga.abs().min(gb.abs());
        if (4.0 / 27.0) * (self.ma.abs() + self.mb.abs()) <= margin {
            return true;
        }
        self.extrema_keep_sign(margin)
    }

    /// The sufficient part of [`keeps_sign`](Self::keeps_sign) alone, without branches:
    /// both end values nonzero and of one sign, and
    ///
    /// ```text
    ///     (4/27) (|ma| + |mb|) <= margin = 1/2 min(|ga|, |gb|).
    /// ```
    ///
    /// `true` implies `keeps_sign()`; `false` leaves it open.
    #[inline]
    pub fn clearly_keeps_sign(&self) -> bool {
        let (ga, gb) = (self.ga, self.gb);
        let same_sign = (ga > 0.0) & (gb > 0.0) | (ga < 0.0) & (gb < 0.0);
        let margin = 0.5 * ga.abs().min(gb.abs());
        same_sign & ((4.0 / 27.0) * (self.ma.abs() + self.mb.abs()) <= margin)
    }

    /// [`clearly_keeps_sign`](Self::clearly_keeps_sign) for every interpolant of the
    /// values `ga[i]`, `gb[i]` and rates `ra[i]`, `rb[i]` on one step of length `h`, in
    /// one pass without branches.
    #[inline]
    pub fn all_clearly_keep_sign(ga: &[f64], ra: &[f64], gb: &[f64], rb: &[f64], h: f64) -> bool {
        ga.iter()
            .zip(ra)
            .zip(gb.iter().zip(rb))
            .fold(true, |all, ((&ga, &ra), (&gb, &rb))| {
                all & CubicHermite::new(ga, ra, gb, rb, h).clearly_keeps_sign()
            })
    }

    /// The rest of [`keeps_sign`](Self::keeps_sign): whether the interior extrema keep the
    /// sign of `ga` with the margin.
    #[inline(never)]
    fn extrema_keep_sign(&self, margin: f64) -> bool {
        let ga = self.ga;
        self.interior_extrema()
            .iter()
            .filter(|s| !s.is_nan())
            .all(|&s| {
                let v = self.value(s);
                v.signum() == ga.signum() && v.abs() >= margin
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_and_its_extrema() {
        // g(t) = t^3 - t on [-1.5, 1.5]: extrema at t = -+1/sqrt(3).
        let g = |t: f64| t * t * t - t;
        let dg = |t: f64| 3.0 * t * t - 1.0;
        let (a, h) = (-1.5, 3.0);
        let c = CubicHermite::new(g(a), dg(a), g(a + h), dg(a + h), h);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            assert!((c.value(s) - g(a + h * s)).abs() < 1e-12);
        }
        let mut e: Vec<f64> = c
            .interior_extrema()
            .iter()
            .filter(|s| !s.is_nan())
            .map(|s| a + h * s)
            .collect();
        e.sort_by(f64::total_cmp);
        let r = 1.0 / 3f64.sqrt();
        assert!(
            (e[0] + r).abs() < 1e-12 && (e[1] - r).abs() < 1e-12,
            "{e:?}"
        );
        assert!((c.max() - g(a + h)).abs() < 1e-12);
    }

    #[test]
    fn sign_screen() {
        // A parabola dipping below zero between two positive ends is not cleared.
        let c = CubicHermite::new(1.0, -10.0, 1.0, 10.0, 1.0);
        assert!(!c.keeps_sign());
        // A gentle one is.
        assert!(CubicHermite::new(1.0, -0.1, 1.2, 0.1, 1.0).keeps_sign());
        assert!(!CubicHermite::new(1.0, 0.0, -1.0, 0.0, 1.0).keeps_sign());
    }
}
