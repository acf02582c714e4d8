//! `prove`: a computer-assisted proof of the rotor's periodic orbit at one torque.
//!
//! ```text
//! cargo run --release -p studies --bin prove -- [--params FILE] [--set key=value ...] \
//!     [--radius 1e-6] [--shift 0] [--order 16] [--step 0.03125] [--out FILE.h5]
//! ```
//!
//! Finds the orbit as `branches` does (`rotor::branches::find_rotor_orbit`: the steady
//! run, period detection, Newton on the section `phi = phase (mod 2 pi)` in the widest
//! contact-free arc), reads its mode sequence off its contact intervals (each pin in
//! contact slipping forwards), and proves it with `proof::rotor::map::prove`: the
//! Krawczyk test for the Poincaré map on the box `centre ± radius` in `(u, u', v, v',
//! phi')`, the return time enclosed, the multipliers enclosed by Gershgorin discs and by a
//! bound of the spectral radius; the verdict is `proved` only if the Krawczyk test passes
//! and that bound is below one. `--shift S` moves the box by `S` radii in every
//! coordinate (a wrong candidate, which must not be proved).
//!
//! Writes `/box/{lower,upper,centre,radius}` `[5]`, `/krawczyk/{lower,upper}` `[5]`,
//! `/period` `[2]`, `/period_box` `[2]`, `/switch_times/{lower,upper}` `[m]`,
//! `/multipliers/{re,im}_{lower,upper}` `[5]` (the Gershgorin discs' bounding boxes),
//! `/multipliers/spectral_radius_bound` (the least of `/multipliers/power_bound`, from the
//! interval powers, and `/multipliers/similarity_bound`, after the similarity to the
//! midpoint's real eigenbasis), `/derivative/{lower,upper}` `[5, 5]`,
//! `/multipliers/numerical` `[5, 2]`, `/modes`
//! `[legs, 2]` (pin in contact or `-1`, slip sign), `/numerical/x` `[6]`; root
//! attributes `verdict`, `phase`.

use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Parser;
use integrator::Method;
use model::contact::Pins;
use model::params::{DriveKind, FrictionLaw};
use model::{Drive, Params};
use proof::Interval;
use proof::rotor::map::{Leg, OrbitProof, RotorMap, SECTION_COORDS, prove, slip_sequence};
use proof::rotor::{PinMode, RotorConstants};
use proof::taylor::Integrator;
use rotor::branches::{
    BranchParameter, OrbitSettings, RotorFamily, RotorOrbit, find_rotor_orbit, section_phase,
};
use studies::cli::{CommonArgs, output_path};

/// Units of the five section coordinates `(u, u', v, v', phi')`.
const COORD_UNITS: &str = "eps, eps omega, eps, eps omega, omega";
/// Units of the state `(u, u', v, v', phi, phi')`.
const STATE_UNITS: &str = "eps, eps omega, eps, eps omega, rad, omega";

/// A proof of the periodic orbit the steady run from the initial state settles on.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/prove.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// Radius of the box in every section coordinate (unit of the coordinate).
    #[arg(long, value_name = "R", default_value_t = 1e-6)]
    radius: f64,
    /// Shift of the box's centre from the numerical orbit, in radii, in every coordinate.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    shift: f64,
    /// Order of the validated Taylor integrator.
    #[arg(long, value_name = "P", default_value_t = 16)]
    order: usize,
    /// Largest step of the validated integrator (unit 1/omega).
    #[arg(long, value_name = "H", default_value_t = 0.03125)]
    step: f64,
}

studies::study_main!(Cli, refuses: ["--quick", "--no-plot", "--fresh", "--range"]);

/// The proof's constants from the model's parameters (the same floating point numbers).
fn constants(p: &Params) -> Result<RotorConstants> {
    if p.friction != FrictionLaw::Coulomb {
        bail!("the proof covers exact Coulomb friction only");
    }
    if p.drive != DriveKind::QuadraticDrag {
        bail!("the proof covers the quadratic drag drive only");
    }
    let Drive::Quadratic(d) = Drive::from_params(p) else {
        bail!("the proof covers the quadratic drag drive only");
    };
    if p.bearing_kind() == model::BearingKind::TurningRace {
        bail!("the proof covers the pinned bearing only");
    }
    let pins = Pins::from_params(p);
    Ok(RotorConstants {
        k: p.k(),
        zeta: p.zeta,
        t0: d.t0,
        cq: d.cq,
        rho: pins.rho,
        tips: pins.tips.clone(),
        kp: pins.surface.stiffness,
        mu: pins.surface.friction,
        ring: p.ring.then_some(p.r0),
    })
}

