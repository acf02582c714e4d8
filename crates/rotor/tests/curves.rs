//! The rotor's circular whirl grazing the pins: the continuation's located grazing, in
//! `T/Ta` and along the gap, against the closed form of `rotor::curves`; the impacting
//! whirl past it, its Floquet multipliers against finite differences.

use continuation::Family;
use continuation::continuation::{Branch, ContSettings, continue_branch};
use continuation::shooting::{multipliers, section_map};
use model::Params;
use rotor::curves::{
    ANGLE_SECTION, InTorque, grazing_curve, locate_whirl_grazing, rotor_cont_settings, whirl,
    whirl_grazing, whirl_orbit,
};

fn params() -> Params {
    Params::from_toml_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/params/calibrated.toml"
    )))
    .unwrap()
}

/// The calibrated rotor with the light shaft damping of the first calibration,
/// `zeta = 0.01`: there the whirl continued below its grazing turns onto an impacting
/// whirl above it. (At the calibrated `zeta = 0.05` the grazing is located as well, to
/// 4e-13, but the branch does not turn onto an impacting whirl.)
fn params_light_damping() -> Params {
    let mut p = params();
    p.apply_overrides(&["zeta=0.01"]).unwrap();
    p
}

/// The whirl of `p` continued down in `T/Ta` from 0.1 above its grazing (60 steps, up to
/// `T/Ta = 3.6`) at `rtol`: the family, the settings and the branch.
fn past_grazing(p: &Params, rtol: f64) -> (InTorque, ContSettings, Branch) {
    let (s_g, _) = whirl_grazing(p).unwrap();
    let mut set = rotor_cont_settings(p, rtol);
    set.p_max = 3.6;
    set.steps = 60;
    let (o, r0) = whirl_orbit(p, s_g + 0.1, &set.shoot).unwrap();
    let fam = InTorque(p.clone());
    let br = continue_branch(&fam, &ANGLE_SECTION, &o.x, r0, -1.0, &set).unwrap();
    (fam, set, br)
}

#[test]
fn whirl_is_a_fixed_point_of_the_section_map() {
    // The closed-form whirl solves the shooting equations as found by Newton.
    let p = params();
    for s in [1.4, 1.8, 2.5] {
        let (x, r) = whirl(&p, s);
        let set = rotor_cont_settings(&p, 1e-11);
        let (o, _) = whirl_orbit(&p, s, &set.shoot).unwrap();
        let err =
            o.x.iter()
                .zip(&x)
                .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        println!("speed {s}: T/Ta = {r:.9}, |Newton - closed form| = {err:.1e}");
        assert!(err < 1e-8, "{err:e}");
    }
}

#[test]
fn whirl_grazing_matches_closed_form() {
    let p = params();
    let (s_g, r_g) = whirl_grazing(&p).unwrap();
    let set = rotor_cont_settings(&p, 1e-11);
    let b = locate_whirl_grazing(&p, s_g + 0.3, &set).unwrap();
    let radius = b.point.x[0].hypot(b.point.x[2]);
    println!(
        "whirl grazes pins {:?} at T/Ta = {:.12} (closed form {r_g:.12}, diff {:.1e}); speed {:.12} ({s_g:.12}); radius {radius:.12} (gap {})",
        b.events,
        b.point.p,
        b.point.p - r_g,
        b.point.x[5],
        p.pin_gap()
    );
    assert_eq!(b.events, vec![0, 3, 6, 9], "all four pins at once");
    assert!((b.point.p - r_g).abs() < 1e-8);
    assert!((b.point.x[5] - s_g).abs() < 1e-8);
}

