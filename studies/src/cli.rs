//! Command-line conventions shared by every study binary.
//!
//! Every study takes the options of [`CommonArgs`]: `--params FILE` (default:
//! `data/params/calibrated.toml` if it exists, else `data/params/baseline.toml`, else the
//! built-in baseline), any number of `--set key=value` overrides (keys of MODEL.md §4),
//! `--threads N`, `--no-progress`, `--out FILE`, `--quick`, `--no-plot`, `--fresh` and
//! `--range lo:hi`. A study states what `--quick` and `--range` mean for it in its own
//! help, and refuses, before anything is written, those that have no meaning for it
//! ([`CommonArgs::refuse`]).
//!
//! A grid study (`fig3`, `regimes`, `basins`) also takes `--shard K/N` ([`GridArgs`]): it computes only shard
//! `K` of `N` of its grid (the points `i` with `i % N == K - 1`, `K` from 1 as a job
//! array's task ids count, see [`sweep::shard`]), journaled and resumable as a whole run
//! is, and writes a shard file to `--out` (default `data/out/STUDY-K-of-N.shard`) instead
//! of its output. `merge --out FILE SHARD...` combines the shard files into the file one
//! process would have written ([`shard_arguments`] are what the shard file records of
//! the command line for that).
//!
//! Every study binary's `main` is one line, `studies::study_main!(Cli, refuses: [...]);`
//! ([`study_main!`](crate::study_main!), through [`start`] and [`main`]): it parses the
//! binary's options, refuses the common options that have no meaning for the study, sets
//! up the thread pool and calls the binary's `run(cli)`. An error ends the program with one line on standard
//! error, `error: ` and the chain of causes, and a non-zero status; never a backtrace,
//! whatever `RUST_BACKTRACE` says. Options are checked before anything is written, each
//! error naming the option, the value and why it is refused.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use model::Params;

/// Arguments every study shares.
#[derive(Args, Debug, Clone, Default)]
pub struct CommonArgs {
    /// Parameters file (TOML). Default: data/params/calibrated.toml if present, else
    /// data/params/baseline.toml, else the built-in baseline.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,

    /// Override one parameter, e.g. `--set kappa=0.03` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,

    /// Number of worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// No progress bars (they also hide themselves when stderr is not a terminal).
    #[arg(long)]
    pub no_progress: bool,

    /// Output file (default data/out/STUDY.h5, STUDY the study's name).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,

    /// A small, fast form of the study, for checks.
    #[arg(long)]
    pub quick: bool,

    /// Do not draw the figure.
    #[arg(long)]
    pub no_plot: bool,

    /// Discard a journal left by an interrupted run instead of resuming it.
    #[arg(long)]
    pub fresh: bool,

    /// The range `lo:hi` of the study's parameter.
    #[arg(long)]
    pub range: Option<String>,
}

/// The options of a grid study's sweep: the shard it computes (`--shard K/N`), the shard
/// files a merge resumes, and a simulated interruption (`--stop-after`, for tests).
#[derive(Args, Debug, Clone, Default)]
pub struct GridArgs {
    /// Compute only shard K of N of the grid (K from 1 to N, e.g. a job array's task id)
    /// and write it as a shard file to --out (default data/out/STUDY-K-of-N.shard), for
    /// `merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<sweep::Shard>,

    /// The shard files whose merged journal this run resumes (set by `merge`; recorded
    /// in the output's `merged_shards` attribute).
    #[arg(long = "merged-from", hide = true, value_name = "FILE")]
    pub merged_from: Vec<PathBuf>,

    /// Stop after this many newly computed points of the sweep, with an error, once they
    /// are journaled (simulates an interruption, for tests).
    #[arg(long, hide = true, value_name = "N")]
    pub stop_after: Option<usize>,
}

