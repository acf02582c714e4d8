//! The torque sweep behind Figure 3 (peak impact forces) and Figure 4 (impact points).
//!
//! For each torque ratio `r_i = lo + (hi - lo) i/(n-1)` the rotor runs from its initial
//! state (rest by default) to its steady regime ([`rotor::steady`]); the peak normal
//! force and the disk centre of every steady impact are kept.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use store::FileWriter;

use crate::cli::LoadedParams;
use crate::run::TorqueSweep;
use crate::sweep::{self, Record, SweepSpec};
use rotor::steady::{Impact, SteadyResult, steady_run_settled};
use serde::{Deserialize, Serialize};

/// Default enlarged regions of T/Ta, chosen from the diagram of the calibrated set: the
/// onset of impacts, the irregular band, the ring-rubbing band.
pub const DEFAULT_ZOOM: &str = "1.5:3.5,3.5:6,19:27";

/// The enlarged regions of the figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Zoom {
    /// `(lo, hi)` of each region, in T/Ta.
    pub regions: Vec<(f64, f64)>,
}

impl Zoom {
    /// Parse `lo:hi,lo:hi,...`.
    pub fn parse(s: &str) -> Result<Zoom> {
        let regions = s
            .split(',')
            .map(|part| {
                let (a, b) = part
                    .split_once(':')
                    .with_context(|| format!("--zoom: region {part:?} is not lo:hi"))?;
                let (a, b): (f64, f64) = (
                    a.trim()
                        .parse()
                        .with_context(|| format!("--zoom: bad number {a:?}"))?,
                    b.trim()
                        .parse()
                        .with_context(|| format!("--zoom: bad number {b:?}"))?,
                );
                anyhow::ensure!(a < b, "--zoom: region {part:?} must have lo < hi");
                Ok((a, b))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Zoom { regions })
    }

    /// `a=lo:hi,b=lo:hi,...`, as stored in the file.
    pub fn describe(&self) -> String {
        self.regions
            .iter()
            .enumerate()
            .map(|(i, (a, b))| format!("{}={a}:{b}", (b'a' + i as u8) as char))
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// What the sweep computes.
pub type Fig3Config = TorqueSweep;

/// Status of one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Status {
    /// The transient criterion was met.
    Settled = 1,
    /// Not settled by the time limit: flagged, its last windows recorded anyway.
    Unsettled = 0,
    /// The integration failed (the error was reported on stderr).
    Failed = -1,
}

/// One torque value's result: also the sweep's journal record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Torque ratio.
    pub r: f64,
    /// Status.
    pub status: Status,
    /// Settle time.
    pub settle_time: f64,
    /// Length of the recorded steady part.
    pub duration: f64,
    /// Mean speed of the steady part.
    pub mean_speed: f64,
    /// Largest radius of the steady part.
    pub max_radius: f64,
    /// Largest radius of the whole run.
    pub max_radius_overall: f64,
    /// Whether the rotor touched the bearing at any time.
    pub touched: bool,
    /// Steady impacts.
    pub impacts: Vec<Impact>,
    /// The regime of the steady part, when the sweep classified its runs (`--regimes`).
    pub regime: Option<RegimeInfo>,
}

/// The regime of one run as the sweep records it ([`rotor::regime::analyse`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegimeInfo {
    /// [`REGIME_MAPPING`] code: -1 analysis failed, 0 undetermined, 1 periodic,
    /// 2 quasi-periodic, 3 chaotic.
    pub code: i64,
    /// Period on the rotor-angle section (returns), 0 if none.
    pub period: i64,
    /// Largest Lyapunov exponent of the spectrum (with saltation).
    pub largest_exponent: f64,
    /// 0-1 test `K` (NaN if not computed).
    pub zero_one_k: f64,
}

/// The enum mapping of `/sweep/regime`.
pub const REGIME_MAPPING: &str = "-1=failed,0=undetermined,1=periodic,2=quasi_periodic,3=chaotic";

/// Legend labels of the regime colours, in code order 0..=3, then failed.
pub const REGIME_LABELS: [&str; 5] = [
    "undetermined",
    "periodic",
    "quasi-periodic",
    "chaotic",
    "analysis failed",
];

