//! `ta`: the least constant torque that takes the contact-free rotor from rest through
//! its critical speed, against the paper's `Ta = 1.3 kappa^(4/3)` (Eq. 7).
//!
//! ```text
//! cargo run --release -p studies --bin ta -- [--quick] [--out FILE.h5]
//! cargo run --release -p studies --bin ta -- --set kappa=0.01 [--set zeta=0] --out FILE.h5
//! ```
//!
//! Full mode (no `--set`): the undamped threshold for `kappa` in {0.003, 0.01, 0.03, 0.1},
//! and, for `kappa` in {0.003, 0.01}, its dependence on `zeta_hat = zeta kappa^(-2/3)` from
//! 0 to 1.5 (step 0.1, or 0.25 with `--quick`). Writes `data/out/ta.h5` and the figure
//! `data/out/ta.png` / `.svg` beside it.
//!
//! Single-case mode (any `--set`): the case `kappa`, `zeta` only (zeta defaults to 0, the
//! study's rotor; a `--params` file given explicitly supplies its own). The bearing is
//! always removed, the drag must be zero and the start at rest. Writes the root
//! attributes `threshold_coefficient` (`T_min / kappa^(4/3)`) and `threshold_ratio`
//! (`T_min / Ta`) and prints `threshold_coefficient = X` last.
//!
//! The passage criterion, the time limit and the bisection checks are documented in
//! [`rotor::ta`].

use std::path::Path;

use anyhow::{Context, Result};
use clap::Parser;
use model::Params;
use rotor::ta::{Bisection, Criterion, DAMPING_KAPPAS, KAPPAS, Survey};
use studies::cli::{CommonArgs, LoadedParams, output_path};
use studies::ta::{figure, open, write_runs, write_thresholds};

/// Least passing torque of the contact-free rotor (paper, Eq. 7).
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/ta.h5; the figure goes beside it in full mode)")))]
#[command(mut_arg("quick", |a| a.help("Coarser zeta_hat grid (step 0.25 instead of 0.1)")))]
#[command(mut_arg("no_plot", |a| a.help("Do not render the figure")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// Relative tolerance of the bisection on r = T/Ta.
    #[arg(long, default_value_t = 1e-4, value_name = "TOL")]
    rel_tol: f64,
}

studies::study_main!(Cli, refuses: ["--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    anyhow::ensure!(
        cli.rel_tol.is_finite() && cli.rel_tol > 0.0 && cli.rel_tol < 0.1,
        "--rel-tol must lie in (0, 0.1), got {}",
        cli.rel_tol
    );
    let crit = Criterion::default();
    let bis = Bisection {
        rel_tol: cli.rel_tol,
        ..Bisection::default()
    };
    // The explicit `--params` file or the undamped rotor, then the overrides.
    let (mut p, source) = match &cli.common.params {
        Some(path) => (Params::from_toml_file(path)?, path.display().to_string()),
        None => (
            Params {
                zeta: 0.0,
                cq_hat: 0.0,
                ..Params::baseline()
            },
            "ta study rotor (baseline with zeta = 0, cq_hat = 0)".to_string(),
        ),
    };
    p.apply_overrides(&cli.common.set)
        .with_context(|| format!("--set, on the parameters of {source}"))?;
    let params = rotor::ta::study_rotor(&p)?;
    let loaded = LoadedParams { params, source };
    let path = output_path(cli.common.out.as_deref(), "ta")?;
    if cli.common.set.is_empty() {
        full(&cli, &loaded, &path, &crit, &bis)
    } else {
        single(&loaded, &path, &crit, &bis)
    }
}

fn single(loaded: &LoadedParams, path: &Path, crit: &Criterion, bis: &Bisection) -> Result<()> {
    let (kappa, zeta) = (loaded.params.kappa, loaded.params.zeta);
    let th = rotor::ta::single(kappa, zeta, crit, bis)?;
    let mut w = open(path, loaded, crit, bis)?;
    w.set_attr("/", "mode", "single")?;
    let (clo, chi) = th.coefficient_bracket();
    for (name, value) in [
        ("threshold_coefficient", th.coefficient()),
        ("threshold_ratio", th.ratio()),
        ("coefficient_lo", clo),
        ("coefficient_hi", chi),
        ("ratio_lo", th.r_lo),
        ("ratio_hi", th.r_hi),
        ("zeta_hat", th.zeta_hat()),
        ("peak_radius", th.passed.peak_radius),
        ("t_pass", th.passed.t_pass),
    ] {
        w.set_attr("/", name, value)?;
    }
    write_runs(&mut w, std::slice::from_ref(&th))?;
    let written = w.commit()?;
    println!("ta: {th} -> {}", written.display());
    if let Some(sn) = rotor::ta::saddle_node(kappa, zeta) {
        let r_sn = sn.torque / model::params::minimum_torque(kappa);
        println!(
            "saddle-node of the steady whirl: r_sn = {r_sn:.6} at speed {:.6}",
            sn.speed
        );
    }
    println!("threshold_ratio = {:.6}", th.ratio());
    println!("threshold_coefficient = {:.6}", th.coefficient());
    Ok(())
}

fn full(
    cli: &Cli,
    loaded: &LoadedParams,
    path: &Path,
    crit: &Criterion,
    bis: &Bisection,
) -> Result<()> {
    let step = if cli.common.quick { 0.25 } else { 0.1 };
    let start = std::time::Instant::now();
    let bar;
    let progress: &dyn sweep::Progress = if cli.common.progress() {
        bar = sweep::Bar::new();
        &bar
    } else {
        &()
    };
    let s = Survey::run(step, crit, bis, progress)?;
    let wall = start.elapsed().as_secs_f64();
    let (zh, n_zh) = (&s.zeta_hats, s.zeta_hats.len());
    let mut w = open(path, loaded, crit, bis)?;
    w.set_attr("/", "mode", "full")?;
    let described = "eccentricity ratio eps/Rg (zeta = 0)";
    w.put(
        "/kappa_sweep/kappa",
        &KAPPAS,
        &[KAPPAS.len()],
        "1",
        described,
    )?;
    write_thresholds(&mut w, "/kappa_sweep", &s.sweep, &[s.sweep.len()])?;
    let described = "eccentricity ratios of the damping sweep";
    w.put(
        "/damping/kappa",
        &DAMPING_KAPPAS,
        &[DAMPING_KAPPAS.len()],
        "1",
        described,
    )?;
    let described = "scaled damping zeta kappa^(-2/3)";
    w.put("/damping/zeta_hat", zh, &[n_zh], "1", described)?;
    write_thresholds(&mut w, "/damping", &s.damped, &[DAMPING_KAPPAS.len(), n_zh])?;
    w.put("/reduced/zeta_hat", zh, &[n_zh], "1", described)?;
    let described = "kappa -> 0 limit T_hat_min(zeta_hat) of the parameter-free slow system";
    w.put("/reduced/coefficient", &s.reduced, &[n_zh], "1", described)?;
    write_runs(&mut w, &s.cases)?;
    let written = w.commit()?;
    if !cli.common.no_plot {
        figure(&s, &written.with_extension(""))?;
    }
    let runs: usize = s.cases.iter().map(|t| t.runs.len()).sum();
    let n = s.cases.len();
    println!(
        "ta: {n} cases, {runs} runs in {wall:.1} s -> {}",
        written.display()
    );
    print!("{s}");
    Ok(())
}
