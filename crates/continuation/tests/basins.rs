//! Basins of a forced double-well (Duffing) oscillator: identical for 1 and 2 threads,
//! fractions converging as the grid is refined.

use continuation::basins::{BasinSettings, Grid, basins};
use continuation::problems::Duffing;
use continuation::section::Section;
use integrator::Direction;

fn run(n: usize, threads: usize) -> continuation::basins::Basins {
    // x'' + 0.3 x' - x + x^3 = 0.1 cos(t): two period-one attractors, one in each well.
    let sys = Duffing {
        c: 0.3,
        k: -1.0,
        b: 1.0,
        force: 0.1,
        omega: 1.0,
    };
    let sec = Section::Angle {
        index: 2,
        phase: 0.0,
        direction: Direction::Rising,
    };
    let grid = Grid {
        u: (-2.0, 2.0),
        w: (-2.0, 2.0),
        nu: n,
        nw: n,
    };
    let set = BasinSettings {
        transient: 30,
        samples: 8,
        ..BasinSettings::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| basins(&sys, &sec, &grid, |u, w| vec![u, w, 0.0], &set))
        .unwrap()
}

#[test]
fn basins_thread_independent_and_converging() {
    let a = run(40, 1);
    let b = run(40, 2);
    assert_eq!(a.labels, b.labels);
    assert_eq!(a.attractors, b.attractors);
    assert_eq!(a.attractors.len(), 2, "two attractors: {:?}", a.attractors);
    let mut prev: Option<Vec<f64>> = None;
    for n in [20, 40, 80] {
        let r = if n == 40 { a.clone() } else { run(n, 2) };
        println!(
            "grid {n}x{n}: fractions {:?}, unresolved {:.4}, S_b {:.4}, S_bb {:.4}",
            r.fractions, r.unresolved, r.entropy, r.boundary_entropy
        );
        if let Some(p) = &prev {
            let d = p
                .iter()
                .zip(&r.fractions)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(d < 0.05, "fractions moved by {d}");
        }
        prev = Some(r.fractions.clone());
    }
}
