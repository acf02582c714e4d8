//! `claims`: every claim of the paper (`paper/claims.toml`) checked on one parameter set,
//! as a table (claim, paper, ours, verdict) on standard output, in HDF5 and in Markdown.
//!
//! ```text
//! cargo run --release -p studies --bin claims -- [--params FILE] [--set key=value ...] \
//!     [--claims paper/claims.toml] [--cheap] [--only ID,...] [--out data/out/claims.h5] \
//!     [--md FILE] [--search data/out/calibrate_claims.h5]
//! ```
//!
//! Exit status 0 when every required claim evaluated holds, 2 when one fails (the table
//! is still written), 1 on an error. `paper/claims.md` is written when every claim is
//! evaluated and `--md` is not given; with `--cheap` or `--only`, only with `--md`.
//! Writes `/claims/{margin,holds,required,runs}` `[n]` and a group `/claims/<id>` per
//! claim with the attributes `words`, `source`, `paper`, `ours`, `verdict`, `cost`.
//!
//! The Markdown page ends with the section "Conflicts found by the search": with
//! `--search FILE` (an output of `calibrate_claims`, refused in one line if it is not
//! one), the pairs of claims the search found never holding together, its size
//! (evaluations, CPU seconds, free keys and ranges, seed, command) and how many sets
//! satisfied each claim; without it, where the conflicts are recorded.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;
use rotor::claims::{ClaimSet, ClaimSettings, Cost};
use studies::cli::{CommonArgs, output_path};

/// Check the paper's claims on one parameter set.
#[derive(Parser, Debug)]
#[command(version)]
#[command(mut_arg("out", |a| a.help("Output file (default data/out/claims.h5)")))]
struct Cli {
    #[command(flatten)]
    common: CommonArgs,
    /// The claims file.
    #[arg(long, value_name = "FILE", default_value = "paper/claims.toml")]
    claims: PathBuf,
    /// Only the claims whose cost is `cheap` (seconds each; what CI runs).
    #[arg(long)]
    cheap: bool,
    /// Only these claims (comma-separated identifiers).
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    only: Vec<String>,
    /// Also write the table in Markdown here (default: paper/claims.md when every claim is evaluated).
    #[arg(long, value_name = "FILE")]
    md: Option<PathBuf>,
    /// A `calibrate_claims` output whose conflicts between claims the Markdown page lists.
    #[arg(long, value_name = "FILE.h5")]
    search: Option<PathBuf>,
}

fn main() -> ExitCode {
    studies::cli::main_with_status(
        || {
            let cli = Cli::parse();
            cli.common
                .refuse("claims", &["--quick", "--no-plot", "--fresh", "--range"])?;
            cli.common.init_threads()?;
            run(cli)
        },
        1,
    )
}

fn run(cli: Cli) -> Result<ExitCode> {
    let set = ClaimSet::from_file(&cli.claims)?;
    for id in &cli.only {
        anyhow::ensure!(
            set.get(id).is_some(),
            "--only: no claim {id:?} in {}",
            cli.claims.display()
        );
    }
    let search = match &cli.search {
        Some(file) => Some((studies::claims::Search::read(file)?, file)),
        None => None,
    };
    let loaded = cli.common.load_params()?;
    let path = output_path(cli.common.out.as_deref(), "claims")?;
    let which: Vec<usize> = (0..set.claims.len())
        .filter(|&i| {
            let c = &set.claims[i];
            (!cli.cheap || c.cost == Cost::Cheap)
                && (cli.only.is_empty() || cli.only.contains(&c.id))
        })
        .collect();
    anyhow::ensure!(!which.is_empty(), "no claim selected");
    let all = which.len() == set.claims.len();
    let md = cli
        .md
        .clone()
        .or_else(|| all.then(|| PathBuf::from("paper/claims.md")));
    let settings = ClaimSettings::default();
    let started = std::time::Instant::now();
    let findings = rotor::claims::evaluate(&set, &which, &loaded.params, &settings);
    let seconds = started.elapsed().as_secs_f64();

    let mut w =
        studies::output::create(&path, &loaded, settings.run.method, &settings.run.settings)?;
    studies::claims::write(&mut w, &set, &which, &findings)?;
    w.set_attr("/", "claims_file", cli.claims.display().to_string())?;
    w.set_attr("/", "seconds", seconds)?;
    let written = w.commit()?;
    let table = rotor::claims::markdown_table(&set, &which, &findings);
    if let Some(md) = &md {
        let conflicts = match &search {
            Some((s, file)) => studies::claims::search_section(s, file),
            None => studies::claims::conflicts_pointer(),
        };
        let text = studies::claims::markdown_page(&loaded, &cli.claims, &table, &conflicts);
        studies::cli::write_atomically(md, text.as_bytes())
            .with_context(|| format!("writing {}", md.display()))?;
    }
    print!("{}", studies::claims::text_table(&set, &which, &findings));
    let failed: Vec<&str> = which
        .iter()
        .zip(&findings)
        .filter(|(i, f)| set.claims[**i].required && !f.pass)
        .map(|(_, f)| f.id.as_str())
        .collect();
    println!(
        "claims -> {}{} ({seconds:.1} s)",
        written.display(),
        md.map(|m| format!(" and {}", m.display()))
            .unwrap_or_default()
    );
    if failed.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("claims: required claims fail: {}", failed.join(", "));
        Ok(ExitCode::from(2))
    }
}
