//! Sharded studies merged bit for bit, with local processes: `fig3 --quick`, `fig6` on
//! five torques, a small `regimes` map, a small `basins` study and `branches` from four
//! seeds (their branches as shards; the merge drops a seed on an earlier branch and
//! follows a period doubling), each run as shards
//! `--shard K/N` for several `N` (one, a few, more shards than points) and merged with
//! `merge`, give the
//! file one process writes, by `compare` (exit status 0: every dataset bit for bit) and
//! attribute by attribute but the run's provenance; a `fig3` shard stopped or SIGKILLed
//! mid-sweep resumes from its journal and the merge still matches; a bad `--shard` is
//! refused naming the value; `merge` refuses mixed, duplicate and incomplete sets of
//! shards, and shards of another code version, in one line naming the files or the
//! points, writing nothing.

mod common;
#[path = "common/same.rs"]
mod same;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use store::FileReader;
use store::compare::RUN_PROVENANCE_ATTRS;
use studies::output::MERGED_SHARDS_ATTR;
use studies::sweep::{SweepSpec, journal};

use common::{run_ok, study, text};

const MERGE: &str = env!("CARGO_BIN_EXE_merge");

/// What every run of a study here is given: no figure, no progress bar, the baseline
/// parameters.
const QUIET_BASELINE: [&str; 4] = [
    "--no-plot",
    "--no-progress",
    "--params",
    "data/params/baseline.toml",
];

/// A grid study on a small grid.
struct Study {
    name: &'static str,
    bin: &'static str,
    /// Its arguments, separated by spaces.
    args: &'static str,
    /// Number of points of its sweep.
    points: usize,
}

/// `fig3 --quick`: 80 torques.
const FIG3: Study = Study {
    name: "fig3",
    bin: env!("CARGO_BIN_EXE_fig3"),
    args: "--quick",
    points: 80,
};

/// A 6 x 2 regime map.
const REGIMES: Study = Study {
    name: "regimes",
    bin: env!("CARGO_BIN_EXE_regimes"),
    args: "--torque-range 1.1:2.2 --n-torque 6 --gap-range 1:2 --n-gap 2 --no-grazing-curve",
    points: 12,
};

/// `fig6` on 5 torques: 15 runs (5 torques x 3 bearings).
const FIG6: Study = Study {
    name: "fig6",
    bin: env!("CARGO_BIN_EXE_fig6"),
    args: "--range 2:20 --n 5",
    points: 15,
};

/// A 4 x 4 basin grid, then 2 torques of 2 x 2.
const BASINS: Study = Study {
    name: "basins",
    bin: env!("CARGO_BIN_EXE_basins"),
    args: "--n 4 --torque-range 10:14 --steps 2 --coarse 2",
    points: 24,
};

/// `branches` from 4 seeds with the calibrated parameters (as `--set` on the baseline):
/// seed 6.5 lies on seed 6's branch, and one period doubling, at 6.2755, is followed.
const BRANCHES: Study = Study {
    name: "branches",
    bin: env!("CARGO_BIN_EXE_branches"),
    args: "--seeds 5,5.5,6,6.5 --range 4.9:6.8 --doublings 1 --max-points 12 \
           --set kappa=0.03176515112147536 --set zeta=0.05 --set cq_hat=1.9105651297475956",
    points: 4,
};

impl Study {
    /// The study with `extra` arguments, writing `out`.
    fn command(&self, extra: &[&str], out: &Path) -> Command {
        let mut c = study(self.bin);
        c.args(self.args.split_whitespace())
            .args(QUIET_BASELINE)
            .args(extra)
            .arg("--out")
            .arg(out)
            .env_remove("WORKBENCH_GIT_COMMIT")
            .env_remove("WORKBENCH_GIT_DIRTY");
        c
    }