/// The regime of the steady part of a run at `p`: from the hybrid state at the settle
/// time of a steady run with the regime analysis's own tolerance (`1e-10`, tighter than
/// the sweep's), integrated once; the analysis continues that trajectory. (When the
/// sweep's run has the same method and tolerance, its own state is that state.)
fn classify(
    p: &model::Params,
    c: &Fig3Config,
    run: &Result<(SteadyResult, rotor::steady::HybridState)>,
) -> RegimeInfo {
    let settings = rotor::regime::RegimeSettings {
        transient: rotor::regime::Transient::Steady(c.criteria),
        clone_estimate: false,
        ..Default::default()
    };
    // A steady run integrates without dense output whatever the settings say.
    let plain = |s: &integrator::Settings| integrator::Settings {
        dense_output: false,
        ..s.clone()
    };
    let same_run =
        c.method == settings.method && plain(&c.settings) == plain(&settings.integrator());
    let analysed = match run {
        Ok((r, at)) if same_run => {
            rotor::regime::analyse_from(at.t, &at.x, at.system.clone(), r.settled, &settings)
        }
        _ => rotor::regime::end_of_transient(p, &settings).and_then(|(t0, x0, sys, settled)| {
            rotor::regime::analyse_from(t0, &x0, sys, settled, &settings)
        }),
    };
    match analysed {
        Ok(rep) => {
            let (code, period) = rep.classification.regime.code();
            RegimeInfo {
                code,
                period,
                largest_exponent: rep.spectrum.largest(),
                zero_one_k: rep.zero_one.map_or(f64::NAN, |z| z.k),
            }
        }
        Err(e) => {
            eprintln!(
                "fig3: regime analysis at T/Ta = {} failed: {e:#}",
                p.torque_ratio
            );
            RegimeInfo {
                code: -1,
                period: 0,
                largest_exponent: f64::NAN,
                zero_one_k: f64::NAN,
            }
        }
    }
}

/// What a dot of the force diagram is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DotClass {
    /// A pin impact of a settled run.
    Pin = 0,
    /// A ring contact of a settled run.
    Ring = 1,
    /// Any impact of a run that did not settle by the time limit.
    Unsettled = 2,
}

impl DotClass {
    /// Legend labels, in code order.
    pub const LABELS: [&str; 3] = [
        "pin impact",
        "ring contact",
        "run not settled by the time limit",
    ];
}

/// The whole sweep, in grid order.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// Lowest torque ratio.
    pub lo: f64,
    /// Highest torque ratio.
    pub hi: f64,
    /// One entry per torque value.
    pub points: Vec<Point>,
}

/// Where impacts appear along T/Ta.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Smallest and largest T/Ta with impacts in the steady regime.
    pub impact_span: Option<(f64, f64)>,
    /// Smallest and largest T/Ta with any contact, transient included.
    pub touch_span: Option<(f64, f64)>,
    /// Runs flagged as not settled.
    pub unsettled: usize,
    /// Runs that failed.
    pub failed: usize,
}

impl Record for Point {
    const NAME: &'static str = "fig3.Point";
    const SCHEMA: u32 = 1;
}

/// The point of torque ratio `r` from its run (and its regime, if classified).
fn point(r: f64, res: &Result<SteadyResult>, regime: Option<RegimeInfo>) -> Point {
    match res {
        Ok(s) => Point {
            r,
            status: if s.settled {
                Status::Settled
            } else {
                Status::Unsettled
            },
            settle_time: s.settle_time,
            duration: s.duration,
            mean_speed: s.mean_speed,
            max_radius: s.max_radius,
            max_radius_overall: s.max_radius_overall,
            touched: s.ever_touched,
            impacts: s.impacts.clone(),
            regime,
        },
        Err(_) => Point {
            r,
            status: Status::Failed,
            settle_time: f64::NAN,
            duration: 0.0,
            mean_speed: f64::NAN,
            max_radius: f64::NAN,
            max_radius_overall: f64::NAN,
            touched: false,
            impacts: Vec::new(),
            regime,
        },
    }
}

/// The journal specification of a sweep writing to `out`.
pub fn sweep_spec(
    loaded: &LoadedParams,
    c: &Fig3Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
) -> SweepSpec {
    c.spec("fig3", loaded, out, fresh, stop_after)
}

