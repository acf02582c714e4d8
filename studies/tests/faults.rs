//! Fault injection for the resumable grid studies (`fig3`, `fig6`, `regimes`, `basins`)
//! and their journal.
//!
//! The oracle of every fault is the study run uninterrupted: after a SIGKILL at a
//! random point, a torn last record, a journal cut inside its header or a stray
//! partial record, the resumed run must write the same datasets bit for bit and remove
//! its journal; after a flipped byte it must do that too, or refuse in one line naming
//! the journal as corrupt (with what to do) with a non-zero exit, leaving the journal as
//! it was and nothing under the output's name. The random choices (where to kill, cut
//! and flip) come from SplitMix64 seeded with [`SEED`], so a failure is reproducible.
//!
//! The journal itself is checked exhaustively in-process by the `sweep` crate's tests
//! (`crates/sweep/tests/journal.rs`).

mod common;

use poincare::rng::SplitMix64;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use store::FileReader;
use studies::sweep::journal::{self, Header};
use studies::sweep::legacy::v1_bytes;

use common::{run_ok, text};

/// Seed of every random choice in this file.
const SEED: u64 = 0x00fa_0175_eed5_2026;

/// The seeded generator of one stream of choices: SplitMix64 from [`SEED`].
fn seeded(k: u64) -> SplitMix64 {
    SplitMix64::new(SEED ^ k.wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// A study on a grid small enough for a run of a second or two.
struct Study {
    name: &'static str,
    /// Its grid's arguments, words separated by spaces.
    args: &'static str,
    /// Number of journaled points.
    points: usize,
}

const FIG3: Study = Study {
    name: "fig3",
    args: "--range 2:12 --n 16",
    points: 16,
};

const FIG6: Study = Study {
    name: "fig6",
    args: "--range 2:20 --n 4",
    points: 12, // 4 torques x 3 bearings
};

const REGIMES: Study = Study {
    name: "regimes",
    args: "--torque-range 1.1:2.2 --n-torque 6 --gap-range 1:2 --n-gap 2 --no-grazing-curve",
    points: 12,
};

const BASINS: Study = Study {
    name: "basins",
    args: "--n 4 --torque-range 10:14 --steps 2 --coarse 2",
    points: 24, // 4 x 4, then 2 torques of 2 x 2
};

impl Study {
    fn command(&self, out: &Path, threads: usize) -> Command {
        let mut c = common::study(common::bin(self.name));
        c.args(self.args.split_whitespace())
            .args(["--params", "data/params/baseline.toml"])
            .args(["--no-plot", "--no-progress", "--threads"])
            .arg(threads.to_string())
            .arg("--out")
            .arg(out)
            .env_remove("RUST_BACKTRACE")
            .env_remove("RUST_LIB_BACKTRACE");
        c
    }
}

fn journal_of(out: &Path) -> PathBuf {
    studies::sweep::SweepSpec::journal_for(out)
}

/// Every dataset of two files, bit for bit.
fn assert_same_datasets(oracle: &Path, b: &Path, what: &str) {
    let (ra, rb) = (
        FileReader::open(oracle).unwrap(),
        FileReader::open(b).unwrap(),
    );
    assert!(ra.datasets().unwrap().len() >= 3, "too few datasets");
    assert_eq!(
        ra.dataset_difference(&rb).unwrap(),
        None,
        "{what}: the resumed file differs from the uninterrupted run"
    );
}

/// A resume that must complete identically: the same datasets as `oracle`, the journal
/// removed. Returns its output.
fn resume_identically(s: &Study, out: &Path, oracle: &Path, threads: usize, what: &str) -> Output {
    check_identical(
        s,
        s.command(out, threads).output().unwrap(),
        out,
        oracle,
        what,
    )
}

/// Checks that the run `o` writing `out` completed identically to `oracle`.
fn check_identical(s: &Study, o: Output, out: &Path, oracle: &Path, what: &str) -> Output {
    assert!(
        o.status.success(),
        "{} {what}: the resume failed: {}",
        s.name,
        text(&o)
    );
    assert_same_datasets(oracle, out, &format!("{} {what}", s.name));
    assert!(
        !journal_of(out).exists(),
        "{} {what}: the journal must be removed once the output is written",
        s.name
    );
    o
}

/// Whole records in a journal's bytes (0 while its header is incomplete).
fn whole_records(bytes: &[u8]) -> usize {
    journal::scan(bytes).map_or(0, |s| s.frames.len())
}

/// Starts the study, SIGKILLs it once its journal holds at least `k` whole records, and
/// returns the journal's bytes.
fn kill_after(s: &Study, out: &Path, k: usize) -> Vec<u8> {
    let journal = journal_of(out);
    let mut child = s
        .command(out, 2)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "{}: the run ended ({status}) before its journal held {k} records",
                s.name
            );
        }
        if let Ok(bytes) = std::fs::read(&journal)
            && whole_records(&bytes) >= k
        {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "{}: no {k} records after 300 s",
            s.name
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!out.exists(), "{}: killed mid-sweep, yet an output", s.name);
    let bytes = std::fs::read(&journal).unwrap();
    let m = whole_records(&bytes);
    assert!(
        m >= k && m < s.points,
        "{}: {m} records after the kill, asked {k} of {}",
        s.name,
        s.points
    );
    bytes
}

