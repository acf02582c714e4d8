//! The data-to-pixel map of one axis.
//!
//! With `t(v) = v` on a linear axis and `t(v) = log10 v` on a log axis, the value `v`
//! of an axis showing `[lo, hi]` between pixels `p0` and `p1` is drawn at
//!
//! ```text
//! p(v) = p0 + (t(v) - t(lo)) / (t(hi) - t(lo)) · (p1 - p0)
//! ```
//!
//! and pixel `p` shows `v(p) = t⁻¹(t(lo) + (p - p0) / (p1 - p0) · (t(hi) - t(lo)))`.
//! This is the map plotters' `ChartBuilder` applies (`.log_scale()` on a log axis)
//! before it rounds to whole pixels; the panels use plotters for the drawing and this
//! map where they work in the transformed space `t` (clipping, outlier marks).

use crate::panel::Scale;

/// `t(v)`: the identity on a linear axis, `log10 v` on a log axis.
pub fn to_axis_space(scale: Scale, v: f64) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log => v.log10(),
    }
}

/// `t⁻¹(u)`: the inverse of [`to_axis_space`].
pub fn from_axis_space(scale: Scale, u: f64) -> f64 {
    match scale {
        Scale::Linear => u,
        Scale::Log => 10f64.powf(u),
    }
}

/// The map of one axis from data values to (fractional) pixels and back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisMap {
    scale: Scale,
    t_lo: f64,
    t_hi: f64,
    p0: f64,
    p1: f64,
}

impl AxisMap {
    /// The axis showing `range` (data units, `lo < hi`, positive on a log axis)
    /// between pixels `pixels.0` (where `lo` is drawn) and `pixels.1` (where `hi` is).
    pub fn new(scale: Scale, range: (f64, f64), pixels: (f64, f64)) -> Self {
        Self {
            scale,
            t_lo: to_axis_space(scale, range.0),
            t_hi: to_axis_space(scale, range.1),
            p0: pixels.0,
            p1: pixels.1,
        }
    }
    /// `p(v)`; NaN for values the axis cannot show (non-positive on a log axis).
    pub fn to_pixel(&self, v: f64) -> f64 {
        let u = to_axis_space(self.scale, v);
        self.p0 + (u - self.t_lo) / (self.t_hi - self.t_lo) * (self.p1 - self.p0)
    }
    /// `v(p)`, the inverse of [`AxisMap::to_pixel`].
    pub fn to_data(&self, p: f64) -> f64 {
        let u = self.t_lo + (p - self.p0) / (self.p1 - self.p0) * (self.t_hi - self.t_lo);
        from_axis_space(self.scale, u)
    }
    /// The range in axis space, `(t(lo), t(hi))`.
    pub fn axis_space_range(&self) -> (f64, f64) {
        (self.t_lo, self.t_hi)
    }
}
