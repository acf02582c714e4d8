//! The `claims` and `calibrate_claims` binaries as a user runs them: the table in HDF5
//! and Markdown, exit status 2 when a required claim fails, the calibration's files, and
//! one-line refusals that write nothing. The checks and the fit are tested in
//! `crates/rotor/tests/claims.rs`.

mod common;

use common::{assert_nothing_written, assert_refused, assert_schema, bin, run_ok, study, text};
use model::Params;
use store::FileReader;

/// Two cheap claims, one that holds on calibrated.toml and one that cannot (a lemon
/// settles at 14.45 from u(0) = 1, so "whirl" fails), the second `required` or not.
fn two(required: bool) -> String {
    let claim = |id: &str, required: bool, expect: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\nwords = \"the disk impacts only in two pins\"\nsource = \"Fig. 5\"\npaper = \"{expect}\"\nrequired = {required}\ncost = \"cheap\"\ncheck = {{ kind = \"signature\", torque_ratio = 14.45, u0 = 1.0, expect = \"{expect}\" }}\n"
        )
    };
    claim("lemon", true, "lemon") + &claim("whirl", required, "whirl")
}

#[test]
fn claims_writes_the_table_and_fails_on_a_required_claim() {
    let dir = tempfile::tempdir().unwrap();
    for (required, status) in [("false", 0), ("true", 2)] {
        let file = dir.path().join(format!("claims-{required}.toml"));
        std::fs::write(&file, two(required == "true")).unwrap();
        let (h5, md) = (
            dir.path().join(format!("c-{required}.h5")),
            dir.path().join(format!("c-{required}.md")),
        );
        let out = study(bin("claims"))
            .arg("--claims")
            .arg(&file)
            .arg("--out")
            .arg(&h5)
            .arg("--md")
            .arg(&md)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(status), "{}", text(&out));
        assert_schema("claims", &h5, &[]);
        let f = FileReader::open(&h5).unwrap();
        assert_eq!(f.read_i64("/claims/holds").unwrap().data, vec![1, 0]);
        assert_eq!(
            f.read_i64("/claims/required").unwrap().data,
            vec![1, i64::from(required == "true")]
        );
        let page = std::fs::read_to_string(&md).unwrap();
        assert!(
            page.contains("| `lemon` |")
                && page.contains("**holds**")
                && page.contains("**fails**"),
            "{page}"
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.contains("lemon") && stdout.contains("ours:"),
            "{stdout}"
        );
        if status == 2 {
            assert!(String::from_utf8_lossy(&out.stderr).contains("required claims fail: whirl"));
        }
    }
}

#[test]
fn claims_refuses_bad_files_and_options_writing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        two(true).replace("expect = \"whirl\" }", "expect = \"square\" }"),
    )
    .unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let h5 = out_dir.join("c.h5");
    let cases: [(&str, Vec<String>, Vec<&str>); 3] = [
        (
            "bad orbit type",
            vec!["--claims".into(), bad.display().to_string()],
            vec!["\"square\" is not an orbit type"],
        ),
        (
            "missing file",
            vec!["--claims".into(), "no/such.toml".into()],
            vec!["cannot read claims file no/such.toml"],
        ),
        (
            "unknown id",
            vec!["--only".into(), "nosuch".into()],
            vec!["--only: no claim \"nosuch\""],
        ),
    ];
    for (what, args, needles) in cases {
        let out = study(bin("claims"))
            .args(&args)
            .arg("--out")
            .arg(&h5)
            .output()
            .unwrap();
        assert_refused(what, &out, 1, &needles);
        assert_nothing_written(what, &out_dir);
    }
}

