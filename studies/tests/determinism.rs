//! The same inputs give the same results for any number of threads and either HDF5
//! engine: each study that runs in parallel, as a user runs it with `--threads 1, 2, 3
//! and 8`, writes files whose datasets agree bit for bit and whose attributes (the run's
//! results stored as attributes, the parameters, units, descriptions) agree exactly.
//!
//! Left out of the comparison, by name and on the root only, are the attributes that
//! record the run rather than its results (`store::compare::RUN_PROVENANCE_ATTRS`): the
//! creation time (`created_utc`) and the command line (`command_line`, which names
//! `--threads` and `--out`). No study stores its thread count or wall time otherwise.
//! Each test also checks that those two are the only attributes that differ when none is
//! left out, so the exclusion hides nothing else.
//!
//! The grids are small but have more points than threads and points of unequal cost
//! (impacting and contact-free runs, seeds that converge in different numbers of steps),
//! so the points complete in a different order for each thread count.
//!
//! Across engines (`#[ignore]`d, run by CI): the same studies built with
//! `--features libhdf5` write, through the reference C library, the same datasets and
//! attributes as the default pure-Rust build, apart from the `hdf5_engine` attribute
//! naming the engine.

mod common;
#[path = "common/same.rs"]
mod same;

use std::path::{Path, PathBuf};
use std::process::Command;

use store::FileReader;
use store::compare::RUN_PROVENANCE_ATTRS;
use store::schema::{COMMAND_LINE_ATTR, HDF5_ENGINE_ATTR};

/// The thread counts every study is run with; the first is the reference.
const THREADS: [usize; 4] = [1, 2, 3, 8];

/// Runs `bin` with `args`, `--threads t` and `--out` for each of [`THREADS`], and checks
/// every file against the one-thread file. `min_datasets` guards against a comparison of
/// next to nothing. The one-thread file is also checked against the schema registry,
/// where every documented dataset of the study is written but those of `optional`.
fn same_for_any_thread_count(
    name: &str,
    bin: &str,
    args: &[&str],
    min_datasets: usize,
    optional: &[&str],
) {
    let dir = tempfile::tempdir().unwrap();
    let files: Vec<PathBuf> = THREADS
        .iter()
        .map(|t| {
            let out = dir.path().join(format!("{name}-{t}.h5"));
            common::run_ok(
                common::study(bin)
                    .args(args)
                    .args(["--no-progress", "--threads", &t.to_string(), "--out"])
                    .arg(&out),
            );
            out
        })
        .collect();
    common::assert_schema(name, &files[0], optional);
    let reference = FileReader::open(&files[0]).unwrap();
    for (t, file) in THREADS.iter().zip(&files).skip(1) {
        let (datasets, attrs) = same::assert_same_results(&files[0], file, RUN_PROVENANCE_ATTRS);
        assert!(
            datasets >= min_datasets && attrs > 0,
            "{name}: only {datasets} datasets and {attrs} attributes compared"
        );
        // The run really had `t` threads, and the provenance left out is all that differs.
        let other = FileReader::open(file).unwrap();
        let line = other.attr_str("/", COMMAND_LINE_ATTR).unwrap();
        assert!(line.contains(&format!("--threads {t}")), "{line}");
        for d in reference.compare_attributes(&other, &[]).unwrap() {
            assert!(
                d.object == "/" && RUN_PROVENANCE_ATTRS.contains(&d.name.as_str()),
                "{name}, {t} threads: {}",
                d.describe()
            );
        }
    }
}

#[test]
fn fig3_is_the_same_for_any_thread_count() {
    // 60 torques: contact-free runs below 2 and above 27, impacting ones between.
    same_for_any_thread_count(
        "fig3",
        env!("CARGO_BIN_EXE_fig3"),
        &["--range", "1:30", "--n", "60", "--no-plot"],
        10,
        &[
            "/sweep/regime",
            "/sweep/period",
            "/sweep/largest_exponent",
            "/sweep/zero_one_k",
            "/sweep/whirl",
        ],
    );
}

#[test]
fn fig4_quick_sweep_is_the_same_for_any_thread_count() {
    // Its own 40-torque sweep, then the orbits at the paper's torques.
    same_for_any_thread_count(
        "fig4",
        env!("CARGO_BIN_EXE_fig4"),
        &["--quick"],
        3,
        &["/<run>/orbit"],
    );
}

#[test]
fn fig6_is_the_same_for_any_thread_count() {
    // 24 torques x 3 bearings = 72 points.
    same_for_any_thread_count(
        "fig6",
        env!("CARGO_BIN_EXE_fig6"),
        &["--range", "1:30", "--n", "24", "--no-plot"],
        10,
        &["/ball/"],
    );
}

#[test]
fn fig9_is_the_same_for_any_thread_count() {
    // Three run-ups (pins, ring only, free) of unequal cost, one per thread at most.
    same_for_any_thread_count(
        "fig9",
        env!("CARGO_BIN_EXE_fig9"),
        &["--t-end", "2000", "--samples", "200", "--no-plot"],
        9,
        &["/ball/"],
    );
}

