//! Rotating the state and the pin set by 2 pi / np rotates the vector field.

mod common;

use std::f64::consts::TAU;

use common::{CASES, Rng, random_state, turn_plane};
use model::state::PHI;
use model::{ContactMode, Params, Rotor};

/// The rotation by `a` of the whole problem: the plane turned, and the rotor angle with it.
fn rotate(x: &[f64; 6], a: f64) -> [f64; 6] {
    let mut y = turn_plane(x, a);
    y[PHI] = x[PHI] + a;
    y
}

#[test]
fn rotating_state_and_pins_rotates_the_field() {
    for n_pins in [3usize, 4, 5] {
        let mut p = Params::baseline();
        p.apply_overrides(&[format!("n_pins={n_pins}"), "pin_angle0=0.3".into()])
            .unwrap();
        let rotor = Rotor::from_params(&p);
        let base = Rotor::from_params(&Params::baseline());
        let a = TAU / n_pins as f64;
        let mut rng = Rng::new(n_pins as u64);
        for case in CASES {
            for _ in 0..10 {
                // Random state and modes from the 4-pin layout, transplanted: the modes
                // are used on whatever contacts index they name.
                let (x, modes4) = random_state(&base, &Params::baseline(), case, &mut rng);
                let mut modes = vec![ContactMode::Open; n_pins + 1];
                for (j, m) in modes4.iter().enumerate().take(n_pins.min(4)) {
                    modes[j] = *m;
                }
                modes[n_pins] = modes4[4];
                // Pin j of the rotated state plays the part of pin j-1 of the original.
                let mut rot_modes = modes.clone();
                for j in 0..n_pins {
                    rot_modes[(j + 1) % n_pins] = modes[j];
                }
                let (mut f, mut g) = ([0.0; 6], [0.0; 6]);
                rotor.field(&x, &modes, &mut f);
                rotor.field(&rotate(&x, a), &rot_modes, &mut g);
                // Rates transform as the state does, but the angle rate is not shifted.
                let mut rf = rotate(&f, a);
                rf[PHI] = f[PHI];
                let scale = f.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                for i in 0..6 {
                    assert!(
                        (rf[i] - g[i]).abs() <= 1e-12 * scale,
                        "np={n_pins} {case:?}: component {i}: {} vs {} (scale {scale})",
                        rf[i],
                        g[i]
                    );
                }
            }
        }
    }
}
