//! Value ranges of axes: the robust automatic range, the full range, fixed bounds.
//!
//! The robust range of values `v` (of `log10 v` on a log axis): with the finite values
//! sorted, `s_0 ≤ … ≤ s_{n-1}`, the core is `[s_a, s_b]`, `a = ⌊0.1 (n-1)⌋`,
//! `b = ⌈0.9 (n-1)⌉`, of width `w = s_b - s_a`. At either end at most
//! `m = max(1, ⌊n / 100⌋)` values may be left out, and only across a gap: the upper
//! bound is `s_j` for the smallest `j ≥ max(b, n-1-m)` with `s_{j+1} - s_j > w`, else
//! `s_{n-1}` (the lower bound likewise from below). So one spike far above a diagram is
//! left out, a branch of many points or values spread without a gap never is. The range
//! `[lo, hi]` found (for a panel: of its scatter points, extended to every line vertex)
//! is widened by `padding · (hi - lo)` on each side; a range of zero width by
//! `max(0.05 |lo|, 0.5)` (a decade on a log axis).

use crate::coords::{from_axis_space, to_axis_space};
use crate::error::{PlotError, Result};
use crate::panel::{Axis, Layer, Panel, Range, Scale};

/// A robust value range and what it leaves out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustRange {
    /// Lower bound, padded.
    pub lo: f64,
    /// Upper bound, padded.
    pub hi: f64,
    /// Finite values below `lo`.
    pub below: usize,
    /// Finite values above `hi`.
    pub above: usize,
    /// Smallest finite value (NaN when there is none).
    pub min: f64,
    /// Largest finite value (NaN when there is none).
    pub max: f64,
}

/// The robust range of the finite `values` (the module documentation gives the rule),
/// padded by `padding` times its width on each side; `[0, 1]` when no value is finite.
pub fn robust_range(values: &[f64], padding: f64) -> RobustRange {
    range_of(values.iter().map(|&v| (v, true)), padding, true, false)
}

/// The padded range from the smallest to the largest finite value.
pub fn full_range(values: &[f64], padding: f64) -> RobustRange {
    range_of(values.iter().map(|&v| (v, true)), padding, false, false)
}

/// `values` are `(value, may be left out)`; only the robust rule leaves any out.
fn range_of(
    values: impl Iterator<Item = (f64, bool)>,
    padding: f64,
    robust: bool,
    log: bool,
) -> RobustRange {
    let (mut s, mut kept) = (Vec::new(), (f64::INFINITY, f64::NEG_INFINITY));
    for (v, may) in values.filter(|v| v.0.is_finite()) {
        if may {
            s.push(v);
        } else {
            kept = (kept.0.min(v), kept.1.max(v));
        }
    }
    s.sort_unstable_by(f64::total_cmp);
    if s.is_empty() && kept.0 <= kept.1 {
        s.push(kept.0);
    }
    let n = s.len();
    if n == 0 {
        return RobustRange {
            lo: 0.0,
            hi: 1.0,
            below: 0,
            above: 0,
            min: f64::NAN,
            max: f64::NAN,
        };
    }
    let (mut i, mut j) = (0, n - 1);
    if robust && n >= 3 {
        let a = (0.1 * (n - 1) as f64).floor() as usize;
        let b = (0.9 * (n - 1) as f64).ceil() as usize;
        let w = s[b] - s[a];
        let m = (n / 100).max(1);
        if let Some(k) = (b.max(n - 1 - m)..n - 1).find(|&k| s[k + 1] - s[k] > w) {
            j = k;
        }
        if let Some(k) = (1..=a.min(m)).rev().find(|&k| s[k] - s[k - 1] > w) {
            i = k;
        }
    }
    let (a, b) = (s[i].min(kept.0), s[j].max(kept.1));
    let (lo, hi) = pad(a, b, padding, log);
    RobustRange {
        lo,
        hi,
        below: s.iter().filter(|&&v| v < a).count(),
        above: s.iter().filter(|&&v| v > b).count(),
        min: s[0].min(kept.0),
        max: s[n - 1].max(kept.1),
    }
}

/// `[lo, hi]` widened by `padding` of its width on each side, or a zero-width range
/// widened by `max(0.05 |lo|, 0.5)` (by half a unit when `log`, a decade in all).
fn pad(lo: f64, hi: f64, padding: f64, log: bool) -> (f64, f64) {
    if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if log { 0.5 } else { (lo.abs() * 0.05).max(0.5) };
        (lo - d, hi + d)
    } else {
        let d = (hi - lo) * padding;
        (lo - d, hi + d)
    }
}

