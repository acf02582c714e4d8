//! Checks of the rotor's periodic orbits against independent oracles: the saltation-aware
//! monodromy against central differences of the section map.

use continuation::ShootSettings;
use continuation::shooting::section_map;
use model::Params;
use model::state::PHI;
use studies::branches::{
    BranchParameter, FollowSettings, OrbitSettings, RotorFamily, RotorOrbit, find_rotor_orbit,
    follow_branch,
};

/// The calibrated parameters (the studies' default set).
fn calibrated() -> Params {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/params/calibrated.toml"
    );
    Params::from_toml_file(std::path::Path::new(path)).expect("calibrated.toml")
}

/// The reduced monodromy of `P^k` by central differences of the section map in the five
/// coordinates other than `phi` (the section's tangent space), step `h (1 + |x_j|)`.
fn fd_monodromy(fam: &RotorFamily, o: &RotorOrbit, h: f64) -> Vec<f64> {
    let set = ShootSettings {
        returns: o.k,
        ..OrbitSettings::default().shoot
    };
    let sys = fam.system(o.p);
    let coords: Vec<usize> = (0..o.x.len()).filter(|&i| i != PHI).collect();
    let m = coords.len();
    let mut out = vec![0.0; m * m];
    for (b, &j) in coords.iter().enumerate() {
        let d = h * (1.0 + o.x[j].abs());
        let mut xp = o.x.clone();
        xp[j] += d;
        let mut xm = o.x.clone();
        xm[j] -= d;
        let rp = section_map(&sys, &o.section, &xp, &set).expect("map +");
        let rm = section_map(&sys, &o.section, &xm, &set).expect("map -");
        for (a, &i) in coords.iter().enumerate() {
            out[a * m + b] = (rp.x[i] - rm.x[i]) / (2.0 * d);
        }
    }
    out
}

/// An impacting orbit: the circular whirl of the calibrated set at T/Ta = 6.506 (found
/// from its steady run), continued down in T/Ta until it grazes the four pins and
/// beyond, onto the impacting whirl; the first point with contacts.
fn impact_orbit() -> (RotorFamily, RotorOrbit) {
    let fam = RotorFamily::new(calibrated(), BranchParameter::TorqueRatio).expect("family");
    let r = 1.0 + 29.0 * 15.0 / 79.0;
    let o = find_rotor_orbit(&fam, r, &OrbitSettings::default()).expect("whirl");
    let fs = FollowSettings {
        max_points: 70,
        chunk: 2,
        ..FollowSettings::default()
    };
    let b = follow_branch(&fam, &o, -1.0, &fs, |_| {}).expect("branch");
    let hit = b
        .orbits
        .iter()
        .find(|o| o.contacts.peaks.len() >= 4 && o.peak_forces().iter().all(|f| *f > 5.0))
        .cloned()
        .unwrap_or_else(|| {
            let last = b.orbits.last().expect("a point");
            panic!(
                "no orbit with pin contacts on the branch: {} points, last at T/Ta = {} with peaks {:?}; {}",
                b.orbits.len(),
                last.p,
                last.peak_forces(),
                b.stop
            )
        });
    (fam, hit)
}

/// Floquet multipliers of an impact orbit from the saltation-aware monodromy agree with
/// those of a central-difference monodromy of the section map to 1e-6 (relative to
/// `max(1, |lambda|)`).
///
/// Not yet met: on the impacting whirl at T/Ta = 3.3227 (four pin contacts per
/// revolution, multipliers ~1e3 and ~1e2) the largest multiplier agrees to 2e-5 with
/// steps h = 1e-6 and the FD estimates converge towards the saltation values as h falls
/// (1e-5, 1e-7, 1e-8 tried), but the rounding of the integrations amplified by the
/// unstable multiplier keeps the small ones at ~1e-2; a stable impact orbit is needed.
#[test]
#[ignore = "agreement 2e-5, not 1e-6, on the only impact orbit found (strongly unstable)"]
fn impact_orbit_multipliers_match_finite_differences() {
    let (fam, o) = impact_orbit();
    println!(
        "orbit at T/Ta = {:.6}: k = {}, period {:.6}, {} contacts per period, peak forces {:.4?}, {} stick entries",
        o.p,
        o.k,
        o.period,
        o.contacts.peaks.len(),
        o.peak_forces(),
        o.contacts.sticks
    );
    let m = o.x.len() - 1;
    let fd = fd_monodromy(&fam, &o, 1e-6);
    let mut mu_fd = continuation::linalg::eigenvalues(&fd, m).expect("eig");
    let mut mu = o.multipliers.clone();
    let key = |a: &(f64, f64), b: &(f64, f64)| {
        b.0.hypot(b.1)
            .total_cmp(&a.0.hypot(a.1))
            .then(b.1.total_cmp(&a.1))
    };
    mu.sort_by(key);
    mu_fd.sort_by(key);
    println!("saltation:          {mu:.10?}");
    println!("finite differences: {mu_fd:.10?}");
    for (a, b) in mu.iter().zip(&mu_fd) {
        let err = (a.0 - b.0).hypot(a.1 - b.1) / a.0.hypot(a.1).max(1.0);
        println!("  |dlambda| / max(1, |lambda|) = {err:.2e}");
        assert!(
            err <= 1e-6,
            "multiplier {a:?} vs finite differences {b:?}: {err:e}"
        );
    }
}
