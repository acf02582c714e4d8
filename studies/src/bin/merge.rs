//! `merge`: the shard files of a grid study (`--shard K/N`) combined into the file one
//! process would have written.
//!
//! ```text
//! cargo run --release -p studies --bin merge -- --out data/out/fig3.h5 data/out/fig3-*-of-8.shard
//! ```
//!
//! Checks that the shards belong to the same sweep (study, arguments, fingerprint,
//! record type, number of points, `N`, code version, the code version being also this
//! program's), that no shard is given twice and that no point is missing; each refusal
//! is one line naming the offending files or points, and nothing is written. Then it
//! writes the sweep's complete journal beside the output and runs the study (the
//! program of that name beside this one) with the shards' arguments and `--out`: the
//! study resumes every point from the journal, computes nothing, and writes its file
//! (and figure) through its own code, the datasets bit for bit those of a single
//! process. The file's root attribute `merged_shards` lists the shard files. Run it
//! from the directory the shards ran in: their arguments (`--params FILE`) are read
//! from there.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use studies::cli::{output_path, write_atomically};
use studies::output::{MERGED_FROM_OPTION, SHARDED_STUDIES, code_version};
use studies::sweep::{SweepSpec, shard};

/// Combine the shard files of a grid study into the file one process would have written.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// The output file.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The shard files (`STUDY --shard K/N --out FILE`), one of each shard, in any order.
    #[arg(required = true, value_name = "SHARD")]
    shards: Vec<PathBuf>,
}

fn main() -> std::process::ExitCode {
    studies::cli::main(run)
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    let merged = shard::merge_journal(&cli.shards)?;
    let info = &merged.info;
    let first = merged.files[0].display();
    let own = code_version();
    anyhow::ensure!(
        info.code_version == own,
        "{first} and the other shards were computed by code version {}, this merge is {own}: merge with the program that computed them",
        info.code_version
    );
    anyhow::ensure!(
        SHARDED_STUDIES.contains(&info.study.as_str()),
        "{first}: shards of study {:?}, merge knows {}",
        info.study,
        SHARDED_STUDIES.join(", ")
    );
    let here = std::env::current_exe().context("locating this program")?;
    let study = here.with_file_name(format!("{}{}", info.study, std::env::consts::EXE_SUFFIX));
    anyhow::ensure!(
        study.is_file(),
        "the study {} is not beside merge (at {}): merge runs it to write the file",
        info.study,
        study.display()
    );
    let journal = SweepSpec::journal_for(&cli.out);
    anyhow::ensure!(
        !journal.exists(),
        "{} exists (an interrupted run into --out {}?): delete it, or merge into another --out",
        journal.display(),
        cli.out.display()
    );
    let out = output_path(Some(&cli.out), &info.study)?;
    write_atomically(&journal, &merged.journal)?;
    let mut command = std::process::Command::new(&study);
    command.args(&info.args).arg("--out").arg(&out);
    for f in &merged.files {
        command.arg(MERGED_FROM_OPTION).arg(f);
    }
    let status = command.status();
    if journal.exists() {
        let _ = std::fs::remove_file(&journal);
    }
    let status = status.with_context(|| format!("running {}", study.display()))?;
    anyhow::ensure!(
        status.success(),
        "{} did not write {} from the shards ({status})",
        info.study,
        out.display()
    );
    println!(
        "merge: {} shards of {} ({} points) -> {}",
        merged.files.len(),
        info.study,
        info.total,
        out.display()
    );
    Ok(())
}