/// The "resuming, m of n points" note of a resumed run, checked.
fn assert_resumed_from(s: &Study, o: &Output, m: usize, what: &str) {
    let note = format!("resuming, {m} of {} points", s.points);
    if m > 0 {
        assert!(
            text(o).contains(&note),
            "{} {what}: expected {note:?}: {}",
            s.name,
            text(o)
        );
    } else {
        assert!(
            !text(o).contains("resuming"),
            "{} {what}: {}",
            s.name,
            text(o)
        );
    }
}

/// Checks that the run `o` refused the damaged journal of `out`: non-zero exit, one line
/// on stderr naming the journal as corrupt and what to do, the journal as it was, and
/// nothing under the output's name.
fn assert_refused(s: &Study, o: &Output, out: &Path, damaged: &[u8], what: &str) {
    assert_refused_because(s, o, out, damaged, what, "corrupt");
}

/// [`assert_refused`] with `reason` in place of "corrupt" in the message.
fn assert_refused_because(
    s: &Study,
    o: &Output,
    out: &Path,
    damaged: &[u8],
    what: &str,
    reason: &str,
) {
    let journal = journal_of(out);
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(
        !o.status.success(),
        "{} {what}: accepted: {}",
        s.name,
        text(o)
    );
    assert_eq!(lines.len(), 1, "{} {what}: not one line: {err}", s.name);
    let line = lines[0];
    for needed in [
        &journal.display().to_string(),
        reason,
        "delete it",
        "--fresh",
    ] {
        assert!(
            line.contains(needed),
            "{} {what}: {needed:?} missing from {line:?}",
            s.name
        );
    }
    assert!(
        !out.exists(),
        "{} {what}: nothing may be written under the final name",
        s.name
    );
    assert_eq!(
        std::fs::read(&journal).unwrap(),
        damaged,
        "{} {what}: a refused journal must be left as it was",
        s.name
    );
}

/// One row of the reliability table, printed (`--nocapture` shows them).
fn report(s: &Study, fault: &str, outcome: &str) {
    eprintln!("{fault} | {} | {outcome}", s.name);
}

