//! `bench_integrator`: the cost of the event-driven integrator on the baseline rotor, and
//! two peers on the same model (the `bench` crate says what is measured and how).
//!
//! ```text
//! cargo run --release -p bench --bin bench_integrator -- [--quick] [--reps N] \
//!     [--python python3] [--scipy-script FILE] [--scipy-timeout S] [--no-scipy]
//! ```
//!
//! `--emit-check` prints the field at fixed states for the SciPy peer's `--check` instead.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Result;
use bench::cli::{ensure_at_least, ensure_positive};
use bench::report::Options;
use bench::scipy::Peer;
use clap::Parser;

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
    /// The SciPy peer script (default: peers/scipy_rotor.py of this crate).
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

fn main() -> ExitCode {
    bench::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    if cli.emit_check {
        println!("{}", bench::check::check_literal()?);
        return Ok(());
    }
    let reps = cli.reps.unwrap_or(if cli.quick { 3 } else { 7 });
    ensure_at_least("--reps", reps, 1)?;
    let timeout = cli
        .scipy_timeout
        .unwrap_or(if cli.quick { 60.0 } else { 300.0 });
    ensure_positive("--scipy-timeout", timeout)?;
    let timeout = Duration::try_from_secs_f64(timeout).map_err(|_| {
        anyhow::anyhow!(
            "--scipy-timeout {} is more seconds than a timer holds",
            bench::cli::show(timeout)
        )
    })?;
    let scipy = (!cli.no_scipy).then(|| Peer {
        python: cli.python,
        script: cli
            .scipy_script
            .unwrap_or_else(bench::scipy::default_script),
        timeout,
    });
    bench::report::run(&Options::new(cli.quick, reps, scipy))
}