/// `"x"`, or `"x (panel 'title')"` when the panel has a title.
pub(crate) fn axis_name(panel_title: &str, axis: &str) -> String {
    if panel_title.is_empty() {
        axis.to_string()
    } else {
        format!("{axis} (panel '{panel_title}')")
    }
}

/// Whether `v` can be drawn on an axis of this scale.
pub(crate) fn valid_on(scale: Scale, v: f64) -> bool {
    v.is_finite() && (scale == Scale::Linear || v > 0.0)
}

/// Resolves an axis range from its setting and the data values along it, each with
/// whether a robust range may leave it out (scatter points may, line vertices not).
pub(crate) fn resolve(
    axis: &Axis,
    values: impl Iterator<Item = (f64, bool)>,
    name: impl Fn() -> String,
) -> Result<(f64, f64)> {
    let bad = |lo, hi, reason| PlotError::InvalidRange {
        axis: name(),
        lo,
        hi,
        reason,
    };
    let (padding, robust) = match axis.range {
        Range::Fixed(lo, hi) => {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(bad(lo, hi, "bounds must be finite"));
            }
            if lo >= hi {
                return Err(bad(lo, hi, "lower bound must be below upper bound"));
            }
            if axis.scale == Scale::Log && lo <= 0.0 {
                return Err(bad(lo, hi, "a log axis needs positive bounds"));
            }
            return Ok((lo, hi));
        }
        Range::Auto { padding } => (padding, true),
        Range::Full { padding } => (padding, false),
    };
    if !(padding.is_finite() && padding >= 0.0) {
        return Err(PlotError::InvalidValue {
            what: "range padding",
            value: padding,
        });
    }
    let scale = axis.scale;
    let t = values
        .filter(|&(v, _)| valid_on(scale, v))
        .map(|(v, may)| (to_axis_space(scale, v), may));
    let r = range_of(t, padding, robust, scale == Scale::Log);
    if r.min.is_nan() {
        return Ok((0.0, 1.0));
    }
    Ok((from_axis_space(scale, r.lo), from_axis_space(scale, r.hi)))
}

/// The points of all layers that can be drawn: both coordinates finite (and positive
/// on a log axis), each with whether a robust range may leave it out (scatter points:
/// yes, they are then marked on the edge; line vertices: no, a curve is always shown
/// whole). Only these decide automatic ranges.
pub(crate) fn usable(panel: &Panel) -> impl Iterator<Item = (f64, f64, bool)> + '_ {
    let (sx, sy) = (panel.x.scale, panel.y.scale);
    panel
        .layers
        .iter()
        .flat_map(|l| {
            let (points, may) = match l {
                Layer::Scatter(s) => (&s.points, true),
                Layer::Line(l) => (&l.points, false),
            };
            points.iter().map(move |&(x, y)| (x, y, may))
        })
        .filter(move |&(x, y, _)| valid_on(sx, x) && valid_on(sy, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_range_skips_bad_values() {
        let axis = Axis::default();
        let (lo, hi) = resolve(
            &axis,
            [1.0, f64::NAN, 3.0, f64::INFINITY]
                .map(|v| (v, true))
                .into_iter(),
            || "x".into(),
        )
        .unwrap();
        assert!(lo < 1.0 && hi > 3.0 && hi < 3.2);
        let log = Axis {
            scale: Scale::Log,
            ..Axis::default()
        };
        let (lo, hi) = resolve(
            &log,
            [-1.0, 0.0, 10.0, 1000.0].map(|v| (v, true)).into_iter(),
            || "y".into(),
        )
        .unwrap();
        assert!(lo < 10.0 && lo > 5.0 && hi > 1000.0);
        let empty = resolve(&axis, std::iter::empty(), || "x".into()).unwrap();
        assert_eq!(empty, (0.0, 1.0));
    }

    #[test]
    fn fixed_range_errors_name_the_axis() {
        let axis = Axis {
            range: Range::Fixed(2.0, 1.0),
            ..Axis::default()
        };
        let e = resolve(&axis, std::iter::empty(), || "y (panel 'main')".into()).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("y (panel 'main')") && msg.contains('2') && msg.contains('1'));
    }
}
