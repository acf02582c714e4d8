//! `bench_integrator`: the cost of the event-driven integrator on the baseline rotor, and
//! two peers on the same model.
//!
//! ```text
//! cargo run --release -p studies --bin bench_integrator -- [--quick] [--reps N] \
//!     [--python python3] [--no-scipy]
//! ```
//!
//! 1. **Our run**: DOP853 at `rtol 1e-10`, `atol 1e-12`, baseline rotor at `r = 14.45` from
//!    rest to `tau = 2000`, every contact transition logged ([`ContactLog`]). The run and
//!    the costs of its parts alone are measured in turn over several rounds and the
//!    fastest of each is compared (noise only adds time, and a shared machine's speed drifts
//!    over seconds, so costs measured at different moments do not compare). Printed: the
//!    wall time, the work counters, the cost of one right-hand-side
//!    evaluation measured alone on the states the run visited (with their contact modes),
//!    and the overhead ratio `wall / (rhs_evals x ns_per_eval)`. The cost alone is
//!    measured twice: on independent states, where consecutive evaluations overlap in the
//!    processor, and with each input waiting on the last output component by component,
//!    as a Runge-Kutta stage `y + h sum a_j k_j` waits on the stage before it; the ratio
//!    is printed against both.
//! 2. **SciPy peer** (`studies/bench/peers/scipy_rotor.py`): `solve_ivp` DOP853 with a numba
//!    right-hand side, `sgn(vt)` friction, no events, `rtol 1e-9`, at `r = 5` to `tau = 100`
//!    (before the first stick phase) and to `tau = 150` (stopped after a time limit, the
//!    ratio then a lower bound); our integrator on the same problems at `rtol 1e-9` and
//!    `1e-10`.
//! 3. **RK4 peer** (here): classical fixed-step RK4, step `0.02/sqrt(kp)`, contact modes
//!    set from the state at the start of each step (closed when the gap is negative,
//!    slipping along `sgn(vt)`, never sticking), at `r = 14.45` to `tau = 2000`; and the
//!    accuracy of both against a reference run at `rtol 1e-13`.
//!
//! `--emit-check` prints the field at fixed states for the SciPy peer's `--check` instead.

use std::cell::{Cell, RefCell};
use std::hint::black_box;
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Parser;
use integrator::{Direction, EventAction, HybridSystem, Integrator, Method, Settings, Stats};
use model::state::{MAX_DIM, ROTOR_DIM};
use model::{ContactLaw, ContactMode, EventKind, Params, Rotor, RotorSystem, SlipDir};
use rotor::run::{ContactLog, rotor_integrator, rotor_system};

/// Benchmark of the event-driven integrator against SciPy and a fixed-step RK4.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// Fewer repetitions and a 60 s limit on the SciPy peer (about a minute in all).
    #[arg(long)]
    quick: bool,
    /// Repetitions of each peer-comparison run (default 7, or 3 with --quick); the median counts.
    #[arg(long, value_name = "N")]
    reps: Option<usize>,
    /// Python interpreter for the SciPy peer.
    #[arg(long, default_value = "python3")]
    python: String,
    /// The SciPy peer script (default: studies/bench/peers/scipy_rotor.py of this crate).
    #[arg(long, value_name = "FILE")]
    scipy_script: Option<PathBuf>,
    /// Stop a SciPy peer run after this many seconds (default 300, or 60 with --quick);
    /// the speed ratio is then a lower bound.
    #[arg(long, value_name = "S")]
    scipy_timeout: Option<f64>,
    /// Skip the SciPy peer.
    #[arg(long)]
    no_scipy: bool,
    /// Print the field at the SciPy peer's check states (Python literal) and exit.
    #[arg(long)]
    emit_check: bool,
}

/// The torque ratio of the main run and of the RK4 peer.
const R_MAIN: f64 = 14.45;
/// The end time of the main run.
const T_MAIN: f64 = 2000.0;
/// The torque ratio of the SciPy peer's problems.
const R_SCIPY: f64 = 5.0;
/// The SciPy peer's end times: the issue's `tau = 150`, and `tau = 100`, which ends before
/// the first stick phase (`tau = 101.22`), where SciPy's step size collapses.
const T_SCIPY: [f64; 2] = [100.0, 150.0];
/// The times at which the state is compared with the reference. The transient is
/// strongly chaotic: differences grow about a hundredfold per 5 time units, so later
/// states (`tau = 50`) differ by O(1) between any two tolerances.
const T_CHECK: [f64; 2] = [10.0, 20.0];
/// How many visited states the cost of one evaluation is measured on.
const N_SAMPLES: usize = 4096;

