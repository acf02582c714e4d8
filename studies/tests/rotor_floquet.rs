//! Floquet multipliers of a rotor impact orbit, the impacting whirl (all four pins once
//! per revolution, reached by continuing the contact-free whirl past its grazing), from
//! the saltation-aware monodromy against central differences of the section map.
//!
//! Finite differences resolve the monodromy to about `1e-7 |DP|` (perturbation `h`,
//! integration at `rtol 1e-13`): the multipliers are compared relative to the spectral
//! radius, the ones of modulus above 1 also relative to themselves.

use continuation::Family;
use continuation::shooting::{multipliers, section_map};
use rotor::curves::{ANGLE_SECTION, InTorque, rotor_cont_settings, whirl_grazing, whirl_orbit};

#[test]
fn impact_orbit_multipliers_match_finite_differences() {
    let p = model::Params::from_toml_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        // The first calibration (zeta = 0.01), where the whirl continued past its grazing
        // turns onto the impacting whirl (tests/curves.rs).
        "/../data/params/calibrated-zeta0.01.toml"
    )))
    .unwrap();
    let (s_g, _) = whirl_grazing(&p).unwrap();
    let mut set = rotor_cont_settings(&p, 1e-12);
    set.steps = 60;
    set.p_max = 3.6;
    let (o, r0) = whirl_orbit(&p, s_g + 0.1, &set.shoot).unwrap();
    let fam = InTorque(p.clone());
    let br =
        continuation::continuation::continue_branch(&fam, &ANGLE_SECTION, &o.x, r0, -1.0, &set)
            .unwrap();
    let pt = br
        .points
        .iter()
        .rev()
        .find(|q| q.gaps[..4].iter().all(|g| g.fired > 0))
        .expect("an impacting whirl");
    let sys = fam.build(pt.p);
    let mut shoot = set.shoot.clone();
    shoot.integration = integrator::Settings::with_tolerances(1e-13, 1e-15);
    let ret = section_map(&sys, &ANGLE_SECTION, &pt.x, &shoot).unwrap();
    let mu = multipliers(&ANGLE_SECTION, &ret.dp, 6).unwrap();
    let h = 1e-6;
    let mut dp = vec![0.0; 36];
    for c in (0..6).filter(|&c| c != 4) {
        let (mut a, mut b) = (pt.x.clone(), pt.x.clone());
        a[c] += h;
        b[c] -= h;
        let ra = section_map(&sys, &ANGLE_SECTION, &a, &shoot).unwrap();
        let rb = section_map(&sys, &ANGLE_SECTION, &b, &shoot).unwrap();
        assert_eq!(ra.count, ret.count, "same impact signature");
        assert_eq!(rb.count, ret.count, "same impact signature");
        for r in 0..6 {
            dp[r * 6 + c] = (ra.x[r] - rb.x[r]) / (2.0 * h);
        }
    }
    let fd = multipliers(&ANGLE_SECTION, &dp, 6).unwrap();
    let radius = mu[0].0.hypot(mu[0].1);
    println!("T/Ta = {:.6}, pin onsets {:?}", pt.p, &ret.count[..12]);
    for (m, f) in mu.iter().zip(&fd) {
        let d = (m.0 - f.0).hypot(m.1 - f.1);
        let modulus = m.0.hypot(m.1);
        println!(
            "saltation {m:?}  finite differences {f:?}  |diff| / spectral radius {:.1e}{}",
            d / radius,
            if modulus > 1.0 {
                format!(", relative {:.1e}", d / modulus)
            } else {
                String::new()
            }
        );
        assert!(d <= 1e-6 * radius);
        if modulus > 1.0 {
            assert!(d <= 1e-6 * modulus);
        }
    }
    assert!(radius > 1.0, "an unstable impact orbit");
}