impl GridArgs {
    /// Checks the options (`--stop-after` at least 1, not both `--shard` and a merge's
    /// files) and records the shard files a merge names
    /// ([`crate::output::record_merged_shards`]); call before the output is written.
    pub fn start(&self) -> Result<()> {
        if let Some(k) = self.stop_after {
            ensure_at_least("--stop-after", k, 1)?;
        }
        anyhow::ensure!(
            self.shard.is_none() || self.merged_from.is_empty(),
            "--shard computes a shard, --merged-from writes the merged file: not both"
        );
        crate::output::record_merged_shards(&self.merged_from);
        Ok(())
    }

    /// How many of a grid's `total` points this run computes: those of its shard, or all.
    pub fn points(&self, total: usize) -> usize {
        self.shard.map_or(total, |s| s.len(total))
    }

    /// With `--shard K/N`, runs this process's shard of `study`'s sweep of `total` points
    /// (`what`, for the line printed): `run(path, shard)` computes the shard's records,
    /// journaled next to the shard file `path` ([`GridArgs::shard_path`] of `out`), and
    /// returns them with the sweep's journal specification; then the shard file is
    /// written and the journal removed ([`crate::output::finish_shard`]). Returns
    /// whether a shard ran (the study has nothing more to do then); without `--shard`,
    /// `false` and nothing done.
    pub fn run_shard<R: sweep::Record>(
        &self,
        study: &str,
        out: Option<&Path>,
        total: usize,
        what: &str,
        run: impl FnOnce(&Path, sweep::Shard) -> Result<(Vec<(usize, R)>, sweep::SweepSpec)>,
    ) -> Result<bool> {
        let Some(shard) = self.shard else {
            return Ok(false);
        };
        let path = GridArgs::shard_path(out, study, shard)?;
        let start = std::time::Instant::now();
        let (records, spec) = run(&path, shard)?;
        let wall = start.elapsed().as_secs_f64();
        crate::output::finish_shard(&path, study, &spec, total, shard, &records)?;
        println!(
            "{study}: shard {shard}, {} of {total} {what} in {wall:.1} s -> {}",
            records.len(),
            path.display()
        );
        Ok(true)
    }

    /// The shard file of `study`'s shard `shard`: `--out` if given, else
    /// `data/out/<study>-<k>-of-<n>.shard` ([`output_path`]).
    pub fn shard_path(out: Option<&Path>, study: &str, shard: sweep::Shard) -> Result<PathBuf> {
        let default =
            PathBuf::from("data/out").join(format!("{study}-{}-of-{}.shard", shard.k, shard.n));
        output_path(Some(out.unwrap_or(&default)), study)
    }
}

/// The options of a command line that a shard file keeps to write the final file: all
/// but those that only say how this process runs (`--shard`, `--out`, `--threads`,
/// `--no-progress`, `--fresh`, `--stop-after`, `--merged-from`), which shards of one
/// sweep may give differently.
pub fn shard_arguments(args: &[String]) -> Vec<String> {
    const WITH_VALUE: [&str; 5] = [
        "--shard",
        "--out",
        "--threads",
        "--stop-after",
        "--merged-from",
    ];
    const FLAGS: [&str; 2] = ["--no-progress", "--fresh"];
    let mut out = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let name = a.split_once('=').map_or(a.as_str(), |(n, _)| n);
        if WITH_VALUE.contains(&name) {
            if !a.contains('=') {
                it.next();
            }
        } else if !FLAGS.contains(&a.as_str()) {
            out.push(a.clone());
        }
    }
    out
}

/// The largest `--threads` accepted: each thread reserves a stack, and far more threads
/// than cores only slow a study down.
pub const MAX_THREADS: usize = 1024;

/// Where the parameters came from.
#[derive(Clone, Debug)]
pub struct LoadedParams {
    /// The validated parameters, overrides applied.
    pub params: Params,
    /// The file they were read from, or `"built-in baseline"`.
    pub source: String,
}

