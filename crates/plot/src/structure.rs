//! Where a diagram has structure: the window along x, of a given width, that holds the
//! most distinct branches of points.
//!
//! The span is cut into columns `width / 20` wide and the y axis into 200 levels across
//! the robust y range of the series ([`crate::robust_range`], so that one spike does not
//! squeeze every branch into one level). The structure of a column is the number of
//! distinct levels its points occupy (a period-`k` orbit gives `k`, chaos many); the
//! structure of a window is the sum over its 20 columns. Of the windows starting on a
//! column edge inside the span, the one with the largest sum wins (the leftmost on a
//! tie), so a single spike scores 1 and a cascade of branches scores high. Several
//! enlargements ([`structure_windows`]) are chosen one after another, each the best of
//! the windows that do not overlap those before.

use std::collections::HashSet;

use crate::ranges::robust_range;

const COLUMNS: usize = 20;
const LEVELS: f64 = 200.0;

/// The window `(x0, x0 + width)` inside `span` with the most structure in `points`
/// (the module documentation gives the measure). `None` when the width is not positive
/// and finite, the span is shorter than the width, or no finite point lies in the span.
pub fn structure_window(points: &[(f64, f64)], width: f64, span: (f64, f64)) -> Option<(f64, f64)> {
    structure_windows(points, width, span, 1).into_iter().next()
}

/// Up to `k` windows `(x0, x0 + width)` inside `span` that do not overlap, each the one
/// with the most structure among the windows that do not overlap those chosen before
/// (the first is [`structure_window`]'s); a window with no structure at all is not
/// chosen. In the order chosen. Empty where [`structure_window`] is `None`.
pub fn structure_windows(
    points: &[(f64, f64)],
    width: f64,
    span: (f64, f64),
    k: usize,
) -> Vec<(f64, f64)> {
    let (lo, hi) = span;
    if !(width.is_finite() && width > 0.0 && lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    if hi - lo < width {
        return Vec::new();
    }
    let inside: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|&(x, y)| x.is_finite() && y.is_finite() && x >= lo && x <= hi)
        .collect();
    if inside.is_empty() {
        return Vec::new();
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
    // The structure of the window starting at each column.
    let mut sums = vec![score[..COLUMNS].iter().sum::<usize>()];
    for start in 1..=score.len() - COLUMNS {
        sums.push(sums[start - 1] + score[start + COLUMNS - 1] - score[start - 1]);
    }
    let mut chosen: Vec<usize> = Vec::new();
    for pass in 0..k {
        let free = |s: usize| chosen.iter().all(|&c| s + COLUMNS <= c || c + COLUMNS <= s);
        // The largest sum, the leftmost on a tie.
        let best = (0..sums.len())
            .filter(|&s| free(s))
            .fold(None, |b: Option<usize>, s| match b {
                Some(b) if sums[b] >= sums[s] => Some(b),
                _ => Some(s),
            });
        match best {
            Some(s) if pass == 0 || sums[s] > 0 => chosen.push(s),
            _ => break,
        }
    }
    chosen
        .into_iter()
        .map(|s| {
            let x0 = (lo + s as f64 * col_w).min(hi - width);
            (x0, x0 + width)
        })
        .collect()
}
