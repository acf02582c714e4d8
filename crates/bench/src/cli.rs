//! The command-line conventions of the workbench's programs, for the bench: an error ends
//! the program with one line on standard error (`error: ` and the chain of causes) and
//! status 1, never a backtrace whatever `RUST_BACKTRACE` says; a closed standard output
//! (`bench_integrator | head`) ends it quietly with status 141; options are checked before
//! any work, each error naming the option, the value and why it is refused.

use std::process::ExitCode;

use anyhow::{Result, ensure};

/// Runs `run`: status 0, or its error as one line on standard error and status 1.
pub fn main(run: impl FnOnce() -> Result<()>) -> ExitCode {
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info.to_string();
        if text.contains("failed printing to stdout") && text.contains("Broken pipe") {
            std::process::exit(141);
        }
        report(info);
    }));
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            use std::io::Write;
            // `{:#}` joins the causes with `: `; a line break inside one becomes `; `.
            let line = format!("{e:#}").replace('\n', "; ");
            let _ = writeln!(std::io::stderr(), "error: {line}");
            ExitCode::FAILURE
        }
    }
}

/// Fails, naming `name` and the value, unless `value >= min`.
pub fn ensure_at_least(name: &str, value: usize, min: usize) -> Result<()> {
    ensure!(value >= min, "{name} must be at least {min}, got {value}");
    Ok(())
}

/// Fails, naming `name` and the value, unless `value` is a finite positive number.
pub fn ensure_positive(name: &str, value: f64) -> Result<()> {
    ensure!(
        value.is_finite() && value > 0.0,
        "{name} must be a positive number, got {}",
        show(value)
    );
    Ok(())
}

/// A number as a user would write it: `0.5`, or `1e300` rather than 301 digits.
pub fn show(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() > 16 {
        format!("{x:e}")
    } else {
        plain
    }
}
