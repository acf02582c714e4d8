//! A map of the steady regimes over the torque ratio and the gap.
//!
//! On the grid `r_i = r_lo + (r_hi - r_lo) i/(n_r - 1)`, `g_j = g_lo + (g_hi - g_lo)
//! j/(n_g - 1)` (the gap parameter `lp` or `R0`), each cell `(j, i)` is one run from rest
//! to its steady regime ([`rotor::steady`], the `fig3` sweep's criteria), and
//!
//! ```text
//!     impacts per revolution   n_rev = N_impacts / ((phi_end - phi_settle) / 2 pi)
//!     mean speed               s = (phi_end - phi_settle) / duration
//!     regime                   rotor::regime::analyse (as `fig3 --regimes`)
//!     largest exponent         lambda_1 of the Lyapunov spectrum with saltation
//!     max multiplier           max |mu| of the Floquet multipliers of P^k, if periodic(k)
//!                              (k = 1 also for a contact-free steady part)
//! ```
//!
//! The multipliers are those of the fixed point of `P^k` on the section `phi = 0 mod 2 pi`
//! (index 4 of the state `(u, u', v, v', phi, phi')`), found by
//! [`continuation::shooting::find_orbit`] from the first section point after the
//! transient (with the contact modes there), the trivial multiplier removed by the
//! section; `max |mu| < 1` is a stable orbit. The regime analysis runs at the sweep's
//! tolerance, so that its transient is the steady run's. Cells are computed in parallel
//! and journaled ([`crate::sweep`]); output is in index order `j n_r + i`, identical for
//! any thread count.

use std::path::Path;

use anyhow::{Context, Result};
use continuation::shooting::{ShootSettings, find_orbit, multipliers};
use integrator::{Direction, Method, Settings};
use model::Params;
use model::state::PHI;
use store::FileWriter;

use crate::basins::GapParam;
use crate::cli::LoadedParams;
use crate::sweep::{self, SweepSpec};
use rotor::regime::{RegimeSettings, Transient, analyse_from};
use rotor::steady::{SteadyCriteria, steady_run_settled};

/// The map's grid and settings.
#[derive(Clone, Debug, PartialEq)]
pub struct RegimeMapConfig {
    /// Torque-ratio range.
    pub torque: (f64, f64),
    /// Number of torque values `n_r`.
    pub n_torque: usize,
    /// The gap parameter.
    pub gap_param: GapParam,
    /// Gap range.
    pub gap: (f64, f64),
    /// Number of gap values `n_g`.
    pub n_gap: usize,
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings (the steady runs and the regime analysis).
    pub settings: Settings,
    /// Transient criterion.
    pub criteria: SteadyCriteria,
}

fn grid(r: (f64, f64), n: usize) -> Vec<f64> {
    rotor::linspace(r, n)
}

impl RegimeMapConfig {
    /// The torque ratios.
    pub fn torques(&self) -> Vec<f64> {
        grid(self.torque, self.n_torque)
    }

    /// The gap values.
    pub fn gaps(&self) -> Vec<f64> {
        grid(self.gap, self.n_gap)
    }

    /// The parameters of cell `k = j n_r + i`.
    pub fn params_at(&self, p: &Params, k: usize) -> Result<Params> {
        let (j, i) = (k / self.n_torque, k % self.n_torque);
        let mut q = p.clone();
        q.torque_ratio = self.torques()[i];
        let g = self.gaps()[j];
        q.set(self.gap_param.key(), model::params::Value::Number(g))?;
        q.validate()
            .with_context(|| format!("{} = {g}", self.gap_param.key()))?;
        Ok(q)
    }

    /// Checks the grid; errors name the bad value.
    pub fn check(&self, p: &Params) -> Result<()> {
        anyhow::ensure!(
            self.n_torque >= 1 && self.n_gap >= 1,
            "grid must have at least one value per axis, got {} x {}",
            self.n_torque,
            self.n_gap
        );
        for k in 0..self.n_torque * self.n_gap {
            self.params_at(p, k)?;
        }
        Ok(())
    }