/// The default parameters file, if one exists under the current directory.
pub fn default_params_file() -> Option<PathBuf> {
    ["data/params/calibrated.toml", "data/params/baseline.toml"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())
}

impl CommonArgs {
    /// Load the parameters file and apply the overrides; every bad value is named.
    pub fn load_params(&self) -> Result<LoadedParams> {
        let (mut params, source) = match self.params.as_ref().cloned().or_else(default_params_file)
        {
            Some(path) => (Params::from_toml_file(&path)?, path.display().to_string()),
            None => (Params::baseline(), "built-in baseline".to_string()),
        };
        params
            .apply_overrides(&self.set)
            .with_context(|| format!("--set, on the parameters of {source}"))?;
        Ok(LoadedParams { params, source })
    }

    /// Refuses, naming the option, any of `options` (spelled as on the command line,
    /// `--range`) that was given: those that have no meaning for `study`.
    pub fn refuse(&self, study: &str, options: &[&str]) -> Result<()> {
        for &option in options {
            let given = match option {
                "--out" => self.out.is_some(),
                "--quick" => self.quick,
                "--no-plot" => self.no_plot,
                "--fresh" => self.fresh,
                "--range" => self.range.is_some(),
                other => anyhow::bail!("{study}: {other} is not an option every study shares"),
            };
            anyhow::ensure!(!given, "{study}: {option} does not apply to this study");
        }
        Ok(())
    }

    /// The range `lo:hi` of `--range` (the study's default where it has one).
    pub fn range(&self) -> Result<(f64, f64)> {
        parse_range(self.range.as_deref().unwrap_or_default())
    }

    /// Whether to show progress bars (`--no-progress` not given).
    pub fn progress(&self) -> bool {
        !self.no_progress
    }

    /// What a study's long work reports through: a progress bar on standard error, or
    /// with `--no-progress` the notes alone ([`sweep::Notes`]).
    pub fn reporter(&self) -> Box<dyn sweep::Progress> {
        if self.progress() {
            Box::new(sweep::Bar::new())
        } else {
            Box::new(sweep::Notes)
        }
    }

    /// Configure the global thread pool (call once, before any parallel work).
    pub fn init_threads(&self) -> Result<()> {
        if let Some(n) = self.threads {
            anyhow::ensure!(n >= 1, "--threads must be at least 1, got {n}");
            anyhow::ensure!(
                n <= MAX_THREADS,
                "--threads {n} is more than {MAX_THREADS}, the most this program starts"
            );
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global()
                .context("configuring the thread pool")?;
        }
        Ok(())
    }
}

/// The entry point of every study: runs `run` and returns status 0, or prints its error
/// as one line (`error: ` and the causes joined by `: `) and returns status 1. A closed
/// standard output ends the program quietly ([`exit_quietly_on_closed_pipe`]).
pub fn main(run: impl FnOnce() -> Result<()>) -> ExitCode {
    main_with_status(|| run().map(|()| ExitCode::SUCCESS), 1)
}

/// What every study does before its own work, then the work: parse the options `C`,
/// refuse those of `refused` that were given ([`CommonArgs::refuse`]), configure the
/// thread pool ([`CommonArgs::init_threads`]) and call `run`, all through [`main`].
/// `common` picks the shared options out of `C`. [`study_main!`](crate::study_main!)
/// writes this call.
pub fn start<C: clap::Parser>(
    study: &str,
    refused: &[&str],
    common: fn(&C) -> &CommonArgs,
    run: fn(C) -> Result<()>,
) -> ExitCode {
    main(|| {
        let cli = C::parse();
        common(&cli).refuse(study, refused)?;
        common(&cli).init_threads()?;
        run(cli)
    })
}