/// The journal specification of a sweep that also classifies every run.
pub fn sweep_spec_with_regimes(
    loaded: &LoadedParams,
    c: &Fig3Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
) -> SweepSpec {
    c.spec("fig3+regimes", loaded, out, fresh, stop_after)
}

/// Run the sweep (resuming from the journal next to `out` if there is one).
pub fn run(
    loaded: &LoadedParams,
    c: &Fig3Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    regimes: bool,
) -> Result<Sweep> {
    let grid = c.grid();
    let spec = if regimes {
        sweep_spec_with_regimes(loaded, c, out, fresh, stop_after)
    } else {
        sweep_spec(loaded, c, out, fresh, stop_after)
    };
    let points = sweep::run(&spec, c.n, |i| {
        let mut p = loaded.params.clone();
        p.torque_ratio = grid[i];
        let run = steady_run_settled(&p, c.method, &c.settings, &c.criteria);
        if let Err(e) = &run {
            eprintln!("fig3: run at T/Ta = {} failed: {e:#}", grid[i]);
        }
        let regime = regimes.then(|| classify(&p, c, &run));
        let res = run.map(|(r, _)| r);
        point(grid[i], &res, regime)
    })?;
    Ok(Sweep {
        lo: c.lo,
        hi: c.hi,
        points,
    })
}

impl Sweep {
    /// Where impacts appear and stop, and the flagged runs.
    pub fn summary(&self) -> Summary {
        let span = |pred: &dyn Fn(&Point) -> bool| {
            let rs: Vec<f64> = self
                .points
                .iter()
                .filter(|p| pred(p))
                .map(|p| p.r)
                .collect();
            rs.first().map(|a| (*a, *rs.last().unwrap_or(a)))
        };
        Summary {
            impact_span: span(&|p| !p.impacts.is_empty()),
            touch_span: span(&|p| p.touched),
            unsettled: self
                .points
                .iter()
                .filter(|p| p.status == Status::Unsettled)
                .count(),
            failed: self
                .points
                .iter()
                .filter(|p| p.status == Status::Failed)
                .count(),
        }
    }

    /// `(T/Ta, peak force)` of every steady impact with its class.
    pub fn force_dots(&self) -> Vec<((f64, f64), DotClass)> {
        let mut out = Vec::new();
        for p in &self.points {
            for i in &p.impacts {
                let class = match (p.status, i.contact) {
                    (Status::Settled, c) if c >= 0 => DotClass::Pin,
                    (Status::Settled, _) => DotClass::Ring,
                    _ => DotClass::Unsettled,
                };
                out.push(((p.r, i.force), class));
            }
        }
        out
    }

    /// The largest peak force for T/Ta in `[a, b]` (0 if none).
    pub fn max_force_in(&self, a: f64, b: f64) -> f64 {
        self.points
            .iter()
            .filter(|p| p.r >= a && p.r <= b)
            .flat_map(|p| p.impacts.iter().map(|i| i.force))
            .fold(0.0, f64::max)
    }
}

