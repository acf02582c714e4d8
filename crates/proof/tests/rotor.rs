//! The rotor's proof model against the workbench's model, and the proof of the lemon orbit.
//!
//! Oracles: the model's floating point field (`model::Rotor::field`) at random states in
//! every mode the proof uses (all pins open; one pin slipping either way), which the
//! interval field must reproduce up to the model's own rounding (`1e-14` relative, plus
//! `kp` times a few ulps of `|d|` for the gap `|d| − ρ` of a pin in contact); the
//! periodic orbit that `rotor::branches` converges to at `T/Ta = 14.45` of
//! `data/params/calibrated.toml`, whose period and section point the validated return of
//! its section point must reproduce to the shooting tolerance. The full proof (a box of
//! radius `1e-6`, the derivative carried through the contacts) takes minutes and is
//! `#[ignore]`d (existence and stability at radius `1e-6` and at `1e-9`, and the
//! 100-radii-shifted box refused):
//!
//! ```text
//! cargo test --offline --release -p proof --test rotor -- --ignored
//! ```

use std::path::Path;

use model::{ContactMode, Params, Rotor, SlipDir};
use proof::Interval;
use proof::rotor::map::{OrbitProof, RotorMap, SECTION_COORDS, prove, slip_sequence};
use proof::rotor::{PinMode, RotorConstants, RotorField};
use proof::taylor::{Integrator, VectorField};
use rotor::branches::{
    BranchParameter, OrbitSettings, RotorFamily, RotorOrbit, find_rotor_orbit, section_phase,
};

fn params() -> Params {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/calibrated.toml");
    let mut p = Params::from_toml_file(&path).expect("calibrated parameters");
    p.torque_ratio = 14.45;
    p.validate().expect("valid parameters");
    p
}

fn constants(p: &Params) -> RotorConstants {
    let model::Drive::Quadratic(d) = model::Drive::from_params(p) else {
        panic!("quadratic drive expected");
    };
    let pins = model::contact::Pins::from_params(p);
    RotorConstants {
        k: p.k(),
        zeta: p.zeta,
        t0: d.t0,
        cq: d.cq,
        rho: pins.rho,
        tips: pins.tips.clone(),
        kp: pins.surface.stiffness,
        mu: pins.surface.friction,
        ring: p.ring.then_some(p.r0),
    }
}

/// xorshift64*: reproducible uniform numbers in `[a, b)`.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        a + (b - a) * ((r >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn the_interval_field_is_the_models_field_in_every_mode() {
    let p = params();
    let c = constants(&p);
    let model = Rotor::from_params(&p);
    let n_pins = c.tips.len();
    assert_eq!(model.n_contacts(), n_pins + 1, "pins and the ring");
    let mut modes: Vec<Vec<PinMode>> = vec![vec![PinMode::Open; n_pins]];
    for j in 0..n_pins {
        for positive in [true, false] {
            let mut m = vec![PinMode::Open; n_pins];
            m[j] = PinMode::Slip(positive);
            modes.push(m);
        }
    }
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut worst = 0.0_f64;
    for m in &modes {
        let field = RotorField {
            c: c.clone(),
            modes: m.clone(),
        };
        let mut cm: Vec<ContactMode> = m
            .iter()
            .map(|pm| match pm {
                PinMode::Open => ContactMode::Open,
                PinMode::Slip(true) => ContactMode::Slip(SlipDir::Positive),
                PinMode::Slip(false) => ContactMode::Slip(SlipDir::Negative),
            })
            .collect();
        cm.push(ContactMode::Open);
        for _ in 0..200 {
            let x = [
                rng.uniform(-3.5, 3.5),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-3.5, 3.5),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-10.0, 10.0),
                rng.uniform(0.1, 5.0),
            ];
            let mut dx = [0.0; 6];
            model.field(&x, &cm, &mut dx);
            let xi: Vec<Interval> = x.iter().map(|&v| Interval::point(v)).collect();
            let fi = field.eval(&xi);
            // A contact's normal force is kp (|d| − ρ) with |d| ≈ ρ ≈ 45: the model's
            // rounding of the gap, a few ulps of |d|, is multiplied by kp.
            let gap_ulps = m
                .iter()
                .enumerate()
                .filter(|(_, pm)| **pm != PinMode::Open)
                .map(|(j, _)| 8.0 * f64::EPSILON * c.kp * (c.pin_gap(j, &xi).mid() + c.rho))
                .fold(0.0, f64::max);
            for i in 0..6 {
                let scale = dx[i].abs().max(1.0);
                let err = (fi[i].mid() - dx[i]).abs();
                worst = worst.max(err / scale);
                assert!(
                    err <= 1e-14 * scale + gap_ulps && fi[i].width() <= 1e-12 * scale + gap_ulps,
                    "mode {m:?}, x = {x:?}, component {i}: interval {} vs model {:e}",
                    fi[i],
                    dx[i]
                );
            }
            // The gaps: the model's pin gaps and the ring's event gap.
            let ring = c.ring_gap(&xi);
            let cr = p.r0;
            let b2 = x[0] * x[0] + x[2] * x[2];
            let ring_model = (-b2 + cr * cr) / (2.0 * cr);
            assert!((ring.mid() - ring_model).abs() <= 1e-14 * ring_model.abs().max(1.0));
        }
    }
    println!("largest relative difference from the model's field: {worst:e}");
}

