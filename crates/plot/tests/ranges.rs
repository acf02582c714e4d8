//! Value ranges, ticks, the data-to-pixel map and the structure window, against
//! values computed here from their definitions.

use plot::{AxisMap, Scale, full_range, robust_range, structure_window, ticks};
use proptest::prelude::*;

/// A bifurcation-like series: 500 values in [0, 10) without gaps.
fn diagram() -> Vec<f64> {
    (0..500)
        .map(|i| 10.0 * ((i * 37 % 500) as f64) / 500.0)
        .collect()
}

fn padded(min: f64, max: f64, padding: f64) -> (f64, f64) {
    let d = (max - min) * padding;
    (min - d, max + d)
}

#[test]
fn one_spike_is_left_out_and_everything_else_kept() {
    let mut v = diagram();
    v.insert(123, 3000.0);
    let r = robust_range(&v, 0.03);
    let rest = diagram();
    let (min, max) = (0.0, rest.iter().copied().fold(f64::MIN, f64::max));
    assert!(r.hi < 3000.0, "the spike is inside: {r:?}");
    assert!(rest.iter().all(|&x| x >= r.lo && x <= r.hi), "{r:?}");
    // Exactly the padded range of the rest.
    let (lo, hi) = padded(min, max, 0.03);
    assert!(
        (r.lo - lo).abs() < 1e-12 && (r.hi - hi).abs() < 1e-12,
        "{r:?}"
    );
    assert_eq!((r.below, r.above, r.max), (0, 1, 3000.0));
    // A spike below likewise.
    let mut v = diagram();
    v.push(-3000.0);
    let r = robust_range(&v, 0.03);
    assert!(r.lo > -3000.0 && rest.iter().all(|&x| x >= r.lo && x <= r.hi));
    assert_eq!((r.below, r.above, r.min), (1, 0, -3000.0));
}

#[test]
fn without_outliers_it_is_the_padded_min_max() {
    for v in [
        diagram(),
        (0..200).map(|i| (i as f64 * 0.1).exp()).collect(),
        vec![1.0, 2.0, 4.0, 8.0],
        (0..1000).map(|i| ((i as f64) * 0.37).sin()).collect(),
    ] {
        let min = v.iter().copied().fold(f64::MAX, f64::min);
        let max = v.iter().copied().fold(f64::MIN, f64::max);
        let (lo, hi) = padded(min, max, 0.05);
        let r = robust_range(&v, 0.05);
        assert_eq!((r.below, r.above), (0, 0), "{v:?}");
        assert!((r.lo - lo).abs() <= 1e-12 * hi.abs() && (r.hi - hi).abs() <= 1e-12 * hi.abs());
        assert_eq!(full_range(&v, 0.05), r);
    }
    // A branch of many points far above is part of the diagram, not an outlier.
    let mut v = diagram();
    v.extend(std::iter::repeat_n(3000.0, 50));
    assert_eq!(robust_range(&v, 0.0).hi, 3000.0);
}

#[test]
fn data_pixel_data_is_the_identity() {
    let lin = AxisMap::new(Scale::Linear, (-3.5, 1234.25), (70.0, 1530.0));
    let log = AxisMap::new(Scale::Log, (1e-3, 1e4), (900.0, 40.0));
    for i in 0..=1000 {
        let u = i as f64 / 1000.0;
        let v = -3.5 + u * (1234.25 + 3.5);
        assert!((lin.to_data(lin.to_pixel(v)) - v).abs() <= 1e-12 * 1234.25);
        let w = 10f64.powf(-3.0 + 7.0 * u);
        assert!((log.to_data(log.to_pixel(w)) / w - 1.0).abs() <= 1e-12);
        let p = 70.0 + u * 1460.0;
        assert!((lin.to_pixel(lin.to_data(p)) - p).abs() <= 1e-12 * 1530.0);
    }
    // The ends map to the ends, a decade to a seventh of the height.
    assert!((log.to_pixel(1e-3) - 900.0).abs() < 1e-12 && (log.to_pixel(1e4) - 40.0).abs() < 1e-9);
    assert!((log.to_pixel(1e-2) - (900.0 - 860.0 / 7.0)).abs() < 1e-9);
    assert!((lin.to_pixel(-3.5) - 70.0).abs() < 1e-12);
}

