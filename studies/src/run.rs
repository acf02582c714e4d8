//! The solver options every study takes (`--method`, `--rtol`, `--atol`), and the sweep
//! of runs from rest over torque ratios that `fig3`, `fig6` and the studies built on them
//! journal.

use std::path::Path;

use clap::{Args, ValueEnum};
use integrator::{Method, Settings};
use rotor::steady::SteadyCriteria;
use sweep::SweepSpec;

use crate::cli::{CommonArgs, LoadedParams};

/// The embedded Runge-Kutta pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Hairer's DOP853 (order 8, dense output of order 7).
    Dop853,
    /// Dormand-Prince 5(4).
    Dp5,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Dop853 => Method::Dop853,
            MethodArg::Dp5 => Method::Dopri5,
        }
    }
}

/// Solver options shared by the studies.
#[derive(Args, Debug, Clone)]
pub struct SolverArgs {
    /// Runge-Kutta pair.
    #[arg(long, value_enum, default_value_t = MethodArg::Dop853)]
    pub method: MethodArg,
    /// Relative tolerance (default: the study's; 1e-10 for single trajectories).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default: rtol / 100).
    #[arg(long)]
    pub atol: Option<f64>,
}

impl SolverArgs {
    /// The integrator settings these options give, with the study's default tolerance.
    pub fn settings_or(&self, default_rtol: f64) -> anyhow::Result<Settings> {
        let rtol = self.rtol.unwrap_or(default_rtol);
        let atol = self.atol.unwrap_or(rtol * 1e-2);
        for (name, v) in [("--rtol", rtol), ("--atol", atol)] {
            anyhow::ensure!(
                v.is_finite() && v > 0.0 && v < 1.0,
                "{name} must be in (0, 1), got {v}"
            );
        }
        Ok(Settings::with_tolerances(rtol, atol))
    }

    /// The integrator settings for a single trajectory (default rtol 1e-10).
    pub fn settings(&self) -> anyhow::Result<Settings> {
        self.settings_or(1e-10)
    }
}

/// A sweep of runs from rest over an evenly spaced grid of torque ratios, each to its
/// steady regime: what `fig3`, `fig6` and the studies built on them compute.
#[derive(Clone, Debug)]
pub struct TorqueSweep {
    /// Lowest torque ratio.
    pub lo: f64,
    /// Highest torque ratio.
    pub hi: f64,
    /// Number of torque values.
    pub n: usize,
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings.
    pub settings: Settings,
    /// Transient criterion and steady recording.
    pub criteria: SteadyCriteria,
    /// Show a progress bar (not part of the sweep's fingerprint).
    pub progress: bool,
}

impl TorqueSweep {
    /// What a torque-sweep study starts with: its parameters loaded and its sweep of `n`
    /// torque values (`quick` of them with `--quick`).
    pub fn start(
        common: &CommonArgs,
        solver: &SolverArgs,
        n: usize,
        quick: usize,
    ) -> anyhow::Result<(LoadedParams, Self)> {
        let loaded = common.load_params()?;
        let n = if common.quick { quick } else { n };
        Ok((loaded, Self::from_args(common, solver, n)?))
    }

    /// The sweep of `n >= 2` torque values over `--range` with the solver options (the
    /// sweeps' default tolerance [`rotor::DEFAULT_RTOL`]) and the default criteria.
    pub fn from_args(common: &CommonArgs, solver: &SolverArgs, n: usize) -> anyhow::Result<Self> {
        let (lo, hi) = common.range()?;
        crate::cli::ensure_at_least("--n", n, 2)?;
        Ok(TorqueSweep {
            lo,
            hi,
            n,
            method: solver.method.into(),
            settings: solver.settings_or(rotor::DEFAULT_RTOL)?,
            criteria: SteadyCriteria::default(),
            progress: common.progress(),
        })
    }

    /// The torque ratios `lo + (hi - lo) i / (n - 1)`.
    pub fn grid(&self) -> Vec<f64> {
        rotor::linspace((self.lo, self.hi), self.n)
    }

    /// How each run of the sweep is integrated.
    pub fn run_settings(&self) -> rotor::torque_sweep::RunSettings {
        rotor::torque_sweep::RunSettings {
            method: self.method,
            settings: self.settings.clone(),
            criteria: self.criteria,
        }
    }

    /// The journal specification of this sweep (study `label`) writing to `out`: its
    /// fingerprint covers the parameters, the grid, the solver and the criteria.
    pub fn spec(
        &self,
        label: &str,
        loaded: &LoadedParams,
        out: &Path,
        fresh: bool,
        stop_after: Option<usize>,
    ) -> SweepSpec {
        let description = format!(
            "{label} v1\n{}\nlo={:?} hi={:?} n={}\nmethod={:?}\nsettings={:?}\ncriteria={:?}",
            loaded.params.to_toml(),
            self.lo,
            self.hi,
            self.n,
            self.method,
            self.settings,
            self.criteria
        );
        SweepSpec::new(label, &description, out, fresh, stop_after, self.progress)
    }
}