    /// The journal specification writing to `out`.
    pub fn spec(&self, loaded: &LoadedParams, out: &Path, fresh: bool) -> SweepSpec {
        let description = format!("regimes v1\n{}\nconfig={:?}", loaded.params.to_toml(), self);
        SweepSpec {
            journal: SweepSpec::journal_for(out),
            fingerprint: sweep::fingerprint(&description),
            label: "regimes".into(),
            fresh,
            stop_after: None,
            progress: true,
        }
    }

    fn regime_settings(&self) -> RegimeSettings {
        RegimeSettings {
            transient: Transient::Steady(self.criteria),
            method: self.method,
            rtol: self.settings.rtol.get(0),
            clone_estimate: false,
            ..RegimeSettings::default()
        }
    }
}

/// One cell of the map: also the sweep's journal record.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// Steady run status: 1 settled, 0 not settled by the limit, -1 failed.
    pub status: i64,
    /// Mean speed of the steady part.
    pub mean_speed: f64,
    /// Impacts per revolution of the steady part.
    pub impacts_per_revolution: f64,
    /// Regime code ([`crate::fig3::REGIME_MAPPING`]).
    pub regime: i64,
    /// Period on the section (0 if none).
    pub period: i64,
    /// Largest Lyapunov exponent.
    pub largest_exponent: f64,
    /// 0-1 test `K`.
    pub zero_one_k: f64,
    /// Largest Floquet multiplier modulus (NaN unless periodic or contact-free, and the
    /// shooting converged).
    pub max_multiplier: f64,
    /// Switching events in the Lyapunov averaging window.
    pub window_events: f64,
    /// Settle time of the steady run.
    pub settle_time: f64,
}

impl sweep::Record for Cell {
    const NAME: &'static str = "regimes.Cell";
    const SCHEMA: u32 = 1;
}

/// Impacts per revolution of a steady run.
pub fn impacts_per_revolution(s: &rotor::steady::SteadyResult) -> f64 {
    let revs = s.mean_speed * s.duration / (2.0 * std::f64::consts::PI);
    if revs > 0.0 {
        s.impacts.len() as f64 / revs
    } else {
        f64::NAN
    }
}

/// The largest Floquet multiplier modulus of the `k`-periodic orbit through the first
/// section point after `(t0, x0)`.
pub fn max_multiplier(
    sys: model::RotorSystem,
    t0: f64,
    x0: &[f64],
    k: usize,
    s: &RegimeSettings,
) -> Result<f64> {
    let section = poincare::Section::angle(PHI, 0.0, Direction::Rising)?;
    let settings = Settings {
        dense_output: false,
        ..s.integrator()
    };
    let mut map =
        poincare::ReturnMap::new(sys, section.clone(), s.method, settings, t0, x0, t0 + 1e4)?;
    let first = map
        .next()
        .context("no section crossing after the transient")?
        .context("integrating to the section")?;
    let sys = map.into_integrator().system().inner().clone();
    let sec = section;
    // A revolution of an impacting orbit takes a few thousand steps: an iterate that
    // needs more than 200,000, or has not come round k times in time, is lost, not slow.
    let base = ShootSettings {
        integration: Settings {
            max_steps: 200_000,
            ..Settings::with_tolerances(1e-11, 1e-13)
        },
        tol: 1e-8,
        ..ShootSettings::default()
    };
    let set = rotor::branches::for_returns(&base, k);
    let orbit = find_orbit(&sys, &sec, &first.x, &set).context("shooting")?;
    let mu = multipliers(&sec, &orbit.ret.dp, first.x.len())?;
    Ok(mu.iter().map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max))
}

