//! The sweep's logic, in process: results in index order for any thread count, an
//! interrupted sweep resumed to the same records as an uninterrupted one, a journal of
//! another sweep refused, and what a sweep reports.

use std::path::Path;
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use sweep::{Progress, Record, SweepSpec};

/// The record of these tests: the point's index and a value computed from it.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
struct Point {
    i: u64,
    x: f64,
}

impl Record for Point {
    const NAME: &'static str = "test.Point";
    const SCHEMA: u32 = 1;
}

/// The oracle of every point: a value of its index alone.
fn work(i: usize) -> Point {
    Point {
        i: i as u64,
        x: (i as f64).sqrt().sin() / (1.0 + i as f64),
    }
}

fn spec(out: &Path, description: &str, stop_after: Option<usize>) -> SweepSpec {
    SweepSpec::new("test", description, out, false, stop_after, false)
}

/// Records what a sweep reports.
#[derive(Default)]
struct Log(Mutex<Vec<String>>);

impl Progress for Log {
    fn start(&self, label: &str, total: usize, done: usize) {
        self.0
            .lock()
            .unwrap()
            .push(format!("start {label} {total} {done}"));
    }
    fn note(&self, line: &str) {
        self.0.lock().unwrap().push(line.to_string());
    }
    fn advance(&self) {
        self.0.lock().unwrap().push("+".into());
    }
    fn finish(&self) {
        self.0.lock().unwrap().push("finish".into());
    }
}

#[test]
fn results_are_in_index_order_for_any_thread_count() {
    let n = 97;
    let oracle: Vec<Point> = (0..n).map(work).collect();
    for threads in [1, 3, 8] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o.h5");
        let s = spec(&out, "order", None);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        // Later indices finish first: completion order is not index order.
        let got = pool
            .install(|| {
                sweep::run(&s, n, |i| {
                    std::thread::sleep(std::time::Duration::from_micros(((n - i) * 20) as u64));
                    work(i)
                })
            })
            .unwrap();
        assert_eq!(got, oracle, "{threads} threads");
        assert!(s.journal.exists());
        sweep::finish(&s).unwrap();
        assert!(!s.journal.exists());
    }
}

#[test]
fn an_interrupted_sweep_resumes_to_the_uninterrupted_records() {
    let n = 40;
    let oracle: Vec<Point> = (0..n).map(work).collect();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.h5");
    let e = sweep::run(&spec(&out, "resume", Some(7)), n, work).unwrap_err();
    assert!(e.to_string().contains("stopped after 7 new points"), "{e}");
    let log = Log::default();
    let computed = Mutex::new(Vec::new());
    let got = sweep::run_with(&spec(&out, "resume", None), n, &log, |i| {
        computed.lock().unwrap().push(i);
        work(i)
    })
    .unwrap();
    assert_eq!(got, oracle);
    // Only the points not journaled are computed again.
    assert_eq!(computed.into_inner().unwrap().len(), n - 7);
    let log = log.0.into_inner().unwrap();
    assert_eq!(log[0], format!("start test {n} 7"));
    assert!(
        log[1].starts_with("test: resuming, 7 of 40 points already in "),
        "{log:?}"
    );
    assert_eq!(log.iter().filter(|l| *l == "+").count(), n - 7);
    assert_eq!(log.last().unwrap(), "finish");
}

#[test]
fn a_journal_of_another_sweep_is_refused_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.h5");
    let s = spec(&out, "one sweep", Some(3));
    assert!(sweep::run(&s, 10, work).is_err());
    let bytes = std::fs::read(&s.journal).unwrap();
    let e = sweep::run(&spec(&out, "another sweep", None), 10, work).unwrap_err();
    assert!(
        e.to_string().contains("belongs to a different sweep"),
        "{e}"
    );
    assert_eq!(std::fs::read(&s.journal).unwrap(), bytes);
    // --fresh discards it.
    let fresh = SweepSpec {
        fresh: true,
        ..spec(&out, "another sweep", None)
    };
    assert_eq!(
        sweep::run(&fresh, 10, work).unwrap(),
        (0..10).map(work).collect::<Vec<_>>()
    );
}
