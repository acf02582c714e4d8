//! Parallel, resumable, deterministic sweeps over indexed points.
//!
//! A sweep evaluates `work(i)` for `i in 0..n` on the rayon pool. Each result is a flat
//! block of fixed-width rows of f64 (its *payload*). Results are streamed, as they
//! complete, to a journal next to the output file (`<out>.journal`, a one-dataset HDF5
//! file that grows in place): memory holds only a small batch, and an interrupted sweep
//! resumes from the points already journaled. The journal layout is
//!
//! ```text
//!     row 0:          [FINGERPRINT, n, fp_hi, fp_lo, 0, ...]
//!     per point i:    [RECORD, i, rows, 0, ...]  followed by `rows` payload rows
//! ```
//!
//! where the fingerprint hashes everything that determines the results (parameters,
//! grid, settings), so a journal is never resumed into a different sweep. Results are
//! returned in index order whatever the completion order, so the output is identical
//! for any number of threads.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use store::FileReader;
use store::append::RowLog;

use integrator::{Method, Settings};

use crate::cli::LoadedParams;
use crate::steady::SteadyCriteria;

const FINGERPRINT: f64 = -1.0;
const RECORD: f64 = -2.0;
const DATASET: &str = "journal";

/// FNV-1a, 64 bits: a stable hash of a sweep's description.
pub fn fingerprint(description: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in description.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// How a sweep runs.
#[derive(Clone, Debug)]
pub struct SweepSpec {
    /// Journal file (`<out>.journal`).
    pub journal: PathBuf,
    /// Hash of everything that determines the results.
    pub fingerprint: u64,
    /// Width of every payload row.
    pub row_width: usize,
    /// Progress bar label.
    pub label: String,
    /// Discard an existing journal instead of resuming it.
    pub fresh: bool,
    /// Stop after this many newly computed points (simulates an interruption; the
    /// sweep then returns an error after journaling them).
    pub stop_after: Option<usize>,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

impl SweepSpec {
    /// The journal path of an output file.
    pub fn journal_for(out: &Path) -> PathBuf {
        let mut s = out.as_os_str().to_owned();
        s.push(".journal");
        PathBuf::from(s)
    }
}

/// Read the points already in a journal: `(fingerprint row ok, per-index payloads)`.
fn read_journal(spec: &SweepSpec, n: usize) -> Result<Vec<Option<Vec<f64>>>> {
    let reader = FileReader::open(&spec.journal)
        .with_context(|| format!("opening journal {}", spec.journal.display()))?;
    let rows = RowLog::read(&reader, DATASET)?;
    let w = spec.row_width + 4;
    let data = rows.data;
    let mut done: Vec<Option<Vec<f64>>> = vec![None; n];
    if data.len() < w {
        return Ok(done);
    }
    let (hi, lo) = (
        (spec.fingerprint >> 32) as f64,
        (spec.fingerprint & 0xffff_ffff) as f64,
    );
    if data[0] != FINGERPRINT || data[1] != n as f64 || data[2] != hi || data[3] != lo {
        bail!(
            "journal {} belongs to a different sweep (other parameters, grid or settings): delete it, or pass --fresh",
            spec.journal.display()
        );
    }
    let mut pos = w;
    while pos + w <= data.len() {
        let head = &data[pos..pos + w];
        if head[0] != RECORD {
            bail!(
                "journal {} is corrupt at value {pos}",
                spec.journal.display()
            );
        }
        let (i, k) = (head[1] as usize, head[2] as usize);
        let end = pos + w + k * w;
        if end > data.len() || i >= n {
            break; // a torn tail: recompute that point
        }
        let mut payload = Vec::with_capacity(k * spec.row_width);
        for r in 0..k {
            let row = &data[pos + w * (1 + r)..pos + w * (2 + r)];
            payload.extend_from_slice(&row[4..]);
        }
        done[i] = Some(payload);
        pos = end;
    }
    Ok(done)
}

/// Evaluate `work(i)` for every `i < n` not already journaled, in parallel; return every
/// payload in index order. The journal is left in place (delete it with
/// [`finish`] once the output is written).
pub fn run<F>(spec: &SweepSpec, n: usize, work: F) -> Result<Vec<Vec<f64>>>
where
    F: Fn(usize) -> Vec<f64> + Sync,
{
    let w = spec.row_width + 4;
    let mut done = if spec.journal.exists() && !spec.fresh {
        read_journal(spec, n)?
    } else {
        vec![None; n]
    };
    let resumed = done.iter().filter(|d| d.is_some()).count();
    let mut log = if resumed > 0 || (spec.journal.exists() && !spec.fresh) {
        RowLog::open(&spec.journal, DATASET)?
    } else {
        let mut log = RowLog::create(&spec.journal, DATASET, w, 256)?;
        let mut head = vec![0.0; w];
        head[0] = FINGERPRINT;
        head[1] = n as f64;
        head[2] = (spec.fingerprint >> 32) as f64;
        head[3] = (spec.fingerprint & 0xffff_ffff) as f64;
        log.append_rows(&head)?;
        log
    };
    let pending: Vec<usize> = (0..n).filter(|&i| done[i].is_none()).collect();
    let bar = crate::cli::progress_bar(
        n as u64,
        "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} ({eta} left)",
        spec.progress,
    );
    bar.set_prefix(spec.label.clone());
    bar.set_position(resumed as u64);
    if resumed > 0 {
        eprintln!(
            "{}: resuming, {resumed} of {n} points already in {}",
            spec.label,
            spec.journal.display()
        );
    }

    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, Vec<f64>)>();
    let mut new_points = 0usize;
    let mut write_error: Option<anyhow::Error> = None;
    std::thread::scope(|scope| {
        let work = &work;
        let stop = &stop;
        let pending = &pending;
        scope.spawn(move || {
            pending.par_iter().for_each_with(tx, |tx, &i| {
                if stop.load(Ordering::Relaxed) {
                    return;
                }
                let payload = work(i);
                let _ = tx.send((i, payload));
            });
        });
        let mut batch: Vec<f64> = Vec::new();
        let mut last_flush = Instant::now();
        let flush = |batch: &mut Vec<f64>, log: &mut RowLog| -> Result<()> {
            log.append_rows(batch)?;
            batch.clear();
            Ok(())
        };
        for (i, payload) in rx {
            if write_error.is_some() || (spec.stop_after.is_some_and(|s| new_points >= s)) {
                stop.store(true, Ordering::Relaxed);
                continue;
            }
            debug_assert_eq!(payload.len() % spec.row_width, 0);
            let k = payload.len() / spec.row_width;
            let mut head = vec![0.0; w];
            head[0] = RECORD;
            head[1] = i as f64;
            head[2] = k as f64;
            batch.extend_from_slice(&head);
            for row in payload.chunks(spec.row_width) {
                batch.extend_from_slice(&[0.0; 4]);
                batch.extend_from_slice(row);
            }
            done[i] = Some(payload);
            new_points += 1;
            bar.inc(1);
            if batch.len() >= 64 * 1024 || last_flush.elapsed() > Duration::from_secs(2) {
                if let Err(e) = flush(&mut batch, &mut log) {
                    write_error = Some(e);
                }
                last_flush = Instant::now();
            }
            if spec.stop_after.is_some_and(|s| new_points >= s) {
                stop.store(true, Ordering::Relaxed);
            }
        }
        if write_error.is_none()
            && let Err(e) = flush(&mut batch, &mut log)
        {
            write_error = Some(e);
        }
    });
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e.context(format!("writing journal {}", spec.journal.display())));
    }
    if let Some(s) = spec.stop_after
        && done.iter().any(Option::is_none)
    {
        bail!(
            "stopped after {s} new points as asked (--stop-after); run again to resume from {}",
            spec.journal.display()
        );
    }
    done.into_iter()
        .enumerate()
        .map(|(i, d)| d.with_context(|| format!("point {i} missing")))
        .collect()
}

