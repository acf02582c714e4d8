//! The `claims` study's writer: the findings in HDF5, the table on standard output and
//! the Markdown page.

use std::path::Path;

use anyhow::Result;
use rotor::claims::{ClaimSet, Finding};
use store::FileWriter;

use crate::cli::LoadedParams;

/// `/claims/{margin,holds,required,runs}` and one group `/claims/<id>` per finding.
pub fn write(
    w: &mut FileWriter,
    set: &ClaimSet,
    which: &[usize],
    findings: &[Finding],
) -> Result<()> {
    let n = findings.len();
    let margin: Vec<f64> = findings.iter().map(|f| f.margin).collect();
    w.put(
        "/claims/margin",
        &margin,
        &[n],
        "1",
        "margin of each claim's check (>= 0: holds)",
    )?;
    let ints = |f: &dyn Fn(usize, &Finding) -> i64| -> Vec<i64> {
        which.iter().zip(findings).map(|(&i, x)| f(i, x)).collect()
    };
    let holds = ints(&|_, f| i64::from(f.pass));
    w.put("/claims/holds", &holds, &[n], "1", "1 if the claim holds")?;
    let required = ints(&|i, _| i64::from(set.claims[i].required));
    w.put(
        "/claims/required",
        &required,
        &[n],
        "1",
        "1 if the claim is required",
    )?;
    let runs = ints(&|_, f| f.runs as i64);
    w.put("/claims/runs", &runs, &[n], "1", "runs made by the check")?;
    let ids: Vec<String> = findings.iter().map(|f| f.id.clone()).collect();
    w.set_attr("/claims", "ids", ids)?;
    for (&i, f) in which.iter().zip(findings) {
        let c = &set.claims[i];
        let g = format!("/claims/{}", c.id);
        w.create_group(&g)?;
        for (name, value) in [
            ("words", c.words.as_str()),
            ("source", c.source.as_str()),
            ("paper", c.paper.as_str()),
            ("ours", f.ours.as_str()),
            ("verdict", f.verdict()),
            ("cost", c.cost.name()),
        ] {
            w.set_attr(&g, name, value)?;
        }
        w.set_attr(&g, "check", format!("{:?}", c.check))?;
    }
    Ok(())
}

/// The table on standard output: claim, paper, ours, verdict.
pub fn text_table(set: &ClaimSet, which: &[usize], findings: &[Finding]) -> String {
    let mut out = String::new();
    for (&i, f) in which.iter().zip(findings) {
        let c = &set.claims[i];
        let req = if c.required { "required" } else { "optional" };
        out.push_str(&format!(
            "{:<26} {:<5} {req:<8} paper: {}\n{:26}                ours:  {}\n",
            c.id,
            f.verdict(),
            c.paper,
            "",
            f.ours
        ));
    }
    out
}

/// `paper/claims.md`: how it was made, and the table.
pub fn markdown_page(loaded: &LoadedParams, claims: &Path, table: &str) -> String {
    let set = loaded.source.as_str();
    format!(
        "# The paper's claims, checked\n\n\
         Every claim of `{}` evaluated on `{set}` by\n\
         `cargo run --release -p studies --bin claims`. The rules of each\n\
         check and its margin are in `crates/rotor/src/claims/checks.rs`; the orbit types\n\
         in `crates/rotor/src/signature.rs`.\n\n{table}",
        claims.display()
    )
}