/// Write the sweep to `path` (atomically) and return the path written.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    c: &Fig3Config,
    s: &Sweep,
    zoom: &Zoom,
) -> Result<PathBuf> {
    let mut w: FileWriter = crate::output::create(path, loaded, c.method, &c.settings)?;
    let n = s.points.len();
    let col = |f: &dyn Fn(&Point) -> f64| s.points.iter().map(f).collect::<Vec<f64>>();
    let put =
        |w: &mut FileWriter, name: &str, data: &[f64], unit: &str, desc: &str| -> Result<()> {
            w.write_f64(name, data, &[data.len()])?;
            w.set_unit(name, unit, desc)?;
            Ok(())
        };
    put(
        &mut w,
        "/sweep/torque_ratio",
        &col(&|p| p.r),
        "Ta",
        "torque ratio T/Ta of each run",
    )?;
    w.write_i64(
        "/sweep/status",
        &s.points.iter().map(|p| p.status as i64).collect::<Vec<_>>(),
        &[n],
    )?;
    w.set_attr(
        "/sweep/status",
        store::schema::ENUM_MAPPING_ATTR,
        "1=settled,0=not_settled,-1=failed",
    )?;
    w.set_attr(
        "/sweep/status",
        "description",
        "transient criterion met (1), not met by the time limit (0), run failed (-1)",
    )?;
    put(
        &mut w,
        "/sweep/settle_time",
        &col(&|p| p.settle_time),
        "1/omega",
        "end of the transient",
    )?;
    put(
        &mut w,
        "/sweep/steady_duration",
        &col(&|p| p.duration),
        "1/omega",
        "length of the recorded steady part",
    )?;
    put(
        &mut w,
        "/sweep/mean_speed",
        &col(&|p| p.mean_speed),
        "omega",
        "mean rotor speed of the steady part",
    )?;
    put(
        &mut w,
        "/sweep/max_radius",
        &col(&|p| p.max_radius),
        "eps",
        "largest |B| of the steady part",
    )?;
    put(
        &mut w,
        "/sweep/max_radius_overall",
        &col(&|p| p.max_radius_overall),
        "eps",
        "largest |B| of the whole run",
    )?;
    let counts: Vec<i64> = s.points.iter().map(|p| p.impacts.len() as i64).collect();
    w.write_i64("/sweep/impact_count", &counts, &[n])?;
    w.set_attr(
        "/sweep/impact_count",
        "description",
        "number of impacts in the steady part",
    )?;
    w.write_i64(
        "/sweep/touched",
        &s.points
            .iter()
            .map(|p| i64::from(p.touched))
            .collect::<Vec<_>>(),
        &[n],
    )?;
    w.set_attr(
        "/sweep/touched",
        "description",
        "1 if the rotor touched the bearing at any time of the run",
    )?;
    if s.points.iter().any(|p| p.regime.is_some()) {
        let g = |f: &dyn Fn(&RegimeInfo) -> f64| -> Vec<f64> {
            s.points
                .iter()
                .map(|p| p.regime.as_ref().map_or(f64::NAN, f))
                .collect()
        };
        let codes: Vec<i64> = s
            .points
            .iter()
            .map(|p| p.regime.map_or(-1, |r| r.code))
            .collect();
        w.write_i64("/sweep/regime", &codes, &[n])?;
        w.set_attr(
            "/sweep/regime",
            store::schema::ENUM_MAPPING_ATTR,
            REGIME_MAPPING,
        )?;
        w.set_attr("/sweep/regime", "description", "regime of the steady part: two indicators agreeing (Lyapunov spectrum, 0-1 test, period)")?;
        let periods: Vec<i64> = s
            .points
            .iter()
            .map(|p| p.regime.map_or(0, |r| r.period))
            .collect();
        w.write_i64("/sweep/period", &periods, &[n])?;
        w.set_attr(
            "/sweep/period",
            "description",
            "period on the rotor-angle section (returns); 0 if none",
        )?;
        put(
            &mut w,
            "/sweep/largest_exponent",
            &g(&|r| r.largest_exponent),
            "omega",
            "largest Lyapunov exponent (QR with saltation)",
        )?;
        put(
            &mut w,
            "/sweep/zero_one_k",
            &g(&|r| r.zero_one_k),
            "1",
            "0-1 test K on the section speed",
        )?;
    }
    let mut offsets = vec![0i64];
    for c in &counts {
        offsets.push(offsets.last().copied().unwrap_or(0) + c);
    }
    w.write_i64("/impacts/offsets", &offsets, &[n + 1])?;
    w.set_attr(
        "/impacts/offsets",
        "description",
        "impacts of run i are rows offsets[i]..offsets[i+1]",
    )?;
    let all: Vec<(f64, &Impact)> = s
        .points
        .iter()
        .flat_map(|p| p.impacts.iter().map(move |i| (p.r, i)))
        .collect();
    let m = all.len();
    put(
        &mut w,
        "/impacts/peak_force",
        &all.iter().map(|(_, i)| i.force).collect::<Vec<_>>(),
        "k1 eps",
        "peak normal force of the contact interval",
    )?;
    put(
        &mut w,
        "/impacts/torque_ratio",
        &all.iter().map(|(r, _)| *r).collect::<Vec<_>>(),
        "Ta",
        "torque ratio of the run",
    )?;
    put(
        &mut w,
        "/impacts/time",
        &all.iter().map(|(_, i)| i.time).collect::<Vec<_>>(),
        "1/omega",
        "time of the force peak",
    )?;
    let pos: Vec<f64> = all.iter().flat_map(|(_, i)| [i.u, i.v]).collect();
    w.write_f64("/impacts/position", &pos, &[m, 2])?;
    w.set_unit(
        "/impacts/position",
        "eps",
        "disk centre (u, v) at the force peak",
    )?;
    w.write_i64(
        "/impacts/contact",
        &all.iter().map(|(_, i)| i.contact).collect::<Vec<_>>(),
        &[m],
    )?;
    w.set_attr(
        "/impacts/contact",
        "description",
        "contact: pins 0..n_pins-1, ring -1",
    )?;
    let sum = s.summary();
    let (a, b) = sum.impact_span.unwrap_or((f64::NAN, f64::NAN));
    w.set_attr("/", "impacts_first_torque_ratio", a)?;
    w.set_attr("/", "impacts_last_torque_ratio", b)?;
    let (a, b) = sum.touch_span.unwrap_or((f64::NAN, f64::NAN));
    w.set_attr("/", "contact_first_torque_ratio", a)?;
    w.set_attr("/", "contact_last_torque_ratio", b)?;
    w.set_attr("/", "enlargements", zoom.describe())?;
    w.set_attr("/", PLATFORM_ATTR, platform())?;
    let cr = &c.criteria;
    w.set_attr(
        "/",
        "steady_criterion",
        format!(
            "windows of {}; settled when two successive windows agree (speed {}, impact count max({}, {} n), mean peak force {}, radius growth {}) after tau >= {}; limit {}; then {} windows or {} impacts recorded, whichever first",
            cr.window,
            cr.speed_tol,
            cr.count_abs,
            cr.count_tol,
            cr.force_tol,
            cr.radius_tol,
            cr.min_time,
            cr.max_time,
            cr.record_windows,
            cr.max_impacts
        ),
    )?;
    Ok(w.commit()?)
}