    /// Runs shard `k/n` (with `extra`) into `dir`; returns its file.
    fn shard(&self, dir: &Path, k: usize, n: usize, extra: &[&str]) -> PathBuf {
        let out = dir.join(format!("{}-{k}-of-{n}.shard", self.name));
        let spec = format!("{k}/{n}");
        let o = run_ok(&mut self.command(&[&["--shard", &spec], extra].concat(), &out));
        let held = (self.points + n - k) / n;
        let line = format!("shard {spec}, {held} of {}", self.points);
        assert!(
            text(&o).contains(&line),
            "{}: {line:?} not in {}",
            self.name,
            text(&o)
        );
        assert!(out.is_file(), "{}", out.display());
        assert!(
            !SweepSpec::journal_for(&out).exists(),
            "shard {spec}: journal left"
        );
        out
    }

    /// Every shard of `n` into `dir`.
    fn shards(&self, dir: &Path, n: usize) -> Vec<PathBuf> {
        (1..=n).map(|k| self.shard(dir, k, n, &[])).collect()
    }

    /// The single-process file, in `dir`.
    fn single(&self, dir: &Path) -> PathBuf {
        let out = dir.join(format!("{}-single.h5", self.name));
        run_ok(&mut self.command(&[], &out));
        out
    }

    /// Runs the study as shards for each `N` of `ns`, merges them and checks the merged
    /// file against the single-process one ([`assert_merged_equals`]).
    fn assert_shards_merge_to_the_single_file(&self, ns: &[usize]) {
        let dir = tempfile::tempdir().unwrap();
        let single = self.single(dir.path());
        for &n in ns {
            let sub = dir.path().join(format!("n{n}"));
            std::fs::create_dir(&sub).unwrap();
            let mut files = self.shards(&sub, n);
            let merged = sub.join("merged.h5");
            // Given in any order; listed in the order of their shards.
            files.rotate_left(n / 2);
            let o = merge(&merged, &files);
            assert!(o.status.success(), "{} N = {n}: {}", self.name, text(&o));
            files.rotate_right(n / 2);
            let what = format!("{} N = {n}", self.name);
            assert_merged_equals(&single, &merged, &files, &what);
        }
    }
}

/// `merge --out out files...`.
fn merge(out: &Path, files: &[PathBuf]) -> Output {
    study(MERGE)
        .arg("--out")
        .arg(out)
        .args(files)
        .env_remove("WORKBENCH_GIT_COMMIT")
        .env_remove("WORKBENCH_GIT_DIRTY")
        .output()
        .unwrap()
}

/// Asserts that the merged file `merged` (of the shard files `files`) equals `single`:
/// `compare` agrees (exit status 0), every dataset bit for bit and every attribute but
/// the run's provenance and the shards' list, which names `files` in order.
fn assert_merged_equals(single: &Path, merged: &Path, files: &[PathBuf], what: &str) {
    let o = Command::new(env!("CARGO_BIN_EXE_compare"))
        .arg(single)
        .arg(merged)
        .output()
        .unwrap();
    assert!(o.status.success(), "{what}: compare: {}", text(&o));
    let mut ignore = RUN_PROVENANCE_ATTRS.to_vec();
    ignore.push(MERGED_SHARDS_ATTR);
    let (datasets, attrs) = same::assert_same_results(single, merged, &ignore);
    assert!(
        datasets >= 10 && attrs > 0,
        "{what}: {datasets} datasets, {attrs} attributes"
    );
    let listed = FileReader::open(merged)
        .unwrap()
        .attr("/", MERGED_SHARDS_ATTR)
        .unwrap();
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    assert_eq!(listed, store::AttrValue::StrArray(names), "{what}");
    assert!(
        !SweepSpec::journal_for(merged).exists(),
        "{what}: the merged journal must be removed"
    );
}

#[test]
fn fig3_shards_merged_equal_the_single_process_file() {
    FIG3.assert_shards_merge_to_the_single_file(&[1, 2, 3, FIG3.points + 3]);
}

#[test]
fn fig6_shards_merged_equal_the_single_process_file() {
    // N = 3 gives each shard one bearing's runs (index 3 k + bearing).
    FIG6.assert_shards_merge_to_the_single_file(&[1, 3, 4, FIG6.points + 1]);
}

