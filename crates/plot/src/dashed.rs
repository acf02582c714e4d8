//! Dashed polylines: a line cut into dashes, for lines that one style of [`crate::Line`]
//! draws solid.

/// Cuts the polyline `points` into dashes separated by `(NaN, NaN)` (a break of
/// [`crate::Line`]): dashes and gaps of about `frac` of the axes each, lengths measured
/// with the x and y spans `sx`, `sy` of the axes as units.
pub fn dashed(points: &[(f64, f64)], sx: f64, sy: f64, frac: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut acc = 0.0;
    let mut on = true;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) / sx).hypot((b.1 - a.1) / sy);
        let steps = ((len / (frac / 4.0)).ceil() as usize).max(1);
        let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        for s in 0..steps {
            if on {
                out.push(at(s as f64 / steps as f64));
                out.push(at((s + 1) as f64 / steps as f64));
            }
            acc += len / steps as f64;
            if acc >= frac {
                acc = 0.0;
                if on {
                    out.push((f64::NAN, f64::NAN));
                }
                on = !on;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::dashed;

    /// A straight line of length 1 (in axes units: 2 over a span of 2) in dashes of 1/8
    /// (binary fractions: exact): four dashes, each 1/8 long, starting every 1/4, on the
    /// line.
    #[test]
    fn a_unit_line_is_four_dashes_of_an_eighth() {
        let d = dashed(&[(0.0, 0.0), (2.0, 0.0)], 2.0, 1.0, 0.125);
        let dashes: Vec<&[(f64, f64)]> = d
            .split(|p| p.0.is_nan())
            .filter(|s| !s.is_empty())
            .collect();
        assert_eq!(dashes.len(), 4, "{d:?}");
        for (i, s) in dashes.iter().enumerate() {
            let (x0, x1) = (s[0].0 / 2.0, s[s.len() - 1].0 / 2.0);
            assert_eq!(x0, 0.25 * i as f64, "dash {i} starts at {x0}");
            assert_eq!(x1 - x0, 0.125, "dash {i} is {} long", x1 - x0);
            assert!(s.iter().all(|p| p.1 == 0.0));
        }
    }
}