/// The mode sequence of one period: for each contact interval in time order, open until
/// the pin's onset, slipping forwards until its release; then open to the section.
fn mode_sequence(orbit: &RotorOrbit, n_pins: usize) -> Result<Vec<Leg>> {
    let mut peaks = orbit.contacts.peaks.clone();
    peaks.sort_by(|a, b| a.phi_onset.total_cmp(&b.phi_onset));
    let mut pins = Vec::new();
    for q in &peaks {
        let Ok(j) = usize::try_from(q.contact) else {
            bail!("the orbit touches the ring (contact {})", q.contact);
        };
        if j >= n_pins {
            bail!("contact {j} is not a pin");
        }
        pins.push(j);
    }
    slip_sequence(&pins, n_pins).context("a contact is not a pin")
}

fn describe_legs(legs: &[Leg]) -> String {
    legs.iter()
        .map(|l| match l.modes.iter().position(|m| *m != PinMode::Open) {
            None => "free".to_string(),
            Some(j) => format!("pin {j} slip+"),
        })
        .collect::<Vec<_>>()
        .join(" -> ")
}

fn bounds(v: &[Interval]) -> (Vec<f64>, Vec<f64>) {
    (
        v.iter().map(|x| x.lo()).collect(),
        v.iter().map(|x| x.hi()).collect(),
    )
}

