//! The enlargements' windows: chosen where the points have the most branches.
//!
//! Oracle: synthetic diagrams with bands of a known number of branches; each window must
//! cover its band, in the order of the bands' structure, never overlapping another.

use plot::{structure_window, structure_windows};

/// One branch along `[0, 100]` but for bands `(x0, x1, branches)`, and a spike at
/// `x = 80` far above everything.
fn diagram(bands: &[(f64, f64, usize)]) -> Vec<(f64, f64)> {
    let mut pts = Vec::new();
    for i in 0..1000 {
        let x = i as f64 * 0.1;
        match bands.iter().find(|b| x >= b.0 && x < b.1) {
            Some(b) => pts.extend((0..b.2).map(|k| (x, 1.0 + k as f64 * 0.5))),
            None => pts.push((x, 2.0 + 0.001 * x)),
        }
    }
    pts.push((80.0, 3000.0));
    pts
}

#[test]
fn three_windows_cover_the_three_bands_in_order_of_structure() {
    let pts = diagram(&[(10.0, 20.0, 5), (40.0, 50.0, 8), (65.0, 75.0, 3)]);
    let w = structure_windows(&pts, 10.0, (0.0, 100.0), 3);
    assert_eq!(w.len(), 3, "{w:?}");
    for (&(a, b), want) in w.iter().zip([40.0, 10.0, 65.0]) {
        assert!((b - a - 10.0).abs() < 1e-12, "{w:?}");
        assert!(
            (a - want).abs() < 1e-9,
            "{w:?}: expected a window at {want}"
        );
    }
    // The first is the single window's choice.
    assert_eq!(structure_window(&pts, 10.0, (0.0, 100.0)), Some(w[0]));
    // No two overlap, even when the most structured places are next to each other.
    let pts = diagram(&[(40.0, 60.0, 8)]);
    let w = structure_windows(&pts, 10.0, (0.0, 100.0), 3);
    for (i, a) in w.iter().enumerate() {
        for b in &w[i + 1..] {
            assert!(a.1 <= b.0 + 1e-9 || b.1 <= a.0 + 1e-9, "{w:?}");
        }
    }
    assert!(
        (w[0].0 - 40.0).abs() < 1e-9 && (w[1].0 - 50.0).abs() < 1e-9,
        "{w:?}"
    );
}

#[test]
fn windows_stay_in_the_span_and_refuse_what_cannot_fit() {
    let pts = diagram(&[(40.0, 50.0, 8)]);
    for &(a, b) in &structure_windows(&pts, 10.0, (60.0, 100.0), 3) {
        assert!(a >= 60.0 && b <= 100.0, "[{a}, {b}]");
    }
    // On two flat branches every window scores alike: the leftmost first, then the next
    // one clear of it; a third window of 30 does not fit in a span of 70 beside them.
    let flat: Vec<(f64, f64)> = (0..700)
        .flat_map(|i| [(i as f64 * 0.1, 1.0), (i as f64 * 0.1, 2.0)])
        .collect();
    let w = structure_windows(&flat, 30.0, (0.0, 70.0), 3);
    assert_eq!(w, vec![(0.0, 30.0), (30.0, 60.0)]);
    assert!(structure_windows(&pts, 200.0, (0.0, 100.0), 3).is_empty());
    assert!(structure_windows(&[], 10.0, (0.0, 100.0), 3).is_empty());
}
