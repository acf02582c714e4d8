//! The basins' computation as a library: the grid of initial conditions, the endpoint of
//! runs whose attractor is known from its branch, and the grid helpers.

use std::path::Path;

use rotor::basins::{self, AttractorCriteria, Axis, GridSpec};

fn calibrated() -> model::Params {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/calibrated.toml");
    model::Params::from_toml_file(&path).unwrap()
}

/// Runs from the grid cells of T/Ta = 14.45 (calibrated) that end on the two-revolution
/// lemon orbit soon after their transient: the orbit hits one pin per half revolution
/// (four contact intervals per period of two revolutions, as its branch shows), so the
/// endpoint counts exactly 2 impacts per revolution, however early in the record the
/// cycle is found.
#[test]
fn a_cycle_found_right_after_the_transient_counts_all_its_impacts() {
    let mut p = calibrated();
    p.torque_ratio = 14.45;
    let settings =
        integrator::Settings::with_tolerances(rotor::DEFAULT_RTOL, rotor::DEFAULT_RTOL * 1e-2);
    let c = AttractorCriteria::default();
    // Cells (row, column) of an 80 x 80 grid over the clearance square whose cycle was
    // found at tau = 410 or 510, one window after the settle time.
    let grid = GridSpec::clearance_square(&p, 80);
    for (row, col) in [(29, 9), (34, 13), (35, 52)] {
        let q = grid.params_at(&p, row * grid.nx + col);
        let (u0, v0) = grid.point(row * grid.nx + col);
        let e = basins::endpoint(&q, integrator::Method::Dop853, &settings, &c).unwrap();
        assert_eq!(e.period, 2, "({u0}, {v0})");
        assert_eq!(
            e.impacts_per_revolution, 2.0,
            "({u0}, {v0}): t_end {}",
            e.t_end
        );
    }
}

/// The cells are the centres of equal cells over each range, in row-major order, and
/// a cell's parameters differ from the base ones in its two coordinates only.
#[test]
fn grid_cells_are_centres_in_row_major_order() {
    let p = calibrated();
    let g = GridSpec {
        x_axis: Axis::Du0,
        y_axis: Axis::V0,
        x: (-1.0, 3.0),
        y: (0.0, 1.0),
        nx: 4,
        ny: 2,
    };
    g.check().unwrap();
    assert_eq!(g.xs(), vec![-0.5, 0.5, 1.5, 2.5]);
    assert_eq!(g.ys(), vec![0.25, 0.75]);
    // k = row * nx + col.
    assert_eq!(g.point(6), (1.5, 0.75));
    let q = g.params_at(&p, 6);
    for i in 0..6 {
        let want = if i == Axis::Du0.index() {
            1.5
        } else if i == Axis::V0.index() {
            0.75
        } else {
            p.initial[i]
        };
        assert_eq!(q.initial[i], want, "state {i}");
    }
    // The clearance square spans the pin gap on both axes.
    let s = GridSpec::clearance_square(&p, 3);
    let gap = (-p.pin_gap(), p.pin_gap());
    assert_eq!((s.x, s.y), (gap, gap));
    // Bad grids are refused with the bad value named.
    let same = GridSpec {
        y_axis: Axis::Du0,
        ..g.clone()
    };
    assert!(same.check().unwrap_err().to_string().contains("du0"));
    let empty = GridSpec { nx: 0, ..g.clone() };
    assert!(empty.check().is_err());
    let reversed = GridSpec {
        x: (3.0, -1.0),
        ..g
    };
    assert!(reversed.check().unwrap_err().to_string().contains("3:-1"));
}

#[test]
fn linspace_includes_both_ends_and_is_evenly_spaced() {
    assert_eq!(
        rotor::linspace((2.0, 4.0), 5),
        vec![2.0, 2.5, 3.0, 3.5, 4.0]
    );
    assert_eq!(rotor::linspace((2.0, 4.0), 1), vec![2.0]);
    assert!(rotor::linspace((2.0, 4.0), 0).is_empty());
    let v = rotor::linspace((-1.0, 1.0), 201);
    assert_eq!((v[0], v[100], v[200]), (-1.0, 0.0, 1.0));
}

/// A bearing with an angle of its own, the turning race: turning, its angle `psi` grows
/// without bound, so it is no coordinate of an attractor, while its speed `psi'` is.
/// Two runs from one disk state, the race turned by 1000 rad in one of them, are the
/// same motion (the race is round: `psi` enters no force) and must be one attractor, a
/// cycle of the section: here the disk rubs the race up to speed in the transient and
/// then whirls just inside its bore with the race turning along.
#[test]
fn the_turning_race_angle_does_not_split_an_attractor() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/turning_race.toml");
    let mut p = model::Params::from_toml_file(&path).unwrap();
    p.set("u0", model::params::Value::Number(3.0)).unwrap();
    p.validate().unwrap();
    let columns = basins::point_columns(&p);
    assert_eq!(columns.join(","), "u,du,v,dv,dphi,dpsi");
    let settings =
        integrator::Settings::with_tolerances(rotor::DEFAULT_RTOL, rotor::DEFAULT_RTOL * 1e-2);
    let c = AttractorCriteria::default();
    let end = |psi0: f64| {
        let mut q = p.clone();
        q.set("psi0", model::params::Value::Number(psi0)).unwrap();
        q.validate().unwrap();
        let e = basins::endpoint(&q, integrator::Method::Dop853, &settings, &c).unwrap();
        assert!(e.status.resolved(), "{e:?}");
        assert!(!e.points.is_empty() && e.points.iter().all(|x| x.len() == columns.len()));
        // The race turns (psi grows without bound), and its speed is in the points;
        // without psi they close into a cycle.
        assert!(e.points.iter().all(|x| x[5] > 0.1), "{:?}", e.points);
        assert_eq!(e.period, 1, "{}", e.describe());
        e
    };
    let ends = vec![end(0.0), end(1000.0)];
    let grid = GridSpec {
        x_axis: Axis::U0,
        y_axis: Axis::V0,
        x: (2.0, 4.0),
        y: (-1.0, 1.0),
        nx: 2,
        ny: 1,
    };
    let b = basins::classify(&grid, ends, &c);
    assert_eq!(
        b.attractors.len(),
        1,
        "psi split an attractor: {:?}",
        b.attractors
    );
    assert_eq!(b.labels, vec![0, 0]);
}