fn run(cli: Cli) -> Result<()> {
    studies::cli::ensure_positive("--radius", cli.radius)?;
    studies::cli::ensure_finite("--shift", cli.shift)?;
    studies::cli::ensure_positive("--step", cli.step)?;
    studies::cli::ensure_at_least("--order", cli.order, 2)?;
    let loaded = cli.common.load_params()?;
    let p = &loaded.params;
    let path = output_path(cli.common.out.as_deref(), "prove")?;
    let c = constants(p)?;
    let clock = Instant::now();
    let fam = RotorFamily::new(p.clone(), BranchParameter::TorqueRatio)?;
    let set = OrbitSettings::default();
    let orbit = find_rotor_orbit(&fam, p.torque_ratio, &set)
        .with_context(|| format!("the orbit at T/Ta = {}", p.torque_ratio))?;
    if orbit.k != 1 {
        bail!(
            "the orbit at T/Ta = {} returns after {} revolutions; the proof covers one",
            p.torque_ratio,
            orbit.k
        );
    }
    let found = clock.elapsed().as_secs_f64();
    let phase = section_phase(&orbit.section);
    let legs = mode_sequence(&orbit, c.tips.len())?;
    let modes = describe_legs(&legs);
    let map = RotorMap {
        c,
        phase,
        legs: legs.clone(),
        integrator: Integrator {
            order: cli.order,
            h: cli.step,
            h_min: cli.step / 1024.0,
        },
        t_max: 50.0,
    };
    let mut centre = [0.0; 5];
    let radius = [cli.radius; 5];
    for (k, &i) in SECTION_COORDS.iter().enumerate() {
        centre[k] = orbit.x[i] + cli.shift * cli.radius;
    }
    let result: OrbitProof = prove(&map, &centre, &radius);
    let seconds = clock.elapsed().as_secs_f64() - found;
    let verdict = result.verdict_text();

    let names = ["u", "du", "v", "dv", "dphi"];
    println!(
        "prove: T/Ta = {}, section phi = {phase} (mod 2 pi), orbit found in {found:.1} s",
        p.torque_ratio
    );
    println!("modes: {modes}");
    for k in 0..5 {
        println!(
            "box {:>4}: centre {:+.15e} radius {:.1e}",
            names[k], centre[k], radius[k]
        );
    }
    if let Some(kk) = &result.k {
        for k in 0..5 {
            println!("K   {:>4}: {}", names[k], kk[k]);
        }
    }
    if let Some(t) = result.period {
        println!("period  {t} (width {:.2e})", t.width());
    }
    if let Some(t) = result.period_box {
        println!("return times of the box {t}");
    }
    for (k, (cen, r)) in result.discs.iter().enumerate() {
        println!("multiplier disc {k}: |lambda - {cen}| <= {r:.3e}");
    }
    if let Some(b) = result.power_bound {
        println!("multiplier bound from the interval powers: |lambda| <= {b:.6}");
    }
    match result.similarity_bound {
        Some(b) => println!("multiplier bound after the eigenbasis similarity: |lambda| <= {b:.6}"),
        None => println!(
            "multiplier bound after the eigenbasis similarity: none (basis not proved invertible)"
        ),
    }
    if let Some(b) = result.spectral_bound {
        println!("every multiplier |lambda| <= {b:.6}");
    }
    let numeric: Vec<String> = orbit
        .multipliers
        .iter()
        .map(|(a, b)| format!("{a:+.6}{b:+.6}i"))
        .collect();
    println!("numerical multipliers (branches): {}", numeric.join(", "));
    println!("proof time {seconds:.1} s");
    println!("verdict: {verdict}");

    let mut w = studies::output::create(&path, &loaded, Method::Dop853, &set.shoot.integration)?;
    let (lo, hi) = bounds(&result.x);
    w.put(
        "/box/lower",
        &lo,
        &[5],
        COORD_UNITS,
        "box lower bounds (u, du, v, dv, dphi)",
    )?;
    w.put(
        "/box/upper",
        &hi,
        &[5],
        COORD_UNITS,
        "box upper bounds (u, du, v, dv, dphi)",
    )?;
    w.put(
        "/box/centre",
        &centre,
        &[5],
        COORD_UNITS,
        "box centre (u, du, v, dv, dphi)",
    )?;
    w.put(
        "/box/radius",
        &radius,
        &[5],
        COORD_UNITS,
        "box radius per coordinate",
    )?;
    if let Some(kk) = &result.k {
        let (lo, hi) = bounds(kk);
        w.put(
            "/krawczyk/lower",
            &lo,
            &[5],
            COORD_UNITS,
            "Krawczyk operator lower bounds",
        )?;
        w.put(
            "/krawczyk/upper",
            &hi,
            &[5],
            COORD_UNITS,
            "Krawczyk operator upper bounds",
        )?;
    }
    if let Some(t) = result.period {
        let doc = "return time of the box's centre [lower, upper]";
        w.put("/period", &[t.lo(), t.hi()], &[2], "1/omega", doc)?;
    }
    if let Some(t) = result.period_box {
        let doc = "return times of the whole box [lower, upper]";
        w.put("/period_box", &[t.lo(), t.hi()], &[2], "1/omega", doc)?;
    }
    let disc =
        |f: &dyn Fn(&(Interval, f64)) -> f64| -> Vec<f64> { result.discs.iter().map(f).collect() };
    let nd = result.discs.len();
    let doc = "Gershgorin disc bounding boxes of the map's derivative on the box";
    let re_lo = disc(&|(c, r)| (*c - Interval::point(*r)).lo());
    let re_hi = disc(&|(c, r)| (*c + Interval::point(*r)).hi());
    let im_lo = disc(&|(_, r)| -*r);
    let im_hi = disc(&|(_, r)| *r);
    w.put("/multipliers/re_lower", &re_lo, &[nd], "1", doc)?;
    w.put("/multipliers/re_upper", &re_hi, &[nd], "1", doc)?;
    w.put("/multipliers/im_lower", &im_lo, &[nd], "1", doc)?;
    w.put("/multipliers/im_upper", &im_hi, &[nd], "1", doc)?;
    if let Some(b) = result.spectral_bound {
        let doc = "upper bound of every multiplier's modulus";
        w.put("/multipliers/spectral_radius_bound", &[b], &[1], "1", doc)?;
    }
    if let Some(b) = result.power_bound {
        let doc = "upper bound of every multiplier's modulus from the interval powers";
        w.put("/multipliers/power_bound", &[b], &[1], "1", doc)?;
    }
    if let Some(b) = result.similarity_bound {
        let doc = "upper bound of every multiplier's modulus after the eigenbasis similarity";
        w.put("/multipliers/similarity_bound", &[b], &[1], "1", doc)?;
    }
    if let Some(dp) = &result.dp {
        let flat: Vec<Interval> = dp.iter().flatten().copied().collect();
        let (lo, hi) = bounds(&flat);
        let doc = "derivative of the map on the box (row-major, section coordinates)";
        w.put("/derivative/lower", &lo, &[5, 5], "1", doc)?;
        w.put("/derivative/upper", &hi, &[5, 5], "1", doc)?;
    }
    let nm: Vec<f64> = orbit
        .multipliers
        .iter()
        .flat_map(|&(a, b)| [a, b])
        .collect();
    let doc = "multipliers (re, im) of the numerical orbit (branches)";
    w.put("/multipliers/numerical", &nm, &[nm.len() / 2, 2], "1", doc)?;
    let m: Vec<i64> = legs
        .iter()
        .flat_map(|l| match l.modes.iter().position(|m| *m != PinMode::Open) {
            None => [-1, 0],
            Some(j) => [j as i64, 1],
        })
        .collect();
    w.write_i64("/modes", &m, &[legs.len(), 2])?;
    let doc = "mode sequence: pin in contact (-1 none), slip sign";
    w.set_attr("/modes", "description", doc)?;
    let sw = result.switches.clone();
    let (lo, hi) = bounds(&sw);
    w.put(
        "/switch_times/lower",
        &lo,
        &[sw.len()],
        "1/omega",
        "switching times, lower",
    )?;
    w.put(
        "/switch_times/upper",
        &hi,
        &[sw.len()],
        "1/omega",
        "switching times, upper",
    )?;
    w.put(
        "/numerical/x",
        &orbit.x,
        &[6],
        STATE_UNITS,
        "section point of the numerical orbit",
    )?;
    w.set_attr("/", "verdict", verdict.clone())?;
    w.set_attr("/", "phase", phase)?;
    w.set_attr("/", "proof_seconds", seconds)?;
    let written = w.commit()?;
    println!("prove -> {}", written.display());
    Ok(())
}
