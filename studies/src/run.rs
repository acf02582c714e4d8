//! The solver options every study takes (`--method`, `--rtol`, `--atol`).

use clap::{Args, ValueEnum};
use integrator::{Method, Settings};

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
