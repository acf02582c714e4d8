//! The contact geometry on `nalgebra` vectors computes the paper's formulas (`paper/model.md`,
//! contact kinematics) in their written floating-point order, bit for bit, on `f64` and
//! on first and second order dual numbers: the studies' datasets depend on every last bit.
//!
//! Oracles: the formulas written out below in the order of the model (the order the
//! contact laws were first written in, before the vector types); and the geometry
//! itself: unit normals, tangents at right angles, the ring's gap `R0 - |B|`, a contact
//! point `|B| + rho` from the axis (on the ring's circle when the gap closes), the pins' gap `|P - B| - rho`.

use model::real::{Dual, Real};
use model::state::{DPHI, DU, DV, ROTOR_DIM, U, V};
use model::{ContactLaw, Kinematics, Params, Pins, Ring, TurningRace};

/// Every bit of a scalar, derivative parts included.
trait Bits: Real {
    fn bits(self) -> Vec<u64>;
}
impl Bits for f64 {
    fn bits(self) -> Vec<u64> {
        vec![self.to_bits()]
    }
}
impl<R: Bits> Bits for Dual<R> {
    fn bits(self) -> Vec<u64> {
        let mut b = self.re.bits();
        b.extend(self.du.bits());
        b
    }
}

fn kin_bits<R: Bits>(k: &Kinematics<R>) -> Vec<Vec<u64>> {
    vec![
        k.gap.bits(),
        k.normal[0].bits(),
        k.normal[1].bits(),
        k.tangent[0].bits(),
        k.tangent[1].bits(),
        k.lever.bits(),
        k.slip.bits(),
        k.penetration_rate.bits(),
    ]
}

/// The ring's kinematics as the model writes them.
fn ring_formula<R: Real>(clearance: f64, rho: f64, x: &[R]) -> Kinematics<R> {
    let r2 = x[U] * x[U] + x[V] * x[V];
    let (r, n) = if r2.value() > 0.0 {
        let r = r2.sqrt();
        (r, [x[U] / r, x[V] / r])
    } else {
        (R::zero(), [R::cst(1.0), R::zero()])
    };
    let t = [-n[1], n[0]];
    Kinematics {
        gap: -r + clearance,
        normal: n,
        tangent: t,
        lever: R::cst(rho),
        slip: x[DU] * t[0] + x[DV] * t[1] + x[DPHI] * rho,
        penetration_rate: n[0] * x[DU] + n[1] * x[DV],
    }
}

fn ring_event_gap_formula<R: Real>(clearance: f64, x: &[R]) -> R {
    (-(x[U] * x[U] + x[V] * x[V]) + clearance * clearance) / (2.0 * clearance)
}

fn ring_contact_point_formula(rho: f64, x: &[f64]) -> [f64; 2] {
    let r = x[U].hypot(x[V]);
    if r > 0.0 {
        [x[U] + rho * x[U] / r, x[V] + rho * x[V] / r]
    } else {
        [rho, 0.0]
    }
}

/// Pin `j`'s kinematics as the model writes them.
fn pin_formula<R: Real>([px, py]: [f64; 2], rho: f64, x: &[R]) -> (Kinematics<R>, R) {
    let dx = -x[U] + px;
    let dy = -x[V] + py;
    let dist = (dx * dx + dy * dy).sqrt();
    let n = [dx / dist, dy / dist];
    let t = [-n[1], n[0]];
    let kin = Kinematics {
        gap: dist - rho,
        normal: n,
        tangent: t,
        lever: dist,
        slip: x[DU] * t[0] + x[DV] * t[1] + x[DPHI] * dist,
        penetration_rate: n[0] * x[DU] + n[1] * x[DV],
    };
    (kin, (dx * dx + dy * dy).sqrt() - rho)
}

