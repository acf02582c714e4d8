//! `branches` as a user runs it, through a period-doubling bubble: the same file for one
//! and two threads (the doublings run in parallel), and each doubled branch born where
//! its parent has a multiplier at -1.
//!
//! The four-pin orbit followed from its steady state at `T/Ta = 5` loses stability in a
//! period doubling at 6.2755 and regains it in another at 6.6890 (paper/reproduction.md).
//! With one level of doublings followed, the file holds the parent and two doubled
//! branches; the oracles are the identity of the two runs' datasets and attributes, and,
//! per doubled branch, twice the parent's section returns, a start at its period
//! doubling, and a parent multiplier within `1e-6` of `-1` there.
//!
//! A run stopped after one seed's branch (the hidden `--stop-after`) resumes from its
//! journal, and one started again with `--fresh` discards it: both write the file of an
//! uninterrupted run (`compare`: every dataset bit for bit) and remove the journal.

mod common;

use std::path::Path;

use common::{bin, run_ok, study, text};
use studies::sweep::SweepSpec;

const ARGS: &str = "--seeds 5 --range 4.9:6.8 --doublings 1 --max-points 18 --no-plot";

#[test]
fn doublings_are_the_same_for_one_and_two_threads_and_start_at_their_period_doublings() {
    let dir = tempfile::tempdir().unwrap();
    let (ra, rb) = common::one_and_two_threads("branches", ARGS, dir.path());
    let (groups, _) = ra.children("/branches").unwrap();
    assert_eq!(
        groups.len(),
        3,
        "parent and two doubled branches: {groups:?}"
    );
    for g in &groups {
        let path = format!("/branches/{g}");
        assert_eq!(ra.attrs(&path).unwrap(), rb.attrs(&path).unwrap(), "{path}");
    }

    let parent_k = ra.attr_i64("/branches/0", "returns").unwrap();
    let pd_at = ra
        .read_f64("/branches/0/bifurcations/torque_ratio")
        .unwrap()
        .data;
    let (kinds, mapping) = ra.read_enum("/branches/0/bifurcations/kind").unwrap();
    let pd_code = mapping
        .code_of("period_doubling")
        .expect("a period_doubling code");
    let mu = ra.read_f64("/branches/0/bifurcations/multipliers").unwrap();
    let per = mu.shape[1] * mu.shape[2];
    // The parent's period doublings, in the order their branches were written.
    let pds: Vec<(f64, &[f64])> = (0..pd_at.len())
        .filter(|&i| kinds.data[i] == pd_code)
        .map(|i| (pd_at[i], &mu.data[i * per..(i + 1) * per]))
        .collect();
    assert_eq!(pds.len(), 2, "{pd_at:?}");
    for (g, (p, m)) in groups[1..].iter().zip(&pds) {
        let path = format!("/branches/{g}");
        assert_eq!(
            ra.attr_i64(&path, "returns").unwrap(),
            2 * parent_k,
            "{path}"
        );
        assert_eq!(ra.attr_f64(&path, "seed").unwrap(), *p, "{path}");
        let start = ra.read_f64(&format!("{path}/torque_ratio")).unwrap().data[0];
        assert_eq!(start, *p, "{path}: starts at its period doubling");
        let to_minus_one = m
            .chunks(2)
            .map(|l| (l[0] + 1.0).hypot(l[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(to_minus_one < 1e-6, "{path}: |mu + 1| = {to_minus_one:e}");
    }
}

#[test]
fn an_interrupted_run_resumes_from_its_journal_and_fresh_starts_again() {
    let dir = tempfile::tempdir().unwrap();
    let args = "--seeds 5,5.5,6,6.5 --range 4.9:6.8 --doublings 0 --max-points 12 --no-plot \
                --no-progress";
    let run = |extra: &[&str], out: &Path| {
        let mut c = study(bin("branches"));
        c.args(args.split_whitespace())
            .args(extra)
            .arg("--out")
            .arg(out);
        c.output().unwrap()
    };
    let whole = dir.path().join("whole.h5");
    run_ok(
        study(bin("branches"))
            .args(args.split_whitespace())
            .arg("--out")
            .arg(&whole),
    );
    for (again, said) in [("", "resuming, 1 of 4 points"), ("--fresh", "")] {
        let out = dir.path().join(format!("again{again}.h5"));
        let journal = SweepSpec::journal_for(&out);
        let o = run(&["--stop-after", "1"], &out);
        assert!(!o.status.success(), "{again}: not stopped: {}", text(&o));
        assert!(
            text(&o).contains("stopped after 1 new points"),
            "{}",
            text(&o)
        );
        assert!(journal.exists() && !out.exists(), "{again}: after the stop");
        let extra: Vec<&str> = again.split_whitespace().collect();
        let o = run(&extra, &out);
        assert!(o.status.success(), "{again}: {}", text(&o));
        assert_eq!(
            text(&o).contains("resuming"),
            !said.is_empty(),
            "{}",
            text(&o)
        );
        assert!(
            text(&o).contains(said),
            "{again}: {said:?} not in {}",
            text(&o)
        );
        assert!(!journal.exists(), "{again}: journal left");
        // compare exits 0 when every dataset is the same bit for bit.
        run_ok(
            std::process::Command::new(bin("compare"))
                .arg(&whole)
                .arg(&out),
        );
    }
}