#[test]
fn regimes_shards_merged_equal_the_single_process_file() {
    REGIMES.assert_shards_merge_to_the_single_file(&[1, 5, REGIMES.points + 1]);
}

#[test]
fn basins_shards_merged_equal_the_single_process_file() {
    BASINS.assert_shards_merge_to_the_single_file(&[1, 5, BASINS.points + 2]);
}

#[test]
fn branches_shards_merged_equal_the_single_process_file() {
    BRANCHES.assert_shards_merge_to_the_single_file(&[1, 2, BRANCHES.points + 1]);
}

/// Asserts that `merge` refused: non-zero exit, one line on stderr holding every one of
/// `needed`, no output file and no journal beside it.
fn assert_refused(o: &Output, out: &Path, needed: &[&str], what: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(!o.status.success(), "{what}: accepted: {}", text(o));
    assert_eq!(lines.len(), 1, "{what}: not one line: {err}");
    for n in needed {
        assert!(lines[0].contains(n), "{what}: {n:?} not in {:?}", lines[0]);
    }
    assert!(!out.exists(), "{what}: {} written", out.display());
    assert!(
        !SweepSpec::journal_for(out).exists(),
        "{what}: a journal beside {} written",
        out.display()
    );
}

#[test]
fn merge_refuses_mixed_duplicate_and_incomplete_shards_writing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let three = FIG3.shards(d, 3);
    let out = d.join("merged.h5");
    let name = |p: &PathBuf| p.display().to_string();

    // A bad --shard, and --shard with --merged-from: refused naming the value, nothing
    // written.
    let bad: [(&[&str], &str); 3] = [
        (
            &["--shard", "0/3"],
            "shard \"0/3\": K must be from 1 to N = 3",
        ),
        (
            &["--shard", "1/x"],
            "shard \"1/x\": N \"x\" is not a whole number",
        ),
        (&["--shard", "1/2", "--merged-from", "a.shard"], "not both"),
    ];
    for (args, needed) in bad {
        let shard = d.join("bad.shard");
        let o = FIG3.command(args, &shard).output().unwrap();
        assert!(!o.status.success(), "{args:?}: accepted");
        assert!(text(&o).contains(needed), "{args:?}: {}", text(&o));
        assert!(
            !shard.exists() && !SweepSpec::journal_for(&shard).exists(),
            "{args:?}"
        );
    }

    // Mixed: shard 2/3 of another torque range.
    let other_dir = d.join("other");
    std::fs::create_dir(&other_dir).unwrap();
    let other = FIG3.shard(&other_dir, 2, 3, &["--range", "2:30"]);
    let o = merge(&out, &[three[0].clone(), other.clone(), three[2].clone()]);
    let (a, b) = (name(&three[0]), name(&other));
    assert_refused(&o, &out, &["different sweeps", "--range", &a, &b], "mixed");

    // Another N.
    let two_dir = d.join("two");
    std::fs::create_dir(&two_dir).unwrap();
    let two = FIG3.shard(&two_dir, 2, 2, &[]);
    let o = merge(&out, &[three[0].clone(), two.clone()]);
    assert_refused(
        &o,
        &out,
        &["different sweeps", "N 3 / 2", &a, &name(&two)],
        "other N",
    );

    // The same file twice, and a copy of a shard.
    let o = merge(
        &out,
        &[
            three[0].clone(),
            three[1].clone(),
            three[2].clone(),
            three[1].clone(),
        ],
    );
    assert_refused(&o, &out, &["given twice", &name(&three[1])], "duplicate");
    let copy = d.join("copy.shard");
    std::fs::copy(&three[1], &copy).unwrap();
    let o = merge(
        &out,
        &[
            three[0].clone(),
            three[1].clone(),
            copy.clone(),
            three[2].clone(),
        ],
    );
    assert_refused(
        &o,
        &out,
        &["both shard 2/3", &name(&three[1]), &name(&copy)],
        "copy",
    );

    // Incomplete: shard 2/3 (torques 1, 4, 7, ...) missing.
    let o = merge(&out, &[three[0].clone(), three[2].clone()]);
    assert_refused(
        &o,
        &out,
        &[
            "miss 27 of the 80 points: 1, 4, 7, 10",
            "shard 2/3 not given",
        ],
        "incomplete",
    );

    // A shard of another code version, and shards of a version other than merge's.
    let mut c = FIG3.command(&["--shard", "2/3"], &d.join("old-2.shard"));
    run_ok(c.env("WORKBENCH_GIT_COMMIT", "0123abc"));
    let old = d.join("old-2.shard");
    let o = merge(&out, &[three[0].clone(), old.clone(), three[2].clone()]);
    assert_refused(
        &o,
        &out,
        &["different sweeps", "code version", "0123abc", &name(&old)],
        "code version",
    );
    let old_all: Vec<PathBuf> = [1, 3]
        .iter()
        .map(|k| {
            let f = d.join(format!("old-{k}.shard"));
            run_ok(
                FIG3.command(&["--shard", &format!("{k}/3")], &f)
                    .env("WORKBENCH_GIT_COMMIT", "0123abc"),
            );
            f
        })
        .collect();
    let o = merge(&out, &[old_all[0].clone(), old.clone(), old_all[1].clone()]);
    assert_refused(
        &o,
        &out,
        &["code version 0123abc", "this merge is"],
        "merge's version",
    );

    // Not a shard file.
    let o = merge(&out, &[three[0].clone(), d.join("absent.shard")]);
    assert_refused(&o, &out, &["absent.shard"], "absent");
}

