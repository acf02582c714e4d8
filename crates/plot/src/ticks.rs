//! Tick positions and their labels.
//!
//! On a linear axis the ticks of `[lo, hi]` with room for `n` labels are the multiples
//! `k · step`, `⌈lo / step⌉ ≤ k ≤ ⌊hi / step⌋`, of the finest step `{1, 2, 5} · 10^e`
//! that gives at most `n` of them. They are computed here from the integers `k` and
//! handed to plotters as the key points of the axis ([`TickedLinear`]): plotters' own
//! key points, accumulated in floats, can miss the last tick of a narrow range far from
//! zero (e.g. `[386977.27412, 386977.27563]` with room for 3 gets 2 ticks, not 3). Labels print every tick with as many decimals
//! as the step needs (`d = max(0, -⌊log10 step⌋)`), or in scientific notation with a
//! mantissa precise to the step when the range is beyond `[1e-3, 1e5)` in magnitude,
//! so neighbouring ticks never share a label. Log axes use plotters' decades and
//! [`log_label`].

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;

/// One tick of a linear axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    /// Position in data units.
    pub value: f64,
    /// Its label.
    pub label: String,
}

/// The ticks a linear axis over `[lo, hi]` with room for `max` labels shows.
pub fn ticks(lo: f64, hi: f64, max: usize) -> Vec<Tick> {
    let f = LinearLabels::new(lo, hi, max);
    tick_values(lo, hi, max)
        .into_iter()
        .map(|value| Tick {
            value,
            label: f.label(value),
        })
        .collect()
}

fn tick_values(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) || max == 0 {
        return Vec::new();
    }
    // Multiples of `step` in [lo, hi], with a margin of a few float roundings.
    let count = |step: f64| {
        let k0 = (lo / step - 1e-9).ceil();
        let k1 = (hi / step + 1e-9).floor();
        (k0, (k1 - k0 + 1.0).max(0.0))
    };
    let mut e = (hi - lo).log10().floor() as i32 + 1;
    let mut best = None;
    'finer: loop {
        for m in [10.0, 5.0, 2.0] {
            let step = m * 10f64.powi(e - 1);
            let (k0, n) = count(step);
            if n > max as f64 || step <= (hi - lo) * 1e-15 {
                break 'finer;
            }
            best = Some((step, k0, n as usize));
        }
        e -= 1;
    }
    match best {
        Some((step, k0, n)) => (0..n).map(|i| (k0 + i as f64) * step).collect(),
        None => Vec::new(),
    }
}

/// A linear axis: plotters' map of `[lo, hi]` to pixels, with the ticks of
/// [`ticks`] as its key points.
pub(crate) struct TickedLinear(RangedCoordf64);

impl From<Range<f64>> for TickedLinear {
    fn from(r: Range<f64>) -> Self {
        Self(r.into())
    }
}

impl Ranged for TickedLinear {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.0.map(v, limit)
    }
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let r = self.0.range();
        tick_values(r.start, r.end, hint.max_num_points())
    }
    fn range(&self) -> Range<f64> {
        self.0.range()
    }
}

impl ValueFormatter<f64> for TickedLinear {
    fn format_ext(&self, v: &f64) -> String {
        let r = self.0.range();
        LinearLabels::new(r.start, r.end, 10).label(*v)
    }
}

/// Labels of the ticks of a linear axis.
pub(crate) struct LinearLabels {
    sci: bool,
    decimals: usize,
    mantissa: usize,
}

impl LinearLabels {
    /// The labels for `[lo, hi]` with at most `max` ticks.
    pub(crate) fn new(lo: f64, hi: f64, max: usize) -> Self {
        let v = tick_values(lo, hi, max);
        let step = match v.as_slice() {
            [a, b, ..] => b - a,
            _ => (hi - lo) / max.max(1) as f64,
        };
        let mag = hi.abs().max(lo.abs());
        let sci = mag >= 1e5 || (mag > 0.0 && mag < 1e-3);
        let ok = step.is_finite() && step > 0.0;
        let e_step = if ok { step.log10().floor() } else { 0.0 };
        let decimals = if ok {
            (-e_step).clamp(0.0, 12.0) as usize
        } else {
            2
        };
        let mantissa = if ok && mag > 0.0 {
            (mag.log10().floor() - e_step).clamp(0.0, 12.0) as usize
        } else {
            1
        };
        Self {
            sci,
            decimals,
            mantissa,
        }
    }

    /// The label of `v`.
    pub(crate) fn label(&self, v: f64) -> String {
        if self.sci {
            let d = self.mantissa;
            let s = format!("{v:.d$e}");
            match s.split_once('e') {
                Some((m, e)) if m.contains('.') => {
                    format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
                }
                _ => s,
            }
        } else {
            let d = self.decimals;
            let s = format!("{v:.d$}");
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                "0".to_string()
            } else {
                s
            }
        }
    }
}

/// The label of a tick on a log axis: `1e-6`, `0.01`, `100`, `2.5e7`.
pub(crate) fn log_label(v: &f64) -> String {
    let e = v.log10();
    if (e - e.round()).abs() < 1e-9 && !(-3.0..=4.0).contains(&e.round()) {
        format!("1e{}", e.round() as i64)
    } else if (-3.0..=4.0).contains(&e.round()) {
        let digits = (2.0 - e.floor()).clamp(0.0, 6.0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.1e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_tidy() {
        let f = LinearLabels::new(2.8, 4.0, 6);
        assert_eq!(f.label(3.0), "3.0");
        assert_eq!(f.label(-0.0), "0");
        assert_eq!(log_label(&100.0), "100");
        assert_eq!(log_label(&1e-6), "1e-6");
        assert_eq!(log_label(&0.01), "0.01");
    }
}