fn lemon() -> RotorOrbit {
    let p = params();
    let fam = RotorFamily::new(p.clone(), BranchParameter::TorqueRatio).expect("family");
    find_rotor_orbit(&fam, p.torque_ratio, &OrbitSettings::default()).expect("the lemon orbit")
}

fn lemon_map(orbit: &RotorOrbit, c: RotorConstants) -> RotorMap {
    let n_pins = c.tips.len();
    let mut peaks = orbit.contacts.peaks.clone();
    peaks.sort_by(|a, b| a.phi_onset.total_cmp(&b.phi_onset));
    let pins: Vec<usize> = peaks
        .iter()
        .map(|q| usize::try_from(q.contact).expect("a pin"))
        .collect();
    let legs = slip_sequence(&pins, n_pins).expect("a pin");
    RotorMap {
        c,
        phase: section_phase(&orbit.section),
        legs,
        integrator: Integrator {
            order: 16,
            h: 0.03125,
            h_min: 0.03125 / 1024.0,
        },
        t_max: 50.0,
    }
}

#[test]
fn the_validated_return_of_the_lemons_section_point_is_the_shooting_orbit() {
    let orbit = lemon();
    assert_eq!(orbit.k, 1, "one revolution per period");
    let mut pins: Vec<i64> = orbit.contacts.peaks.iter().map(|q| q.contact).collect();
    pins.sort_unstable();
    assert_eq!(
        pins,
        vec![0, 2],
        "a lemon on pins 0 and 2, one contact each"
    );
    let map = lemon_map(&orbit, constants(&params()));
    let x: Vec<Interval> = orbit.x.iter().map(|&v| Interval::point(v)).collect();
    let img = map.image(&x, false).expect("validated return");
    let t = img.crossing.t;
    println!(
        "period {t} (width {:e}), shooting {}",
        t.width(),
        orbit.period
    );
    // The shooting orbit is a Newton iterate to 1e-9; the enclosure is the exact return.
    assert!(
        (t.mid() - orbit.period).abs() <= 1e-7,
        "period {t} vs shooting {}",
        orbit.period
    );
    assert!(t.width() <= 1e-9, "period enclosure {t} too wide");
    for &i in &SECTION_COORDS {
        let xi = img.crossing.x[i];
        assert!(
            (xi.mid() - orbit.x[i]).abs() <= 1e-7,
            "coordinate {i}: return {xi} vs section point {}",
            orbit.x[i]
        );
    }
    assert_eq!(img.switches.len(), 4, "onset and release at two pins");
}

fn centre_and_radius(orbit: &RotorOrbit, shift: f64, r: f64) -> ([f64; 5], [f64; 5]) {
    let mut centre = [0.0; 5];
    for (k, &i) in SECTION_COORDS.iter().enumerate() {
        centre[k] = orbit.x[i] + shift * r;
    }
    (centre, [r; 5])
}

/// The lemon and the proof on the box of radius `r` about it shifted by `shift` radii
/// (verdict printed).
fn prove_about_the_lemon(shift: f64, r: f64) -> (RotorOrbit, OrbitProof) {
    let orbit = lemon();
    let map = lemon_map(&orbit, constants(&params()));
    let (centre, radius) = centre_and_radius(&orbit, shift, r);
    let out = prove(&map, &centre, &radius);
    println!("{}", out.verdict_text());
    (orbit, out)
}

#[test]
#[ignore = "minutes: the derivative through both contacts on a box"]
fn a_box_shifted_by_a_hundred_radii_is_not_proved() {
    let (_, out) = prove_about_the_lemon(100.0, 1e-6);
    assert!(out.verdict.is_err(), "a wrong candidate was proved");
}

#[test]
#[ignore = "minutes: the derivative through both contacts on a box"]
fn the_lemon_exists_in_a_box_of_radius_1e_9_about_the_shooting_orbit_and_is_stable() {
    assert_the_lemon_is_proved(1e-9);
}

#[test]
#[ignore = "minutes: the derivative through both contacts on a box"]
fn the_lemon_exists_in_a_box_of_radius_1e_6_about_the_shooting_orbit_and_is_stable() {
    assert_the_lemon_is_proved(1e-6);
}

/// Existence (the Krawczyk operator inside the box of radius `r`), the period, and every
/// multiplier inside the unit circle.
fn assert_the_lemon_is_proved(r: f64) {
    let (orbit, out) = prove_about_the_lemon(0.0, r);
    assert!(out.exists, "Krawczyk not proved: {}", out.verdict_text());
    let k = out.k.as_ref().expect("the Krawczyk operator");
    for (ki, xi) in k.iter().zip(&out.x) {
        assert!(ki.interior(*xi), "K = {ki} not inside {xi}");
    }
    let t = out.period.expect("the period");
    assert!((t.mid() - orbit.period).abs() <= 1e-7, "period {t}");
    // Stability: every member of DP(X) has its spectrum inside the unit circle.
    let rho = out.spectral_bound.expect("a multiplier bound");
    assert!(
        rho < 1.0,
        "multipliers bounded by {rho}: {}",
        out.verdict_text()
    );
    assert!(out.verdict.is_ok(), "{}", out.verdict_text());
}
