//! The claims file, the checks against the paper's numbers, and the calibration against
//! the claims: its objective, its global points, its determinism on one and two threads,
//! its resumption after a stop by the budget, and its refusals.

use std::path::Path;

use model::Params;
use rotor::claims::fit::{ClaimsFit, Plan, Range, Stage};
use rotor::claims::{ClaimSet, ClaimSettings, Cost};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn calibrated() -> Params {
    Params::from_toml_file(&root().join("data/params/calibrated.toml")).unwrap()
}

/// One `[[claim]]` table of a claims file: identifier, whether required, the check.
fn claim(id: &str, required: bool, check: &str) -> String {
    format!(
        "[[claim]]\nid = \"{id}\"\nwords = \"w\"\nsource = \"s\"\npaper = \"p\"\nrequired = {required}\ncost = \"cheap\"\ncheck = {check}\n"
    )
}

fn committed() -> ClaimSet {
    ClaimSet::from_file(&root().join("paper/claims.toml")).unwrap()
}

#[test]
fn the_committed_claims_file_holds_every_claim_the_issue_lists() {
    let set = committed();
    let ids: Vec<&str> = set.claims.iter().map(|c| c.id.as_str()).collect();
    for id in [
        "lower-threshold",
        "upper-threshold",
        "fig5-star-from-rest",
        "fig5-lemon-displaced",
        "two-attractors",
        "chaos-band",
        "chaos-at-10",
        "impactless-after-impacts",
        "fig6-free-speed",
        "period-doubling",
        "fig9-ring-alone",
    ] {
        assert!(ids.contains(&id), "{id} missing from paper/claims.toml");
    }
    // Every claim quotes the paper and says where.
    for c in &set.claims {
        assert!(c.words.len() > 30 && !c.source.is_empty(), "{}", c.id);
    }
    // CI runs the required cheap claims: the required ones are all cheap.
    assert!(
        set.claims
            .iter()
            .filter(|c| c.required)
            .all(|c| c.cost == Cost::Cheap)
    );
}

#[test]
fn a_bad_claims_file_is_refused_naming_the_value() {
    let claim = |check: &str| claim("a", true, check);
    let cases = [
        (claim("{ kind = \"wobble\" }"), "wobble"),
        (
            claim("{ kind = \"signature\", torque_ratio = 14.45, expect = \"square\" }"),
            "\"square\" is not an orbit type",
        ),
        (
            claim("{ kind = \"signature\", torque_ratio = -1.0, expect = \"star\" }"),
            "torque_ratio must be a positive number, got -1",
        ),
        (
            claim("{ kind = \"chaos_band\", range = [11.0, 9.0], n = 5, min_fraction = 0.5 }"),
            "range must be [lo, hi] with 0 < lo < hi, got [11, 9]",
        ),
        (
            claim("{ kind = \"chaos_band\", range = [9.0, 11.0], n = 5, min_fraction = 1.5 }"),
            "min_fraction must be in (0, 1], got 1.5",
        ),
        (
            claim("{ kind = \"upper_threshold\", target = 27.5, rel_tol = 0.02, extra = 1 }"),
            "extra",
        ),
        (
            format!(
                "{}{}",
                claim("{ kind = \"upper_threshold\", target = 27.5, rel_tol = 0.02 }"),
                claim("{ kind = \"upper_threshold\", target = 27.5, rel_tol = 0.02 }")
            ),
            "claim id \"a\" appears twice",
        ),
        (String::new(), "claim"),
    ];
    for (text, needle) in cases {
        let e = ClaimSet::from_toml_str(&text, "test.toml").unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains(needle) && msg.contains("test.toml"),
            "{needle:?} not in {msg:?}"
        );
    }
}

/// The paper's two thresholds (1.5 and 27.5, Sec. 3) hold within 2 % for the committed
/// calibrated parameters, and a set with a doubled eccentricity misses the upper one.
#[test]
fn the_threshold_claims_check_the_papers_numbers() {
    let set = committed();
    let which: Vec<usize> = ["lower-threshold", "upper-threshold"]
        .iter()
        .map(|id| set.claims.iter().position(|c| c.id == *id).unwrap())
        .collect();
    let s = ClaimSettings::default();
    for f in rotor::claims::evaluate(&set, &which, &calibrated(), &s) {
        assert!(f.pass && f.margin > 0.5, "{f:?}");
    }
    let mut p = calibrated();
    p.kappa *= 2.0;
    let f = rotor::claims::evaluate(&set, &which[1..], &p, &s);
    // r_up ~ kappa^-1.2 (calibration.md): about 11.9, far below 27.5.
    let r: f64 = f[0]
        .ours
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(!f[0].pass && (8.0..16.0).contains(&r), "{f:?}");
}