/// The `main` of a study binary: `studies::study_main!(Cli, refuses: ["--range"]);`
/// defines `fn main` as [`start`] with the binary's name (`CARGO_BIN_NAME`), the common
/// options it refuses, the `common: CommonArgs` field of `Cli`, and the binary's
/// `fn run(cli: Cli) -> anyhow::Result<()>`.
#[macro_export]
macro_rules! study_main {
    ($cli:ty, refuses: [$($option:literal),* $(,)?]) => {
        fn main() -> std::process::ExitCode {
            $crate::cli::start::<$cli>(
                env!("CARGO_BIN_NAME"),
                &[$($option),*],
                |cli| &cli.common,
                run,
            )
        }
    };
}

/// [`main`] for a program with statuses of its own: `run` returns the status, and an
/// error prints one line and returns `failure`.
pub fn main_with_status(run: impl FnOnce() -> Result<ExitCode>, failure: u8) -> ExitCode {
    exit_quietly_on_closed_pipe();
    match run() {
        Ok(code) => code,
        Err(e) => {
            // A closed standard error cannot be reported on; the status still tells.
            use std::io::Write;
            let _ = writeln!(std::io::stderr(), "error: {}", one_line(&e));
            ExitCode::from(failure)
        }
    }
}

/// An error and its causes on one line, joined by `: ` as `{e:#}` does, with line breaks
/// inside a message replaced by `; ` and a cause left out when the message before it
/// already ends with it (an error that prints its source, and also returns it as its
/// source, would otherwise say it twice).
pub fn one_line(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause
            .to_string()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        if text.is_empty() || out.ends_with(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

/// A number as a user would write it: `1000`, `0.5`, or `1e-300` rather than 300 digits.
pub fn show(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() > 16 {
        format!("{x:e}")
    } else {
        plain
    }
}

/// Fails, naming `name` and the value, unless `value` is a finite positive number.
pub fn ensure_positive(name: &str, value: f64) -> Result<()> {
    anyhow::ensure!(
        value.is_finite() && value > 0.0,
        "{name} must be a positive number, got {}",
        show(value)
    );
    Ok(())
}

/// Fails, naming `name` and the value, unless `value` is a finite number `>= 0`.
pub fn ensure_non_negative(name: &str, value: f64) -> Result<()> {
    anyhow::ensure!(
        value.is_finite() && value >= 0.0,
        "{name} must be a finite number >= 0, got {}",
        show(value)
    );
    Ok(())
}

/// Fails, naming `name` and the value, unless `value` is a finite number.
pub fn ensure_finite(name: &str, value: f64) -> Result<()> {
    anyhow::ensure!(
        value.is_finite(),
        "{name} must be a finite number, got {value}"
    );
    Ok(())
}

/// Fails, naming `name` and the value, unless `value >= min`.
pub fn ensure_at_least(name: &str, value: usize, min: usize) -> Result<()> {
    anyhow::ensure!(value >= min, "{name} must be at least {min}, got {value}");
    Ok(())
}

/// The machine's physical memory in bytes (`MemTotal` of `/proc/meminfo`), or 16 GiB
/// where it cannot be read.
pub fn memory_bytes() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            let line = t.lines().find(|l| l.starts_with("MemTotal:"))?;
            let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kib * 1024.0)
        })
        .unwrap_or(16.0 * 1024.0 * 1024.0 * 1024.0)
}

fn human_bytes(b: f64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut x = b;
    let mut i = 0;
    while x >= 1024.0 && i + 1 < units.len() {
        x /= 1024.0;
        i += 1;
    }
    if i + 1 == units.len() && x >= 1024.0 {
        return format!("{b:.1e} B");
    }
    format!("{x:.1} {}", units[i])
}

/// Refuses a run whose results cannot fit in memory: `count` items (grid points,
/// samples, rows) of at least `bytes_each` bytes each, against the machine's physical
/// memory. `what` names the options and their values (`--n 1e9`).
pub fn ensure_fits(what: &str, count: f64, bytes_each: f64) -> Result<()> {
    let need = count * bytes_each;
    let have = memory_bytes();
    anyhow::ensure!(
        need.is_finite() && need <= have,
        "{what}: {count:.3e} items of at least {bytes_each} bytes need {} of memory, more than this machine's {}",
        human_bytes(need),
        human_bytes(have)
    );
    Ok(())
}

