//! A map of the steady regimes over the torque ratio and the gap: the grid and one cell.
//!
//! On the grid `r_i = r_lo + (r_hi - r_lo) i/(n_r - 1)`, `g_j = g_lo + (g_hi - g_lo)
//! j/(n_g - 1)` (the gap parameter `lp` or `R0`), each cell `(j, i)` is one run from rest
//! to its steady regime ([`crate::steady`], the `fig3` sweep's criteria), and
//!
//! ```text
//!     impacts per revolution   n_rev = N_impacts / ((phi_end - phi_settle) / 2 pi)
//!     mean speed               s = (phi_end - phi_settle) / duration
//!     regime                   crate::regime::analyse_from (as `fig3 --regimes`)
//!     largest exponent         lambda_1 of the Lyapunov spectrum with saltation
//!     max multiplier           max |mu| of the Floquet multipliers of P^k, if periodic(k)
//!                              (k = 1 also for a contact-free steady part)
//!     whirl                    direction and ratio w / W of the disk centre's whirl over
//!                              the analysed part (crate::whirl_direction)
//! ```
//!
//! The multipliers are those of the fixed point of `P^k` on the section `phi = 0 mod 2 pi`,
//! found by [`continuation::shooting::find_orbit`] from the first section point after the
//! transient (with the contact modes there), the trivial multiplier removed by the
//! section; `max |mu| < 1` is a stable orbit. The regime analysis runs at the sweep's
//! tolerance, so that its transient is the steady run's. A cell is a function of its
//! parameters alone, so a sweep over the cells is the same for any thread count.

use anyhow::{Context, Result};
use continuation::shooting::{ShootSettings, find_orbit, multipliers};
use integrator::{Direction, Method, Settings};
use model::Params;
use model::state::PHI;
use sweep::Progress;

use crate::basins::GapParam;
use crate::regime::{RegimeSettings, Transient, analyse_from};
use crate::steady::{SteadyCriteria, SteadyResult, steady_run_settled};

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

impl RegimeMapConfig {
    /// The torque ratios.
    pub fn torques(&self) -> Vec<f64> {
        crate::linspace(self.torque, self.n_torque)
    }

    /// The gap values.
    pub fn gaps(&self) -> Vec<f64> {
        crate::linspace(self.gap, self.n_gap)
    }

    /// Number of cells, `n_r n_g`.
    pub fn len(&self) -> usize {
        self.n_torque * self.n_gap
    }

    /// Whether the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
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
        for k in 0..self.len() {
            self.params_at(p, k)?;
        }
        Ok(())
    }

    /// The regime analysis of a cell: the run's method, tolerance and criteria, no clone.
    pub fn regime_settings(&self) -> RegimeSettings {
        RegimeSettings {
            transient: Transient::Steady(self.criteria),
            method: self.method,
            rtol: self.settings.rtol.get(0),
            clone_estimate: false,
            ..RegimeSettings::default()
        }
    }

    /// Cell `k` of the map of `p`: its parameters' [`cell`], [`Cell::FAILED`] if they are
    /// invalid.
    pub fn cell_at(&self, p: &Params, k: usize, progress: &dyn Progress) -> Cell {
        match self.params_at(p, k) {
            Ok(q) => cell(&q, self, progress),
            Err(_) => Cell::FAILED,
        }
    }
}

/// One cell of the map.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// Steady run status: 1 settled, 0 not settled by the limit, -1 failed.
    pub status: i64,
    /// Mean speed of the steady part.
    pub mean_speed: f64,
    /// Impacts per revolution of the steady part.
    pub impacts_per_revolution: f64,
    /// Regime code (`-1` failed, else [`poincare::Regime::code`]).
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
    /// Whirl direction of the disk centre over the analysed steady part
    /// ([`crate::whirl_direction::WHIRL_MAPPING`]; -1 failed).
    pub whirl: i64,
    /// Whirl ratio `w / W` over the same part (NaN if the analysis failed).
    pub whirl_ratio: f64,
}

impl Cell {
    /// A cell whose run failed: status and regime `-1`, no period, every value NaN.
    pub const FAILED: Cell = Cell {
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
        whirl: -1,
        whirl_ratio: f64::NAN,
    };
}

impl sweep::Record for Cell {
    const NAME: &'static str = "regimes.Cell";
    // 2: the whirl direction and ratio.
    const SCHEMA: u32 = 2;
}

/// Impacts per revolution of a steady run.
pub fn impacts_per_revolution(s: &SteadyResult) -> f64 {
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
    let set = crate::branches::for_returns(&base, k);
    let orbit = find_orbit(&sys, &section, &first.x, &set).context("shooting")?;
    let mu = multipliers(&section, &orbit.ret.dp, first.x.len())?;
    Ok(mu.iter().map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max))
}

/// One cell: the steady run, the regime, the multipliers if periodic. What fails is a
/// note on `progress` and NaN in the cell.
pub fn cell(p: &Params, c: &RegimeMapConfig, progress: &dyn Progress) -> Cell {
    let mut out = Cell::FAILED;
    let r = p.torque_ratio;
    let (s, at) = match steady_run_settled(p, c.method, &c.settings, &c.criteria) {
        Ok(v) => v,
        Err(e) => {
            progress.note(&format!("regimes: run at T/Ta = {r} failed: {e:#}"));
            return out;
        }
    };
    out.status = i64::from(s.settled);
    out.mean_speed = s.mean_speed;
    out.impacts_per_revolution = impacts_per_revolution(&s);
    out.settle_time = s.settle_time;
    // The regime settings are the run's own (method, tolerance, criteria), so its hybrid
    // state at the settle time is the one a fresh run to that time would reach: the
    // analysis continues the trajectory instead of integrating the transient again.
    let rs = c.regime_settings();
    let rep = match analyse_from(at.t, &at.x, at.system.clone(), s.settled, &rs) {
        Ok(rep) => rep,
        Err(e) => {
            progress.note(&format!(
                "regimes: regime analysis at T/Ta = {r} failed: {e:#}"
            ));
            return out;
        }
    };
    let (code, period) = rep.classification.regime.code();
    out.regime = code;
    out.period = period;
    out.largest_exponent = rep.spectrum.largest();
    out.zero_one_k = rep.zero_one.map_or(f64::NAN, |z| z.k);
    out.window_events = rep.spectrum.events as f64;
    out.whirl = rep.whirl.direction.code();
    out.whirl_ratio = rep.whirl.ratio;
    // A contact-free steady part is the free whirl, a fixed point of P whose slow
    // approach (rate zeta) the period test may not yet see: shoot for it too.
    let k = if period > 0 {
        period as usize
    } else if out.impacts_per_revolution == 0.0 {
        1
    } else {
        0
    };
    if k > 0 {
        match max_multiplier(at.system, at.t, &at.x, k, &rs) {
            Ok(m) => out.max_multiplier = m,
            Err(e) => progress.note(&format!(
                "regimes: Floquet multipliers at T/Ta = {r} failed: {e:#}"
            )),
        }
    }
    out
}
