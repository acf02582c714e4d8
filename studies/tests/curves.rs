//! The rotor's circular whirl grazing the pins: the continuation's located grazing, in
//! `T/Ta` and along the gap, against the closed form of `rotor::curves`.

use model::Params;
use rotor::curves::{
    ANGLE_SECTION, InTorque, grazing_curve, locate_whirl_grazing, rotor_cont_settings, whirl,
    whirl_grazing, whirl_orbit,
};

fn params() -> Params {
    Params::from_toml_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/params/calibrated.toml"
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
    let (s_g, r_g) = whirl_grazing(&p).unwrap();
    let mut set = rotor_cont_settings(&p, 1e-11);
    set.p_max = 3.6;
    set.steps = 60;
    let (o, r0) = whirl_orbit(&p, s_g + 0.1, &set.shoot).unwrap();
    let fam = InTorque(p.clone());
    let br =
        continuation::continuation::continue_branch(&fam, &ANGLE_SECTION, &o.x, r0, -1.0, &set)
            .unwrap();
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