#[test]
fn calibrate_claims_quick_writes_every_evaluation_and_a_parameter_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("two.toml");
    std::fs::write(&file, two(false)).unwrap();
    let (h5, toml) = (dir.path().join("cc.h5"), dir.path().join("cc.toml"));
    let out = run_ok(
        study(bin("calibrate_claims"))
            .args(["--quick", "--free", "zeta,mu", "--claims"])
            .arg(&file)
            .arg("--out")
            .arg(&h5)
            .arg("--params-out")
            .arg(&toml),
    );
    assert_schema("calibrate_claims", &h5, &[]);
    let f = FileReader::open(&h5).unwrap();
    let values = f.read_f64("/evaluations/values").unwrap();
    // --quick: 6 global points, then one Nelder-Mead run of 3 iterations.
    assert_eq!(values.shape[1], 2);
    assert!(values.shape[0] > 6, "{:?}", values.shape);
    let stage = f.read_i64("/evaluations/stage").unwrap().data;
    assert_eq!(stage.iter().filter(|&&s| s == 0).count(), 6);
    // The parameter file reads back, and its free values are the best evaluation's.
    let p = Params::from_toml_file(&toml).unwrap();
    let best = f.read_i64("/best/index").unwrap().data[0] as usize;
    assert_eq!(
        [p.zeta, p.mu],
        [values.data[2 * best], values.data[2 * best + 1]]
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("conflict"));
    // The journal is gone once the file is written.
    assert!(!dir.path().join("cc.h5.journal").exists());
}

#[test]
fn calibrate_claims_refuses_bad_ranges_and_budgets_writing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "unknown claim required",
            "--require fig5-star",
            &["--require fig5-star: no such claim", "fig5-star-from-rest"],
        ),
        (
            "reversed range",
            "--range-of mu=0.4:0.1",
            &["--range-of mu", "lo must be less than hi"],
        ),
        (
            "range the model refuses",
            "--range-of mu=-0.5:0.1",
            &["mu = -0.5 is refused"],
        ),
        (
            "range of a key not free",
            "--free zeta --range-of mu=0:0.1",
            &["mu is not free"],
        ),
        ("unknown key", "--free rho", &["cannot fit \"rho\""]),
        (
            "zero budget",
            "--budget 0",
            &["--budget must be a positive number of CPU seconds, got 0"],
        ),
    ];
    for (what, args, needles) in cases {
        let out = study(bin("calibrate_claims"))
            .args(args.split_whitespace())
            .arg("--out")
            .arg(out_dir.join("cc.h5"))
            .arg("--params-out")
            .arg(out_dir.join("cc.toml"))
            .output()
            .unwrap();
        assert_refused(what, &out, 1, needles);
        assert_nothing_written(what, &out_dir);
    }
}

/// Three cheap claims on the signature at 14.45: from u(0) = 1 a lemon, or a whirl, and
/// from rest a star; none required, so the search's pairs depend on the sets it meets.
fn three() -> String {
    let claim = |id: &str, u0: f64, expect: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\nwords = \"the disk impacts\"\nsource = \"Fig. 5\"\npaper = \"{expect}\"\nrequired = false\ncost = \"cheap\"\ncheck = {{ kind = \"signature\", torque_ratio = 14.45, u0 = {u0}, expect = \"{expect}\" }}\n"
        )
    };
    claim("lemon", 1.0, "lemon") + &claim("whirl", 1.0, "whirl") + &claim("star", 0.0, "star")
}

