//! `report`: the one-command report. Runs the studies that make the paper's figures
//! (`fig3`, `fig4` from its sweep, `fig5`, `fig6`, `fig9`) and `claims`, each as a child
//! process of the sibling binary with the same `--params`/`--set`, then writes the page:
//! per paper figure its caption, our figure and one line of what it shows, then the
//! claims table (`studies::report`).
//!
//! ```text
//! cargo run --release -p studies --bin report -- [--params FILE] [--set key=value ...] \
//!     [--quick] [--data-dir data/out] [--figures paper/figures] [--report paper/report.md] \
//!     [--claims paper/claims.toml] [--search data/out/calibrate_claims.h5]
//! ```
//!
//! Prints one line per study with its time. A failing study stops the report with one
//! line naming it and its exit status, and leaves the previous page and figures as they
//! were. `--quick` runs every study in its quick form (the cheap claims only, their page
//! in the data directory) and says so on the page; a full run has the claims study write
//! `claims.md` beside the page.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use studies::cli::CommonArgs;
use studies::report::ReportConfig;

/// Run the studies of the paper's figures and write the report page.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("quick", |a| a.help("Every study in its quick form (coarse grids, cheap claims)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// Directory of the studies' HDF5 outputs (and the figures as drawn).
    #[arg(long, value_name = "DIR", default_value = "data/out")]
    data_dir: PathBuf,
    /// Directory the figures are copied to.
    #[arg(long, value_name = "DIR", default_value = "paper/figures")]
    figures: PathBuf,
    /// The page.
    #[arg(long, value_name = "FILE", default_value = "paper/report.md")]
    report: PathBuf,
    /// The claims file, passed on to the claims study.
    #[arg(long, value_name = "FILE", default_value = "paper/claims.toml")]
    claims: PathBuf,
    /// A `calibrate_claims` output whose conflicts the claims page lists.
    #[arg(long, value_name = "FILE.h5")]
    search: Option<PathBuf>,
}

studies::study_main!(Cli, refuses: ["--out", "--no-plot", "--fresh", "--range"]);

fn run(cli: Cli) -> Result<()> {
    let exe = std::env::current_exe().context("locating the report binary")?;
    let bin_dir = exe
        .parent()
        .context("the report binary has no directory")?
        .to_path_buf();
    let cfg = ReportConfig {
        quick: cli.common.quick,
        params: cli.common.params.clone(),
        set: cli.common.set.clone(),
        threads: cli.common.threads,
        claims: cli.claims,
        search: cli.search,
        data_dir: cli.data_dir,
        figures_dir: cli.figures,
        report: cli.report,
    };
    let started = std::time::Instant::now();
    let page = studies::report::run(&cfg, &bin_dir)?;
    println!(
        "report -> {} ({:.1} s)",
        page.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