/// One cell: the steady run, the regime, the multipliers if periodic.
pub fn cell(p: &Params, c: &RegimeMapConfig) -> Cell {
    let mut out = Cell {
        status: -1,
        mean_speed: f64::NAN,
        impacts_per_revolution: f64::NAN,
        regime: -1,
        period: 0,
        largest_exponent: f64::NAN,
        zero_one_k: f64::NAN,
        max_multiplier: f64::NAN,
        window_events: f64::NAN,
        settle_time: f64::NAN,
    };
    let at_settle = match steady_run_settled(p, c.method, &c.settings, &c.criteria) {
        Ok((s, at)) => {
            out.status = i64::from(s.settled);
            out.mean_speed = s.mean_speed;
            out.impacts_per_revolution = impacts_per_revolution(&s);
            out.settle_time = s.settle_time;
            (at, s.settled)
        }
        Err(e) => {
            eprintln!("regimes: run at T/Ta = {} failed: {e:#}", p.torque_ratio);
            return out;
        }
    };
    // The regime settings are the run's own (method, tolerance, criteria), so its hybrid
    // state at the settle time is the one a fresh run to that time would reach: the
    // analysis continues the trajectory instead of integrating the transient again.
    let rs = c.regime_settings();
    let (at, settled) = at_settle;
    let analysed = analyse_from(at.t, &at.x, at.system.clone(), settled, &rs)
        .map(|rep| (at.t, at.x, at.system, rep));
    match analysed {
        Ok((t0, x0, sys, rep)) => {
            let (code, period) = rep.classification.regime.code();
            out.regime = code;
            out.period = period;
            out.largest_exponent = rep.spectrum.largest();
            out.zero_one_k = rep.zero_one.map_or(f64::NAN, |z| z.k);
            out.window_events = rep.spectrum.events as f64;
            // A contact-free steady part is the free whirl, a fixed point of P whose
            // slow approach (rate zeta) the period test may not yet see: shoot for it too.
            let k = if period > 0 {
                period as usize
            } else if out.impacts_per_revolution == 0.0 {
                1
            } else {
                0
            };
            if k > 0 {
                match max_multiplier(sys, t0, &x0, k, &rs) {
                    Ok(m) => out.max_multiplier = m,
                    Err(e) => eprintln!(
                        "regimes: Floquet multipliers at T/Ta = {} failed: {e:#}",
                        p.torque_ratio
                    ),
                }
            }
        }
        Err(e) => eprintln!(
            "regimes: regime analysis at T/Ta = {} failed: {e:#}",
            p.torque_ratio
        ),
    }
    out
}

/// The map, cells in index order `j n_r + i`.
#[derive(Clone, Debug)]
pub struct RegimeMap {
    /// Torque ratios.
    pub torques: Vec<f64>,
    /// Gap values.
    pub gaps: Vec<f64>,
    /// Cells.
    pub cells: Vec<Cell>,
}

/// Runs the map (resuming from the journal next to `out`).
pub fn run(
    loaded: &LoadedParams,
    c: &RegimeMapConfig,
    out: &Path,
    fresh: bool,
    progress: bool,
) -> Result<RegimeMap> {
    let p = &loaded.params;
    c.check(p)?;
    let mut spec = c.spec(loaded, out, fresh);
    spec.progress = progress;
    let n = c.n_torque * c.n_gap;
    let cells = sweep::run(&spec, n, |k| match c.params_at(p, k) {
        Ok(q) => cell(&q, c),
        Err(_) => Cell {
            status: -1,
            mean_speed: f64::NAN,
            impacts_per_revolution: f64::NAN,
            regime: -1,
            period: 0,
            largest_exponent: f64::NAN,
            zero_one_k: f64::NAN,
            max_multiplier: f64::NAN,
            window_events: f64::NAN,
            settle_time: f64::NAN,
        },
    })?;
    Ok(RegimeMap {
        torques: c.torques(),
        gaps: c.gaps(),
        cells,
    })
}