fn baseline(r: f64) -> Result<Params> {
    let mut p = Params::baseline();
    p.torque_ratio = r;
    p.validate()?;
    Ok(p)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The first onset at a pin (not the ring) in an event log.
fn first_pin_onset(log: &ContactLog) -> Option<f64> {
    (0..log.len())
        .find(|&i| log.kind[i] == EventKind::Onset.code() && log.contact[i] >= 0)
        .map(|i| log.time[i])
}

// ---------------------------------------------------------------------------------------
// Our integrator.

/// One run of our integrator.
struct OurRun {
    wall: f64,
    stats: Stats,
    log: ContactLog,
    state: Vec<f64>,
}

fn run_ours(p: &Params, rtol: f64, atol: f64, t_end: f64) -> Result<OurRun> {
    // The event log needs no dense output: it is built only for steps with an event.
    let settings = Settings {
        dense_output: false,
        ..Settings::with_tolerances(rtol, atol)
    };
    let mut it = rotor_integrator(p, Method::Dop853, settings)?;
    let mut log = ContactLog::default();
    let start = Instant::now();
    it.integrate(t_end, &mut log)?;
    let wall = start.elapsed().as_secs_f64();
    Ok(OurRun {
        wall,
        stats: it.stats(),
        log,
        state: it.state().to_vec(),
    })
}

/// Median wall time of `reps` runs after one untimed warm-up run; the counters and log of
/// the last one.
fn time_ours(p: &Params, rtol: f64, atol: f64, t_end: f64, reps: usize) -> Result<OurRun> {
    let mut walls = Vec::with_capacity(reps);
    let mut last = Some(run_ours(p, rtol, atol, t_end)?);
    for _ in 0..reps {
        let run = run_ours(p, rtol, atol, t_end)?;
        walls.push(run.wall);
        if let Some(prev) = &last {
            let prev: &OurRun = prev;
            anyhow::ensure!(prev.stats == run.stats, "runs differ between repetitions");
        }
        last = Some(run);
    }
    let mut run = last.context("no repetitions")?;
    run.wall = median(&mut walls);
    Ok(run)
}

/// A state the integrator evaluated something at, with the contact modes in force.
#[derive(Clone, Debug)]
struct Visit {
    x: [f64; ROTOR_DIM],
    dx: [f64; ROTOR_DIM],
    modes: Vec<ContactMode>,
    /// For a call of one event function: its index, and whether its rate was asked for.
    which: (usize, bool),
}

/// The rotor system with call counters and a record of the states of every call.
struct Recording {
    inner: RotorSystem,
    rhs_calls: Cell<u64>,
    event_calls: Cell<u64>,
    rate_calls: Cell<u64>,
    both_calls: Cell<u64>,
    single_calls: Cell<u64>,
    rhs_visits: RefCell<Vec<Visit>>,
    event_visits: RefCell<Vec<Visit>>,
    single_visits: RefCell<Vec<Visit>>,
}

impl Recording {
    fn visit(&self, x: &[f64], dx: Option<&[f64]>) -> Visit {
        let mut v = Visit {
            x: [0.0; ROTOR_DIM],
            dx: [0.0; ROTOR_DIM],
            modes: self.inner.modes().to_vec(),
            which: (0, false),
        };
        v.x.copy_from_slice(&x[..ROTOR_DIM]);
        if let Some(dx) = dx {
            v.dx.copy_from_slice(&dx[..ROTOR_DIM]);
        }
        v
    }
}

impl HybridSystem for Recording {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn n_events(&self) -> usize {
        self.inner.n_events()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx);
        self.rhs_calls.set(self.rhs_calls.get() + 1);
        let v = self.visit(x, Some(dx));
        self.rhs_visits.borrow_mut().push(v);
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.inner.events(t, x, g);
        self.event_calls.set(self.event_calls.get() + 1);
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        self.inner.event_rates(t, x, dx, dg);
        self.rate_calls.set(self.rate_calls.get() + 1);
        let v = self.visit(x, Some(dx));
        self.event_visits.borrow_mut().push(v);
    }
    fn events_and_rates(&self, t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        self.inner.events_and_rates(t, x, dx, g, dg);
        self.both_calls.set(self.both_calls.get() + 1);
        let v = self.visit(x, Some(dx));
        self.event_visits.borrow_mut().push(v);
    }
    fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
        self.single_calls.set(self.single_calls.get() + 1);
        let mut v = self.visit(x, None);
        v.which = (i, false);
        self.single_visits.borrow_mut().push(v);
        self.inner.event(i, t, x, scratch)
    }
    fn event_rate(&self, i: usize, t: f64, x: &[f64], dx: &[f64], scratch: &mut [f64]) -> f64 {
        self.single_calls.set(self.single_calls.get() + 1);
        let mut v = self.visit(x, Some(dx));
        v.which = (i, true);
        self.single_visits.borrow_mut().push(v);
        self.inner.event_rate(i, t, x, dx, scratch)
    }
    fn direction(&self, i: usize) -> Direction {
        self.inner.direction(i)
    }
    fn switches(&self, i: usize) -> bool {
        self.inner.switches(i)
    }
    fn mode_key(&self) -> u64 {
        self.inner.mode_key()
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        self.inner.on_events(t, x, fired)
    }
}

