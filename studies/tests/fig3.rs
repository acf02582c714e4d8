//! The fig3 sweep as a user runs it: deterministic for any thread count, resumable after
//! an interruption, reproducing the committed quick reference, refusing bad parameters.

mod common;

use std::path::Path;
use std::process::Command;

use rotor::signature::OrbitKind;
use store::FileReader;
use studies::fig3;

use common::{run_ok, text, workspace_root};

fn fig3_bin() -> Command {
    common::study(env!("CARGO_BIN_EXE_fig3"))
}

/// Every dataset of two files, bit for bit.
fn assert_same_datasets(a: &Path, b: &Path) {
    let (ra, rb) = (FileReader::open(a).unwrap(), FileReader::open(b).unwrap());
    assert!(ra.datasets().unwrap().len() > 5, "too few datasets");
    assert_eq!(ra.dataset_difference(&rb).unwrap(), None);
}

/// Six torque values, with impacts in the transient and a mix of steady regimes.
fn small_sweep(out: &Path) -> Command {
    let mut c = fig3_bin();
    c.args([
        "--params",
        "data/params/baseline.toml",
        "--range",
        "4:10",
        "--n",
        "6",
        "--no-plot",
        "--out",
    ])
    .arg(out);
    c
}

#[test]
fn output_is_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("one.h5"), dir.path().join("two.h5"));
    run_ok(small_sweep(&a).args(["--threads", "1"]));
    run_ok(small_sweep(&b).args(["--threads", "2"]));
    assert_same_datasets(&a, &b);
}

#[test]
fn an_interrupted_sweep_resumes_from_its_journal() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, resumed) = (dir.path().join("whole.h5"), dir.path().join("resumed.h5"));
    run_ok(&mut small_sweep(&whole));
    // Interrupt after two points: an error, a journal, and no output file.
    let out = small_sweep(&resumed)
        .args(["--stop-after", "2", "--threads", "1"])
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "the interrupted run must fail: {}",
        text(&out)
    );
    let journal = dir.path().join("resumed.h5.journal");
    assert!(journal.exists(), "the journal must stay for the resume");
    assert!(
        !resumed.exists(),
        "nothing may be written under the final name"
    );
    // Resume: the two journaled points are not recomputed, and the result is the same.
    let out = run_ok(&mut small_sweep(&resumed));
    assert!(
        text(&out).contains("resuming, 2 of 6 points"),
        "{}",
        text(&out)
    );
    assert!(
        !journal.exists(),
        "the journal is removed once the output is written"
    );
    assert_same_datasets(&whole, &resumed);
}

#[test]
fn a_journal_from_another_sweep_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("s.h5");
    let _ = small_sweep(&out_path)
        .args(["--stop-after", "1"])
        .output()
        .unwrap();
    let out = small_sweep(&out_path)
        .args(["--set", "mu=0.2"])
        .output()
        .unwrap();
    common::assert_refused(
        "another sweep's journal",
        &out,
        1,
        &["belongs to a different sweep"],
    );
}

/// `fig3 --quick` on the baseline into `out`, with `extra` options.
fn quick_sweep(out: &Path, extra: &[&str]) {
    run_ok(
        fig3_bin()
            .args([
                "--quick",
                "--no-plot",
                "--no-progress",
                "--params",
                "data/params/baseline.toml",
            ])
            .args(extra)
            .arg("--out")
            .arg(out),
    );
}

fn reference() -> std::path::PathBuf {
    workspace_root().join("data/reference/fig3-quick.h5")
}

/// CI's reproducibility check: `fig3 --quick` against the committed reference, every
/// dataset. On the platform the reference was made on (`fig3::platform`: architecture,
/// C library and its version, FMA/AVX2) bit for bit; on another, within the tolerances
/// of `fig3::Tolerances` (derived from the sweep's `rtol`, stated there). Either way the
/// new file also passes the cross-machine comparison, and the check says which it made.
#[test]
fn quick_sweep_reproduces_the_committed_reference() {
    let dir = tempfile::tempdir().unwrap();
    let new = dir.path().join("fig3-quick.h5");
    quick_sweep(&new, &[]);
    let tol = fig3::Tolerances::default();
    let (how, diffs) = fig3::compare_files(&reference(), &new, &tol).expect("files readable");
    println!("compared with the reference: {how:?}");
    assert!(
        diffs.is_empty(),
        "fig3 --quick differs from data/reference/fig3-quick.h5 ({how:?}) in {} place(s):\n  {}\n\
         If the change is intended, regenerate the reference:\n  \
         cargo run --release -p studies --bin fig3 -- --quick --no-plot --params data/params/baseline.toml --out data/reference/fig3-quick.h5",
        diffs.len(),
        diffs.join("\n  ")
    );
    let r = FileReader::open(&new).unwrap();
    assert_eq!(r.datasets().unwrap().len(), 18, "{:?}", r.datasets());
    assert_eq!(
        r.attr_str("/", fig3::PLATFORM_ATTR).unwrap(),
        fig3::platform()
    );
    let (a, b) = (fig3::read(&reference()).unwrap(), fig3::read(&new).unwrap());
    let across = fig3::compare_across_machines(&a, &b, &tol);
    assert!(across.is_empty(), "{across:?}");
}

