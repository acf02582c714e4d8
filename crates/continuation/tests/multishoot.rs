//! Multiple shooting (2 and 3 segments) on Shaw-Holmes orbits, stable and saddle,
//! against the closed form.

use std::f64::consts::PI;

use continuation::multishoot::find_multi_orbit;
use continuation::problems::ShawHolmes;
use continuation::section::Section;
use continuation::shooting::{ShootSettings, section_map};
use integrator::Direction;

#[test]
fn multiple_shooting_matches_closed_form() {
    let set = ShootSettings::default();
    for &(d, w, sign) in &[(0.0, 2.6, 1.0), (0.5, 1.8, -1.0), (0.0, 2.7, 1.0)] {
        let sys = ShawHolmes::new(0.05, w, 0.8, d);
        let exact = sys.period_one(sign).unwrap();
        for m in [2usize, 3] {
            let sections: Vec<Section> = (0..m)
                .map(|j| Section::Angle {
                    index: 2,
                    phase: 2.0 * PI * j as f64 / m as f64,
                    direction: Direction::Rising,
                })
                .collect();
            // Guesses: the exact point perturbed, flowed to each section.
            let mut x = exact.state_at_zero_phase.to_vec();
            x[0] += 2e-3;
            x[1] -= 2e-3;
            let mut guess = vec![x.clone()];
            for j in 1..m {
                let r = section_map(&sys, &sections[j], &guess[j - 1], &ShootSettings::default())
                    .unwrap();
                let mut y = r.x.clone();
                y[2] = 2.0 * PI * j as f64 / m as f64;
                guess.push(y);
            }
            let o = find_multi_orbit(&sys, &sections, &guess, &set).unwrap();
            let ex = (o.points[0][0] - exact.state_at_zero_phase[0])
                .abs()
                .max((o.points[0][1] - exact.state_at_zero_phase[1]).abs());
            let emu = (0..2)
                .map(|i| {
                    (o.multipliers[i].0 - exact.multipliers[i].0)
                        .hypot(o.multipliers[i].1 - exact.multipliers[i].1)
                })
                .fold(0.0f64, f64::max);
            println!(
                "d={d} omega={w} m={m}: state err {ex:.1e}, multipliers {:?} (exact {:?}) err {emu:.1e}, period {:.12} (2pi/omega {:.12}), {} iters",
                o.multipliers,
                exact.multipliers,
                o.period,
                2.0 * PI / w,
                o.iterations
            );
            assert!(ex < 1e-9);
            assert!(emu < 1e-8);
            assert!((o.period - 2.0 * PI / w).abs() < 1e-9);
        }
    }
}
