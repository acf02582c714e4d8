//! Where a diagram has structure: the window along x, of a given width, that holds the
//! most distinct branches of points.
//!
//! The span is cut into columns `width / 20` wide and the y axis into 200 levels across
//! the robust y range of the series ([`crate::robust_range`], so that one spike does not
//! squeeze every branch into one level). The structure of a column is the number of
//! distinct levels its points occupy (a period-`k` orbit gives `k`, chaos many); the
//! structure of a window is the sum over its 20 columns. Of the windows starting on a
//! column edge inside the span, the one with the largest sum wins (the leftmost on a
//! tie), so a single spike scores 1 and a cascade of branches scores high.

use std::collections::HashSet;

use crate::ranges::robust_range;

const COLUMNS: usize = 20;
const LEVELS: f64 = 200.0;

/// The window `(x0, x0 + width)` inside `span` with the most structure in `points`
/// (the module documentation gives the measure). `None` when the width is not positive
/// and finite, the span is shorter than the width, or no finite point lies in the span.
pub fn structure_window(points: &[(f64, f64)], width: f64, span: (f64, f64)) -> Option<(f64, f64)> {
    let (lo, hi) = span;
    if !(width.is_finite() && width > 0.0 && lo.is_finite() && hi.is_finite()) {
        return None;
    }
    if hi - lo < width {
        return None;
    }
    let inside: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|&(x, y)| x.is_finite() && y.is_finite() && x >= lo && x <= hi)
        .collect();
    if inside.is_empty() {
        return None;
    }
    let ys: Vec<f64> = inside.iter().map(|p| p.1).collect();
    let r = robust_range(&ys, 0.0);
    let dy = (r.hi - r.lo) / LEVELS;
    let col_w = width / COLUMNS as f64;
    let n_cols = ((hi - lo) / col_w).round() as usize;
    let mut levels: Vec<HashSet<i64>> = vec![HashSet::new(); n_cols.max(COLUMNS)];
    for &(x, y) in &inside {
        let c = (((x - lo) / col_w) as usize).min(levels.len() - 1);
        let level = ((y.clamp(r.lo, r.hi) - r.lo) / dy).floor() as i64;
        levels[c].insert(level);
    }
    let score: Vec<usize> = levels.iter().map(HashSet::len).collect();
    let mut best = (0usize, score[..COLUMNS].iter().sum::<usize>());
    let mut sum = best.1;
    for start in 1..=score.len() - COLUMNS {
        sum = sum + score[start + COLUMNS - 1] - score[start - 1];
        if sum > best.1 {
            best = (start, sum);
        }
    }
    let x0 = (lo + best.0 as f64 * col_w).min(hi - width);
    Some((x0, x0 + width))
}