/// Whole records in a journal's bytes (0 while its header is incomplete).
fn whole_records(bytes: &[u8]) -> usize {
    journal::scan(bytes).map_or(0, |s| s.frames.len())
}

#[test]
fn an_interrupted_shard_resumes_from_its_journal_and_the_merge_still_matches() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let single = FIG3.single(d);
    let mut files = FIG3.shards(d, 3);
    // Shard 2/3 (27 torques) stopped after 5 new points, then resumed.
    let stopped = d.join("stopped-2-of-3.shard");
    let o = FIG3
        .command(&["--shard", "2/3", "--stop-after", "5"], &stopped)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("stopped after 5 new points"),
        "{}",
        text(&o)
    );
    assert!(!stopped.exists(), "a stopped shard wrote its file");
    let o = run_ok(&mut FIG3.command(&["--shard", "2/3"], &stopped));
    assert!(
        text(&o).contains("resuming, 5 of 27 points"),
        "{}",
        text(&o)
    );
    assert!(!SweepSpec::journal_for(&stopped).exists());
    files[1] = stopped;
    let merged = d.join("stopped.h5");
    let o = merge(&merged, &files);
    assert!(o.status.success(), "{}", text(&o));
    assert_merged_equals(&single, &merged, &files, "stopped shard");

    // Shard 3/3 (26 torques) SIGKILLed once its journal holds 3 records, then rerun.
    let killed = d.join("killed-3-of-3.shard");
    let journal = SweepSpec::journal_for(&killed);
    let mut child = FIG3
        .command(&["--shard", "3/3", "--threads", "1"], &killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !std::fs::read(&journal).is_ok_and(|b| whole_records(&b) >= 3) {
        let ended = child.try_wait().unwrap();
        assert!(
            ended.is_none(),
            "the shard ended ({ended:?}) before it was killed"
        );
        let waited = start.elapsed();
        assert!(
            waited < Duration::from_secs(120),
            "no 3 records after {waited:?}"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!killed.exists(), "a killed shard wrote its file");
    let m = whole_records(&std::fs::read(&journal).unwrap());
    assert!((3..26).contains(&m), "{m} records after the kill");
    let o = run_ok(&mut FIG3.command(&["--shard", "3/3"], &killed));
    assert!(
        text(&o).contains(&format!("resuming, {m} of 26 points")),
        "{}",
        text(&o)
    );
    files[2] = killed;
    let merged = d.join("killed.h5");
    let o = merge(&merged, &files);
    assert!(o.status.success(), "{}", text(&o));
    assert_merged_equals(&single, &merged, &files, "killed shard");
}
