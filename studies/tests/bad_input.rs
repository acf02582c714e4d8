//! Bad input is refused: every study, given a bad option value, a broken parameters file,
//! a damaged input file or an output it cannot write, prints one line on standard error
//! naming the value and why, exits non-zero, prints no backtrace (whatever
//! `RUST_BACKTRACE` says) and leaves nothing under its output name, nor a journal.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{assert_nothing_written, assert_refused, bin, run_ok, study, text, with_backtraces};

/// `bin args...` with `--out DIR/sub/out.h5` is refused naming every needle; nothing is
/// written (not even the directory `sub`).
fn refuses(bin: &str, name: &str, args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sub").join("out.h5");
    let what = format!("{name} {}", args.join(" "));
    let o = with_backtraces(bin)
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_refused(&what, &o, 1, needles);
    assert_nothing_written(&what, dir.path());
}

/// Refusal cases, one a line: the study, its arguments (none holds a space), then after
/// ` => ` what the error must say, the parts separated by ` | `.
const CASES: &str = r#"
# Every study: threads, overrides, the parameters file.
fig3      --threads 0                            => --threads | 0
fig3      --threads 100000                       => --threads 100000
orbit     --t-end 1 --threads 0                  => --threads | 0
fig5      --threads 0                            => --threads | 0
lyapunov  --threads 0                            => --threads | 0
fig3      --set kapa=0.03                        => --set, on the parameters of data/params/calibrated.toml: unknown parameter key `kapa`
fig6      --set kappa=nan                        => kappa = NaN
orbit     --t-end 1 --set kappa                  => override `kappa`
fig9      --params no/such.toml                  => no/such.toml
# fig3
fig3      --n 1                                  => --n | at least 2 | got 1
fig3      --n 1000000000000000                   => --n 1000000000000000 | memory
fig3      --range 5                              => --range | lo:hi | "5"
fig3      --range a:3                            => --range | "a" | not a number
fig3      --range 3:1                            => --range "3:1" | lo must be less than hi
fig3      --range nan:3                          => --range "nan:3" | finite
fig3      --range 1:inf                          => --range "1:inf" | finite
fig3      --zoom 1:inf,2:3,4:5                   => --zoom | finite
fig3      --zoom 3:2                             => --zoom | lo < hi
fig3      --rtol 0                               => --rtol | got 0
fig3      --rtol nan                             => --rtol | NaN
fig3      --atol=-1                              => --atol | got -1
fig3      --stop-after 0                         => --stop-after | got 0
# fig6
fig6      --n 1                                  => --n | got 1
fig6      --n 1000000000000000                   => --n 1000000000000000 | memory
fig6      --range 3:3                            => --range "3:3"
# fig9
fig9      --t-end 0                              => --t-end | got 0
fig9      --t-end nan                            => --t-end | NaN
fig9      --t-end inf                            => --t-end | inf
fig9      --t-end=-5                             => --t-end | got -5
fig9      --samples 0                            => --samples | got 0
fig9      --samples 1000000000000000             => --samples 1000000000000000 | memory
fig9      --torque-ratio=-1                      => --torque-ratio | got -1
fig9      --torque-ratio nan                     => --torque-ratio | NaN
# fig4
fig4      --duration 0                           => --duration | got 0
fig4      --duration inf                         => --duration | inf
fig4      --duration 1e15                        => --duration 1000000000000000 | memory
fig4      --orbits 5,nan                         => --orbits | NaN
fig4      --orbits=-1                            => --orbits | got -1
fig4      --from no/such/fig3.h5                 => no/such/fig3.h5
# fig5
fig5      --torque-ratio 0                       => --torque-ratio | got 0
fig5      --u0 nan                               => --u0 | NaN
fig5      --u0 10                                => --u0 10 | u0 = 10 | outside the ring clearance
fig5      --duration=-1                          => --duration | got -1
fig5      --duration 1e300                       => --duration | memory
# orbit
orbit     --t-end 0                              => --t-end | got 0
orbit     --t-end=-1                             => --t-end | got -1
orbit     --t-end nan                            => --t-end | NaN
orbit     --t-end inf                            => --t-end | inf
orbit     --t-end 1 --samples 0                  => --samples | got 0
orbit     --t-end 1 --samples 1000000000000000   => --samples 1000000000000000 | memory
# lyapunov
lyapunov  --t-total 0                            => --t-total | got 0
lyapunov  --t-renorm 0                           => --t-renorm | got 0
lyapunov  --transient=-1                         => --transient | got -1
lyapunov  --transient nan                        => --transient | NaN
lyapunov  --t-align inf                          => --t-align | inf
lyapunov  --clone-d0 0                           => --clone-d0 | got 0
lyapunov  --t-total 1                            => --t-total 1 | twice --t-renorm 1
lyapunov  --t-align 1000                         => --t-align 1000 | --t-total 1000
lyapunov  --t-renorm 1e-300                      => --t-renorm 1e-300 | memory
# basins
basins    --n 0                                  => --n | got 0
basins    --coarse 0                             => --coarse | got 0
basins    --steps 0 --torque-range 1:2           => --steps | got 0
basins    --x-range 1:1                          => --x-range "1:1"
basins    --y-range nan:1                        => --y-range "nan:1"
basins    --torque-range x                       => --torque-range | "x"
basins    --gap-range 2:1                        => --gap-range "2:1"
basins    --torque-ratio 0                       => --torque-ratio | got 0
basins    --n 1000000000                         => --n 1000000000 | memory
basins    --x-axis v0 --y-axis v0                => axes must differ
basins    --stop-after 0                         => --stop-after | got 0
# regimes
regimes   --n-torque 0                           => --n-torque | got 0
regimes   --n-gap 0                              => --n-gap | got 0
regimes   --torque-range 1                       => --torque-range | lo:hi
regimes   --gap-range inf:2                      => --gap-range "inf:2" | finite
regimes   --n-torque 100000000 --n-gap 100000000 => --n-torque 100000000 x --n-gap 100000000 | memory
regimes   --gap-param R0 --gap-range 0.5:1       => lp = 1.56 | shorter than the clearance
# branches
branches  --range 1:1                            => --range "1:1"
branches  --h-max 0                              => --h-max | got 0
branches  --max-points 1                         => --max-points | got 1
branches  --n-seeds 0                            => --n-seeds | got 0
branches  --seeds 100                            => 100 | outside --range 1:30
branches  --doublings 50                         => --doublings 50
branches  --parameter foo                        => foo
branches  --max-points 1000000000000000          => --max-points 1000000000000000 | memory
# calibrate
calibrate --landscape 1                          => --landscape 1
calibrate --landscape 1000000000                 => --landscape 1000000000 | memory
calibrate --max-iters 0                          => --max-iters | got 0
calibrate --sd-tol 0                             => --sd-tol | got 0
calibrate --step nan                             => --step | NaN
calibrate --free foo                             => foo
calibrate --write-params data/params             => --write-params data/params | directory
# ta
ta        --rel-tol 0                            => --rel-tol | got 0
ta        --rel-tol 0.5                          => --rel-tol | got 0.5
ta        --set cq_hat=1                         => cq_hat must be 0
"#;