/// Every fault on one study, against its uninterrupted run.
fn exercise(s: &Study, stream: u64) {
    let mut rng = seeded(stream);
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(format!("{name}.h5"));

    // (a) The oracle: the study uninterrupted.
    let oracle = path("oracle");
    run_ok(&mut s.command(&oracle, 2));
    assert!(!journal_of(&oracle).exists());

    // (b) SIGKILL after k records, k random in 1..=n/2; resumed on one thread.
    let killed = path("killed");
    let k = rng.index(1, s.points / 2 + 1);
    let partial = kill_after(s, &killed, k);
    let scan = journal::scan(&partial).unwrap();
    let m = scan.frames.len();
    let o = resume_identically(s, &killed, &oracle, 1, &format!("SIGKILL after {k}"));
    assert_resumed_from(s, &o, m, "SIGKILL");
    report(
        s,
        &format!("SIGKILL after {m} of {} records", s.points),
        "completed identically",
    );

    let whole = &partial[..scan.whole_len];
    let with_journal = |name: &str, bytes: &[u8]| -> PathBuf {
        let out = path(name);
        std::fs::write(journal_of(&out), bytes).unwrap();
        out
    };

    // (c) Torn records: the last record cut at a random byte.
    let last = scan.frames.last().unwrap();
    let cut = rng.index(last.start + 1, last.end);
    let out = with_journal("torn-last", &whole[..cut]);
    let o = resume_identically(s, &out, &oracle, 2, "last record cut");
    assert!(text(&o).contains("partial record"), "{}", text(&o));
    assert_resumed_from(s, &o, m - 1, "last record cut");
    report(
        s,
        &format!(
            "last record cut at byte {} of {}",
            cut - last.start,
            last.end - last.start
        ),
        "completed identically",
    );

    // A partial record appended: a genuine record of a missing point, cut inside its
    // head, then inside its payload.
    let missing = (0..s.points as u64)
        .find(|i| scan.frames.iter().all(|f| f.index != *i))
        .unwrap();
    let mut stray = Vec::new();
    let payload: Vec<u8> = (0..64u8).map(|v| v.wrapping_mul(37)).collect();
    journal::record_bytes(missing, &payload, &mut stray);
    for (name, lo, hi) in [
        ("stray-head", 1, journal::RECORD_HEAD_LEN),
        ("stray-payload", journal::RECORD_HEAD_LEN, stray.len()),
    ] {
        let mut bytes = whole.to_vec();
        bytes.extend_from_slice(&stray[..rng.index(lo, hi)]);
        let out = with_journal(name, &bytes);
        let o = resume_identically(s, &out, &oracle, 2, name);
        assert!(text(&o).contains("partial record"), "{}", text(&o));
        assert_resumed_from(s, &o, m, name);
        report(
            s,
            &format!(
                "partial record appended ({} of {} bytes)",
                bytes.len() - whole.len(),
                stray.len()
            ),
            "completed identically",
        );
    }

    // A journal cut inside its header (killed while creating it): a fresh start.
    let kept = rng.index(1, journal::HEADER_LEN);
    let out = with_journal("torn-header", &whole[..kept]);
    let o = resume_identically(s, &out, &oracle, 2, "header cut");
    assert_resumed_from(s, &o, 0, "header cut");
    report(
        s,
        &format!(
            "journal cut inside its header ({kept} of {} bytes)",
            journal::HEADER_LEN
        ),
        "completed identically",
    );

    // (d) One flipped byte: in the header, in a record's head, in a payload, in a
    // record's checksum, and in the middle of the file.
    let f = &scan.frames[rng.index(0, m)];
    let payload_at = |f: &journal::Frame, r: &mut SplitMix64| {
        let (a, b) = (
            f.start + journal::RECORD_HEAD_LEN,
            f.end - journal::RECORD_TAIL_LEN,
        );
        if a < b { r.index(a, b) } else { a - 1 }
    };
    let places = [
        ("header", rng.index(0, journal::HEADER_LEN)),
        (
            "record head",
            rng.index(f.start, f.start + journal::RECORD_HEAD_LEN),
        ),
        ("payload", payload_at(f, &mut rng)),
        (
            "record checksum",
            rng.index(f.end - journal::RECORD_TAIL_LEN, f.end),
        ),
        ("middle", whole.len() / 2),
    ];
    for (i, (place, at)) in places.into_iter().enumerate() {
        let mut bytes = whole.to_vec();
        bytes[at] ^= rng.index(1, 256) as u8;
        let name = format!("flip-{i}");
        let out = with_journal(&name, &bytes);
        let what = format!("byte {at} ({place}) flipped");
        let o = s.command(&out, 2).output().unwrap();
        if o.status.success() {
            // Allowed only if the output is the uninterrupted one, bit for bit.
            check_identical(s, o, &out, &oracle, &what);
            report(s, &what, "completed identically");
        } else {
            assert_refused(s, &o, &out, &bytes, &what);
            report(s, &what, "refused with a clear message, nothing written");
            if i == 0 {
                // What the message says to do works.
                let o = s.command(&out, 2).arg("--fresh").output().unwrap();
                check_identical(s, o, &out, &oracle, "--fresh after a refusal");
                report(s, "--fresh after that refusal", "completed identically");
            }
        }
    }
}

/// One test a study: kills, torn records and flipped bytes, each with its own seed.
macro_rules! survives {
    ($($test:ident: $study:ident, $seed:literal;)*) => {$(
        #[test]
        fn $test() {
            exercise(&$study, $seed);
        }
    )*};
}

survives! {
    fig3_survives_kills_torn_records_and_flipped_bytes: FIG3, 3;
    fig6_survives_kills_torn_records_and_flipped_bytes: FIG6, 6;
    regimes_survives_kills_torn_records_and_flipped_bytes: REGIMES, 7;
    basins_survives_kills_torn_records_and_flipped_bytes: BASINS, 8;
}