/// Read a sweep back from a file written by [`write()`].
pub fn read(path: &Path) -> Result<Sweep> {
    let r = store::FileReader::open(path).with_context(|| format!("opening {}", path.display()))?;
    let f = |name: &str| -> Result<Vec<f64>> {
        Ok(r.read_f64(name)
            .with_context(|| format!("{}: {name}", path.display()))?
            .data)
    };
    let i = |name: &str| -> Result<Vec<i64>> {
        Ok(r.read_i64(name)
            .with_context(|| format!("{}: {name}", path.display()))?
            .data)
    };
    let (tr, status, settle, dur, speed, rad, rad_all, touched) = (
        f("/sweep/torque_ratio")?,
        i("/sweep/status")?,
        f("/sweep/settle_time")?,
        f("/sweep/steady_duration")?,
        f("/sweep/mean_speed")?,
        f("/sweep/max_radius")?,
        f("/sweep/max_radius_overall")?,
        i("/sweep/touched")?,
    );
    let offsets = i("/impacts/offsets")?;
    let (force, time, pos, contact) = (
        f("/impacts/peak_force")?,
        f("/impacts/time")?,
        f("/impacts/position")?,
        i("/impacts/contact")?,
    );
    let n = tr.len();
    let regimes = if r.exists("/sweep/regime") {
        Some((
            i("/sweep/regime")?,
            i("/sweep/period")?,
            f("/sweep/largest_exponent")?,
            f("/sweep/zero_one_k")?,
        ))
    } else {
        None
    };
    anyhow::ensure!(
        offsets.len() == n + 1,
        "{}: /impacts/offsets has {} entries for {n} runs",
        path.display(),
        offsets.len()
    );
    let points = (0..n)
        .map(|k| {
            let impacts = (offsets[k] as usize..offsets[k + 1] as usize)
                .map(|m| Impact {
                    time: time[m],
                    force: force[m],
                    u: pos[2 * m],
                    v: pos[2 * m + 1],
                    contact: contact[m],
                })
                .collect();
            Point {
                r: tr[k],
                status: match status[k] {
                    1 => Status::Settled,
                    0 => Status::Unsettled,
                    _ => Status::Failed,
                },
                settle_time: settle[k],
                duration: dur[k],
                mean_speed: speed[k],
                max_radius: rad[k],
                max_radius_overall: rad_all[k],
                touched: touched[k] != 0,
                impacts,
                regime: regimes.as_ref().map(|(c, p, l, z)| RegimeInfo {
                    code: c[k],
                    period: p[k],
                    largest_exponent: l[k],
                    zero_one_k: z[k],
                }),
            }
        })
        .collect();
    let (lo, hi) = (
        tr.first().copied().unwrap_or(0.0),
        tr.last().copied().unwrap_or(1.0),
    );
    Ok(Sweep { lo, hi, points })
}

