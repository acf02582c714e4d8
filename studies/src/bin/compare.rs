//! `compare`: do two output files hold the same results?
//!
//! ```text
//! cargo run --release -p studies --bin compare -- A.h5 B.h5 [--rtol R] [--atol A] [--all]
//! ```
//!
//! Prints where each file came from (commit, time, command line), the parameters that
//! differ, and every dataset that differs: bit for bit by default, or by more than
//! `A + R max(|a|, |b|)` with `--rtol R` and/or `--atol A` (integers always exactly). Exit status 0 when the datasets
//! agree, 1 when some differ, 2 when a file cannot be read. Attributes other than the
//! parameters are not compared: provenance differs between any two runs.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;
use store::{Agreement, AttrValue, FileReader, schema};

/// Compare the datasets and parameters of two output files.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// The first file.
    first: PathBuf,
    /// The second file.
    second: PathBuf,
    /// Float elements agree within this relative difference (default: bit for bit).
    #[arg(long, value_name = "R")]
    rtol: Option<f64>,
    /// Float elements agree within this absolute difference, added to the relative one
    /// (default: bit for bit).
    #[arg(long, value_name = "A")]
    atol: Option<f64>,
    /// List the datasets that agree too.
    #[arg(long)]
    all: bool,
}

fn main() -> ExitCode {
    studies::cli::main_with_status(
        || {
            Ok(if run(&Cli::parse())? {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        },
        2,
    )
}

/// Whether the datasets agree.
fn run(cli: &Cli) -> Result<bool> {
    for (name, v) in [("--rtol", cli.rtol), ("--atol", cli.atol)] {
        if let Some(x) = v {
            anyhow::ensure!(
                x.is_finite() && x >= 0.0,
                "{name} must be a non-negative number, got {x}"
            );
        }
    }
    let agreement = match (cli.rtol, cli.atol) {
        (None, None) => Agreement::Bits,
        (r, a) => Agreement::Within {
            rtol: r.unwrap_or(0.0),
            atol: a.unwrap_or(0.0),
        },
    };
    let open =
        |p: &PathBuf| FileReader::open(p).with_context(|| format!("opening {}", p.display()));
    let (a, b) = (open(&cli.first)?, open(&cli.second)?);
    println!(
        "compare: {} and {}",
        cli.first.display(),
        cli.second.display()
    );
    for (label, r) in [("first ", &a), ("second", &b)] {
        println!("  {label}  {}", provenance(r));
    }

    for group in [
        schema::MODEL_PARAMETERS_GROUP,
        schema::SOLVER_PARAMETERS_GROUP,
    ] {
        let lines = parameter_differences(&a, &b, group)?;
        if lines.is_empty() {
            println!("  {group}: same");
        } else {
            println!("  {group}: {} differ", lines.len());
            for l in lines {
                println!("    {l}");
            }
        }
    }

    let list = a
        .compare_datasets(&b, agreement)
        .context("comparing the datasets")?;
    let differing = list.iter().filter(|c| c.difference.is_some()).count();
    let how = match agreement {
        Agreement::Bits => "bit for bit".to_string(),
        Agreement::Within { rtol, atol } => format!("within {atol:e} + {rtol:e} |value|"),
    };
    println!(
        "  datasets ({how}): {} compared, {} agree, {differing} differ",
        list.len(),
        list.len() - differing
    );
    for c in &list {
        if cli.all || c.difference.is_some() {
            println!("    {}", c.describe());
        }
    }
    Ok(differing == 0)
}

/// `commit C (dirty), created T: command`, from whatever provenance the file carries.
fn provenance(r: &FileReader) -> String {
    let text = |name: &str| match r.attr("/", name) {
        Ok(AttrValue::Str(s)) => Some(s),
        Ok(other) => Some(format!("{other:?}")),
        Err(_) => None,
    };
    let dirty = matches!(r.attr("/", schema::GIT_DIRTY_ATTR), Ok(AttrValue::I64(1)))
        || text(schema::GIT_DIRTY_ATTR).as_deref() == Some("true");
    format!(
        "commit {}{}, created {}: {}",
        text(schema::GIT_COMMIT_ATTR).unwrap_or_else(|| "unknown".into()),
        if dirty { " (uncommitted changes)" } else { "" },
        text(schema::CREATED_UTC_ATTR).unwrap_or_else(|| "unknown".into()),
        text(schema::COMMAND_LINE_ATTR).unwrap_or_else(|| "unknown".into()),
    )
}

/// `key: value in the first / in the second` for every parameter of `group` that differs
/// or is in one file only (no lines when neither file has the group).
fn parameter_differences(a: &FileReader, b: &FileReader, group: &str) -> Result<Vec<String>> {
    let read = |r: &FileReader| -> Result<Vec<store::Parameter>> {
        if r.exists(group) {
            r.parameters(group)
                .with_context(|| format!("reading {group} of {}", r.path().display()))
        } else {
            Ok(Vec::new())
        }
    };
    let (pa, pb) = (read(a)?, read(b)?);
    let mut keys: Vec<&str> = pa.iter().chain(&pb).map(|p| p.key.as_str()).collect();
    keys.sort_unstable();
    keys.dedup();
    let value =
        |ps: &[store::Parameter], k: &str| ps.iter().find(|p| p.key == k).map(|p| p.value.clone());
    let show = |v: &Option<AttrValue>| match v {
        None => "absent".to_string(),
        Some(AttrValue::Str(s)) => s.clone(),
        Some(AttrValue::F64(x)) => format!("{x}"),
        Some(AttrValue::I64(x)) => format!("{x}"),
        Some(other) => format!("{other:?}"),
    };
    Ok(keys
        .into_iter()
        .filter_map(|k| {
            let (x, y) = (value(&pa, k), value(&pb, k));
            (x != y).then(|| format!("{k}: {} / {}", show(&x), show(&y)))
        })
        .collect())
}