/// Writes the map to `path` (atomically).
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    c: &RegimeMapConfig,
    m: &RegimeMap,
    grazing: Option<&rotor::curves::GrazingCurve>,
) -> Result<std::path::PathBuf> {
    let mut w: FileWriter = crate::output::create(path, loaded, c.method, &c.settings)?;
    let (nr, ng) = (m.torques.len(), m.gaps.len());
    let put = |w: &mut FileWriter,
               name: &str,
               data: &[f64],
               shape: &[usize],
               unit: &str,
               desc: &str|
     -> Result<()> {
        w.write_f64(name, data, shape)?;
        w.set_unit(name, unit, desc)?;
        Ok(())
    };
    put(
        &mut w,
        "/regimes/torque_ratio",
        &m.torques,
        &[nr],
        "Ta",
        "torque ratio of each column",
    )?;
    put(
        &mut w,
        "/regimes/gap",
        &m.gaps,
        &[ng],
        "eps",
        "gap parameter of each row",
    )?;
    w.set_attr("/regimes/gap", "parameter", c.gap_param.key())?;
    let f = |g: &dyn Fn(&Cell) -> f64| m.cells.iter().map(g).collect::<Vec<f64>>();
    let i = |g: &dyn Fn(&Cell) -> i64| m.cells.iter().map(g).collect::<Vec<i64>>();
    put(
        &mut w,
        "/regimes/impacts_per_revolution",
        &f(&|c| c.impacts_per_revolution),
        &[ng, nr],
        "1",
        "impacts per revolution of the steady part",
    )?;
    put(
        &mut w,
        "/regimes/mean_speed",
        &f(&|c| c.mean_speed),
        &[ng, nr],
        "omega",
        "mean speed of the steady part",
    )?;
    put(
        &mut w,
        "/regimes/largest_exponent",
        &f(&|c| c.largest_exponent),
        &[ng, nr],
        "omega",
        "largest Lyapunov exponent (QR with saltation)",
    )?;
    put(
        &mut w,
        "/regimes/zero_one_k",
        &f(&|c| c.zero_one_k),
        &[ng, nr],
        "1",
        "0-1 test K on the section speed",
    )?;
    put(
        &mut w,
        "/regimes/max_multiplier",
        &f(&|c| c.max_multiplier),
        &[ng, nr],
        "1",
        "largest Floquet multiplier modulus of the periodic orbit (P^k for periodic(k), P for a contact-free steady part; NaN: neither, or the shooting failed)",
    )?;
    put(
        &mut w,
        "/regimes/window_events",
        &f(&|c| c.window_events),
        &[ng, nr],
        "1",
        "switching events in the Lyapunov averaging window",
    )?;
    put(
        &mut w,
        "/regimes/settle_time",
        &f(&|c| c.settle_time),
        &[ng, nr],
        "1/omega",
        "end of the transient of the steady run",
    )?;
    w.write_i64("/regimes/regime", &i(&|c| c.regime), &[ng, nr])?;
    w.set_attr(
        "/regimes/regime",
        store::schema::ENUM_MAPPING_ATTR,
        crate::fig3::REGIME_MAPPING,
    )?;
    w.set_attr(
        "/regimes/regime",
        "description",
        "regime of the steady part, as fig3 --regimes",
    )?;
    w.write_i64("/regimes/period", &i(&|c| c.period), &[ng, nr])?;
    w.set_attr(
        "/regimes/period",
        "description",
        "period on the rotor-angle section, 0 if none",
    )?;
    w.write_i64("/regimes/status", &i(&|c| c.status), &[ng, nr])?;
    w.set_attr(
        "/regimes/status",
        store::schema::ENUM_MAPPING_ATTR,
        "1=settled,0=not_settled,-1=failed",
    )?;
    w.set_attr(
        "/regimes/status",
        "description",
        "steady criterion of the run met, not met by the limit, run failed",
    )?;
    if let Some(g) = grazing {
        let n = g.gap.len();
        let base = "/regimes/whirl_grazing";
        put(
            &mut w,
            &format!("{base}/gap"),
            &g.gap,
            &[n],
            "eps",
            "gap parameter along the whirl's grazing curve",
        )?;
        put(
            &mut w,
            &format!("{base}/torque_ratio"),
            &g.torque_ratio,
            &[n],
            "Ta",
            "T/Ta where the contact-free whirl grazes the pins (continuation)",
        )?;
        put(
            &mut w,
            &format!("{base}/speed"),
            &g.speed,
            &[n],
            "omega",
            "speed of the grazing whirl",
        )?;
        put(
            &mut w,
            &format!("{base}/closed_form"),
            &g.closed_form,
            &[n],
            "Ta",
            "T/Ta of the grazing from the closed-form whirl (rotor::curves)",
        )?;
        w.set_attr(&format!("{base}/gap"), "parameter", g.key.as_str())?;
        w.set_attr(
            &format!("{base}/torque_ratio"),
            "stopped",
            g.stopped.join("; ").as_str(),
        )?;
    }
    Ok(w.commit()?)
}