/// Visited states in one flat layout: state, rate and contact modes of each sample.
struct Samples {
    x: Vec<[f64; ROTOR_DIM]>,
    dx: Vec<[f64; ROTOR_DIM]>,
    modes: Vec<ContactMode>,
    which: Vec<(usize, bool)>,
    n_contacts: usize,
}

impl Samples {
    fn len(&self) -> usize {
        self.x.len()
    }
    fn modes(&self, i: usize) -> &[ContactMode] {
        &self.modes[i * self.n_contacts..(i + 1) * self.n_contacts]
    }
}

/// What the instrumented run saw.
struct Census {
    stats: Stats,
    event_calls: u64,
    rate_calls: u64,
    both_calls: u64,
    single_calls: u64,
    rhs_samples: Samples,
    event_samples: Samples,
    single_samples: Samples,
}

/// `N_CHUNKS` runs of consecutive visits, evenly spread over the run, `N_SAMPLES` visits
/// in all: consecutive calls keep the run's mode sequence (and so its branch pattern).
fn chunks(v: Vec<Visit>, n_contacts: usize) -> Samples {
    const N_CHUNKS: usize = 16;
    let len = N_SAMPLES / N_CHUNKS;
    let mut out = Samples {
        x: Vec::with_capacity(N_SAMPLES),
        dx: Vec::with_capacity(N_SAMPLES),
        modes: Vec::with_capacity(N_SAMPLES * n_contacts),
        which: Vec::with_capacity(N_SAMPLES),
        n_contacts,
    };
    let span = v.len().saturating_sub(len);
    for c in 0..N_CHUNKS {
        let start = span * c / (N_CHUNKS - 1);
        for s in v.iter().skip(start).take(len) {
            out.x.push(s.x);
            out.dx.push(s.dx);
            out.modes.extend_from_slice(&s.modes);
            out.which.push(s.which);
        }
    }
    out
}

/// Runs the main problem once through the recording wrapper.
fn census(p: &Params, rtol: f64, atol: f64, t_end: f64) -> Result<Census> {
    let (sys, x0) = rotor_system(p);
    let rec = Recording {
        inner: sys,
        rhs_calls: Cell::new(0),
        event_calls: Cell::new(0),
        rate_calls: Cell::new(0),
        both_calls: Cell::new(0),
        single_calls: Cell::new(0),
        rhs_visits: RefCell::new(Vec::new()),
        event_visits: RefCell::new(Vec::new()),
        single_visits: RefCell::new(Vec::new()),
    };
    let settings = Settings {
        dense_output: false,
        ..Settings::with_tolerances(rtol, atol)
    };
    let mut it = Integrator::new(rec, Method::Dop853, settings, 0.0, &x0)?;
    it.integrate(t_end, &mut ())?;
    let stats = it.stats();
    let rec = it.into_system();
    let nc = rec.inner.rotor().n_contacts();
    anyhow::ensure!(
        rec.rhs_calls.get() == stats.rhs_evals,
        "Stats.rhs_evals ({}) differs from the rhs calls counted ({})",
        stats.rhs_evals,
        rec.rhs_calls.get()
    );
    Ok(Census {
        stats,
        event_calls: rec.event_calls.get(),
        rate_calls: rec.rate_calls.get(),
        both_calls: rec.both_calls.get(),
        single_calls: rec.single_calls.get(),
        rhs_samples: chunks(rec.rhs_visits.into_inner(), nc),
        event_samples: chunks(rec.event_visits.into_inner(), nc),
        single_samples: chunks(rec.single_visits.into_inner(), nc),
    })
}

/// The fastest batch's time per item of `f` applied to every sample in turn. Noise on a
/// shared machine only adds time, so the fastest batch is the least disturbed one.
fn ns_per_call(samples: usize, budget: Duration, mut f: impl FnMut(usize)) -> f64 {
    if samples == 0 {
        return 0.0;
    }
    // Warm up and size a batch to about 10 ms.
    let start = Instant::now();
    let mut passes = 0usize;
    while start.elapsed() < Duration::from_millis(10) || passes == 0 {
        for i in 0..samples {
            f(i);
        }
        passes += 1;
    }
    let mut times = Vec::new();
    let start = Instant::now();
    while start.elapsed() < budget || times.len() < 5 {
        let t0 = Instant::now();
        for _ in 0..passes {
            for i in 0..samples {
                f(i);
            }
        }
        times.push(t0.elapsed().as_secs_f64() * 1e9 / (passes * samples) as f64);
    }
    times.into_iter().fold(f64::INFINITY, f64::min)
}