#[test]
fn claims_search_lists_the_conflicts_the_evaluations_imply() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("three.toml");
    std::fs::write(&file, three()).unwrap();
    let (search, toml) = (dir.path().join("cc.h5"), dir.path().join("cc.toml"));
    run_ok(
        study(bin("calibrate_claims"))
            .args(["--quick", "--free", "zeta,mu", "--claims"])
            .arg(&file)
            .arg("--out")
            .arg(&search)
            .arg("--params-out")
            .arg(&toml),
    );
    // The oracle: the definition of a conflict on the file's evaluations. A claim holds
    // for a set not rejected whose margin is >= 0; two conflict when each holds for some
    // set and no set makes both hold.
    let f = FileReader::open(&search).unwrap();
    let margins = f.read_f64("/evaluations/margins").unwrap();
    let rejected = f.read_i64("/evaluations/rejected").unwrap().data;
    let ids: Vec<String> = f
        .attr_str("/evaluations/margins", "columns")
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let (n, m) = (rejected.len(), ids.len());
    assert_eq!(margins.shape, vec![n, m]);
    let holds = |i: usize, k: usize| rejected[i] == 0 && margins.data[i * m + k] >= 0.0;
    let mut expected = Vec::new();
    for a in 0..m {
        for b in a + 1..m {
            let some = |k: usize| (0..n).any(|i| holds(i, k));
            if some(a) && some(b) && !(0..n).any(|i| holds(i, a) && holds(i, b)) {
                expected.push(format!("- `{}` and `{}`", ids[a], ids[b]));
            }
        }
    }
    let md = dir.path().join("claims.md");
    let out = study(bin("claims"))
        .arg("--claims")
        .arg(&file)
        .arg("--out")
        .arg(dir.path().join("claims.h5"))
        .arg("--md")
        .arg(&md)
        .arg("--search")
        .arg(&search)
        .output()
        .unwrap();
    assert!(matches!(out.status.code(), Some(0 | 2)), "{}", text(&out));
    let page = std::fs::read_to_string(&md).unwrap();
    let section = page
        .split_once("## Conflicts found by the search")
        .unwrap_or_else(|| panic!("no conflicts section: {page}"))
        .1;
    let listed: Vec<&str> = section.lines().filter(|l| l.starts_with("- `")).collect();
    assert_eq!(listed, expected, "{section}");
    if expected.is_empty() {
        assert!(section.contains("No two claims conflict"), "{section}");
    }
    // The search's size and how many sets satisfy each claim.
    assert!(
        section.contains(&format!("{n} evaluations"))
            && section.contains("seed 1")
            && section.contains("zeta=[")
            && section.contains("mu=[")
            && section.contains("--bin calibrate_claims -- --quick --free zeta,mu"),
        "{section}"
    );
    for (k, id) in ids.iter().enumerate() {
        let count = (0..n).filter(|&i| holds(i, k)).count();
        let row = format!("| `{id}` | no | {count} of {n} |");
        assert!(section.contains(&row), "{row:?} missing: {section}");
    }
    // Without --search the page says where the conflicts are recorded.
    let plain = dir.path().join("plain.md");
    let out = study(bin("claims"))
        .arg("--claims")
        .arg(&file)
        .args(["--only", "lemon", "--out"])
        .arg(dir.path().join("plain.h5"))
        .arg("--md")
        .arg(&plain)
        .output()
        .unwrap();
    assert!(matches!(out.status.code(), Some(0 | 2)), "{}", text(&out));
    let page = std::fs::read_to_string(&plain).unwrap();
    assert!(
        page.contains("## Conflicts found by the search")
            && page.contains("root attribute `conflicts`")
            && page.contains("claims --search FILE.h5"),
        "{page}"
    );
}

#[test]
fn claims_refuses_a_search_file_that_is_not_a_calibration() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("two.toml");
    std::fs::write(&file, two(false)).unwrap();
    // A claims output is an HDF5 file of the workbench, but not a calibrate_claims one.
    let other = dir.path().join("claims.h5");
    let out = study(bin("claims"))
        .arg("--claims")
        .arg(&file)
        .args(["--only", "lemon", "--out"])
        .arg(&other)
        .arg("--md")
        .arg(dir.path().join("first.md"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    for (what, search) in [
        ("not a calibration", other.clone()),
        ("missing file", dir.path().join("no-such.h5")),
    ] {
        let out = study(bin("claims"))
            .arg("--claims")
            .arg(&file)
            .arg("--out")
            .arg(out_dir.join("c.h5"))
            .arg("--md")
            .arg(out_dir.join("c.md"))
            .arg("--search")
            .arg(&search)
            .output()
            .unwrap();
        assert_refused(what, &out, 1, &["--search", &search.display().to_string()]);
        assert_nothing_written(what, &out_dir);
    }
    let out = study(bin("claims"))
        .arg("--claims")
        .arg(&file)
        .arg("--out")
        .arg(out_dir.join("c.h5"))
        .arg("--md")
        .arg(out_dir.join("c.md"))
        .arg("--search")
        .arg(&other)
        .output()
        .unwrap();
    assert_refused(
        "not a calibration",
        &out,
        1,
        &["not a calibrate_claims output"],
    );
}