/// A lemon from u(0) = 1 at 14.45 (required) and a star from rest there.
fn fast() -> String {
    let signature = |u0: f64, expect: &str| {
        format!(
            "{{ kind = \"signature\", torque_ratio = 14.45, u0 = {u0:?}, expect = \"{expect}\" }}"
        )
    };
    claim("lemon", true, &signature(1.0, "lemon")) + &claim("star", false, &signature(0.0, "star"))
}

fn fast_fit() -> ClaimsFit {
    let base = calibrated();
    let ranges = ["zeta", "mu"]
        .iter()
        .map(|k| Range::for_claims(k).unwrap())
        .collect();
    let set = ClaimSet::from_toml_str(&fast(), "fast").unwrap();
    ClaimsFit::new(set, base, ranges, ClaimSettings::default()).unwrap()
}

fn plan(budget: f64) -> Plan {
    Plan {
        global: 5,
        starts: 1,
        local_iters: 2,
        step: 0.2,
        seed: 3,
        budget_cpu: budget,
    }
}

#[test]
fn the_objective_weighs_failing_claims_and_pulls_thresholds_to_target() {
    let fit = fast_fit();
    // Both hold: 0. A failing required claim weighs 4, an optional one 1, each by how far
    // it fails, at most 3.
    assert_eq!(fit.objective(&[1.0, 1.0]), 0.0);
    assert_eq!(fit.objective(&[-1.0, 1.0]), 4.0);
    assert_eq!(fit.objective(&[1.0, -1.0]), 1.0);
    assert_eq!(fit.objective(&[-10.0, -0.5]), 12.5);
    assert_eq!(fit.objective(&[f64::NAN, 1.0]), 12.0);
}

#[test]
fn the_global_points_start_at_the_start_set_and_fill_the_box() {
    let fit = fast_fit();
    assert_eq!(fit.global_point(0, 3), fit.start_values());
    let pts: Vec<Vec<f64>> = (1..64).map(|i| fit.global_point(i, 3)).collect();
    for p in &pts {
        for (r, v) in fit.ranges.iter().zip(p) {
            assert!(*v >= r.lo && *v <= r.hi, "{} = {v}", r.key);
        }
    }
    // A low-discrepancy sequence: every quarter of each axis holds 16 +- 2 of 63 points.
    for (k, r) in fit.ranges.iter().enumerate() {
        let (a, b) = if r.log {
            (r.lo.ln(), r.hi.ln())
        } else {
            (r.lo, r.hi)
        };
        for q in 0..4 {
            let n = pts
                .iter()
                .filter(|p| {
                    let x = if r.log { p[k].ln() } else { p[k] };
                    ((x - a) / (b - a) * 4.0).floor() as usize == q
                })
                .count();
            assert!((14..=18).contains(&n), "{}: quarter {q} holds {n}", r.key);
        }
    }
    // Another seed, other points.
    assert_ne!(fit.global_point(1, 3), fit.global_point(1, 4));
}

fn run_in(
    threads: usize,
    dir: &Path,
    name: &str,
    budget: f64,
    fresh: bool,
) -> rotor::claims::fit::FitResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let fit = fast_fit();
    pool.install(|| fit.run(&plan(budget), &dir.join(name), fresh, &()).unwrap())
}