/// Root attribute naming the platform a file was computed on ([`platform`]).
pub const PLATFORM_ATTR: &str = "platform";

/// What the bits of a sweep depend on beside its inputs and the program: the target
/// (architecture, OS, C library), the C library's version (its `libm` computes the
/// `sin`, `cos`, `exp`, `ln`, `pow` of every step) and, on x86-64, whether the CPU has the
/// FMA and AVX2 units (glibc picks other implementations of those functions on CPUs
/// without them). Two files with the same inputs and the same platform hold the same bits:
/// the program itself is compiled without fast-math, so its floating-point operations are
/// neither reordered nor fused (that is why the toolchain's version is not part of this).
///
/// Example: `x86_64-linux-gnu, glibc 2.36, fma avx2`.
pub fn platform() -> String {
    let libc = std::process::Command::new("getconf")
        .arg("GNU_LIBC_VERSION")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "libc unknown".into());
    let env = if cfg!(target_env = "gnu") {
        "gnu"
    } else if cfg!(target_env = "musl") {
        "musl"
    } else if cfg!(target_env = "msvc") {
        "msvc"
    } else {
        "other"
    };
    #[cfg(target_arch = "x86_64")]
    let features = {
        let mut f = Vec::new();
        if std::arch::is_x86_feature_detected!("fma") {
            f.push("fma");
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            f.push("avx2");
        }
        if f.is_empty() {
            "no fma".to_string()
        } else {
            f.join(" ")
        }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let features = String::from("-");
    format!(
        "{}-{}-{env}, {libc}, {features}",
        std::env::consts::ARCH,
        std::env::consts::OS
    )
}

/// Tolerances of [`compare_across_machines`], derived from the integrator's relative
/// tolerance `rtol` of the sweep.
///
/// Across machines the runs differ by rounding: a C library's `libm` may return another
/// last bit. Each run is then an integration of its own, within the error control of
/// the same `rtol` (and `atol = rtol / 100`); how far two of them end apart depends on
/// the dynamics:
///
/// * A run that never touches the bearing (`touched = 0`: the smooth run-up to a whirl
///   that clears the pins) is smooth throughout and attracted to its whirl: the two runs
///   differ by at most their two global errors. The step controller keeps each step's
///   local error below `rtol |x|`, and an error along the neutral direction (the rotor
///   angle) adds up over the steps of a window, about `10^3` of them (`W = 100`, steps of
///   about `0.1`). So the mean speed, the settle time's window and the recorded length
///   agree to `smooth * rtol` with `smooth = 10^3`; the largest radii, maxima of samples
///   at step ends and dense-output quarter points, also move with the sample times when a
///   step decision flips (the samples sit where the steps fall), which allows
///   `sampled * rtol` with `sampled = 10^4`. Measured with rounding-size changes of the
///   inputs (`zeta` by one ulp: at most `1e-10`; `atol` by `1e-7` relative, which moves
///   every step: `3.4e-6` on the largest radius of the whole run, `2e-14` on the speed).
///   The status, the impact count (0) and the `touched` flag are exact.
/// * A run that touched: impacts with friction and stick make its motion sensitive to
///   rounding (the chaotic runs) and a rounding-size change can land it on another
///   attractor (the same `zeta` change moves the mean speed of 14 of the 72 runs that
///   touch by more than 10 %, 22 by more than `1e-3`, and the status of 13; no run's
///   `touched` flag, in that test or the `atol` one). Such runs are not
///   compared value by value; what is compared is what a change of the rounding cannot
///   move: that the run touched (the first contact comes at the end of the smooth
///   run-up, as for the runs above), that it did not fail, and the bounds every run
///   obeys: its steady impacts (peak force finite and positive, force peak no later
///   than the end of its recorded steady part, a contact index of the bearing) and its
///   radii (the steady part's largest radius at most the whole run's).
///
/// The grid is exact (the same arithmetic on the same inputs), and so are the datasets
/// derived from the runs, checked in the new file by [`compare_files`]:
/// `/impacts/offsets` the running sum of `/sweep/impact_count`, `/impacts/torque_ratio`
/// each impact's grid value. The regime datasets of `--regimes`, when present, are
/// compared by their layout only (their indicators are those of the chaotic runs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// The integrator's relative tolerance of the sweep's runs.
    pub rtol: f64,
    /// Smooth runs' mean speed agrees to `smooth * rtol` (relative).
    pub smooth: f64,
    /// Smooth runs' largest radii agree to `sampled * rtol` (relative).
    pub sampled: f64,
}