/// The cross-machine comparison against a stand-in for another machine: the same sweep
/// with `zeta` one ulp larger, a change of the size of a rounding difference. Bit for
/// bit the files differ (the comparison would fail it on one machine); within the
/// cross-machine tolerances they agree.
#[test]
fn a_rounding_size_change_passes_across_machines_only() {
    let dir = tempfile::tempdir().unwrap();
    let new = dir.path().join("fig3-quick-ulp.h5");
    quick_sweep(&new, &["--set", "zeta=0.010000000000000002"]);
    let r = FileReader::open(&new).unwrap();
    let bits = FileReader::open(reference())
        .unwrap()
        .dataset_difference(&r)
        .unwrap();
    assert!(bits.is_some(), "one ulp of zeta changed no bit");
    let (a, b) = (fig3::read(&reference()).unwrap(), fig3::read(&new).unwrap());
    let d = fig3::compare_across_machines(&a, &b, &fig3::Tolerances::default());
    assert!(d.is_empty(), "{d:#?}");
}

/// The comparisons report a changed run readably: bit for bit any change; across
/// machines a smooth run's speed beyond `10^3 rtol`, a touched run's flag, an impact out
/// of its run's bounds, and nothing for a scattered chaotic run.
#[test]
fn comparison_reports_what_differs() {
    let reference = fig3::read(&workspace_root().join("data/reference/fig3-quick.h5")).unwrap();
    let tol = fig3::Tolerances::default();
    assert!(fig3::compare_across_machines(&reference, &reference, &tol).is_empty());
    let smooth = reference
        .points
        .iter()
        .position(|p| !p.touched)
        .expect("a run that never touches");
    let busy = reference
        .points
        .iter()
        .position(|p| p.impacts.len() > 10)
        .expect("a run with impacts");
    let mut changed = reference.clone();
    changed.points[smooth].mean_speed *= 1.0 + 2e-6;
    changed.points[busy].impacts[3].force = -1.0;
    let diffs = fig3::compare_across_machines(&reference, &changed, &tol);
    assert_eq!(diffs.len(), 2, "{diffs:#?}");
    assert!(diffs[0].contains("smooth run: mean speed"), "{diffs:?}");
    assert!(diffs[1].contains("impact out of bounds"), "{diffs:?}");
    // Within tolerance, or a touched run's scatter: no difference.
    let mut close = reference.clone();
    close.points[smooth].mean_speed *= 1.0 + 5e-7;
    close.points[busy].mean_speed *= 1.2;
    close.points[busy].impacts.truncate(5);
    assert!(fig3::compare_across_machines(&reference, &close, &tol).is_empty());
    let mut touched = reference.clone();
    touched.points[smooth].touched = true;
    let diffs = fig3::compare_across_machines(&reference, &touched, &tol);
    assert!(
        diffs.len() == 1 && diffs[0].contains("touched the bearing"),
        "{diffs:?}"
    );
}

/// `--regimes` classifies each run: at T/Ta = 3 (baseline) the steady impacting motion is
/// chaotic by both the Lyapunov spectrum and the 0-1 test, and the figure can be coloured
/// by regime.
#[test]
fn regimes_are_recorded_per_torque_value() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("regimes.h5");
    let mut cmd = fig3_bin();
    cmd.args([
        "--params",
        "data/params/baseline.toml",
        "--range",
        "3:10",
        "--n",
        "2",
        "--regimes",
        "--colour",
        "regime",
        "--out",
    ])
    .arg(&out);
    run_ok(&mut cmd);
    assert!(
        dir.path().join("regimes.png").exists(),
        "the regime-coloured figure is drawn"
    );
    let r = FileReader::open(&out).unwrap();
    let codes = r.read_i64("/sweep/regime").unwrap().data;
    let largest = r.read_f64("/sweep/largest_exponent").unwrap().data;
    let k = r.read_f64("/sweep/zero_one_k").unwrap().data;
    assert_eq!(codes.len(), 2);
    assert_eq!(
        codes[0], 3,
        "T/Ta = 3 should be chaotic: codes {codes:?}, exponents {largest:?}, K {k:?}"
    );
    assert!(
        largest[0] > 0.05 && k[0] > 0.8,
        "largest exponent {} and K {} at T/Ta = 3",
        largest[0],
        k[0]
    );
    // Read back through the library too.
    let s = fig3::read(&out).unwrap();
    assert_eq!(s.points[0].regime.map(|g| g.code), Some(3));
    // The whirl of each run: an enum with its mapping, and the direction the rule gives
    // for the stored ratio (forward at or above 0.05, backward at or below -0.05).
    common::assert_schema("fig3", &out, &[]);
    let whirl = r.read_i64("/sweep/whirl").unwrap().data;
    let ratio = r.read_f64("/sweep/whirl_ratio").unwrap().data;
    assert_eq!(
        r.attr_str("/sweep/whirl", store::schema::ENUM_MAPPING_ATTR)
            .unwrap(),
        "-1=failed,0=none,1=forward,2=backward"
    );
    assert_eq!((whirl.len(), ratio.len()), (2, 2));
    for (w, q) in whirl.iter().zip(&ratio) {
        let rule = if *q >= 0.05 {
            1
        } else if *q <= -0.05 {
            2
        } else {
            0
        };
        assert_eq!(*w, rule, "whirl {whirl:?}, ratios {ratio:?}");
    }
    for (p, (w, q)) in s.points.iter().zip(whirl.iter().zip(&ratio)) {
        let g = p.regime.unwrap();
        assert_eq!((g.whirl, g.whirl_ratio.to_bits()), (*w, q.to_bits()));
    }
}

