//! Floquet multipliers of an impact orbit from the saltation-aware monodromy against a
//! finite-difference monodromy of the stroboscopic map.

use continuation::problems::ShawHolmes;
use continuation::shooting::{ShootSettings, find_orbit, multipliers, section_map};

#[test]
fn multipliers_match_finite_differences() {
    let sec = ShawHolmes::section();
    let set = ShootSettings::default();
    for &(d, w) in &[(0.0, 2.0), (0.0, 2.7), (0.5, 1.6)] {
        let sys = ShawHolmes::new(0.05, w, 0.8, d);
        let exact = sys.period_one(1.0).unwrap();
        let orbit = find_orbit(&sys, &sec, &exact.state_at_zero_phase, &set).unwrap();
        let mu = multipliers(&sec, &orbit.ret.dp, 3).unwrap();
        // Central differences of the map (x, v) -> (x, v) at phase 0.
        let h = 1e-6;
        let mut j = [0.0; 4];
        for c in 0..2 {
            let mut xp = orbit.x.clone();
            let mut xm = orbit.x.clone();
            xp[c] += h;
            xm[c] -= h;
            let a = section_map(&sys, &sec, &xp, &set).unwrap().x;
            let b = section_map(&sys, &sec, &xm, &set).unwrap().x;
            for r in 0..2 {
                j[r * 2 + c] = (a[r] - b[r]) / (2.0 * h);
            }
        }
        let fd = continuation::linalg::eigenvalues(&j, 2).unwrap();
        let err = (0..2)
            .map(|i| (mu[i].0 - fd[i].0).hypot(mu[i].1 - fd[i].1))
            .fold(0.0f64, f64::max);
        println!(
            "d={d} omega={w}: saltation {mu:?}, finite differences {fd:?}, max diff {err:.1e}"
        );
        assert!(err < 1e-6);
    }
}