impl Tolerances {
    /// The tolerances of a sweep run with relative tolerance `rtol`.
    pub fn for_rtol(rtol: f64) -> Self {
        Tolerances {
            rtol,
            smooth: 1e3,
            sampled: 1e4,
        }
    }
}

impl Default for Tolerances {
    /// For [`rotor::DEFAULT_RTOL`].
    fn default() -> Self {
        Tolerances::for_rtol(rotor::DEFAULT_RTOL)
    }
}

/// Compare a sweep with a reference computed on another machine, within `tol` (what is
/// compared, and why, is documented on [`Tolerances`]); every difference is one line.
pub fn compare_across_machines(reference: &Sweep, new: &Sweep, tol: &Tolerances) -> Vec<String> {
    let mut out = Vec::new();
    if reference.points.len() != new.points.len() {
        out.push(format!(
            "grid: {} torque values in the reference, {} now",
            reference.points.len(),
            new.points.len()
        ));
        return out;
    }
    let rel = |a: f64, b: f64| {
        if a == b {
            0.0
        } else {
            (a - b).abs() / a.abs().max(b.abs())
        }
    };
    // NaN is never within a tolerance.
    let within = |r: f64, limit: f64| r <= limit;
    for (a, b) in reference.points.iter().zip(&new.points) {
        let at = format!("T/Ta = {:.4}", a.r);
        if a.r.to_bits() != b.r.to_bits() {
            out.push(format!("{at}: grid value differs ({} now)", b.r));
            continue;
        }
        if a.touched != b.touched {
            out.push(format!(
                "{at}: touched the bearing {} in the reference, {} now",
                a.touched, b.touched
            ));
            continue;
        }
        if (a.status == Status::Failed) != (b.status == Status::Failed) {
            out.push(format!(
                "{at}: status {:?} in the reference, {:?} now",
                a.status, b.status
            ));
            continue;
        }
        if !a.touched {
            if a.status != b.status
                || a.settle_time != b.settle_time
                || a.duration != b.duration
                || !b.impacts.is_empty()
            {
                out.push(format!(
                    "{at}: smooth run: status {:?}, settled at {}, recorded {}, {} impacts in the reference; {:?}, {}, {}, {} now",
                    a.status,
                    a.settle_time,
                    a.duration,
                    a.impacts.len(),
                    b.status,
                    b.settle_time,
                    b.duration,
                    b.impacts.len()
                ));
            }
            if !within(rel(a.mean_speed, b.mean_speed), tol.smooth * tol.rtol) {
                out.push(format!(
                    "{at}: smooth run: mean speed {:e} in the reference, {:e} now (relative {:.1e} > {:.0e})",
                    a.mean_speed,
                    b.mean_speed,
                    rel(a.mean_speed, b.mean_speed),
                    tol.smooth * tol.rtol
                ));
            }
            for (name, x, y) in [
                ("largest radius", a.max_radius, b.max_radius),
                (
                    "largest radius of the run",
                    a.max_radius_overall,
                    b.max_radius_overall,
                ),
            ] {
                if !within(rel(x, y), tol.sampled * tol.rtol) {
                    out.push(format!(
                        "{at}: smooth run: {name} {x:e} in the reference, {y:e} now (relative {:.1e} > {:.0e})",
                        rel(x, y),
                        tol.sampled * tol.rtol
                    ));
                }
            }
            continue;
        }
        if b.status == Status::Failed {
            continue;
        }
        if !(b.max_radius <= b.max_radius_overall && b.mean_speed.is_finite()) {
            out.push(format!(
                "{at}: largest radius {} of the steady part above the run's {}, or mean speed {}",
                b.max_radius, b.max_radius_overall, b.mean_speed
            ));
        }
        // An impact is recorded when its contact interval ends in the steady part; its
        // force peak may come before the part starts.
        let (t0, t1) = (b.settle_time, b.settle_time + b.duration);
        if let Some(i) = b.impacts.iter().find(|i| {
            let bounded = i.force.is_finite()
                && i.force > 0.0
                && i.time >= 0.0
                && i.time <= t1
                && i.contact >= -1
                && i.u.is_finite()
                && i.v.is_finite();
            !bounded
        }) {
            out.push(format!(
                "{at}: impact out of bounds: force {} at tau = {} (steady part [{t0}, {t1}]), contact {}, at ({}, {})",
                i.force, i.time, i.contact, i.u, i.v
            ));
        }
    }
    out
}

