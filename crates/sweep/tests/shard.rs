//! Shards, in process: `K/N` parsed (each error naming the value), the grid dealt out
//! so that every index is in exactly one shard and the shards' sizes differ by at most
//! one, shards run and merged back into the records of the whole sweep, and the
//! refusals of a merge (a file given twice, another sweep, the same shard twice,
//! missing points, a damaged file).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sweep::shard::{self, Shard, ShardInfo};
use sweep::{Record, SweepSpec};

/// The record of these tests: the point's index, and a value of the index alone (the
/// oracle of every point, [`work`]).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
struct Point(u64, f64);

impl Record for Point {
    const NAME: &'static str = "test.ShardPoint";
    const SCHEMA: u32 = 1;
}

fn work(i: usize) -> Point {
    Point(i as u64, (i as f64).sqrt().sin() / (1.0 + i as f64))
}

#[test]
fn shards_parse_from_k_slash_n() {
    for (s, k, n) in [
        ("1/1", 1, 1),
        ("2/8", 2, 8),
        ("8/8", 8, 8),
        (" 3 / 40 ", 3, 40),
    ] {
        let got: Shard = s.parse().unwrap();
        assert_eq!(got, Shard { k, n }, "{s:?}");
        assert_eq!(got.to_string(), format!("{k}/{n}"));
    }
}

#[test]
fn a_bad_shard_is_refused_naming_the_value() {
    for (s, why) in [
        ("0/3", "K must be from 1 to N = 3"),
        ("4/3", "K must be from 1 to N = 3"),
        ("1/0", "N must be at least 1"),
        ("0/0", "N must be at least 1"),
        ("3", "is not K/N"),
        ("", "is not K/N"),
        ("a/3", "K \"a\" is not a whole number"),
        ("1/b", "N \"b\" is not a whole number"),
        ("-1/3", "K \"-1\" is not a whole number"),
        ("1.5/3", "K \"1.5\" is not a whole number"),
        ("1/2/3", "N \"2/3\" is not a whole number"),
    ] {
        let e = s.parse::<Shard>().unwrap_err().to_string();
        assert!(e.contains(&format!("{s:?}")), "{s:?}: {e}");
        assert!(e.contains(why), "{s:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{s:?}: {e}");
    }
}

#[test]
fn every_index_is_in_exactly_one_shard_and_the_shards_are_balanced() {
    for total in [0usize, 1, 2, 7, 16, 80, 101] {
        for n in [1usize, 2, 3, 4, 7, 16, 79, 80, 81, 200] {
            let mut owner = vec![0usize; total];
            let mut sizes = Vec::new();
            for k in 1..=n {
                let s = Shard::new(k, n).unwrap();
                let idx = s.indices(total);
                assert_eq!(idx.len(), s.len(total), "{s} of {total}");
                assert_eq!(s.is_empty(total), idx.is_empty());
                assert!(idx.windows(2).all(|w| w[0] < w[1]), "{s}: not increasing");
                for &i in &idx {
                    assert!(i < total && s.holds(i) && i % n == k - 1, "{s}: {i}");
                    owner[i] += 1;
                }
                sizes.push(idx.len());
            }
            assert!(
                owner.iter().all(|&c| c == 1),
                "total {total}, N {n}: {owner:?}"
            );
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "total {total}, N {n}: sizes {sizes:?}");
        }
    }
}

fn info(total: usize, s: Shard, description: &str) -> ShardInfo {
    ShardInfo {
        study: "test".into(),
        args: vec!["--n".into(), total.to_string()],
        fingerprint: sweep::fingerprint(description),
        record: Point::NAME.into(),
        schema: Point::SCHEMA,
        total: total as u64,
        shard: s,
        code_version: "abc123".into(),
    }
}

/// Runs shard `s` of the sweep of `total` points into `dir`, writes its shard file and
/// returns its path.
fn run_and_write(dir: &Path, total: usize, s: Shard, description: &str) -> PathBuf {
    let out = dir.join(format!("{description}-{}-of-{}.shard", s.k, s.n));
    let spec = SweepSpec::new("test", description, &out, false, None, false);
    let records = sweep::run_shard(&spec, total, s, work).unwrap();
    assert_eq!(
        records.iter().map(|r| r.0).collect::<Vec<_>>(),
        s.indices(total)
    );
    shard::write(&out, &info(total, s, description), &records).unwrap();
    sweep::finish(&spec).unwrap();
    out
}

fn shards(dir: &Path, total: usize, n: usize, description: &str) -> Vec<PathBuf> {
    (1..=n)
        .map(|k| run_and_write(dir, total, Shard::new(k, n).unwrap(), description))
        .collect()
}