#[test]
fn grazing_curve_along_the_pin_length_matches_closed_form() {
    let p = params();
    let qs = [1.6, 1.7, 1.8];
    let set = rotor_cont_settings(&p, 1e-11);
    let curve = grazing_curve(&p, "lp", &qs, &set).unwrap();
    assert!(curve.stopped.is_none(), "{:?}", curve.stopped);
    let mut worst = 0.0f64;
    for cp in &curve.points {
        let mut q = p.clone();
        q.lp = cp.q;
        let (_, r_g) = whirl_grazing(&q).unwrap();
        println!(
            "lp = {:.2}: T/Ta = {:.12} (closed form {r_g:.12}, diff {:.1e})",
            cp.q,
            cp.point.p,
            cp.point.p - r_g
        );
        worst = worst.max((cp.point.p - r_g).abs());
    }
    assert_eq!(curve.points.len(), qs.len() + 1);
    assert!(worst < 1e-8, "{worst:e}");
}

/// At the calibrated damping, toward shorter pins (the side the `regimes` map covers).
#[test]
fn grazing_curve_toward_shorter_pins_matches_closed_form_at_the_calibrated_damping() {
    let p = params();
    let qs = [1.5, 1.4, 1.3, 1.2, 1.1, 1.0];
    let set = rotor_cont_settings(&p, 1e-11);
    let curve = grazing_curve(&p, "lp", &qs, &set).unwrap();
    assert!(curve.stopped.is_none(), "{:?}", curve.stopped);
    assert_eq!(curve.points.len(), qs.len() + 1);
    let mut worst = 0.0f64;
    for cp in &curve.points {
        let mut q = p.clone();
        q.lp = cp.q;
        let (_, r_g) = whirl_grazing(&q).unwrap();
        worst = worst.max((cp.point.p - r_g).abs());
    }
    println!("zeta = {}: worst |T/Ta - closed form| {worst:.1e}", p.zeta);
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn whirl_continues_past_grazing_onto_the_impacting_whirl() {
    // Compliant pins: the section map is C^1 at the grazing and the branch goes round
    // the corner onto an impacting whirl (all four pins once per revolution) that exists
    // on the same side, T/Ta above the grazing value.
    let p = params_light_damping();
    let (_, r_g) = whirl_grazing(&p).unwrap();
    let (_, _, br) = past_grazing(&p, 1e-11);
    let g: Vec<f64> = br
        .bifurcations
        .iter()
        .filter(|b| b.kind == continuation::BifurcationKind::Grazing)
        .map(|b| b.point.p)
        .collect();
    let impacting: Vec<_> = br
        .points
        .iter()
        .filter(|q| q.gaps[..4].iter().all(|g| g.fired > 0))
        .collect();
    println!(
        "grazings {g:?} (closed form {r_g:.12}); {} impacting points, T/Ta from {:.6} to {:.6}, largest multiplier at the last {:?}",
        impacting.len(),
        impacting.first().map_or(f64::NAN, |q| q.p),
        impacting.last().map_or(f64::NAN, |q| q.p),
        impacting.last().map(|q| q.multipliers[0])
    );
    assert!(!g.is_empty() && (g[0] - r_g).abs() < 1e-8);
    assert!(impacting.len() >= 3, "continued onto the impacting whirl");
    assert!(
        impacting.iter().all(|q| q.p > r_g),
        "the impacting whirl lies above the grazing"
    );
}

/// Floquet multipliers of a rotor impact orbit, the impacting whirl (all four pins once
/// per revolution, reached by continuing the contact-free whirl past its grazing), from
/// the saltation-aware monodromy against central differences of the section map.
///
/// Finite differences resolve the monodromy to about `1e-7 |DP|` (perturbation `h`,
/// integration at `rtol 1e-13`): the multipliers are compared relative to the spectral
/// radius, the ones of modulus above 1 also relative to themselves.
#[test]
fn impact_orbit_multipliers_match_finite_differences() {
    let p = model::Params::from_toml_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        // The first calibration (zeta = 0.01), where the whirl continued past its grazing
        // turns onto the impacting whirl (above).
        "/../../data/params/calibrated-zeta0.01.toml"
    )))
    .unwrap();
    let (fam, set, br) = past_grazing(&p, 1e-12);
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