#[test]
fn regimes_is_the_same_for_any_thread_count() {
    // 3 torques x 2 pin lengths, each a steady run, a Lyapunov spectrum and shooting.
    same_for_any_thread_count(
        "regimes",
        env!("CARGO_BIN_EXE_regimes"),
        &[
            "--torque-range",
            "6.8:30",
            "--n-torque",
            "3",
            "--gap-range",
            "1:2",
            "--n-gap",
            "2",
            "--no-plot",
            "--no-grazing-curve",
        ],
        10,
        &["/regimes/whirl_grazing/"],
    );
}

#[test]
fn basins_is_the_same_for_any_thread_count() {
    // A 10 x 10 grid, and its fractions continued over 3 torques on 5 x 5 grids.
    same_for_any_thread_count(
        "basins",
        env!("CARGO_BIN_EXE_basins"),
        &["--quick", "--torque-range", "10:16", "--no-plot"],
        10,
        &["/continued/gap/"],
    );
}

#[test]
fn branches_is_the_same_for_any_thread_count() {
    // Four seeds, each branch followed both ways (they finish in another order than
    // given).
    same_for_any_thread_count(
        "branches",
        env!("CARGO_BIN_EXE_branches"),
        &[
            "--seeds",
            "3,5,9,20",
            "--max-points",
            "4",
            "--doublings",
            "0",
            "--no-plot",
        ],
        10,
        &[],
    );
}

#[test]
fn calibrate_is_the_same_for_any_thread_count() {
    // The landscape, the Nelder-Mead steps (two threshold scans in parallel) and the
    // sensitivities.
    same_for_any_thread_count(
        "calibrate",
        env!("CARGO_BIN_EXE_calibrate"),
        &["--quick", "--seed", "7", "--no-plot", "--no-write-params"],
        10,
        &[],
    );
}

#[test]
fn ta_is_the_same_for_any_thread_count() {
    // The 16 cases of the quick grid, bisections of unequal length, coarse tolerance.
    same_for_any_thread_count(
        "ta",
        env!("CARGO_BIN_EXE_ta"),
        &["--quick", "--rel-tol", "0.09", "--no-plot"],
        10,
        &[],
    );
}

/// The directory of the studies built with `--features libhdf5`.
const LIBHDF5_BIN_DIR: &str = "STUDIES_LIBHDF5_BIN_DIR";

/// Runs `args` with the study at `bin`, writing `out`.
fn run_to(bin: &Path, args: &[&str], out: &Path) {
    common::run_ok(
        common::study(bin.to_str().unwrap())
            .args(args)
            .args(["--no-progress", "--out"])
            .arg(out),
    );
}

#[test]
#[ignore = "needs the studies built with --features libhdf5: .ci/run builds them and sets STUDIES_LIBHDF5_BIN_DIR"]
fn either_engine_writes_the_same_results() {
    // A relative directory is taken from the workspace root, where CI runs.
    let dir = std::env::var_os(LIBHDF5_BIN_DIR).map(|d| common::workspace_root().join(d)).unwrap_or_else(|| {
        panic!("{LIBHDF5_BIN_DIR} must name the directory of the studies built with --features libhdf5")
    });
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 2] = [
        (
            "fig3",
            env!("CARGO_BIN_EXE_fig3"),
            &["--quick", "--no-plot"],
        ),
        (
            "basins",
            env!("CARGO_BIN_EXE_basins"),
            &["--quick", "--no-plot"],
        ),
    ];
    for (name, pure_bin, args) in cases {
        let other_bin = dir.join(name);
        assert!(
            other_bin.is_file(),
            "{} missing: build it with --features libhdf5",
            other_bin.display()
        );
        let (a, b) = (
            tmp.path().join(format!("{name}-pure.h5")),
            tmp.path().join(format!("{name}-libhdf5.h5")),
        );
        run_to(Path::new(pure_bin), args, &a);
        run_to(&other_bin, args, &b);
        // Each file was written by the engine it should have been.
        let engine = |p: &Path| {
            FileReader::open(p)
                .unwrap()
                .attr_str("/", HDF5_ENGINE_ATTR)
                .unwrap()
        };
        assert_eq!(engine(&a), store::Engine::Pure.name(), "{name}");
        assert!(engine(&b).starts_with("libhdf5"), "{name}: {}", engine(&b));
        let mut ignore = RUN_PROVENANCE_ATTRS.to_vec();
        ignore.push(HDF5_ENGINE_ATTR);
        let (datasets, attrs) = same::assert_same_results(&a, &b, &ignore);
        assert!(
            datasets >= 10 && attrs > 0,
            "{name}: {datasets} datasets, {attrs} attributes"
        );
        // And the `compare` study agrees (exit status 0: the same datasets).
        let out = Command::new(env!("CARGO_BIN_EXE_compare"))
            .arg(&a)
            .arg(&b)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", common::text(&out));
    }
}