/// Faults beyond the journal's bytes, on fig3: a second kill during the resume, a
/// half-written output left by a kill during the final write, a second run into the
/// same output while the first runs, a journal of the previous format, a directory in
/// the journal's place.
#[test]
fn fig3_survives_a_second_kill_a_stale_output_and_a_concurrent_run() {
    let s = &FIG3;
    let mut rng = seeded(33);
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(format!("{name}.h5"));
    let oracle = path("oracle");
    run_ok(&mut s.command(&oracle, 2));

    // Killed, killed again while resuming, resumed.
    let out = path("twice");
    let first = whole_records(&kill_after(s, &out, rng.index(1, s.points / 3 + 1)));
    let k2 = first + rng.index(1, (s.points - first) / 2 + 1);
    let second = whole_records(&kill_after(s, &out, k2));
    assert!(second > first);
    let o = resume_identically(s, &out, &oracle, 1, "killed twice");
    assert_resumed_from(s, &o, second, "killed twice");
    report(
        s,
        &format!(
            "SIGKILL after {first}, again after {second} of {} records",
            s.points
        ),
        "completed identically",
    );

    // Killed while writing the output: a partial journal and a half-written
    // `<out>.tmp` (here a truncated copy of the uninterrupted output).
    let out = path("stale");
    let partial = kill_after(s, &out, rng.index(1, s.points / 2 + 1));
    let mut tmp = out.clone().into_os_string();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let full = std::fs::read(&oracle).unwrap();
    std::fs::write(&tmp, &full[..full.len() / 2]).unwrap();
    resume_identically(s, &out, &oracle, 2, "stale half-written output");
    assert!(!tmp.exists(), "the half-written output must be replaced");
    report(
        s,
        &format!(
            "SIGKILL after {} records, half-written {{out}}.tmp left",
            whole_records(&partial)
        ),
        "completed identically",
    );

    // A second run into the same output while the first runs: refused; the first
    // completes identically.
    let out = path("busy");
    let journal = journal_of(&out);
    let mut first = s
        .command(&out, 1)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    while whole_records(&std::fs::read(&journal).unwrap_or_default()) < 1 {
        assert!(
            first.try_wait().unwrap().is_none(),
            "the first run ended early"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    let o = s.command(&out, 1).output().unwrap();
    let still_running = first.try_wait().unwrap().is_none();
    assert!(
        !o.status.success(),
        "the second run must refuse: {}",
        text(&o)
    );
    let err = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(&journal.display().to_string()) && err.contains("in use by another run"),
        "{err}"
    );
    assert!(still_running, "the first run must still be running");
    assert!(first.wait().unwrap().success());
    assert_same_datasets(&oracle, &out, "fig3 beside a refused second run");
    assert!(!journal.exists());
    report(
        s,
        "a second run into the same output while the first runs",
        "second refused with a clear message; first completed identically",
    );

    // Journals this program did not write in its own format, each refused as such with
    // nothing written: the previous format (HDF5 rows), format version 1 (rows of floats,
    // written by an older version), another study's record type (fig6's, in fig3's
    // place). --fresh starts over from the first two and completes identically.
    let old = path("old-format");
    {
        let mut log = store::append::RowLog::create(journal_of(&old), "journal", 8, 16).unwrap();
        log.append_rows(&[-1.0, 16.0, 1.0, 2.0, 0.0, 0.0, 0.0, 0.0])
            .unwrap();
    }
    let other = Header {
        fingerprint: 0x5eed,
        n: s.points as u64,
        record: "fig6.SpeedPoint".into(),
        schema: 1,
    };
    let foreign: [(&str, Vec<u8>, &str, &str, bool); 3] = [
        (
            "old-format",
            std::fs::read(journal_of(&old)).unwrap(),
            "corrupt",
            "journal in the previous (HDF5) format",
            true,
        ),
        (
            "v1",
            v1_bytes(0x5eed, s.points as u64),
            "written by an older version",
            "journal of format version 1 (rows of floats)",
            true,
        ),
        (
            "other-type",
            other.to_bytes().to_vec(),
            "holds records of type fig6.SpeedPoint",
            "journal of another study's record type (fig6.SpeedPoint)",
            false,
        ),
    ];
    for (name, bytes, reason, fault, fresh) in foreign {
        let out = path(name);
        std::fs::write(journal_of(&out), &bytes).unwrap();
        let o = s.command(&out, 2).output().unwrap();
        assert_refused_because(s, &o, &out, &bytes, fault, reason);
        report(s, fault, "refused with a clear message, nothing written");
        if fresh {
            let o = s.command(&out, 2).arg("--fresh").output().unwrap();
            check_identical(s, o, &out, &oracle, &format!("--fresh over a {fault}"));
            report(s, "--fresh over that journal", "completed identically");
        }
    }

    // A directory where the journal goes.
    let out = path("dir");
    let journal = journal_of(&out);
    std::fs::create_dir(&journal).unwrap();
    let o = s.command(&out, 2).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert!(!o.status.success());
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(&journal.display().to_string()), "{err}");
    assert!(!out.exists());
    report(
        s,
        "a directory in the journal's place",
        "refused with a clear message, nothing written",
    );
}