/// Every evaluation of the calibration against the claims, the best sets and the conflicts.
pub fn write_fit(
    w: &mut FileWriter,
    fit: &rotor::claims::fit::ClaimsFit,
    plan: &rotor::claims::fit::Plan,
    r: &rotor::claims::fit::FitResult,
) -> Result<()> {
    let (n, d, c) = (r.evaluations.len(), fit.ranges.len(), fit.fitted.len());
    let e = &r.evaluations;
    let values: Vec<f64> = e.iter().flat_map(|x| x.values.clone()).collect();
    w.put(
        "/evaluations/values",
        &values,
        &[n, d],
        "1",
        "free values of every evaluation",
    )?;
    let keys: Vec<String> = fit.ranges.iter().map(|r| r.key.clone()).collect();
    w.set_attr("/evaluations/values", "columns", keys.join(","))?;
    let margins: Vec<f64> = e.iter().flat_map(|x| x.margins.clone()).collect();
    w.put(
        "/evaluations/margins",
        &margins,
        &[n, c],
        "1",
        "margin of each fitted claim (>= 0: holds; NaN: rejected set)",
    )?;
    let ids: Vec<String> = fit
        .fitted
        .iter()
        .map(|&i| fit.set.claims[i].id.clone())
        .collect();
    w.set_attr("/evaluations/margins", "columns", ids.join(","))?;
    let f = |g: &dyn Fn(&rotor::claims::fit::Evaluation) -> f64| -> Vec<f64> {
        e.iter().map(g).collect()
    };
    w.put(
        "/evaluations/objective",
        &f(&|x| x.objective),
        &[n],
        "1",
        "objective J",
    )?;
    w.put(
        "/evaluations/cpu_seconds",
        &f(&|x| x.cpu_seconds),
        &[n],
        "s",
        "CPU seconds of the evaluation",
    )?;
    let i = |g: &dyn Fn(&rotor::claims::fit::Evaluation) -> i64| -> Vec<i64> {
        e.iter().map(g).collect()
    };
    w.put(
        "/evaluations/stage",
        &i(&|x| x.stage as i64),
        &[n],
        "1",
        "enum 0=global,1=local",
    )?;
    w.put(
        "/evaluations/start",
        &i(&|x| x.start as i64),
        &[n],
        "1",
        "Nelder-Mead run of a local evaluation",
    )?;
    w.put(
        "/evaluations/holding",
        &i(&|x| x.holding as i64),
        &[n],
        "1",
        "fitted claims that hold",
    )?;
    w.put(
        "/evaluations/required_holding",
        &i(&|x| x.required_holding as i64),
        &[n],
        "1",
        "required fitted claims that hold",
    )?;
    w.put(
        "/evaluations/rejected",
        &i(&|x| i64::from(!x.rejected.is_empty())),
        &[n],
        "1",
        "1 if the set was rejected (out of range or refused)",
    )?;
    let best: Vec<i64> = r.best.iter().map(|&b| b as i64).collect();
    w.put(
        "/best/index",
        &best,
        &[best.len()],
        "1",
        "rows of /evaluations of the best distinct sets, best first",
    )?;
    let conflicts: Vec<String> = r
        .conflicts
        .iter()
        .map(|(a, b)| format!("{a} x {b}"))
        .collect();
    w.set_attr("/", "conflicts", conflicts)?;
    let ranges: Vec<String> = fit
        .ranges
        .iter()
        .map(|r| {
            format!(
                "{}=[{}, {}]{}",
                r.key,
                r.lo,
                r.hi,
                if r.log { " log" } else { "" }
            )
        })
        .collect();
    w.set_attr("/", "ranges", ranges)?;
    w.set_attr("/", "seed", plan.seed as i64)?;
    w.set_attr("/", "plan", format!("{plan:?}"))?;
    w.set_attr("/", "stopped_by_budget", i64::from(r.stopped_by_budget))?;
    w.set_attr("/", "cpu_seconds", r.cpu_seconds)?;
    let runs: Vec<String> = r
        .local_runs
        .iter()
        .map(|(k, t)| format!("{k} iterations: {t}"))
        .collect();
    w.set_attr("/", "local_runs", runs)?;
    Ok(())
}

/// The best sets, the claims each satisfies, the conflicts.
pub fn fit_summary(
    fit: &rotor::claims::fit::ClaimsFit,
    r: &rotor::claims::fit::FitResult,
) -> String {
    let mut s = format!(
        "calibrate_claims: {} evaluations, {:.0} CPU s{}\n",
        r.evaluations.len(),
        r.cpu_seconds,
        if r.stopped_by_budget {
            ", STOPPED BY THE BUDGET"
        } else {
            ""
        }
    );
    let required = fit
        .fitted
        .iter()
        .filter(|&&i| fit.set.claims[i].required)
        .count();
    for (rank, &b) in r.best.iter().enumerate() {
        let e = &r.evaluations[b];
        let values: Vec<String> = fit
            .ranges
            .iter()
            .zip(&e.values)
            .map(|(r, v)| format!("{}={v:.6}", r.key))
            .collect();
        s.push_str(&format!(
            "#{} (evaluation {b}): J = {:.4}, required {}/{required}, claims {}/{}: {}\n",
            rank + 1,
            e.objective,
            e.required_holding,
            e.holding,
            fit.fitted.len(),
            values.join(" ")
        ));
        for (k, &i) in fit.fitted.iter().enumerate() {
            let verdict = if e.margins[k] >= 0.0 {
                "holds"
            } else {
                "fails"
            };
            s.push_str(&format!(
                "    {:<26} {verdict}  {}\n",
                fit.set.claims[i].id, e.ours[k]
            ));
        }
    }
    if r.conflicts.is_empty() {
        s.push_str("conflicts: none among the evaluated sets\n");
    } else {
        for (a, b) in &r.conflicts {
            s.push_str(&format!(
                "conflict: {a} and {b} never hold together (each holds for some set)\n"
            ));
        }
    }
    s
}

/// The best set as a parameter file, its fitted values marked and the claims it satisfies listed.
pub fn fit_params_toml(
    fit: &rotor::claims::fit::ClaimsFit,
    p: &model::Params,
    best: &rotor::claims::fit::Evaluation,
    source: &str,
    plan: &rotor::claims::fit::Plan,
) -> String {
    let mut s = format!(
        "# Parameters calibrated against the paper's claims (study `calibrate_claims`, seed {}),\n# from {source}. Objective J = {:.4}; the fitted claims:\n",
        plan.seed, best.objective
    );
    for (k, &i) in fit.fitted.iter().enumerate() {
        let c = &fit.set.claims[i];
        let verdict = if best.margins[k] >= 0.0 {
            "holds"
        } else {
            "fails"
        };
        s.push_str(&format!(
            "#   {} ({}): {verdict}, {}\n",
            c.id,
            if c.required { "required" } else { "optional" },
            best.ours[k]
        ));
    }
    let free: Vec<String> = fit
        .ranges
        .iter()
        .map(|r| format!("{} in [{}, {}]", r.key, r.lo, r.hi))
        .collect();
    s.push_str(&format!("#   free: {}\n\n", free.join(", ")));
    let keys: Vec<&str> = fit.ranges.iter().map(|r| r.key.as_str()).collect();
    s.push_str(&model::params_toml::annotated(p, |k| {
        if keys.contains(&k) { "  # fitted" } else { "" }
    }));
    s
}
