//! The sweep of runs from rest over torque ratios behind the paper's Figures 3 and 4:
//! each run's steady impacts (peak force, disk centre), its settle time, speed and
//! radii, and optionally its regime; and the comparison of two such sweeps computed on
//! different machines ([`Tolerances`], [`compare_across_machines`]).
//!
//! For each torque ratio `r_i = lo + (hi - lo) i/(n-1)` the rotor runs from its initial
//! state (rest by default) to its steady regime ([`crate::steady`]).

use anyhow::Result;
use integrator::{Method, Settings};
use model::Params;
use serde::{Deserialize, Serialize};

use crate::regime::{RegimeSettings, Transient};
use crate::steady::{HybridState, Impact, SteadyCriteria, SteadyResult, steady_run_settled};

/// How every run of a sweep is integrated.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings.
    pub settings: Settings,
    /// Transient criterion and steady recording.
    pub criteria: SteadyCriteria,
}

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

/// The regime of one run as the sweep records it ([`crate::regime::analyse`]).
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
    /// Whirl direction of the disk centre over the analysed steady part
    /// ([`crate::whirl_direction::WHIRL_MAPPING`]): -1 analysis failed, 0 none,
    /// 1 forward, 2 backward.
    pub whirl: i64,
    /// Whirl ratio `w / W` over the same part (NaN if the analysis failed).
    pub whirl_ratio: f64,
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
    p: &Params,
    c: &RunSettings,
    run: &Result<(SteadyResult, HybridState)>,
    who: &str,
) -> RegimeInfo {
    let settings = RegimeSettings {
        transient: Transient::Steady(c.criteria),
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
            crate::regime::analyse_from(at.t, &at.x, at.system.clone(), r.settled, &settings)
        }
        _ => crate::regime::end_of_transient(p, &settings).and_then(|(t0, x0, sys, settled)| {
            crate::regime::analyse_from(t0, &x0, sys, settled, &settings)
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
                whirl: rep.whirl.direction.code(),
                whirl_ratio: rep.whirl.ratio,
            }
        }
        Err(e) => {
            eprintln!(
                "{who}: regime analysis at T/Ta = {} failed: {e:#}",
                p.torque_ratio
            );
            RegimeInfo {
                code: -1,
                period: 0,
                largest_exponent: f64::NAN,
                zero_one_k: f64::NAN,
                whirl: -1,
                whirl_ratio: f64::NAN,
            }
        }
    }
}

/// What a dot of the force diagram is (its code is its index in [`DotClass::LABELS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DotClass {
    /// A pin impact of a settled run.
    Pin,
    /// A ring contact of a settled run.
    Ring,
    /// Any impact of a run that did not settle by the time limit.
    Unsettled,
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

impl sweep::Record for Point {
    const NAME: &'static str = "fig3.Point";
    // 2: the regime's whirl direction and ratio.
    const SCHEMA: u32 = 2;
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

/// The point of the rotor of `p` (its torque ratio set): its run from rest to the
/// steady regime, and with `regimes` the regime of the steady part. A failed run is
/// reported on stderr, its line led by `who` (the study or claim that asked), and
/// recorded as [`Status::Failed`].
pub fn sweep_point(p: &Params, c: &RunSettings, regimes: bool, who: &str) -> Point {
    let run = steady_run_settled(p, c.method, &c.settings, &c.criteria);
    if let Err(e) = &run {
        eprintln!("{who}: run at T/Ta = {} failed: {e:#}", p.torque_ratio);
    }
    let regime = regimes.then(|| classify(p, c, &run, who));
    point(p.torque_ratio, &run.map(|(r, _)| r), regime)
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
/// derived from the runs, checked in the new file by `studies::fig3::compare_files`:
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
    /// For [`crate::DEFAULT_RTOL`].
    fn default() -> Self {
        Tolerances::for_rtol(crate::DEFAULT_RTOL)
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
