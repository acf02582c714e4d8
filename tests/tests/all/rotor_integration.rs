//! The baseline rotor through the event-driven integrator: energy balance, saltation
//! against finite differences of the flow, the stalls that stop other integrators,
//! agreement between methods, and a parallel sweep's results in index order whatever
//! order its points complete in.

use integrator::{Integrator, Method, Settings, Variational};
use model::state::{DPHI, PHI};
use model::{EventKind, Params, Rotor, RotorSystem};
use rotor::run::{ContactLog, rotor_integrator};

/// The rotor of `p` from its initial state to `t_end` (DOP853, tolerances `1e-10`,
/// `1e-12`): the integrator there and the contact log of the run.
fn logged_run(p: &Params, t_end: f64) -> (Integrator<RotorSystem>, ContactLog) {
    let mut it =
        rotor_integrator(p, Method::Dop853, Settings::with_tolerances(1e-10, 1e-12)).unwrap();
    let mut log = ContactLog::default();
    it.integrate(t_end, &mut log).unwrap();
    (it, log)
}

fn params(overrides: &[&str]) -> Params {
    let mut p = Params::baseline();
    p.apply_overrides(overrides).expect("valid overrides");
    p
}

/// With zeta = cq = mu = 0 the only power is the constant motor torque's, so
/// E(tau) - E(0) = r Ta (phi(tau) - phi(0)) / k exactly, through every pin and ring contact.
#[test]
fn integrated_energy_balance_through_contacts() {
    let p = params(&["zeta=0", "cq_hat=0", "mu=0", "mu_ring=0", "torque_ratio=5"]);
    let mut it =
        rotor_integrator(&p, Method::Dop853, Settings::with_tolerances(1e-12, 1e-14)).unwrap();
    let mut log = ContactLog::default();
    let rotor = it.system().rotor().clone();
    let x0 = it.state().to_vec();
    let e0 = rotor.energy(&x0, it.system().modes()).total();
    it.integrate(200.0, &mut log).unwrap();
    let x = it.state();
    let e1 = rotor.energy(x, it.system().modes()).total();
    let work = p.torque_ratio * p.ta() * (x[PHI] - x0[PHI]) / p.k();
    let impacts = log.count(EventKind::Onset);
    assert!(
        impacts >= 10,
        "the test needs contacts: only {impacts} onsets"
    );
    let rel = ((e1 - e0) - work).abs() / work.abs();
    assert!(
        rel < 1e-8,
        "motor work {work} vs energy change {} (rel {rel:e}) over {impacts} impacts",
        e1 - e0
    );
}

/// Baseline, r = 5, 2000 time units from rest: the spin stalls under pin friction, the
/// slip reverses and contacts stick; the run completes and the log shows it.
#[test]
fn baseline_r5_completes_through_stalls_and_slip_reversals() {
    let p = params(&["torque_ratio=5"]);
    let (it, log) = logged_run(&p, 2000.0);
    assert_eq!(it.t(), 2000.0);
    let sticks = log.count(EventKind::Stick);
    let unsticks = log.count(EventKind::Unstick);
    let reversals = log.count(EventKind::SlipReversal);
    assert!(
        sticks > 10 && unsticks + 1 >= sticks,
        "stick {sticks}, unstick {unsticks}"
    );
    assert!(reversals > 0, "no slip reversal logged");
    // Slowest spin at a stick or reversal: the stalls are real.
    let min_speed = log
        .kind
        .iter()
        .zip(log.state.chunks(log.dim))
        .filter(|(k, _)| **k == EventKind::Stick.code() || **k == EventKind::SlipReversal.code())
        .map(|(_, s)| s[DPHI].abs())
        .fold(f64::INFINITY, f64::min);
    assert!(min_speed < 0.2, "slowest spin at a slip event {min_speed}");
}

fn first_contact_interval(method: Method) -> (f64, f64, f64) {
    let p = params(&["torque_ratio=14.45"]);
    let mut it = rotor_integrator(&p, method, Settings::with_tolerances(1e-13, 1e-15)).unwrap();
    let mut log = ContactLog::default();
    while log.count(EventKind::Release) == 0 {
        it.integrate(it.t() + 10.0, &mut log).unwrap();
    }
    let find = |k: EventKind| {
        log.kind
            .iter()
            .position(|&c| c == k.code())
            .expect("event logged")
    };
    let onset = log.time[find(EventKind::Onset)];
    let release = log.time[find(EventKind::Release)];
    let peak = log.normal_force[find(EventKind::ForcePeak)];
    (onset, release, peak)
}

