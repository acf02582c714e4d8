//! Command-line conventions shared by every study binary.
//!
//! Every study takes `--params FILE` (default: `data/params/calibrated.toml` if it exists,
//! else `data/params/baseline.toml`, else the built-in baseline), any number of
//! `--set key=value` overrides (keys of MODEL.md §4), `--threads N`, `--no-progress`, and
//! `--out FILE`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use model::Params;

/// Arguments every study shares.
#[derive(Args, Debug, Clone)]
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
}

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
        params.apply_overrides(&self.set)?;
        Ok(LoadedParams { params, source })
    }

    /// Whether to show progress bars (`--no-progress` not given).
    pub fn progress(&self) -> bool {
        !self.no_progress
    }

    /// Configure the global thread pool (call once, before any parallel work).
    pub fn init_threads(&self) -> Result<()> {
        if let Some(n) = self.threads {
            anyhow::ensure!(n >= 1, "--threads must be at least 1, got {n}");
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global()
                .context("configuring the thread pool")?;
        }
        Ok(())
    }
}

/// Fails, naming `name` and the value, unless `value` is a finite positive number.
pub fn ensure_positive(name: &str, value: f64) -> Result<()> {
    anyhow::ensure!(
        value.is_finite() && value > 0.0,
        "{name} must be a positive number, got {value}"
    );
    Ok(())
}

/// The output path: `--out` if given, else `data/out/<name>.h5`; its directory is created.
pub fn output_path(out: Option<&Path>, name: &str) -> Result<PathBuf> {
    let path = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("data/out").join(format!("{name}.h5")));
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("creating output directory {}", dir.display()))?;
    }
    Ok(path)
}

/// Parse a range `lo:hi` with `lo < hi`.
pub fn parse_range(s: &str) -> Result<(f64, f64)> {
    let (a, b) = s
        .split_once(':')
        .with_context(|| format!("--range must be lo:hi, got {s:?}"))?;
    let lo: f64 = a
        .trim()
        .parse()
        .with_context(|| format!("--range: bad lower bound {a:?}"))?;
    let hi: f64 = b
        .trim()
        .parse()
        .with_context(|| format!("--range: bad upper bound {b:?}"))?;
    anyhow::ensure!(
        lo.is_finite() && hi.is_finite() && lo < hi,
        "--range must have lo < hi, got {lo}:{hi}"
    );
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