#[test]
fn merged_shards_are_the_whole_sweep() {
    let total = 23;
    let oracle: Vec<Point> = (0..total).map(work).collect();
    for n in [1, 2, 3, 5, 23, 30] {
        let dir = tempfile::tempdir().unwrap();
        let mut files = shards(dir.path(), total, n, "merge");
        // In any order; the files are listed in the order of their shards.
        files.reverse();
        let (got_info, got) = shard::merge::<Point>(&files).unwrap();
        files.reverse();
        assert_eq!(shard::merge_journal(&files).unwrap().files, files);
        assert_eq!(got, oracle, "N = {n}");
        assert_eq!(got_info.total, total as u64);
        assert_eq!(got_info.shard.n, n);
        for f in &files {
            assert!(!SweepSpec::journal_for(f).exists());
            let mut tmp = f.as_os_str().to_owned();
            tmp.push(".tmp");
            assert!(!Path::new(&tmp).exists());
        }
    }
}

#[test]
fn an_interrupted_shard_resumes_from_its_journal() {
    let (total, s) = (40, Shard::new(2, 3).unwrap());
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.shard");
    let stopped = SweepSpec::new("test", "resume", &out, false, Some(4), false);
    let e = sweep::run_shard(&stopped, total, s, work).unwrap_err();
    assert!(e.to_string().contains("stopped after 4 new points"), "{e}");
    let bytes = std::fs::read(&stopped.journal).unwrap();
    let scan = sweep::journal::scan(&bytes).unwrap();
    assert_eq!(scan.frames.len(), 4);
    assert!(scan.frames.iter().all(|f| s.holds(f.index as usize)));
    // Resumed: only the other points are computed.
    let spec = SweepSpec::new("test", "resume", &out, false, None, false);
    let computed = std::sync::atomic::AtomicUsize::new(0);
    let records = sweep::run_shard(&spec, total, s, |i| {
        computed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        work(i)
    })
    .unwrap();
    assert_eq!(computed.into_inner(), s.len(total) - 4);
    let oracle: Vec<(usize, Point)> = s.indices(total).into_iter().map(|i| (i, work(i))).collect();
    assert_eq!(records, oracle);
}

fn merge_error(files: &[PathBuf]) -> String {
    let e = shard::merge::<Point>(files).unwrap_err().to_string();
    assert_eq!(e.lines().count(), 1, "{e}");
    e
}

#[test]
fn a_merge_refuses_a_file_given_twice_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let files = shards(dir.path(), 10, 2, "twice");
    let e = merge_error(&[files[0].clone(), files[1].clone(), files[0].clone()]);
    assert!(e.contains("given twice"), "{e}");
    assert!(e.contains(&files[0].display().to_string()), "{e}");
    // The same file under another name (a copy is another file: two files of shard 1).
    let copy = dir.path().join("copy.shard");
    std::fs::copy(&files[0], &copy).unwrap();
    let e = merge_error(&[files[0].clone(), files[1].clone(), copy.clone()]);
    assert!(e.contains("are both shard 1/2"), "{e}");
    for f in [&files[0], &copy] {
        assert!(e.contains(&f.display().to_string()), "{e}");
    }
}

#[test]
fn a_merge_refuses_shards_of_different_sweeps_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let a = shards(dir.path(), 10, 2, "a");
    let b = shards(dir.path(), 10, 2, "b");
    let e = merge_error(&[a[0].clone(), b[1].clone()]);
    assert!(e.contains("shards of different sweeps"), "{e}");
    assert!(e.contains("fingerprint"), "{e}");
    for f in [&a[0], &b[1]] {
        assert!(e.contains(&f.display().to_string()), "{e}");
    }
    // Another N, another number of points.
    let three = shards(dir.path(), 10, 3, "a");
    let e = merge_error(&[a[0].clone(), three[1].clone()]);
    assert!(e.contains("N 2 / 3"), "{e}");
    let other_size = shards(dir.path(), 11, 2, "c");
    let e = merge_error(&[other_size[0].clone(), b[1].clone()]);
    assert!(e.contains("points 11 / 10"), "{e}");
}

#[test]
fn a_merge_refuses_missing_points_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let files = shards(dir.path(), 10, 3, "missing");
    let e = merge_error(&[files[0].clone(), files[2].clone()]);
    // Shard 2/3 holds 1, 4, 7.
    assert!(e.contains("miss 3 of the 10 points: 1, 4, 7"), "{e}");
    assert!(e.contains("shard 2/3 not given"), "{e}");
    assert!(merge_error(&[]).contains("no shard files"));
}

#[test]
fn a_damaged_shard_file_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let files = shards(dir.path(), 10, 2, "damaged");
    let good = std::fs::read(&files[0]).unwrap();
    for at in [0, 20, 40, good.len() - 30, good.len() - 1] {
        let mut bad = good.clone();
        bad[at] ^= 0x10;
        std::fs::write(&files[0], &bad).unwrap();
        let e = merge_error(&files);
        assert!(
            e.contains(&files[0].display().to_string()),
            "byte {at}: {e}"
        );
    }
    std::fs::write(&files[0], &good[..good.len() - 5]).unwrap();
    let e = merge_error(&files);
    assert!(e.contains("cut short"), "{e}");
    let e = merge_error(&[files[1].clone(), dir.path().join("absent.shard")]);
    assert!(e.contains("absent.shard"), "{e}");
}