#[test]
fn bad_option_values_are_refused_in_one_line_naming_them() {
    // Every case is tried; the failures are listed together.
    let failed: Vec<String> = CASES
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .filter(|line| {
            let (call, needles) = line.split_once(" => ").expect("`study args => needles`");
            let mut words = call.split_whitespace();
            let name = words.next().expect("a study");
            let args: Vec<&str> = words.collect();
            let needles: Vec<&str> = needles.split(" | ").collect();
            std::panic::catch_unwind(|| refuses(bin(name), name, &args, &needles)).is_err()
        })
        .map(String::from)
        .collect();
    assert!(
        failed.is_empty(),
        "not refused as they should be: {failed:#?}"
    );
    // compare: status 2 for an error.
    let o = with_backtraces(env!("CARGO_BIN_EXE_compare"))
        .args(["a.h5", "b.h5", "--rtol=-1"])
        .output()
        .unwrap();
    assert_refused("compare --rtol -1", &o, 2, &["--rtol", "got -1"]);
}

#[test]
fn a_clap_usage_error_prints_no_backtrace() {
    let o = with_backtraces(env!("CARGO_BIN_EXE_fig3"))
        .args(["--n", "many"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--n") && stderr.contains("many"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("backtrace") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

#[test]
fn a_broken_parameters_file_is_named_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "truncated.toml",
            "kappa = 0.03\nzeta = ",
            vec!["truncated.toml", "line 2,"],
        ),
        (
            "unknown.toml",
            "kappa = 0.03\n[bearing]\nkpp = 1.0\n",
            vec!["unknown.toml", "line 3", "`bearing.kpp`"],
        ),
        (
            "twice.toml",
            "[a]\nkappa = 0.03\n[b]\nkappa = 0.04\n",
            vec!["twice.toml", "`a.kappa` on line 2", "`b.kappa` on line 4"],
        ),
        // Readable, but two values out of range: both are named.
        (
            "invalid.toml",
            "kp = -5.0\nlp = 9.0\n",
            vec!["kp = -5", "lp = 9"],
        ),
    ];
    for (name, body, needles) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, body).unwrap();
        let out_dir = dir.path().join("out");
        for (bin, extra) in [
            (bin("orbit"), &["--t-end", "1"][..]),
            (bin("ta"), &[][..]),
            (bin("fig3"), &["--quick", "--no-plot"][..]),
        ] {
            let o = with_backtraces(bin)
                .args(extra)
                .arg("--params")
                .arg(&p)
                .arg("--out")
                .arg(out_dir.join("x.h5"))
                .output()
                .unwrap();
            assert_refused(name, &o, 1, &needles);
            assert!(!out_dir.exists(), "{name}: output directory made");
        }
    }
}