/// The cost of one field evaluation, one `events` call and one `event_rates` call alone.
#[derive(Clone, Copy)]
struct UnitCosts {
    rhs_ns: f64,
    /// One field evaluation whose input waits on the previous output, component by
    /// component, as a Runge-Kutta stage waits on the stage before it.
    rhs_dependent_ns: f64,
    events_ns: f64,
    rates_ns: f64,
    both_ns: f64,
    /// One event function or its rate alone, as root location asks for them.
    single_ns: f64,
}

impl UnitCosts {
    /// The smaller of each cost.
    fn min(self, o: UnitCosts) -> UnitCosts {
        UnitCosts {
            rhs_ns: self.rhs_ns.min(o.rhs_ns),
            rhs_dependent_ns: self.rhs_dependent_ns.min(o.rhs_dependent_ns),
            events_ns: self.events_ns.min(o.events_ns),
            rates_ns: self.rates_ns.min(o.rates_ns),
            both_ns: self.both_ns.min(o.both_ns),
            single_ns: self.single_ns.min(o.single_ns),
        }
    }
}

fn unit_costs(p: &Params, c: &Census, budget: Duration) -> UnitCosts {
    let rotor = Rotor::from_params(p);
    let dim = rotor.dim();
    let mut dx = [0.0; MAX_DIM];
    let rs = &c.rhs_samples;
    let rhs_ns = ns_per_call(rs.len(), budget, |i| {
        rotor.field(
            black_box(&rs.x[i][..]),
            black_box(rs.modes(i)),
            &mut dx[..dim],
        );
        black_box(&dx);
    });
    // `x_j + 0 dx_j`: the same state, but component j cannot be formed before the last
    // evaluation's component j exists (a Runge-Kutta stage `y + h sum a k` has the same
    // dependency), so consecutive evaluations overlap no more than in a run.
    let zero = black_box(0.0f64);
    let mut xin = [0.0; MAX_DIM];
    let rhs_dependent_ns = ns_per_call(rs.len(), budget, |i| {
        for j in 0..dim {
            xin[j] = rs.x[i][j] + zero * dx[j];
        }
        rotor.field(&xin[..dim], black_box(rs.modes(i)), &mut dx[..dim]);
    });
    // The event functions go through the system (one, as in the run), its modes switched
    // when the sample's differ.
    let es = &c.event_samples;
    let (mut sys, _) = rotor_system(p);
    let mut g = vec![0.0; sys.n_events()];
    let set = |sys: &mut RotorSystem, i: usize| {
        if sys.modes() != es.modes(i) {
            sys.set_modes(es.modes(i));
        }
    };
    let events_ns = ns_per_call(es.len(), budget, |i| {
        set(&mut sys, i);
        sys.events(0.0, black_box(&es.x[i][..]), &mut g);
        black_box(&g);
    });
    let rates_ns = ns_per_call(es.len(), budget, |i| {
        set(&mut sys, i);
        sys.event_rates(
            0.0,
            black_box(&es.x[i][..]),
            black_box(&es.dx[i][..]),
            &mut g,
        );
        black_box(&g);
    });
    let mut dg = vec![0.0; sys.n_events()];
    let both_ns = ns_per_call(es.len(), budget, |i| {
        set(&mut sys, i);
        sys.events_and_rates(
            0.0,
            black_box(&es.x[i][..]),
            black_box(&es.dx[i][..]),
            &mut g,
            &mut dg,
        );
        black_box((&g, &dg));
    });
    let ss = &c.single_samples;
    let single_ns = ns_per_call(ss.len(), budget, |i| {
        if sys.modes() != ss.modes(i) {
            sys.set_modes(ss.modes(i));
        }
        let (k, rate) = ss.which[i];
        let x = black_box(&ss.x[i][..]);
        black_box(if rate {
            sys.event_rate(k, 0.0, x, black_box(&ss.dx[i][..]), &mut g)
        } else {
            sys.event(k, 0.0, x, &mut g)
        });
    });
    UnitCosts {
        rhs_ns,
        rhs_dependent_ns,
        events_ns,
        rates_ns,
        both_ns,
        single_ns,
    }
}

/// Shares of the sampled field evaluations by contact configuration.
fn mode_mix(s: &Samples) -> String {
    let n = s.len().max(1) as f64;
    let closed = |i: usize| s.modes(i).iter().filter(|m| m.is_closed()).count();
    let count = |f: &dyn Fn(usize) -> bool| (0..s.len()).filter(|&i| f(i)).count() as f64 / n;
    format!(
        "{:.1}% no contact, {:.1}% one, {:.1}% two or more, {:.1}% with a sticking contact",
        100.0 * count(&|i| closed(i) == 0),
        100.0 * count(&|i| closed(i) == 1),
        100.0 * count(&|i| closed(i) >= 2),
        100.0 * count(&|i| s.modes(i).contains(&ContactMode::Stick)),
    )
}

