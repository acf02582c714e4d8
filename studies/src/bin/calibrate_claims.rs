//! `calibrate_claims`: the free parameters that make the most of the paper's claims hold
//! (`paper/claims.toml`, the claims with `fit = true`), by a global stage (a shifted
//! Halton sequence over the ranges, in parallel) and a local one (Nelder-Mead from the
//! best global points); the objective and the stages: `rotor::claims::fit`.
//!
//! ```text
//! cargo run --release -p studies --bin calibrate_claims -- [--params FILE] [--set key=value ...] \
//!     [--claims paper/claims.toml] [--require ID,...] [--free kappa,cq_hat,zeta,mu,kp] [--range key=lo:hi ...] \
//!     [--global 200] [--starts 2] [--local-iters 40] [--step 0.1] [--seed 1] \
//!     [--budget 3600] [--quick] [--out data/out/calibrate_claims.h5] [--params-out FILE] [--fresh]
//! ```
//!
//! Every evaluation is journaled next to the output (`<out>.journal`): a killed run
//! resumes. Writes every evaluation to the HDF5 file, the best set to `--params-out`
//! (default `data/out/calibrate_claims.toml`; it becomes `data/params/calibrated.toml`
//! only by a deliberate copy, when it makes more required claims hold), and prints the
//! best sets, the claims each satisfies, and the claims that conflict.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use rotor::claims::fit::{ClaimsFit, FREE_KEYS, Plan, Range};
use rotor::claims::{ClaimSet, ClaimSettings};
use studies::cli::{CommonArgs, output_path};

/// Calibrate the free parameters against the paper's claims.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("quick", |a| a.help("A small global stage and short local runs (CI)")))]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/calibrate_claims.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// The claims file.
    #[arg(long, value_name = "FILE", default_value = "paper/claims.toml")]
    claims: PathBuf,
    /// Treat these claims as required in this run's objective (comma-separated ids), e.g.
    /// `--require fig5-star-from-rest` to search for Fig. 5's pair with the thresholds.
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    require: Vec<String>,
    /// Free parameters (comma-separated; of kappa, cq_hat, zeta, mu, kp, lp).
    #[arg(
        long,
        value_name = "KEYS",
        value_delimiter = ',',
        default_value = "kappa,cq_hat,zeta,mu,kp"
    )]
    free: Vec<String>,
    /// The range of a free parameter, `key=lo:hi` (repeatable; defaults in rotor::claims::fit::Range::for_claims).
    #[arg(long = "range-of", value_name = "KEY=LO:HI")]
    ranges: Vec<String>,
    /// Points of the global stage (the start set included).
    #[arg(long, value_name = "N", default_value_t = 200)]
    global: usize,
    /// Nelder-Mead runs, from the best distinct global points.
    #[arg(long, value_name = "K", default_value_t = 2)]
    starts: usize,
    /// Iterations of each Nelder-Mead run.
    #[arg(long, value_name = "N", default_value_t = 40)]
    local_iters: u64,
    /// Initial simplex size (log coordinates where the range is logarithmic).
    #[arg(long, value_name = "S", default_value_t = 0.1)]
    step: f64,
    /// Seed of the Halton shift and of the simplices.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// CPU seconds (all threads) after which the calibration stops and reports.
    #[arg(long, value_name = "SECONDS", default_value_t = 3600.0)]
    budget: f64,
    /// Where the best set goes (default data/out/calibrate_claims.toml).
    #[arg(long, value_name = "FILE")]
    params_out: Option<PathBuf>,
}

studies::study_main!(Cli, refuses: ["--no-plot", "--range"]);

fn run(cli: Cli) -> Result<()> {
    let mut set = ClaimSet::from_file(&cli.claims)?;
    for id in &cli.require {
        let id = id.trim();
        let known = set
            .claims
            .iter()
            .map(|c| c.id.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let Some(claim) = set.claims.iter_mut().find(|c| c.id == id) else {
            anyhow::bail!(
                "--require {id}: no such claim in {} (its claims: {known})",
                cli.claims.display()
            );
        };
        claim.required = true;
    }
    let loaded = cli.common.load_params()?;
    let start = &loaded.params;
    let mut ranges = Vec::new();
    for key in &cli.free {
        ranges.push(Range::for_claims(key.trim())?);
    }
    for spec in &cli.ranges {
        let (key, lohi) = spec
            .split_once('=')
            .with_context(|| format!("--range-of {spec:?}: expected key=lo:hi"))?;
        let (lo, hi) = studies::cli::parse_range_named(&format!("--range-of {key}"), lohi)?;
        let Some(slot) = ranges.iter_mut().find(|r| r.key == key) else {
            anyhow::bail!(
                "--range-of {spec}: {key} is not free (free: {}; the keys that can be: {})",
                cli.free.join(","),
                FREE_KEYS.join(", ")
            );
        };
        *slot = Range::checked(key, lo, hi, slot.log, start)?;
    }
    let plan = if cli.common.quick {
        Plan {
            global: 6,
            starts: 1,
            local_iters: 3,
            ..plan_of(&cli)
        }
    } else {
        plan_of(&cli)
    };
    plan.validate()?;
    let path = output_path(cli.common.out.as_deref(), "calibrate_claims")?;
    let params_out = match &cli.params_out {
        Some(p) => p.clone(),
        None => output_path(None, "calibrate_claims")?.with_extension("toml"),
    };
    let settings = ClaimSettings::default();
    let fit = ClaimsFit::new(set, start.clone(), ranges, settings)?;
    let journal = sweep::SweepSpec::journal_for(&path);
    let result = fit.run(&plan, &journal, cli.common.fresh, &*cli.common.reporter())?;
    let mut w = studies::output::create(
        &path,
        &loaded,
        fit.settings.run.method,
        &fit.settings.run.settings,
    )?;
    studies::claims::write_fit(&mut w, &fit, &plan, &result)?;
    let written = w.commit()?;
    let best = &result.evaluations[result.best[0]];
    let p = fit.params_of(&best.values)?;
    let text = studies::claims::fit_params_toml(&fit, &p, best, &loaded.source, &plan);
    studies::cli::write_atomically(&params_out, text.as_bytes())
        .with_context(|| format!("writing {}", params_out.display()))?;
    if result.stopped_by_budget {
        eprintln!(
            "calibrate_claims: stopped by the budget; the journal {} is kept: the same command with a larger --budget continues from it",
            journal.display()
        );
    } else {
        std::fs::remove_file(&journal).ok();
    }
    print!("{}", studies::claims::fit_summary(&fit, &result));
    println!(
        "calibrate_claims -> {} and {} ({:.0} CPU s)",
        written.display(),
        params_out.display(),
        result.cpu_seconds
    );
    Ok(())
}

fn plan_of(cli: &Cli) -> Plan {
    Plan {
        global: cli.global,
        starts: cli.starts,
        local_iters: cli.local_iters,
        step: cli.step,
        seed: cli.seed,
        budget_cpu: cli.budget,
    }
}