/// A real store file, small: a short orbit.
fn real_file(dir: &Path) -> PathBuf {
    let p = dir.join("real.h5");
    run_ok(
        study(env!("CARGO_BIN_EXE_orbit"))
            .args(["--t-end", "2", "--no-progress", "--out"])
            .arg(&p),
    );
    p
}

/// Damaged copies of `real`: not HDF5, empty, cut short, a flipped block at its start.
fn damaged(dir: &Path, real: &Path) -> Vec<PathBuf> {
    let bytes = std::fs::read(real).unwrap();
    let mut flipped = bytes.clone();
    for b in &mut flipped[8..600] {
        *b ^= 0x5a;
    }
    [
        ("text.h5", b"kappa = 0.03\n".to_vec()),
        ("empty.h5", Vec::new()),
        ("cut.h5", bytes[..bytes.len().min(2000)].to_vec()),
        ("flipped.h5", flipped),
    ]
    .into_iter()
    .map(|(n, b)| {
        let p = dir.join(n);
        std::fs::write(&p, b).unwrap();
        p
    })
    .collect()
}

#[test]
fn a_damaged_input_file_is_named_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let real = real_file(dir.path());
    let inputs = dir.path().join("inputs");
    std::fs::create_dir(&inputs).unwrap();
    for bad in damaged(&inputs, &real) {
        let name = bad.display().to_string();
        let o = with_backtraces(env!("CARGO_BIN_EXE_compare"))
            .arg(&bad)
            .arg(&real)
            .output()
            .unwrap();
        // compare prints the files' provenance as it goes: the error is the last line.
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "compare {name}: {}", text(&o));
        assert_eq!(stderr.lines().count(), 1, "compare {name}: {stderr}");
        assert!(
            stderr.starts_with("error: ") && stderr.contains(&name),
            "{stderr}"
        );
        assert!(
            !stderr.contains("panicked") && !stderr.contains("backtrace"),
            "{stderr}"
        );
        for (bin, args) in [
            (
                env!("CARGO_BIN_EXE_fig4"),
                vec!["--from".to_string(), name.clone()],
            ),
            (
                env!("CARGO_BIN_EXE_branches"),
                vec!["--quick".into(), "--fig3".into(), name.clone()],
            ),
        ] {
            let out = dir.path().join("out");
            let o = with_backtraces(bin)
                .args(&args)
                .arg("--out")
                .arg(out.join("x.h5"))
                .output()
                .unwrap();
            assert_refused(&format!("{bin} {args:?}"), &o, 1, &[&name]);
            assert!(!out.exists(), "{bin} {name}: wrote {out:?}");
        }
    }
}

#[test]
fn an_output_that_cannot_be_made_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "x").unwrap();
    // A directory wanted where a regular file is (permissions do not stop root; this does).
    let o = with_backtraces(env!("CARGO_BIN_EXE_orbit"))
        .args(["--t-end", "1", "--out"])
        .arg(file.join("x.h5"))
        .output()
        .unwrap();
    assert_refused("--out under a file", &o, 1, &[&file.display().to_string()]);
    // An existing directory as the output file.
    let o = with_backtraces(env!("CARGO_BIN_EXE_orbit"))
        .args(["--t-end", "1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_refused("--out a directory", &o, 1, &["is a directory"]);
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

/// `bin args` with writes beyond `kib` KiB failing (EFBIG, the signal ignored): a full disk.
fn with_file_size_limit(bin: &str, kib: u64) -> Command {
    let mut c = study("/bin/sh");
    c.arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f {}; exec \"$0\" \"$@\"",
            // POSIX sh counts 512-byte blocks.
            kib * 2
        ))
        .arg(bin)
        .env("RUST_BACKTRACE", "1");
    c
}