/// The first pin contact of r = 14.45 from rest, located by two different pairs.
#[test]
fn first_impact_agrees_between_dp5_and_dop853() {
    let a = first_contact_interval(Method::Dopri5);
    let b = first_contact_interval(Method::Dop853);
    assert!((a.0 - b.0).abs() <= 1e-10 * a.0, "onset {} vs {}", a.0, b.0);
    assert!(
        (a.1 - b.1).abs() <= 1e-10 * a.1,
        "release {} vs {}",
        a.1,
        b.1
    );
    assert!(
        (a.2 - b.2).abs() <= 1e-10 * a.2,
        "peak force {} vs {}",
        a.2,
        b.2
    );
}

/// The payload of one sweep point: the state after `tau = 60` from rest at torque ratio
/// `r`, then the onset count.
fn sweep_point(r: f64) -> Vec<f64> {
    let p = params(&[&format!("torque_ratio={r}")]);
    let (it, log) = logged_run(&p, 60.0);
    let mut v = it.state().to_vec();
    v.push(log.count(EventKind::Onset) as f64);
    v
}

/// `studies::sweep::run` gathers its points as they complete, from every thread of the
/// pool, and must return them in index order: the basis of "the same datasets for any
/// thread count". Here point 0 is held back until every other point has completed, so
/// the points arrive in an order other than the index order (checked), and the payloads
/// returned must be those of the same points evaluated one after another on this thread,
/// bit for bit. The points are evaluated on the pool the caller installed.
#[test]
fn a_parallel_sweep_returns_its_points_in_index_order_whatever_the_completion_order() {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::{Duration, Instant};

    /// A point's values as a journal record.
    #[derive(serde::Serialize, serde::Deserialize)]
    struct Row(Vec<f64>);
    impl studies::sweep::Record for Row {
        const NAME: &'static str = "test.Row";
        const SCHEMA: u32 = 1;
    }

    // sweep::run evaluates on the caller's pool: a pool of three threads installed here
    // (not the global one), checked inside the work.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let torques = [5.0, 14.45, 20.0, 3.0, 8.0, 26.0];
    let n = torques.len();
    let expected: Vec<Vec<f64>> = torques.iter().map(|&r| sweep_point(r)).collect();

    let dir = std::env::temp_dir().join(format!("sweep-order-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = studies::sweep::SweepSpec {
        journal: dir.join("out.h5.journal"),
        fingerprint: studies::sweep::fingerprint("sweep order test"),
        label: "order".into(),
        fresh: true,
        stop_after: None,
        progress: false,
    };
    let done = AtomicUsize::new(0);
    let order = Mutex::new(Vec::new());
    let got = pool
        .install(|| {
            studies::sweep::run(&spec, n, |i| {
                assert_eq!(
                    rayon::current_num_threads(),
                    3,
                    "point {i} evaluated outside the caller's pool"
                );
                if i == 0 {
                    let start = Instant::now();
                    while done.load(Ordering::SeqCst) < n - 1
                        && start.elapsed() < Duration::from_secs(120)
                    {
                        std::thread::sleep(Duration::from_millis(5));
                    }
                }
                let v = sweep_point(torques[i]);
                order.lock().unwrap().push(i);
                done.fetch_add(1, Ordering::SeqCst);
                Row(v)
            })
        })
        .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let order = order.into_inner().unwrap();
    assert_eq!(
        order.last(),
        Some(&0),
        "point 0 should complete last: {order:?}"
    );
    assert_eq!(got.len(), n);
    for (i, (a, Row(b))) in expected.iter().zip(&got).enumerate() {
        assert_eq!(
            a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "point {i} (T/Ta = {}), completion order {order:?}",
            torques[i]
        );
    }
}

/// The state transition matrix across a friction reversal (a jump of the vector field,
/// saltation applied) matches central differences of the flow map.
#[test]
fn saltation_across_friction_reversal_matches_finite_differences() {
    // Find a slip reversal of the baseline at r = 14.45 and the contact onset before it.
    let p = params(&["torque_ratio=14.45"]);
    let search = Settings::with_tolerances(1e-10, 1e-12);
    let mut it = rotor_integrator(&p, Method::Dop853, search.clone()).unwrap();
    let mut log = ContactLog::default();
    it.integrate(2000.0, &mut log).unwrap();
    let rev = log
        .kind
        .iter()
        .position(|&k| k == EventKind::SlipReversal.code())
        .expect("a slip reversal");
    // Start a little before the reversal (from the onset of its contact interval) and
    // stop a little after it, before anything else switches.
    let onset = (0..rev)
        .rev()
        .find(|&i| log.kind[i] == EventKind::Onset.code())
        .unwrap();
    let next = log.time[rev + 1..]
        .first()
        .copied()
        .unwrap_or(log.time[rev] + 0.1);
    let t0 = log.time[onset] + 0.5 * (log.time[rev] - log.time[onset]);
    let t1 = log.time[rev] + 0.5 * (next - log.time[rev]);
    // State at t0 from a fresh run stopped exactly there.
    let mut it = rotor_integrator(&p, Method::Dop853, search).unwrap();
    it.integrate(t0, &mut ()).unwrap();
    let x0 = it.state().to_vec();
    let modes0 = it.system().modes().to_vec();
    let rotor = Rotor::from_params(&p);
    let flow = |x: &[f64]| -> (Vec<f64>, usize) {
        let mut sys = RotorSystem::new(rotor.clone(), x);
        sys.set_modes(&modes0);
        // The flow map's noise is the event location error times the jump of the field
        // (about 2 mu fN): locate events far below the default tolerance.
        let settings = Settings {
            event_time_tol: 1e-15,
            ..Settings::with_tolerances(1e-13, 1e-15)
        };
        let mut it = Integrator::new(sys, Method::Dop853, settings, t0, x).unwrap();
        let mut log = ContactLog::default();
        it.integrate(t1, &mut log).unwrap();
        (it.state().to_vec(), log.count(EventKind::SlipReversal))
    };
    let (_, reversals) = flow(&x0);
    assert_eq!(
        reversals, 1,
        "the window must contain exactly the one reversal"
    );
    // The tangent flow with saltation.
    let mut sys = RotorSystem::new(rotor.clone(), &x0);
    sys.set_modes(&modes0);
    let var = Variational::new(sys);
    let z0 = var.initial_state(&x0).unwrap();
    let settings = Settings {
        error_dim: Some(6),
        ..Settings::with_tolerances(1e-13, 1e-15)
    };
    let mut vit = Integrator::new(var, Method::Dop853, settings, t0, &z0).unwrap();
    vit.integrate(t1, &mut ()).unwrap();
    let z = vit.state().to_vec();
    let var = vit.system();
    for j in 0..6 {
        let h = 1e-5 * x0[j].abs().max(1.0);
        let (mut xp, mut xm) = (x0.clone(), x0.clone());
        xp[j] += h;
        xm[j] -= h;
        let (fp, np) = flow(&xp);
        let (fm, nm) = flow(&xm);
        assert_eq!(
            (np, nm),
            (1, 1),
            "perturbed runs must see the same reversal"
        );
        let col: Vec<f64> = (0..6).map(|i| (fp[i] - fm[i]) / (2.0 * h)).collect();
        let scale = col.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        for i in 0..6 {
            let err = (var.phi(&z, i, j) - col[i]).abs() / scale;
            assert!(
                err < 1e-6,
                "Phi[{i}][{j}] = {} vs finite difference {} (rel {err:e})",
                var.phi(&z, i, j),
                col[i]
            );
        }
    }
}

/// The event log of r = 14.45 from rest over tau = 300: each contact interval (onset to
/// release of one contact) holds exactly one force-peak event, with a positive force.
#[test]
fn one_force_peak_per_contact_interval() {
    let p = params(&["torque_ratio=14.45"]);
    let (_, log) = logged_run(&p, 300.0);
    let (onset, release, peak) = (
        EventKind::Onset.code(),
        EventKind::Release.code(),
        EventKind::ForcePeak.code(),
    );
    let mut open: std::collections::HashMap<i64, (usize, f64)> = Default::default();
    let mut intervals = 0;
    for k in 0..log.time.len() {
        let c = log.contact[k];
        if log.kind[k] == onset {
            open.insert(c, (0, f64::NAN));
        } else if log.kind[k] == peak {
            let e = open.get_mut(&c).expect("a peak inside a contact interval");
            e.0 += 1;
            e.1 = log.normal_force[k];
        } else if log.kind[k] == release {
            let (n, f) = open.remove(&c).expect("a release after an onset");
            assert_eq!(
                n, 1,
                "contact {c}: {n} force peaks in the interval ending at {}",
                log.time[k]
            );
            assert!(f > 0.0);
            intervals += 1;
        }
    }
    assert!(intervals > 100, "{intervals} contact intervals");
}
