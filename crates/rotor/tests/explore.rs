//! The bookkeeping of `rotor::branches::explore` on branches made by hand: which orbits
//! lie on a branch (linear interpolation between its points within 1e-2 relative), and
//! the list of distinct bifurcations.

use continuation::BifurcationKind;
use rotor::branches::{
    Exploration, OrbitContacts, Peak, RotorBifurcation, RotorBranch, RotorOrbit, angle_section,
    on_branch,
};

/// An orbit at `p` on the section of `phase`: state `(p, 2p, 3, 4, 5, 6)`, period
/// `10 + p`, two contact intervals of peak forces `p` then `3p` (in time order).
fn orbit(p: f64, phase: f64, k: usize) -> RotorOrbit {
    let peak = |force| Peak {
        contact: 0,
        force,
        release_time: 0.0,
        phi_onset: 0.0,
        phi_release: 0.0,
    };
    RotorOrbit {
        p,
        section: angle_section(phase),
        x: vec![p, 2.0 * p, 3.0, 4.0, 5.0, 6.0],
        k,
        period: 10.0 + p,
        multipliers: vec![(0.5, 0.0)],
        monodromy: Vec::new(),
        contacts: OrbitContacts {
            peaks: vec![peak(p), peak(3.0 * p)],
            sticks: 0,
            open_at_end: 0,
        },
        residual: 0.0,
        method: "single shooting",
    }
}

/// The branch of [`orbit`] at `p = 1, 2, 3` on the section of phase 0.
fn branch(bifurcations: Vec<RotorBifurcation>) -> RotorBranch {
    RotorBranch {
        k: 1,
        section: angle_section(0.0),
        orbits: [1.0, 2.0, 3.0].map(|p| orbit(p, 0.0, 1)).to_vec(),
        bifurcations,
        stop: String::new(),
    }
}

#[test]
fn an_orbit_is_on_the_branch_where_the_interpolation_meets_it() {
    let b = branch(Vec::new());
    // Between two points, on the same section: the states are linear in p.
    assert!(on_branch(&b, &orbit(1.5, 0.0, 1)));
    assert!(on_branch(&b, &orbit(2.75, 0.0, 1)));
    // A state 5 % off (beyond the 1e-2 relative tolerance) is not on it.
    let mut off = orbit(1.5, 0.0, 1);
    off.x[1] *= 1.05;
    assert!(!on_branch(&b, &off));
    // Beyond the branch's range, or of another period: not on it.
    assert!(!on_branch(&b, &orbit(3.5, 0.0, 1)));
    assert!(!on_branch(&b, &orbit(1.5, 0.0, 2)));
    // On another section the states differ; the period and the sorted peak forces match.
    let mut other = orbit(1.5, 1.0, 1);
    other.x = vec![9.0; 6];
    other.contacts.peaks.reverse();
    assert!(on_branch(&b, &other));
    other.contacts.peaks[0].force *= 1.05;
    assert!(!on_branch(&b, &other));
    let mut late = orbit(1.5, 1.0, 1);
    late.period *= 1.05;
    assert!(!on_branch(&b, &late));
}

#[test]
fn each_bifurcation_is_listed_once_by_parameter() {
    let bif = |kind, p| RotorBifurcation {
        kind,
        p,
        orbit: orbit(p, 0.0, 1),
        critical_distance: 0.0,
    };
    let pd = BifurcationKind::PeriodDoubling;
    let e = Exploration {
        branches: vec![
            (
                1.0,
                branch(vec![bif(BifurcationKind::Fold, 2.5), bif(pd, 1.23456)]),
            ),
            // The same period doubling met again (to 4 decimals), and a grazing there.
            (
                2.0,
                branch(vec![
                    bif(pd, 1.234561),
                    bif(BifurcationKind::Grazing, 1.23456),
                ]),
            ),
        ],
        skipped: Vec::new(),
    };
    assert_eq!(
        e.distinct_bifurcations(),
        ["grazing@1.2346", "period_doubling@1.2346", "fold@2.5000"]
    );
    assert_eq!(e.n_bifurcations(), 4);
    assert_eq!(e.n_points(), 6);
}

/// Stable, stable, unstable, unstable with two contacts, then one contact: three pieces,
/// each ending on the first point of the next.
#[test]
fn a_branch_is_cut_where_its_stability_or_contact_count_changes() {
    let mut b = branch(Vec::new());
    b.orbits.extend([4.0, 5.0].map(|p| orbit(p, 0.0, 1)));
    for o in &mut b.orbits[2..] {
        o.multipliers = vec![(-1.5, 0.0)];
    }
    b.orbits[4].contacts.peaks.pop();
    assert_eq!(b.pieces(), [0..3, 2..5, 4..5]);
    b.orbits.clear();
    assert!(b.pieces().is_empty());
}