/// Cost of integrating the rotor over one time unit `1/omega` on one core, with impacts
/// (measured: `orbit --set torque_ratio=14.45 --t-end 2000` in 0.20 s).
pub const SECONDS_PER_TIME_UNIT: f64 = 1e-4;

/// Warns on standard error, before the work starts, when it will take more than an hour:
/// `core_seconds` of work on one core (a count times a measured cost), spread over the
/// global thread pool when `parallel`. Returns the warning.
pub fn warn_if_long(what: &str, core_seconds: f64, parallel: bool) -> Option<String> {
    let threads = if parallel {
        rayon::current_num_threads().max(1)
    } else {
        1
    };
    let seconds = core_seconds / threads as f64;
    (seconds > 3600.0).then(|| {
        let msg = format!(
            "warning: {what} will take about {:.3} h on {threads} thread{} (estimated from the measured cost of a run); interrupt with Ctrl-C if that is not what you meant",
            seconds / 3600.0,
            if threads == 1 { "" } else { "s" }
        );
        eprintln!("{msg}");
        msg
    })
}

/// The output path: `--out` if given, else `data/out/<name>.h5`; its directory is created.
/// An existing directory of that name is refused.
pub fn output_path(out: Option<&Path>, name: &str) -> Result<PathBuf> {
    let path = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("data/out").join(format!("{name}.h5")));
    anyhow::ensure!(
        !path.is_dir() && path.file_name().is_some(),
        "--out {} is a directory, not a file name",
        path.display()
    );
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("creating output directory {}", dir.display()))?;
    }
    Ok(path)
}

/// Writes `bytes` to `path` through a temporary file beside it (`<name>.tmp`), renamed
/// into place once complete: a failed write (a full disk) leaves the previous file, or
/// nothing, under the final name, and removes the temporary file. The directory is
/// created if missing.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file name", path.display()))?;
    let mut tmp_name = name.to_os_string();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("creating directory {}", dir.display()))?;
    }
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("writing {}", tmp.display()));
    }
    Ok(())
}

/// Parse the range `lo:hi` of `--range`, with finite `lo < hi`.
pub fn parse_range(s: &str) -> Result<(f64, f64)> {
    parse_range_named("--range", s)
}

/// Parse a range `lo:hi` with finite `lo < hi` given to option `name`; the error names the
/// option and the value.
pub fn parse_range_named(name: &str, s: &str) -> Result<(f64, f64)> {
    let (a, b) = s
        .split_once(':')
        .with_context(|| format!("{name} must be lo:hi, got {s:?}"))?;
    let bound = |x: &str, which: &str| -> Result<f64> {
        let v: f64 = x.trim().parse().map_err(|_| {
            anyhow::anyhow!("{name} {s:?}: the {which} bound {x:?} is not a number")
        })?;
        anyhow::ensure!(
            v.is_finite(),
            "{name} {s:?}: the {which} bound must be finite, got {v}"
        );
        Ok(v)
    };
    let (lo, hi) = (bound(a, "lower")?, bound(b, "upper")?);
    anyhow::ensure!(lo < hi, "{name} {s:?}: lo must be less than hi");
    Ok((lo, hi))
}

/// A progress bar over `len` items drawn with `template` (indicatif's syntax), or a hidden
/// one when `show` is false.
pub fn progress_bar(len: u64, template: &str, show: bool) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressStyle};
    let bar = if show {
        ProgressBar::new(len)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Makes a closed standard output (`study | head`) end the program quietly with the
/// status a shell reports for a broken pipe (141), instead of a panic message: `println!`
/// panics when the reader has gone. Call first in `main`; any other panic is reported as
/// before.
pub fn exit_quietly_on_closed_pipe() {
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        report(info);
    }));
}
