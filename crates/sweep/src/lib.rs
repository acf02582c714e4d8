//! Parallel, resumable, deterministic sweeps over indexed points.
//!
//! A sweep evaluates `work(i)` for `i in 0..n` on the rayon pool. Each result is a typed
//! [`Record`] of the caller (a serde struct, named and versioned). Each result is
//! written, as soon as it is computed, as one checksummed record of a journal next to
//! the output file (`<out>.journal`, see [`journal`] for its format and how it survives
//! a kill, a torn write or a damaged byte): an interrupted sweep resumes from the points
//! already journaled, and a damaged journal is refused rather than trusted. The
//! journal's header carries a fingerprint hashing everything that determines the
//! results (parameters, grid, settings), so a journal is never resumed into a different
//! sweep. Results are returned in index order whatever the completion order, so the
//! output is identical for any number of threads.
//!
//! The crate has no command line and draws nothing itself: what a sweep tells its user
//! (a resume, a dropped torn record, each point done) goes through a [`Progress`]
//! reporter. [`run`] uses [`Bar`] (an indicatif bar on standard error, feature `bar`,
//! on by default) when [`SweepSpec::progress`] is set and [`Notes`] otherwise; pass your
//! own reporter to [`run_with`].

pub mod journal;
pub mod legacy;
pub mod shard;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

use journal::{Header, Journal};
pub use shard::Shard;

/// FNV-1a, 64 bits: a stable hash of a sweep's description.
pub fn fingerprint(description: &str) -> u64 {
    journal::fnv1a(description.as_bytes())
}

/// The result of one point of a sweep, as its journal holds it.
///
/// A journal names the type of its records and their schema version in its header, and
/// a journal of another type or version is refused: change [`Record::SCHEMA`] whenever
/// the type's fields change.
pub trait Record: Serialize + DeserializeOwned + Send {
    /// Name of the record type in journal headers (at most
    /// [`journal::NAME_LEN`] bytes).
    const NAME: &'static str;
    /// Schema version of the record type.
    const SCHEMA: u32;
}

/// How a sweep runs.
#[derive(Clone, Debug)]
pub struct SweepSpec {
    /// Journal file (`<out>.journal`).
    pub journal: PathBuf,
    /// Hash of everything that determines the results.
    pub fingerprint: u64,
    /// Label of the sweep in what it reports.
    pub label: String,
    /// Discard an existing journal instead of resuming it.
    pub fresh: bool,
    /// Stop after this many newly computed points (simulates an interruption; the
    /// sweep then returns an error after journaling them).
    pub stop_after: Option<usize>,
    /// Show a progress bar on stderr (with [`run`]).
    pub progress: bool,
}

impl SweepSpec {
    /// The sweep `label` whose results `description` determines (its fingerprint),
    /// journaled next to `out`.
    pub fn new(
        label: &str,
        description: &str,
        out: &Path,
        fresh: bool,
        stop_after: Option<usize>,
        progress: bool,
    ) -> SweepSpec {
        SweepSpec {
            journal: SweepSpec::journal_for(out),
            fingerprint: fingerprint(description),
            label: label.into(),
            fresh,
            stop_after,
            progress,
        }
    }

    /// The journal path of an output file.
    pub fn journal_for(out: &Path) -> PathBuf {
        let mut s = out.as_os_str().to_owned();
        s.push(".journal");
        PathBuf::from(s)
    }
}

/// What a sweep tells its user while it runs. Called from the thread that journals the
/// points, never concurrently.
pub trait Progress: Sync {
    /// The sweep `label` of `total` points starts, `done` of them already journaled.
    fn start(&self, label: &str, total: usize, done: usize);
    /// A note for the user (a resume, a dropped torn record), one line.
    fn note(&self, line: &str);
    /// One more point is journaled.
    fn advance(&self);
    /// The sweep has ended (completed or not).
    fn finish(&self);
}

/// No reporter: a sweep that reports nothing.
impl Progress for () {
    fn start(&self, _label: &str, _total: usize, _done: usize) {}
    fn note(&self, _line: &str) {}
    fn advance(&self) {}
    fn finish(&self) {}
}

