//! The SciPy peer (`peers/scipy_rotor.py`): `solve_ivp` DOP853 with a numba right-hand
//! side, `sgn(vt)` friction, no events, `rtol 1e-9`, `atol 1e-12`, on the baseline rotor
//! at `r = 5` from rest. The script times its own solves (compilation and a warm-up
//! excluded) and prints one JSON object. Its speed ratio is `scipy wall / our wall` on the
//! same problem (target >= 100x); a run stopped after the time limit counts the limit as
//! its wall time, and the ratio is then a lower bound.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};

/// How to run the peer.
#[derive(Clone, Debug)]
pub struct Peer {
    /// The Python interpreter.
    pub python: String,
    /// The script.
    pub script: PathBuf,
    /// Stop a run after this long.
    pub timeout: Duration,
}

/// The peer script of this crate.
pub fn default_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("peers/scipy_rotor.py")
}

/// What the SciPy peer reported.
#[derive(Clone, Debug)]
pub struct ScipyRun {
    /// Median wall time of its solves in seconds.
    pub wall: f64,
    /// Right-hand-side evaluations.
    pub nfev: f64,
    /// Accepted steps.
    pub steps: f64,
    /// `solve_ivp`'s status.
    pub status: f64,
    /// The time reached.
    pub t_reached: f64,
    /// `scipy X, numba Y`.
    pub versions: String,
}

/// How a SciPy peer run ended.
#[derive(Clone, Debug)]
pub enum ScipyOutcome {
    /// It finished.
    Done(ScipyRun),
    /// It was stopped after this many seconds.
    TimedOut(f64),
}

impl ScipyOutcome {
    /// The wall time to compare: the run's, or the limit it was stopped at.
    pub fn wall(&self) -> f64 {
        match self {
            ScipyOutcome::Done(run) => run.wall,
            ScipyOutcome::TimedOut(limit) => *limit,
        }
    }
}

/// The value of `key` in a flat JSON object (numbers and plain strings only).
pub fn json_field<'a>(json: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!("\"{key}\":");
    let rest = json[json.find(&pat)? + pat.len()..].trim_start();
    if let Some(s) = rest.strip_prefix('"') {
        return s.split('"').next();
    }
    rest.split([',', '}']).next().map(str::trim)
}

fn json_number(json: &str, key: &str) -> Result<f64> {
    json_field(json, key)
        .with_context(|| format!("no `{key}` in the peer's output: {json}"))?
        .parse()
        .with_context(|| format!("`{key}` is not a number in the peer's output: {json}"))
}

impl Peer {
    /// Runs the peer at torque ratio `r` to `t_end`, `repeat` timed solves. An error when
    /// it cannot start, lacks its modules or fails.
    pub fn run(&self, r: f64, t_end: f64, repeat: usize) -> Result<ScipyOutcome> {
        let mut child = Command::new(&self.python)
            .arg(&self.script)
            .args(["--r", &r.to_string(), "--t-end", &t_end.to_string()])
            .args(["--rtol", "1e-9", "--atol", "1e-12"])
            .args(["--repeat", &repeat.to_string()])
            .args(["--parent-pid", &std::process::id().to_string()])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .with_context(|| format!("starting `{}`", self.python))?;
        let deadline = Instant::now() + self.timeout;
        let status = loop {
            if let Some(status) = child.try_wait()? {
                break status;
            }
            if Instant::now() > deadline {
                child.kill().ok();
                child.wait().ok();
                return Ok(ScipyOutcome::TimedOut(self.timeout.as_secs_f64()));
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        let (mut out, mut err) = (String::new(), String::new());
        if let Some(mut s) = child.stdout.take() {
            s.read_to_string(&mut out)?;
        }
        if let Some(mut s) = child.stderr.take() {
            s.read_to_string(&mut err)?;
        }
        let line = out.lines().last().unwrap_or("").trim();
        if let Some(e) = json_field(line, "error") {
            bail!("{e} (install with `pip install scipy numba`)");
        }
        if !status.success() {
            bail!("exited with {status}: {}", err.trim());
        }
        let version = |key| json_field(line, key).unwrap_or("?");
        Ok(ScipyOutcome::Done(ScipyRun {
            wall: json_number(line, "wall_s")?,
            nfev: json_number(line, "nfev")?,
            steps: json_number(line, "steps")?,
            status: json_number(line, "status")?,
            t_reached: json_number(line, "t_reached")?,
            versions: format!("scipy {}, numba {}", version("scipy"), version("numba")),
        }))
    }
}