#[test]
fn the_fit_is_the_same_on_one_and_two_threads_and_resumes_after_the_budget() {
    let dir = tempfile::tempdir().unwrap();
    let one = run_in(1, dir.path(), "one.journal", 1e9, true);
    let two = run_in(2, dir.path(), "two.journal", 1e9, true);
    let strip = |r: &rotor::claims::fit::FitResult| {
        r.evaluations
            .iter()
            .map(|e| {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
                (
                    e.stage,
                    bits(&e.values),
                    bits(&e.margins),
                    e.objective.to_bits(),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&one), strip(&two));
    assert_eq!(one.best, two.best);
    assert!(!one.stopped_by_budget);
    assert_eq!(
        one.evaluations
            .iter()
            .filter(|e| e.stage == Stage::Global)
            .count(),
        5
    );
    assert!(one.evaluations.iter().any(|e| e.stage == Stage::Local));
    // A budget of a millisecond stops after the first batch; the rerun resumes from
    // the journal and ends where the uninterrupted run did.
    let cut = run_in(1, dir.path(), "cut.journal", 1e-3, true);
    assert!(cut.stopped_by_budget && cut.evaluations.len() < one.evaluations.len());
    let resumed = run_in(1, dir.path(), "cut.journal", 1e9, false);
    assert_eq!(strip(&resumed), strip(&one));
    assert_eq!(cut.computed, cut.evaluations.len());
    assert_eq!(
        resumed.computed,
        one.evaluations.len() - cut.evaluations.len()
    );
    // A finished run's journal replays whole: both stages, nothing computed again.
    let again = run_in(2, dir.path(), "one.journal", 1e9, false);
    assert_eq!(again.computed, 0);
    assert_eq!(strip(&again), strip(&one));
}

#[test]
fn a_budget_that_runs_out_in_the_first_simplex_stops_the_run_there() {
    // One thread: the first batch of the global stage (4 points), then the budget.
    let dir = tempfile::tempdir().unwrap();
    let cut = run_in(1, dir.path(), "local.journal", 1e-3, true);
    assert!(cut.stopped_by_budget);
    assert_eq!(cut.evaluations.len(), 4);
    // Two threads: one batch holds the fifth point; the budget then runs out at the
    // first evaluation of Nelder-Mead's first simplex, which must stop the run as a
    // stop by the budget (not an error, not a panic) with the five points journaled.
    let local = run_in(2, dir.path(), "local.journal", 1e-3, false);
    assert!(local.stopped_by_budget);
    assert_eq!(local.computed, 1);
    assert_eq!(local.evaluations.len(), 5);
    assert!(local.evaluations.iter().all(|e| e.stage == Stage::Global));
    assert_eq!(local.local_runs.len(), 1);
}

#[test]
fn bad_ranges_and_budgets_are_refused_with_the_value() {
    let base = calibrated();
    let msg = |r: anyhow::Result<Range>| format!("{:#}", r.unwrap_err());
    assert!(
        msg(Range::checked("mu", 0.4, 0.1, false, &base))
            .contains("--range mu=0.4:0.1: need finite ends with lo < hi")
    );
    assert!(msg(Range::checked("zeta", -0.1, 0.1, true, &base)).contains("log coordinates"));
    assert!(msg(Range::checked("mu", -0.5, 0.1, false, &base)).contains("mu = -0.5 is refused"));
    assert!(msg(Range::for_claims("rho")).contains("cannot fit \"rho\""));
    for (budget, needle) in [(0.0, "got 0"), (f64::NAN, "got NaN"), (-5.0, "got -5")] {
        let e = plan(budget).validate().unwrap_err();
        assert!(
            format!("{e}").contains("--budget must be a positive number of CPU seconds")
                && format!("{e}").contains(needle)
        );
    }
    let mut p = plan(10.0);
    p.global = 0;
    assert!(format!("{}", p.validate().unwrap_err()).contains("--global must be at least 1"));
}

/// The paper's two thresholds, each within 2 %.
fn thresholds() -> String {
    claim(
        "lower",
        true,
        "{ kind = \"lower_threshold\", target = 1.5, rel_tol = 0.02 }",
    ) + &claim(
        "upper",
        true,
        "{ kind = \"upper_threshold\", target = 27.5, rel_tol = 0.02 }",
    )
}

/// At a shaft damping far from the start set's (zeta in [0.075, 0.085], where the start
/// set's upper threshold is about 22.7), the global stage's completion of `kappa` and
/// `cq_hat` brings both thresholds within 2 % of the paper's 1.5 and 27.5.
#[test]
fn the_completion_meets_the_papers_thresholds_at_another_damping() {
    let base = calibrated();
    let mut ranges: Vec<Range> = ["kappa", "cq_hat"]
        .iter()
        .map(|k| Range::for_claims(k).unwrap())
        .collect();
    ranges.push(Range::checked("zeta", 0.075, 0.085, true, &base).unwrap());
    let set = ClaimSet::from_toml_str(&thresholds(), "thresholds").unwrap();
    let fit = ClaimsFit::new(set, base.clone(), ranges, ClaimSettings::default()).unwrap();
    assert!(fit.completion.is_some());
    let raw = fit.global_point(1, 3);
    let mut uncompleted = raw.clone();
    uncompleted[..2].copy_from_slice(&fit.start_values()[..2]);
    let before = fit.evaluate(&uncompleted, Stage::Global, 0);
    assert!(
        before.margins[1] < 0.0,
        "upper threshold met without completion: {before:?}"
    );
    let v = fit.global_candidate(1, 3);
    assert_eq!(v[2], raw[2], "zeta is the Halton point's");
    let after = fit.evaluate(&v, Stage::Global, 0);
    assert!(after.margins.iter().all(|&m| m >= 0.0), "{after:?}");
    // The start set itself (index 0) is evaluated as it is.
    assert_eq!(fit.global_candidate(0, 3), fit.start_values());
}