// ---------------------------------------------------------------------------------------
// The RK4 peer.

/// One fixed-step RK4 run.
struct Rk4Run {
    wall: f64,
    evals: u64,
    steps: u64,
    state: [f64; ROTOR_DIM],
    first_pin_onset: Option<f64>,
}

/// Classical RK4 with step `h` from rest to `t_end` (last step shortened), the contact
/// modes set from the state at the start of each step: closed while the gap is negative,
/// slipping along `sgn(vt)`, never sticking. The first pin onset is the root of the
/// linear interpolant of the gap over the step where it turns negative.
fn rk4(p: &Params, h: f64, t_end: f64) -> Rk4Run {
    let rotor = Rotor::from_params(p);
    let nc = rotor.n_contacts();
    let pin = |j: usize| rotor.contacts.id(j) >= 0;
    let mut modes = vec![ContactMode::Open; nc];
    let mut gap_prev = vec![f64::INFINITY; nc];
    let mut first_pin_onset = None;
    let mut x = [0.0; ROTOR_DIM];
    x.copy_from_slice(&p.initial);
    let (mut k1, mut k2, mut k3, mut k4, mut y) =
        ([0.0; ROTOR_DIM], [0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
    let n_full = (t_end / h).floor() as u64;
    let start = Instant::now();
    let mut steps = 0u64;
    let mut t = 0.0;
    let mut h_prev = h;
    while t < t_end {
        let hs = if steps < n_full { h } else { t_end - t };
        if hs <= 0.0 {
            break;
        }
        for j in 0..nc {
            let kin = rotor.contacts.kinematics(j, &x);
            modes[j] = if kin.gap < 0.0 {
                ContactMode::Slip(SlipDir::of(kin.slip))
            } else {
                ContactMode::Open
            };
            if first_pin_onset.is_none() && pin(j) && gap_prev[j] >= 0.0 && kin.gap < 0.0 {
                let g0 = gap_prev[j];
                first_pin_onset = Some(t - h_prev + h_prev * g0 / (g0 - kin.gap));
            }
            gap_prev[j] = kin.gap;
        }
        rotor.field(&x, &modes, &mut k1);
        for i in 0..ROTOR_DIM {
            y[i] = x[i] + 0.5 * hs * k1[i];
        }
        rotor.field(&y, &modes, &mut k2);
        for i in 0..ROTOR_DIM {
            y[i] = x[i] + 0.5 * hs * k2[i];
        }
        rotor.field(&y, &modes, &mut k3);
        for i in 0..ROTOR_DIM {
            y[i] = x[i] + hs * k3[i];
        }
        rotor.field(&y, &modes, &mut k4);
        for i in 0..ROTOR_DIM {
            x[i] += hs / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        steps += 1;
        h_prev = hs;
        t = if steps <= n_full {
            steps as f64 * h
        } else {
            t_end
        };
    }
    let wall = start.elapsed().as_secs_f64();
    Rk4Run {
        wall,
        evals: 4 * steps,
        steps,
        state: x,
        first_pin_onset,
    }
}

/// Largest absolute difference between two states.
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------
// The SciPy peer.

/// What the SciPy peer reported.
struct ScipyRun {
    wall: f64,
    nfev: f64,
    steps: f64,
    status: f64,
    t_reached: f64,
    versions: String,
}

/// The value of `key` in a flat JSON object (numbers and plain strings only).
fn json_field<'a>(json: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!("\"{key}\":");
    let rest = json[json.find(&pat)? + pat.len()..].trim_start();
    if let Some(s) = rest.strip_prefix('"') {
        return s.split('"').next();
    }
    rest.split([',', '}']).next().map(str::trim)
}

fn json_number(json: &str, key: &str) -> Result<f64> {
    json_field(json, key)
        .with_context(|| format!("no `{key}` in the peer's output: {json}"))?
        .parse()
        .with_context(|| format!("`{key}` is not a number in the peer's output: {json}"))
}

/// How a SciPy peer run ended.
enum ScipyOutcome {
    /// It finished.
    Done(ScipyRun),
    /// It was stopped after this many seconds.
    TimedOut(f64),
}

fn run_scipy(cli: &Cli, t_end: f64, repeat: usize) -> Result<ScipyOutcome> {
    let script = cli.scipy_script.clone().unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bench/peers/scipy_rotor.py")
    });
    let mut child = Command::new(&cli.python)
        .arg(&script)
        .args(["--r", &R_SCIPY.to_string(), "--t-end", &t_end.to_string()])
        .args(["--rtol", "1e-9", "--atol", "1e-12"])
        .args(["--repeat", &repeat.to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("starting `{}`", cli.python))?;
    let limit = cli
        .scipy_timeout
        .unwrap_or(if cli.quick { 60.0 } else { 300.0 });
    let deadline = Instant::now() + Duration::from_secs_f64(limit);
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if Instant::now() > deadline {
            child.kill().ok();
            child.wait().ok();
            return Ok(ScipyOutcome::TimedOut(limit));
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut out = String::new();
    let mut err = String::new();
    if let Some(mut s) = child.stdout.take() {
        s.read_to_string(&mut out)?;
    }
    if let Some(mut s) = child.stderr.take() {
        s.read_to_string(&mut err)?;
    }
    let line = out.lines().last().unwrap_or("").trim().to_string();
    if let Some(e) = json_field(&line, "error") {
        bail!("{e} (install with `pip install scipy numba`)");
    }
    if !status.success() {
        bail!("exited with {status}: {}", err.trim());
    }
    Ok(ScipyOutcome::Done(ScipyRun {
        wall: json_number(&line, "wall_s")?,
        nfev: json_number(&line, "nfev")?,
        steps: json_number(&line, "steps")?,
        status: json_number(&line, "status")?,
        t_reached: json_number(&line, "t_reached")?,
        versions: format!(
            "scipy {}, numba {}",
            json_field(&line, "scipy").unwrap_or("?"),
            json_field(&line, "numba").unwrap_or("?")
        ),
    }))
}

// ---------------------------------------------------------------------------------------
// The SciPy peer's check values.

fn emit_check() -> Result<()> {
    let p = baseline(R_MAIN)?;
    let rotor = Rotor::from_params(&p);
    let states: [(&str, [f64; 6]); 6] = [
        ("rest", [0.0; 6]),
        ("free whirl", [1.3, -0.4, -0.7, 2.1, 0.9, 1.7]),
        ("pin 0, vt > 0", [2.95, 0.8, 0.3, 1.5, 2.0, 1.2]),
        ("pin 1, vt < 0", [0.2, 1.1, 2.98, -0.5, -1.0, -0.05]),
        ("pins 0 and 1", [3.1, -0.3, 3.1, 0.6, 0.4, 0.6]),
        ("pins 0, 3 and ring", [3.3, 0.9, -3.2, 1.4, 3.0, 2.2]),
    ];
    println!("CHECK_R = {R_MAIN}");
    println!("CHECK = [");
    for (label, x) in states {
        let modes: Vec<ContactMode> = (0..rotor.n_contacts())
            .map(|j| {
                let kin = rotor.contacts.kinematics(j, &x);
                if kin.gap < 0.0 {
                    ContactMode::Slip(SlipDir::of(kin.slip))
                } else {
                    ContactMode::Open
                }
            })
            .collect();
        let mut dx = [0.0; 6];
        rotor.field(&x, &modes, &mut dx);
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|a| format!("{a:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!(
            "    (\"{label}\", [{}], [{}]),  # modes {modes:?}",
            fmt(&x),
            fmt(&dx)
        );
    }
    println!("]");
    Ok(())
}

// ---------------------------------------------------------------------------------------

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    if cli.emit_check {
        return emit_check();
    }
    let reps = cli.reps.unwrap_or(if cli.quick { 3 } else { 7 });
    studies::cli::ensure_at_least("--reps", reps, 1)?;
    if let Some(t) = cli.scipy_timeout {
        studies::cli::ensure_positive("--scipy-timeout", t)?;
    }
    let rounds = if cli.quick { 8 } else { 24 };
    let budget = Duration::from_millis(if cli.quick { 25 } else { 40 });
    let (rtol, atol) = (1e-10, 1e-12);
    let p = baseline(R_MAIN)?;

    println!("bench_integrator: baseline rotor (MODEL.md §4), from rest, exact Coulomb friction");
    println!(
        "  main run: {rounds} rounds of the run followed by its unit costs, the fastest of each compared"
    );
    println!(
        "  (a shared machine's speed can drift 2x over seconds); peers: median of {reps} runs"
    );
    println!();

    // 1. Our run, and the cost of its parts alone, measured in turn.
    let c = census(&p, rtol, atol, T_MAIN)?;
    let mut ours = run_ours(&p, rtol, atol, T_MAIN)?;
    let mut walls = Vec::with_capacity(rounds);
    let mut u: Option<UnitCosts> = None;
    for _ in 0..rounds {
        let run = run_ours(&p, rtol, atol, T_MAIN)?;
        anyhow::ensure!(run.stats == ours.stats, "runs differ between repetitions");
        walls.push(run.wall);
        let round = unit_costs(&p, &c, budget);
        u = Some(u.map_or(round, |m| m.min(round)));
    }
    let u = u.context("no rounds")?;
    anyhow::ensure!(
        c.stats == ours.stats,
        "the instrumented run differs from the timed one"
    );
    ours.wall = walls.iter().copied().fold(f64::INFINITY, f64::min);
    let wall_median = median(&mut walls);
    let s = ours.stats;
    let rhs_cost = s.rhs_evals as f64 * u.rhs_ns * 1e-9;
    let ev_cost = (c.event_calls as f64 * u.events_ns
        + c.rate_calls as f64 * u.rates_ns
        + c.both_calls as f64 * u.both_ns
        + c.single_calls as f64 * u.single_ns)
        * 1e-9;
    let log = &ours.log;
    println!(
        "== ours: DOP853 rtol {rtol:e} atol {atol:e}, r = {R_MAIN}, tau = 0..{T_MAIN}, event log on"
    );
    println!(
        "  wall time                  {:>12.4} s   fastest round (median {wall_median:.4} s)",
        ours.wall
    );
    println!("  rhs evaluations            {:>12}", s.rhs_evals);
    println!(
        "  steps                      {:>12}   accepted, + {} rejected",
        s.accepted_steps, s.rejected_steps
    );
    println!(
        "  events                     {:>12}   switching times ({} events fired, {} logged transitions)",
        s.event_calls,
        s.fired_events,
        log.len()
    );
    println!(
        "    by kind                               {} onsets, {} releases, {} slip reversals, {} sticks, {} unsticks, {} force peaks",
        log.count(EventKind::Onset),
        log.count(EventKind::Release),
        log.count(EventKind::SlipReversal),
        log.count(EventKind::Stick),
        log.count(EventKind::Unstick),
        log.count(EventKind::ForcePeak)
    );
    println!(
        "  event-function evaluations {:>12}   (Stats.event_evals; calls: {} events + {} event_rates + {} events_and_rates + {} of one function)",
        s.event_evals, c.event_calls, c.rate_calls, c.both_calls, c.single_calls
    );
    println!(
        "  ns per rhs evaluation      {:>12.1}   alone, on {} visited states with their modes",
        u.rhs_ns,
        c.rhs_samples.len()
    );
    println!(
        "    mode mix of those states              {}",
        mode_mix(&c.rhs_samples)
    );
    println!(
        "  ns per events / event_rates / events_and_rates / one-function call {:.1} / {:.1} / {:.1} / {:.1}   alone, on {} visited states",
        u.events_ns,
        u.rates_ns,
        u.both_ns,
        u.single_ns,
        c.event_samples.len()
    );
    println!(
        "  ns per rhs evaluation      {:>12.1}   alone, each input waiting on the last output (as a stage waits on the one before)",
        u.rhs_dependent_ns
    );
    println!(
        "  ns per rhs evaluation, in the run {:>9.1}   (wall / rhs evaluations)",
        ours.wall * 1e9 / s.rhs_evals as f64
    );
    println!(
        "  RATIO wall / (rhs evals x ns per eval) {:>6.2}   target <= 1.5",
        ours.wall / rhs_cost
    );
    println!(
        "    against the dependent cost           {:>6.2}",
        ours.wall / (s.rhs_evals as f64 * u.rhs_dependent_ns * 1e-9)
    );
    println!(
        "    wall split: rhs {:.1}%, event functions {:.1}%, rest {:.1}% (stepping, dense output, root finding, switching)",
        100.0 * rhs_cost / ours.wall,
        100.0 * ev_cost / ours.wall,
        100.0 * (ours.wall - rhs_cost - ev_cost) / ours.wall
    );
    println!(
        "    wall / (rhs + event-function cost)  {:>6.2}",
        ours.wall / (rhs_cost + ev_cost)
    );
    println!();

    // 2. The SciPy peer.
    println!(
        "== SciPy peer: solve_ivp DOP853 + numba rhs, sgn(vt) friction, no events, rtol 1e-9 atol 1e-12, r = {R_SCIPY}, from rest"
    );
    if cli.no_scipy {
        println!("  skipped (--no-scipy)");
    } else {
        let p5 = baseline(R_SCIPY)?;
        for t_end in T_SCIPY {
            let outcome = match run_scipy(&cli, t_end, reps.min(3)) {
                Err(e) => {
                    println!("  skipped: SciPy peer unavailable: {e:#}");
                    break;
                }
                Ok(o) => o,
            };
            println!("  -- tau = 0..{t_end}");
            let scipy_wall = match &outcome {
                ScipyOutcome::Done(sp) => {
                    println!(
                        "  scipy ({}): wall {:.4} s, nfev {}, steps {}, status {}, reached tau = {}",
                        sp.versions, sp.wall, sp.nfev, sp.steps, sp.status, sp.t_reached
                    );
                    sp.wall
                }
                ScipyOutcome::TimedOut(limit) => {
                    println!(
                        "  scipy: did not finish in {limit} s (stopped; step size collapse once a contact should stick)"
                    );
                    *limit
                }
            };
            for our_rtol in [1e-9, 1e-10] {
                let o = time_ours(&p5, our_rtol, atol, t_end, reps)?;
                let (bound, nfev_ratio) = match &outcome {
                    ScipyOutcome::Done(sp) => (
                        "",
                        format!("nfev ratio {:.2}", sp.nfev / o.stats.rhs_evals as f64),
                    ),
                    ScipyOutcome::TimedOut(_) => (">", "lower bound".to_string()),
                };
                println!(
                    "  ours rtol {our_rtol:e}: wall {:.5} s, rhs evals {}, steps {}, events {} ({} sticks)  ->  SPEED RATIO {bound}{:.0}x  (target >= 100x; {nfev_ratio})",
                    o.wall,
                    o.stats.rhs_evals,
                    o.stats.accepted_steps,
                    o.stats.event_calls,
                    o.log.count(EventKind::Stick),
                    scipy_wall / o.wall,
                );
            }
        }
    }
    println!();

    // 3. The RK4 peer and accuracy.
    let h = 0.02 / p.kp.sqrt();
    println!(
        "== RK4 peer: fixed step h = 0.02/sqrt(kp) = {h:.6e}, modes from the state each step (no stick), r = {R_MAIN}, tau = 0..{T_MAIN}"
    );
    let mut walls = Vec::new();
    black_box(rk4(&p, h, T_MAIN / 10.0).state); // warm-up
    let mut rk = None;
    for _ in 0..reps.min(3) {
        let run = rk4(&p, h, T_MAIN);
        walls.push(run.wall);
        rk = Some(run);
    }
    let rk = rk.context("no repetitions")?;
    let rk_wall = median(&mut walls);
    println!(
        "  wall {:.4} s, rhs evals {}, steps {}, {:.1} ns per evaluation in the run",
        rk_wall,
        rk.evals,
        rk.steps,
        rk_wall * 1e9 / rk.evals as f64
    );
    println!(
        "  SPEED RATIO rk4 / ours {:.1}x   (target >= 10x)",
        rk_wall / ours.wall
    );
    println!();

    let (ref_rtol, ref_atol) = (1e-13, 1e-14);
    let reference: Vec<OurRun> = T_CHECK
        .iter()
        .map(|&t| run_ours(&p, ref_rtol, ref_atol, t))
        .collect::<Result<_>>()?;
    let ref_onset = first_pin_onset(&reference[0].log);
    println!(
        "== accuracy at r = {R_MAIN} against our DOP853 at rtol {ref_rtol:e} atol {ref_atol:e} (first pin onset at tau = {})",
        ref_onset.map_or("none".into(), |t| format!("{t:.12}")),
    );
    let onset_err = |t: Option<f64>| match (t, ref_onset) {
        (Some(a), Some(b)) => format!("{:.2e}", (a - b).abs()),
        _ => "n/a".into(),
    };
    let mut header = format!("  {:<34} {:>20}", "", "|error| first onset");
    for t in T_CHECK {
        header += &format!(" {:>20}", format!("max|error| tau={t}"));
    }
    println!("{header}");
    let row = |name: String, onset: Option<f64>, states: Vec<Vec<f64>>| {
        let mut line = format!("  {name:<34} {:>20}", onset_err(onset));
        for (s, r) in states.iter().zip(&reference) {
            line += &format!(" {:>20.2e}", max_diff(s, &r.state));
        }
        println!("{line}");
    };
    for (rt, at) in [(rtol, atol), (1e-12, 1e-14)] {
        let runs: Vec<OurRun> = T_CHECK
            .iter()
            .map(|&t| run_ours(&p, rt, at, t))
            .collect::<Result<_>>()?;
        row(
            format!("ours rtol {rt:e} atol {at:e}"),
            first_pin_onset(&runs[0].log),
            runs.into_iter().map(|r| r.state).collect(),
        );
    }
    for (name, step) in [
        ("rk4 h = 0.02/sqrt(kp)", h),
        ("rk4 h/4 (for its convergence)", h / 4.0),
    ] {
        let runs: Vec<Rk4Run> = T_CHECK.iter().map(|&t| rk4(&p, step, t)).collect();
        row(
            name.to_string(),
            runs[0].first_pin_onset,
            runs.iter().map(|r| r.state.to_vec()).collect(),
        );
    }
    Ok(())
}