/// Whether `step` is 1, 2 or 5 times a power of ten.
fn nice(step: f64) -> bool {
    let e = step.log10().floor();
    let m = step / 10f64.powf(e);
    [1.0, 2.0, 5.0, 10.0].iter().any(|n| (m - n).abs() < 1e-6)
}

proptest! {
    #[test]
    fn ticks_are_nice_and_cover_the_range(
        lo in -1e6f64..1e6,
        span_exp in -4.0f64..7.0,
        max in 2usize..11,
    ) {
        let hi = lo + 10f64.powf(span_exp);
        prop_assume!(hi > lo && (hi - lo) > 1e-9 * lo.abs().max(1.0));
        let t = ticks(lo, hi, max);
        // Nice steps are at most 2.5 times apart, so some step puts 2 to 6 ticks in any
        // range: with room for 6 labels there are at least two; with less, at least one.
        let least = if max >= 6 { 2 } else { 1 };
        prop_assert!(t.len() >= least && t.len() <= max, "{} ticks in [{lo}, {hi}]", t.len());
        prop_assert!(t[0].value >= lo - 1e-9 * (hi - lo) && t[0].value <= hi + 1e-9 * (hi - lo));
        prop_assume!(t.len() >= 2);
        // Ticks are computed in floats: allow a few units in the last place of the
        // largest tick value.
        let ulp = 8.0 * f64::EPSILON * t.iter().map(|k| k.value.abs()).fold(0.0, f64::max);
        let raw = t[1].value - t[0].value;
        let e = raw.log10().floor();
        let step = (raw / 10f64.powf(e)).round() * 10f64.powf(e);
        prop_assert!((raw - step).abs() <= ulp + 1e-12 * step && nice(step), "step {raw}");
        for (k, w) in t.windows(2).enumerate() {
            prop_assert!(((w[1].value - w[0].value) - step).abs() <= ulp + 1e-12 * step, "uneven at {k}");
            prop_assert!(w[0].label != w[1].label, "label {} twice", w[0].label);
        }
        for tk in &t {
            prop_assert!(tk.value >= lo - ulp && tk.value <= hi + ulp);
            // A multiple of the step, and its label reads back as its value.
            let k = (tk.value / step).round();
            prop_assert!((tk.value - k * step).abs() <= ulp + 1e-12 * step, "{} off the grid", tk.value);
            let back: f64 = tk.label.parse().map_err(|_| TestCaseError::fail(tk.label.clone()))?;
            prop_assert!((back - tk.value).abs() <= ulp + 1e-6 * step, "{} for {}", tk.label, tk.value);
        }
        // Covering: no more than a step is left without a tick at either end.
        prop_assert!(t[0].value - lo <= step + ulp);
        prop_assert!(hi - t[t.len() - 1].value <= step + ulp);
    }
}

#[test]
fn structure_window_finds_the_branches() {
    // One branch on [0, 100] except on [40, 50], where eight branches are, plus one
    // spike at x = 80 far above everything.
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for i in 0..1000 {
        let x = i as f64 * 0.1;
        if (40.0..50.0).contains(&x) {
            for k in 0..8 {
                pts.push((x, 1.0 + k as f64 * 0.5));
            }
        } else {
            pts.push((x, 2.0 + 0.001 * x));
        }
    }
    pts.push((80.0, 3000.0));
    let (a, b) = structure_window(&pts, 10.0, (0.0, 100.0)).unwrap();
    assert!((b - a - 10.0).abs() < 1e-12);
    assert!(
        (a - 40.0).abs() < 1e-9,
        "window [{a}, {b}], expected [40, 50]"
    );
    // A narrower window lies inside the band.
    let (a, b) = structure_window(&pts, 4.0, (0.0, 100.0)).unwrap();
    assert!(a >= 40.0 - 1e-9 && b <= 50.0 + 1e-9, "[{a}, {b}]");
    // Restricted to a span without the band, it stays in the span.
    let (a, b) = structure_window(&pts, 10.0, (60.0, 100.0)).unwrap();
    assert!(a >= 60.0 && b <= 100.0);
    assert_eq!(structure_window(&pts, 200.0, (0.0, 100.0)), None);
    assert_eq!(structure_window(&pts, f64::NAN, (0.0, 100.0)), None);
}