/// A small deterministic generator (64-bit LCG, top 53 bits).
struct Lcg(u64);
impl Lcg {
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// States across the bearing (`[u, du, v, dv, phi, dphi, psi, dpsi]`), the centre and
/// the axes among them.
fn states(rng: &mut Lcg, p: &Params) -> Vec<[f64; 8]> {
    let mut out = Vec::new();
    for i in 0..400 {
        let r = match i {
            0 => 0.0,
            _ => rng.uniform(0.0, p.r0 * 1.05),
        };
        let a = match i % 5 {
            1 => 0.0,
            2 => std::f64::consts::FRAC_PI_2,
            _ => rng.uniform(0.0, std::f64::consts::TAU),
        };
        let mut x = [0.0; 8];
        x[U] = r * a.cos();
        x[V] = if i % 5 == 1 { 0.0 } else { r * a.sin() };
        x[DU] = rng.uniform(-2.0, 2.0);
        x[DV] = rng.uniform(-2.0, 2.0);
        x[DPHI] = rng.uniform(-1.0, 3.0);
        x[ROTOR_DIM + 1] = rng.uniform(-1.0, 1.0);
        out.push(x);
    }
    out
}

/// Seeding directions: every coordinate alone (so that derivative parts are exact zeros
/// with their signs), and random ones.
fn directions(rng: &mut Lcg) -> Vec<[f64; 8]> {
    let mut out: Vec<[f64; 8]> = (0..8)
        .map(|k| {
            let mut v = [0.0; 8];
            v[k] = 1.0;
            v
        })
        .collect();
    for _ in 0..3 {
        out.push(std::array::from_fn(|_| rng.uniform(-1.0, 1.0)));
    }
    out
}

/// Asserts that contact `j` of `law` at `x` has the formula's kinematics `kin` and event
/// gap `gap`, bit for bit; `what` names the contact and `ctx` the state.
fn assert_contact_bits<L: ContactLaw, R: Bits>(
    law: &L,
    j: usize,
    x: &[R],
    (kin, gap): (Kinematics<R>, R),
    what: &str,
    ctx: &str,
) {
    assert_eq!(
        kin_bits(&law.kinematics(j, x)),
        kin_bits(&kin),
        "{what} {ctx}"
    );
    assert_eq!(
        law.event_gap(j, x).bits(),
        gap.bits(),
        "{what} event gap {ctx}"
    );
}

/// Checks the laws against the formulas at `x` over one scalar type.
fn same_bits<R: Bits>(ring: &Ring, race: &TurningRace, pins: &Pins, x: &[R], ctx: &str) {
    let formula = ring_formula(ring.clearance, ring.rho, x);
    let gap = ring_event_gap_formula(ring.clearance, x);
    assert_contact_bits(ring, 0, x, (formula, gap), "ring", ctx);
    let mut race_formula = ring_formula(race.clearance, race.rho, x);
    let arm = -race_formula.gap + (race.clearance + race.rho);
    race_formula.slip =
        x[DU] * race_formula.tangent[0] + x[DV] * race_formula.tangent[1] + x[DPHI] * race.rho
            - x[ROTOR_DIM + 1] * arm;
    let gap = ring_event_gap_formula(race.clearance, x);
    assert_contact_bits(race, 0, x, (race_formula, gap), "turning race", ctx);
    for (j, &tip) in pins.tips.iter().enumerate() {
        let formula = pin_formula(tip, pins.rho, x);
        assert_contact_bits(pins, j, x, formula, &format!("pin {j}"), ctx);
    }
}

fn laws() -> (Params, Ring, TurningRace, Pins) {
    let mut p = Params::baseline();
    p.ring = true;
    let ring = Ring::from_params(&p);
    let race = TurningRace::from_params(&p);
    let pins = Pins::from_params(&p);
    (p, ring, race, pins)
}

#[test]
fn the_geometry_is_the_formulas_bit_for_bit_in_f64_and_dual_numbers() {
    let (p, ring, race, pins) = laws();
    assert!(!pins.tips.is_empty());
    let mut rng = Lcg(7);
    let dirs = directions(&mut rng);
    for (i, x) in states(&mut rng, &p).iter().enumerate() {
        same_bits(&ring, &race, &pins, &x[..], &format!("f64 state {i}"));
        assert_eq!(
            ring.contact_point(0, x).map(f64::to_bits),
            ring_contact_point_formula(ring.rho, x).map(f64::to_bits),
            "ring contact point, state {i}"
        );
        assert_eq!(
            race.contact_point(0, x).map(f64::to_bits),
            ring_contact_point_formula(race.rho, x).map(f64::to_bits),
            "race contact point, state {i}"
        );
        for (d, v) in dirs.iter().enumerate() {
            let xd: Vec<Dual<f64>> = x.iter().zip(v).map(|(&a, &b)| Dual::new(a, b)).collect();
            same_bits(&ring, &race, &pins, &xd, &format!("dual state {i} dir {d}"));
            // Second order, as the stick mode's Jacobian takes it.
            let w = &dirs[(d + 3) % dirs.len()];
            let xdd: Vec<Dual<Dual<f64>>> = (0..8)
                .map(|k| Dual::new(Dual::new(x[k], v[k]), Dual::new(w[k], 0.0)))
                .collect();
            same_bits(
                &ring,
                &race,
                &pins,
                &xdd,
                &format!("dual2 state {i} dir {d}"),
            );
        }
    }
}

#[test]
fn the_geometry_is_the_bearing_s() {
    let (p, ring, _, pins) = laws();
    let mut rng = Lcg(11);
    for (i, x) in states(&mut rng, &p).iter().enumerate() {
        let r = x[U].hypot(x[V]);
        let mut kins = vec![("ring", ring.kinematics(0, &x[..]))];
        for j in 0..pins.tips.len() {
            let k = pins.kinematics(j, &x[..]);
            let [px, py] = pins.tips[j];
            let d = (px - x[U]).hypot(py - x[V]);
            assert!(
                (k.gap - (d - pins.rho)).abs() < 1e-13,
                "pin {j} gap, state {i}"
            );
            assert!((k.lever - d).abs() < 1e-13, "pin {j} lever, state {i}");
            kins.push(("pin", k));
        }
        for (name, k) in &kins {
            let [nx, ny] = k.normal;
            let [tx, ty] = k.tangent;
            assert!((nx.hypot(ny) - 1.0).abs() < 1e-15, "{name} |n|, state {i}");
            assert!((nx * tx + ny * ty).abs() < 1e-15, "{name} n.t, state {i}");
            assert!(
                (nx * ty - ny * tx - 1.0).abs() < 1e-15,
                "{name} t = (-n_y, n_x)"
            );
            let slip = x[DU] * tx + x[DV] * ty + x[DPHI] * k.lever;
            assert!((k.slip - slip).abs() < 1e-13, "{name} slip, state {i}");
        }
        let k = &kins[0].1;
        assert!((k.gap - (p.r0 - r)).abs() < 1e-14, "ring gap, state {i}");
        let c = ring.contact_point(0, x);
        // The disk's rim point nearest the wall: `|B| + rho` from the axis, which is
        // `R0 + rho - h`, on the wall's circle when the gap closes.
        let radius = c[0].hypot(c[1]) - (ring.clearance + ring.rho - k.gap);
        assert!(radius.abs() < 1e-13, "ring contact point, state {i}");
        if r > 0.0 {
            // The contact point lies on the normal through the centre.
            let along = (c[0] - x[U]) * k.normal[1] - (c[1] - x[V]) * k.normal[0];
            assert!(
                along.abs() < 1e-13,
                "ring contact point direction, state {i}"
            );
        }
    }
}