#[test]
fn a_full_disk_is_one_line_and_leaves_nothing_under_the_final_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("orbit.h5");
    let o = with_file_size_limit(env!("CARGO_BIN_EXE_orbit"), 64)
        .args(["--t-end", "5", "--no-progress", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_refused(
        "orbit on a full disk",
        &o,
        1,
        &["orbit.h5.tmp", "File too large"],
    );
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "left {left:?}");
}

#[test]
fn a_sweep_that_fails_to_write_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    // A small sweep of six torques into `out`.
    let args = |c: &mut Command, out: &Path| {
        c.args(["--range", "4:10", "--n", "6", "--threads", "1"])
            .args(["--no-progress", "--no-plot", "--out"])
            .arg(out);
    };
    let fig3 = |out: &Path| {
        let mut c = study(env!("CARGO_BIN_EXE_fig3"));
        args(&mut c, out);
        c
    };
    let reference = dir.path().join("reference.h5");
    run_ok(&mut fig3(&reference));
    // A limit of 0 fails the journal's header, 1 KiB its first records, 64 KiB the
    // output file.
    for kib in [0, 1, 64] {
        let out = dir.path().join(format!("full-{kib}")).join("fig3.h5");
        std::fs::create_dir(out.parent().unwrap()).unwrap();
        let mut limited = with_file_size_limit(env!("CARGO_BIN_EXE_fig3"), kib);
        args(&mut limited, &out);
        let o = limited.output().unwrap();
        assert_refused(
            &format!("fig3 on a disk full at {kib} KiB"),
            &o,
            1,
            &["File too large"],
        );
        assert!(!out.exists(), "{out:?} written on a full disk");
        assert!(!out.with_extension("h5.tmp").exists());
        // Whatever the failed run left (its journal), a run with room finishes it, to the
        // result of a run never interrupted.
        run_ok(&mut fig3(&out));
        let cmp = study(env!("CARGO_BIN_EXE_compare"))
            .arg(&reference)
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(
            cmp.status.code(),
            Some(0),
            "limit {kib} KiB: {}",
            text(&cmp)
        );
    }
}

#[test]
fn a_params_file_written_by_calibrate_is_never_half_written() {
    // The fitted parameters go through a temporary name: a failed write leaves the
    // previous file. Exercised through the helper calibrate uses.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("calibrated.toml");
    std::fs::write(&p, "kappa = 0.03\n").unwrap();
    studies::cli::write_atomically(&p, b"kappa = 0.04\n").unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "kappa = 0.04\n");
    // A rename that fails (onto a directory that is not empty): the temporary file goes.
    let occupied = dir.path().join("occupied");
    std::fs::create_dir_all(occupied.join("inside")).unwrap();
    let e = studies::cli::write_atomically(&occupied, b"x").unwrap_err();
    assert!(format!("{e:#}").contains("occupied.tmp"), "{e:#}");
    let mut left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    left.sort();
    assert_eq!(left, ["calibrated.toml", "occupied"]);
}

#[test]
fn a_cause_is_said_once() {
    // io::Error is both printed by the parameters error and returned as its source.
    let o = with_backtraces(env!("CARGO_BIN_EXE_orbit"))
        .args(["--t-end", "1", "--params", "no/such.toml"])
        .output()
        .unwrap();
    assert_refused("missing params", &o, 1, &["no/such.toml", "No such file"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(stderr.matches("No such file").count(), 1, "{stderr}");
}

#[test]
fn a_run_too_big_for_memory_is_refused_and_a_long_one_is_announced() {
    let memory = studies::cli::memory_bytes();
    assert!(memory > 1e8, "{memory}");
    // The bound is the machine's memory, exactly.
    assert!(studies::cli::ensure_fits("--n", memory / 8.0, 8.0).is_ok());
    let e = studies::cli::ensure_fits("--n 7", 2.0 * memory / 8.0, 8.0).unwrap_err();
    assert!(format!("{e}").starts_with("--n 7: "), "{e}");
    assert!(studies::cli::ensure_fits("--n", f64::INFINITY, 8.0).is_err());
    // An hour of work is not announced; more is, with the time it will take.
    assert_eq!(studies::cli::warn_if_long("one hour", 3600.0, false), None);
    let w = studies::cli::warn_if_long("fig3 --n 1e6", 1e6 * 0.026, false).unwrap();
    assert!(
        w.contains("fig3 --n 1e6") && w.contains("7.222 h on 1 thread"),
        "{w}"
    );
}