/// How [`compare_files`] compared two fig3 files.
#[derive(Clone, Debug, PartialEq)]
pub enum Comparison {
    /// Both files were made on the same platform: every dataset bit for bit.
    Bits,
    /// The platforms differ (or the reference does not say): [`compare_across_machines`].
    AcrossMachines {
        /// The reference's platform (`"unknown"` if not recorded).
        reference: String,
        /// The new file's.
        new: String,
    },
}

/// Compare the fig3 file `new` with the `reference` file: the same datasets (paths,
/// types, shapes) in both, then, when both were made on the same [`platform`], every
/// dataset bit for bit; otherwise every run within `tol` ([`compare_across_machines`]).
/// Returns how it compared and every difference, one line each.
pub fn compare_files(
    reference: &Path,
    new: &Path,
    tol: &Tolerances,
) -> Result<(Comparison, Vec<String>)> {
    let open =
        |p: &Path| store::FileReader::open(p).with_context(|| format!("opening {}", p.display()));
    let (ra, rb) = (open(reference)?, open(new)?);
    let pf = |r: &store::FileReader| {
        r.attr_str("/", PLATFORM_ATTR)
            .unwrap_or_else(|_| "unknown".into())
    };
    let (pa, pb) = (pf(&ra), pf(&rb));
    let mut out = Vec::new();
    let (la, lb) = (ra.datasets()?, rb.datasets()?);
    for d in la.iter().filter(|d| !lb.contains(d)) {
        out.push(format!("{d}: only in the reference"));
    }
    for d in lb.iter().filter(|d| !la.contains(d)) {
        out.push(format!("{d}: not in the reference"));
    }
    if pa == pb && pa != "unknown" {
        out.extend(
            ra.compare_datasets(&rb, store::compare::Agreement::Bits)?
                .iter()
                .filter(|c| c.difference.is_some())
                .map(store::compare::DatasetComparison::describe),
        );
        return Ok((Comparison::Bits, out));
    }
    for d in la.iter().filter(|d| lb.contains(d)) {
        let (ia, ib) = (ra.info(d)?, rb.info(d)?);
        if ia.dtype != ib.dtype || ia.shape.len() != ib.shape.len() {
            out.push(format!("{d}: {ia:?} in the reference, {ib:?} now"));
        }
    }
    let (b, i) = (
        |n: &str| rb.read_f64(n).map(|a| a.data),
        |n: &str| rb.read_i64(n).map(|a| a.data),
    );
    let (grid, counts, offsets, at) = (
        b("/sweep/torque_ratio")?,
        i("/sweep/impact_count")?,
        i("/impacts/offsets")?,
        b("/impacts/torque_ratio")?,
    );
    let mut sum = 0;
    let mut consistent = offsets.len() == counts.len() + 1 && offsets.first() == Some(&0);
    for (k, c) in counts.iter().enumerate() {
        sum += c;
        let from = offsets.get(k).copied().unwrap_or(sum);
        consistent &= offsets.get(k + 1) == Some(&sum)
            && (from..sum).all(|m| {
                at.get(m as usize)
                    .is_some_and(|r| r.to_bits() == grid[k].to_bits())
            });
    }
    if !consistent || at.len() as i64 != sum {
        out.push(
            "/impacts/offsets, /impacts/torque_ratio: not the running sum of /sweep/impact_count and the runs' grid values".into(),
        );
    }
    out.extend(compare_across_machines(&read(reference)?, &read(new)?, tol));
    Ok((
        Comparison::AcrossMachines {
            reference: pa,
            new: pb,
        },
        out,
    ))
}