/// `--zoom auto` (the default) records the three windows it chose from the swept data:
/// those of `fig3::Zoom::auto` on the sweep read back, inside the range, left to right;
/// an explicit `--zoom` is recorded as given.
#[test]
fn the_enlargements_are_chosen_from_the_data_unless_given() {
    let dir = tempfile::tempdir().unwrap();
    let (auto, given) = (dir.path().join("auto.h5"), dir.path().join("given.h5"));
    run_ok(small_sweep(&auto).args(["--threads", "2"]));
    run_ok(small_sweep(&given).args(["--threads", "2", "--zoom", "4:5,6.5:7,9:9.5"]));
    let r = FileReader::open(&auto).unwrap();
    let want = fig3::Zoom::auto(&fig3::read(&auto).unwrap());
    assert_eq!(want.regions.len(), 3);
    assert!(
        want.regions.windows(2).all(|w| w[0].1 <= w[1].0),
        "{want:?}"
    );
    assert!(
        want.regions
            .iter()
            .all(|&(a, b)| a >= 4.0 && b <= 10.0 && b - a > 0.59)
    );
    assert_eq!(r.attr_str("/", "enlargements").unwrap(), want.describe());
    assert!(
        r.attr_str("/", "enlargements_chosen")
            .unwrap()
            .starts_with("auto")
    );
    let r = FileReader::open(&given).unwrap();
    assert_eq!(
        r.attr_str("/", "enlargements").unwrap(),
        "a=4:5,b=6.5:7,c=9:9.5"
    );
    assert_eq!(r.attr_str("/", "enlargements_chosen").unwrap(), "--zoom");
}

/// The orbit signature of each run, stored and drawn: on the calibrated rotor from rest,
/// T/Ta = 14.45 is the paper's lemon (pins 0 and 2 in turn) and T/Ta = 30 clears the pins
/// (an impactless whirl); the file holds `/sweep/signature` with its mapping, the
/// revolutions per period and force levels, and the figure is drawn coloured by
/// signature (the default).
#[test]
fn each_run_has_its_orbit_signature() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("signatures.h5");
    run_ok(
        fig3_bin()
            .args([
                "--params",
                "data/params/calibrated.toml",
                "--range",
                "14.45:30",
                "--n",
                "2",
                "--out",
            ])
            .arg(&out),
    );
    common::assert_schema(
        "fig3",
        &out,
        &[
            "/sweep/regime",
            "/sweep/period",
            "/sweep/largest_exponent",
            "/sweep/zero_one_k",
            "/sweep/whirl",
        ],
    );
    assert!(dir.path().join("signatures.png").exists(), "figure drawn");
    let r = FileReader::open(&out).unwrap();
    let codes = r.read_i64("/sweep/signature").unwrap().data;
    let (lemon, whirl) = (OrbitKind::Lemon.code(), OrbitKind::Whirl.code());
    assert_eq!(codes, vec![lemon, whirl]);
    assert_eq!(
        r.attr_str("/sweep/signature", "kinds").unwrap(),
        "-1=failed,0=whirl,1=lemon,2=star,3=ring_rub,4=periodic,5=irregular"
    );
    let period = r.read_i64("/sweep/signature_period").unwrap().data;
    let levels = r.read_i64("/sweep/force_levels").unwrap().data;
    assert!(period[0] >= 1 && levels[0] >= 1, "{period:?} {levels:?}");
    assert_eq!((period[1], levels[1]), (0, 0), "the whirl has no impacts");
    // The lemon's contacts, read back from the file: pins 0 and 2 only.
    let contact = r.read_i64("/impacts/contact").unwrap().data;
    let offsets = r.read_i64("/impacts/offsets").unwrap().data;
    let mut hit: Vec<i64> = contact[offsets[0] as usize..offsets[1] as usize].to_vec();
    hit.sort_unstable();
    hit.dedup();
    assert_eq!(hit, vec![0, 2]);
}