/// Remove a sweep's journal once its output file is written.
pub fn finish(spec: &SweepSpec) -> Result<()> {
    if spec.journal.exists() {
        std::fs::remove_file(&spec.journal)
            .with_context(|| format!("removing {}", spec.journal.display()))?;
    }
    Ok(())
}

/// A sweep of runs from rest over an evenly spaced grid of torque ratios, each to its
/// steady regime: what `fig3`, `fig6` and the studies built on them compute.
#[derive(Clone, Debug)]
pub struct TorqueSweep {
    /// Lowest torque ratio.
    pub lo: f64,
    /// Highest torque ratio.
    pub hi: f64,
    /// Number of torque values.
    pub n: usize,
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings.
    pub settings: Settings,
    /// Transient criterion and steady recording.
    pub criteria: SteadyCriteria,
    /// Show a progress bar (not part of the sweep's fingerprint).
    pub progress: bool,
}

impl TorqueSweep {
    /// The torque ratios `lo + (hi - lo) i / (n - 1)`.
    pub fn grid(&self) -> Vec<f64> {
        let d = (self.n.max(2) - 1) as f64;
        (0..self.n)
            .map(|i| self.lo + (self.hi - self.lo) * i as f64 / d)
            .collect()
    }

    /// The journal specification of this sweep (study `label`, payload rows of
    /// `row_width`) writing to `out`: its fingerprint covers the parameters, the grid, the
    /// solver and the criteria.
    pub fn spec(
        &self,
        label: &str,
        row_width: usize,
        loaded: &LoadedParams,
        out: &Path,
        fresh: bool,
        stop_after: Option<usize>,
    ) -> SweepSpec {
        let description = format!(
            "{label} v1\n{}\nlo={:?} hi={:?} n={}\nmethod={:?}\nsettings={:?}\ncriteria={:?}",
            loaded.params.to_toml(),
            self.lo,
            self.hi,
            self.n,
            self.method,
            self.settings,
            self.criteria
        );
        SweepSpec {
            journal: SweepSpec::journal_for(out),
            fingerprint: fingerprint(&description),
            row_width,
            label: label.into(),
            fresh,
            stop_after,
            progress: self.progress,
        }
    }
}
