//! Forced Duffing oscillator: folds of the frequency response from pseudo-arclength
//! continuation of the stroboscopic map against harmonic balance.

use continuation::BifurcationKind;
use continuation::continuation::continue_branch;
use continuation::problems::Duffing;

mod common;
use common::{DuffingIn, duffing_section, parameters_of};

/// Local extrema of `omega(a)` on the harmonic-balance curve (both branches).
fn hb_folds(d: &Duffing) -> Vec<f64> {
    let mut out = Vec::new();
    for sign in [1.0, -1.0] {
        let w = |a: f64| d.hb_omega(a, sign);
        let da = 1e-5;
        let slope = |a: f64| match (w(a + da), w(a - da)) {
            (Some(p), Some(m)) => Some(p - m),
            _ => None,
        };
        let n = 20000;
        let amax = 2.0;
        let mut prev: Option<(f64, f64)> = None;
        for i in 1..n {
            let a = amax * i as f64 / n as f64;
            let s = slope(a);
            if let (Some((a0, s0)), Some(s1)) = (prev, s)
                && s0 * s1 < 0.0
            {
                let (mut lo, mut hi) = (a0, a);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if slope(mid).unwrap() * s0 > 0.0 {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                out.push(w(0.5 * (lo + hi)).unwrap());
            }
            prev = s.map(|s| (a, s));
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

#[test]
fn folds_match_harmonic_balance() {
    let d = Duffing {
        c: 0.02,
        k: 1.0,
        b: 0.4,
        force: 0.01,
        omega: 0.9,
    };
    let hb = hb_folds(&d);
    println!("harmonic-balance folds: {hb:?}");
    assert_eq!(hb.len(), 2);
    let sec = duffing_section();
    let x0 = [d.force / (d.k - d.omega * d.omega), 0.0, 0.0];
    let set = common::arclength(0.01, 0.05, 600, (f64::NEG_INFINITY, 1.1));
    let br = continue_branch(&DuffingIn::omega(d.clone()), &sec, &x0, d.omega, 1.0, &set).unwrap();
    let mut folds = parameters_of(&br, BifurcationKind::Fold);
    folds.sort_by(f64::total_cmp);
    println!(
        "continuation folds: {folds:?} ({} points, last omega {})",
        br.points.len(),
        br.points.last().unwrap().p
    );
    assert_eq!(folds.len(), 2);
    for (f, h) in folds.iter().zip(&hb) {
        println!(
            "fold {f:.8} vs HB {h:.8}: relative difference {:.2e}",
            (f - h).abs() / h
        );
        assert!((f - h).abs() / h < 2e-4);
    }
}