/// A reporter that prints its notes on standard error and draws nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Notes;

impl Progress for Notes {
    fn start(&self, _label: &str, _total: usize, _done: usize) {}
    fn note(&self, line: &str) {
        eprintln!("{line}");
    }
    fn advance(&self) {}
    fn finish(&self) {}
}

/// A progress bar on standard error (hidden when it is not a terminal), and the notes
/// printed above it.
#[cfg(feature = "bar")]
#[derive(Debug)]
pub struct Bar(indicatif::ProgressBar);

#[cfg(feature = "bar")]
impl Bar {
    /// The bar's template (indicatif's syntax).
    pub const TEMPLATE: &'static str =
        "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} ({eta} left)";

    /// A new bar; it appears when the sweep starts.
    pub fn new() -> Bar {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(Bar::TEMPLATE)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Bar(bar)
    }
}

#[cfg(feature = "bar")]
impl Default for Bar {
    fn default() -> Bar {
        Bar::new()
    }
}

#[cfg(feature = "bar")]
impl Progress for Bar {
    fn start(&self, label: &str, total: usize, done: usize) {
        self.0.set_prefix(label.to_string());
        self.0.set_length(total as u64);
        self.0.set_position(done as u64);
    }
    fn note(&self, line: &str) {
        self.0.suspend(|| eprintln!("{line}"));
    }
    fn advance(&self) {
        self.0.inc(1);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// Calls `f` with the reporter [`run`] uses: a [`Bar`] when `spec.progress` (and the
/// feature `bar` is on), else [`Notes`].
fn with_reporter<T>(spec: &SweepSpec, f: impl FnOnce(&dyn Progress) -> T) -> T {
    #[cfg(feature = "bar")]
    if spec.progress {
        return f(&Bar::new());
    }
    #[cfg(not(feature = "bar"))]
    let _ = spec;
    f(&Notes)
}

/// [`run_with`] reporting through a [`Bar`] when `spec.progress` (and the feature `bar`
/// is on), else through [`Notes`].
pub fn run<R, F>(spec: &SweepSpec, n: usize, work: F) -> Result<Vec<R>>
where
    R: Record,
    F: Fn(usize) -> R + Sync,
{
    with_reporter(spec, |progress| run_with(spec, n, progress, work))
}

/// Evaluate `work(i)` for every `i < n` not already journaled, in parallel on the
/// calling thread's rayon pool; return every record in index order. The journal is left
/// in place (delete it with [`finish`] once the output is written).
pub fn run_with<R, F>(
    spec: &SweepSpec,
    n: usize,
    progress: &dyn Progress,
    work: F,
) -> Result<Vec<R>>
where
    R: Record,
    F: Fn(usize) -> R + Sync,
{
    let done = run_indices(spec, n, None, progress, work)?;
    done.into_iter()
        .enumerate()
        .map(|(i, d)| d.with_context(|| format!("point {i} missing")))
        .collect()
}

/// [`run_shard_with`] reporting as [`run`] does.
pub fn run_shard<R, F>(spec: &SweepSpec, n: usize, shard: Shard, work: F) -> Result<Vec<(usize, R)>>
where
    R: Record,
    F: Fn(usize) -> R + Sync,
{
    with_reporter(spec, |progress| {
        run_shard_with(spec, n, shard, progress, work)
    })
}

/// [`run_with`] over the points of one shard of the sweep of `n` points only
/// ([`Shard::indices`]): evaluate `work(i)` for each of them not already journaled and
/// return them, with their indices, in index order. The journal is the sweep's own (its
/// header names the whole sweep of `n` points), so a killed shard resumes from it like a
/// whole sweep does.
pub fn run_shard_with<R, F>(
    spec: &SweepSpec,
    n: usize,
    shard: Shard,
    progress: &dyn Progress,
    work: F,
) -> Result<Vec<(usize, R)>>
where
    R: Record,
    F: Fn(usize) -> R + Sync,
{
    let indices = shard.indices(n);
    let mut done = run_indices(spec, n, Some(&indices), progress, work)?;
    indices
        .iter()
        .map(|&i| {
            let record = done[i]
                .take()
                .with_context(|| format!("point {i} missing"))?;
            Ok((i, record))
        })
        .collect()
}

/// Evaluates `work(i)` for every `i` of `indices` (every `i < n` when `None`) not
/// already journaled; returns the records of the sweep by index, `None` outside
/// `indices`.
fn run_indices<R, F>(
    spec: &SweepSpec,
    n: usize,
    indices: Option<&[usize]>,
    progress: &dyn Progress,
    work: F,
) -> Result<journal::Records<R>>
where
    R: Record,
    F: Fn(usize) -> R + Sync,
{
    let header = Header {
        fingerprint: spec.fingerprint,
        n: n as u64,
        record: R::NAME.to_string(),
        schema: R::SCHEMA,
    };
    let opened = Journal::open::<R>(&spec.journal, &header, spec.fresh)?;
    let (mut log, mut done) = (opened.journal, opened.done);
    let wanted: Vec<usize> = match indices {
        Some(list) => list.to_vec(),
        None => (0..n).collect(),
    };
    let count = wanted.len();
    let resumed = wanted.iter().filter(|&&i| done[i].is_some()).count();
    let pending: Vec<usize> = wanted
        .iter()
        .copied()
        .filter(|&i| done[i].is_none())
        .collect();
    progress.start(&spec.label, count, resumed);
    if opened.torn_bytes > 0 {
        progress.note(&format!(
            "{}: {} ended in a partial record ({} bytes, from an interrupted write): dropped, its point is computed again",
            spec.label,
            spec.journal.display(),
            opened.torn_bytes
        ));
    }
    if resumed > 0 {
        progress.note(&format!(
            "{}: resuming, {resumed} of {count} points already in {}",
            spec.label,
            spec.journal.display()
        ));
    }
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, R)>();
    // The points are evaluated on the calling thread's rayon pool (the global one, or
    // the one a caller `install`ed); a scoped thread journals them as they complete.
    let (log, done, write_error) = std::thread::scope(|scope| {
        let stop = &stop;
        let writer = scope.spawn(move || {
            let mut new_points = 0usize;
            let mut write_error: Option<anyhow::Error> = None;
            for (i, payload) in rx {
                if write_error.is_some() || (spec.stop_after.is_some_and(|s| new_points >= s)) {
                    stop.store(true, Ordering::Relaxed);
                    continue;
                }
                if let Err(e) = log.append(i, &payload) {
                    write_error = Some(e);
                    stop.store(true, Ordering::Relaxed);
                    continue;
                }
                done[i] = Some(payload);
                new_points += 1;
                progress.advance();
                if spec.stop_after.is_some_and(|s| new_points >= s) {
                    stop.store(true, Ordering::Relaxed);
                }
            }
            if write_error.is_none()
                && let Err(e) = log.sync()
            {
                write_error = Some(e);
            }
            (log, done, write_error)
        });
        pending.par_iter().for_each_with(tx, |tx, &i| {
            if stop.load(Ordering::Relaxed) {
                return;
            }
            let payload = work(i);
            let _ = tx.send((i, payload));
        });
        writer
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
    });
    progress.finish();
    drop(log);
    if let Some(e) = write_error {
        return Err(e);
    }
    if let Some(s) = spec.stop_after
        && wanted.iter().any(|&i| done[i].is_none())
    {
        bail!(
            "stopped after {s} new points as asked (--stop-after); run again to resume from {}",
            spec.journal.display()
        );
    }
    Ok(done)
}

/// Remove a sweep's journal once its output file is written.
pub fn finish(spec: &SweepSpec) -> Result<()> {
    if spec.journal.exists() {
        std::fs::remove_file(&spec.journal)
            .with_context(|| format!("removing {}", spec.journal.display()))?;
    }
    Ok(())
}
