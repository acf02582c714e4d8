//! The `claims` study's writer: the findings in HDF5, the table on standard output and
//! the Markdown page.

use std::path::Path;

use anyhow::{Context, Result};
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

/// `paper/claims.md`: how it was made, the table, then `conflicts` (the section of
/// [`search_section`], or [`conflicts_pointer`] without a search file).
pub fn markdown_page(loaded: &LoadedParams, claims: &Path, table: &str, conflicts: &str) -> String {
    let set = loaded.source.as_str();
    format!(
        "# The paper's claims, checked\n\n\
         Every claim of `{}` evaluated on `{set}` by\n\
         `cargo run --release -p studies --bin claims`. The rules of each\n\
         check and its margin are in `crates/rotor/src/claims/checks.rs`; the orbit types\n\
         in `crates/rotor/src/signature.rs`.\n\n{table}\n{conflicts}",
        claims.display()
    )
}

/// The heading of the section of `paper/claims.md` on the claims that conflict.
pub const CONFLICTS_HEADING: &str = "## Conflicts found by the search";

/// The section of `paper/claims.md` without a search file: where the conflicts are found
/// and recorded.
pub fn conflicts_pointer() -> String {
    format!(
        "{CONFLICTS_HEADING}\n\n\
         Two claims conflict when each holds for some parameter set evaluated by the\n\
         calibration against the claims and no evaluated set makes both hold\n\
         (`rotor::claims::fit`). `cargo run --release -p studies --bin calibrate_claims`\n\
         prints them and records them in its output (default\n\
         `data/out/calibrate_claims.h5`: the root attribute `conflicts`, every evaluation's\n\
         margins in `/evaluations/margins`); `claims --search FILE.h5` adds them here, with\n\
         the size of the search. The pairs the calibration of `data/params/claims-fit.toml`\n\
         found are stated in [`calibration.md`](calibration.md) (\"Against the claims\").\n"
    )
}

/// What a `calibrate_claims` output records of its search: its size, the claims fitted,
/// how many sets satisfy each, and the pairs that conflict.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    /// Evaluations made.
    pub evaluations: usize,
    /// Evaluations whose set was rejected (out of range or refused by the model).
    pub rejected: usize,
    /// CPU seconds of the search (all threads): the sum over its evaluations, those of
    /// earlier runs it resumed from included.
    pub cpu_seconds: f64,
    /// Whether the search was stopped by its CPU-time budget.
    pub stopped_by_budget: bool,
    /// The free parameters and their ranges, as the file records them (`key=[lo, hi]`,
    /// ` log` for a logarithmic range).
    pub ranges: Vec<String>,
    /// Seed of the search.
    pub seed: i64,
    /// The command that made the file, the program by its name only.
    pub command: String,
    /// Commit of the code that made the file.
    pub git_commit: String,
    /// The fitted claims, in the columns' order of `/evaluations/margins`.
    pub claims: Vec<String>,
    /// For each fitted claim, the evaluated sets (not rejected) where it holds.
    pub holding: Vec<usize>,
    /// The fitted claims required in the search's objective, when the file records them.
    pub required: Option<Vec<String>>,
    /// The pairs of claims that conflict, as the search found them.
    pub conflicts: Vec<(String, String)>,
}

/// The program's name and arguments of a provenance command line: its first word
/// (the program, perhaps shell-quoted) reduced to the file name.
fn command_of(line: &str) -> String {
    let (program, rest) = if let Some(quoted) = line.strip_prefix('\'') {
        match quoted.find('\'') {
            Some(end) => (&quoted[..end], quoted[end + 1..].trim_start()),
            None => (quoted, ""),
        }
    } else {
        line.split_once(' ').unwrap_or((line, ""))
    };
    let name = Path::new(program)
        .file_name()
        .map_or_else(|| program.to_string(), |n| n.to_string_lossy().into_owned());
    if rest.is_empty() {
        name
    } else {
        format!("{name} {rest}")
    }
}

impl Search {
    /// Reads the search from a `calibrate_claims` output; refuses, in one line, a file
    /// that is not one.
    pub fn read(path: &Path) -> Result<Search> {
        let f = store::FileReader::open(path)
            .with_context(|| format!("--search {}: cannot open", path.display()))?;
        let what = || format!("--search {}: not a calibrate_claims output", path.display());
        for name in [
            "/evaluations/margins",
            "/evaluations/rejected",
            "/best/index",
        ] {
            anyhow::ensure!(f.exists(name), "{} (no {name})", what());
        }
        for name in [
            "conflicts",
            "ranges",
            "seed",
            "cpu_seconds",
            "stopped_by_budget",
        ] {
            anyhow::ensure!(
                f.attr("/", name).is_ok(),
                "{} (no root attribute {name})",
                what()
            );
        }
        let margins = f.read_f64("/evaluations/margins").with_context(what)?;
        let rejected = f.read_i64("/evaluations/rejected").with_context(what)?.data;
        // The search's CPU time over every evaluation, including those of earlier runs
        // it resumed from its journal (the root attribute counts the last run only).
        let cpu_seconds: f64 = (f
            .read_f64("/evaluations/cpu_seconds")
            .with_context(what)?
            .data)
            .iter()
            .sum();
        let claims: Vec<String> = f
            .attr_str("/evaluations/margins", "columns")
            .with_context(what)?
            .split(',')
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect();
        let n = rejected.len();
        anyhow::ensure!(
            margins.shape == [n, claims.len()],
            "{} (/evaluations/margins is {:?}, expected [{n}, {}])",
            what(),
            margins.shape,
            claims.len()
        );
        let holding = (0..claims.len())
            .map(|k| {
                (0..n)
                    .filter(|&i| rejected[i] == 0 && margins.data[i * claims.len() + k] >= 0.0)
                    .count()
            })
            .collect();
        let strings = |name: &str| -> Result<Vec<String>> {
            match f.attr("/", name)? {
                store::AttrValue::StrArray(v) => Ok(v),
                store::AttrValue::Str(s) => Ok(vec![s]),
                other => anyhow::bail!(
                    "{} (root attribute {name} is a {}, not strings)",
                    what(),
                    other.type_name()
                ),
            }
        };
        let mut conflicts = Vec::new();
        for pair in strings("conflicts")? {
            let Some((a, b)) = pair.split_once(" x ") else {
                anyhow::bail!("{} (conflict {pair:?} is not `a x b`)", what());
            };
            conflicts.push((a.to_string(), b.to_string()));
        }
        let required = f
            .attr("/", REQUIRED_ATTR)
            .is_ok()
            .then(|| strings(REQUIRED_ATTR));
        Ok(Search {
            evaluations: n,
            rejected: rejected.iter().filter(|&&r| r != 0).count(),
            cpu_seconds,
            stopped_by_budget: f.attr_i64("/", "stopped_by_budget")? != 0,
            ranges: strings("ranges")?,
            seed: f.attr_i64("/", "seed")?,
            command: command_of(
                &f.attr_str("/", store::schema::COMMAND_LINE_ATTR)
                    .unwrap_or_default(),
            ),
            git_commit: f
                .attr_str("/", store::schema::GIT_COMMIT_ATTR)
                .unwrap_or_else(|_| "unknown".into()),
            claims,
            holding,
            required: required.transpose()?,
            conflicts,
        })
    }
}

/// Root attribute of a `calibrate_claims` output: the fitted claims required in the
/// search's objective (those of the claims file and those of `--require`).
pub const REQUIRED_ATTR: &str = "required_claims";

/// The section of `paper/claims.md` from a search (`claims --search FILE`): the size of
/// the search, how many sets satisfy each claim, and the pairs that conflict, one bullet
/// `` - `a` and `b` `` each.
pub fn search_section(s: &Search, file: &Path) -> String {
    let name = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let mut out = format!(
        "{CONFLICTS_HEADING}\n\n\
         Two claims conflict when each holds for some parameter set the calibration against\n\
         the claims evaluated and no evaluated set makes both hold (`rotor::claims::fit`).\n\
         The search of `{name}` (commit {}): {} evaluations ({} rejected), {:.0} CPU s{}, seed {};\n\
         free: {}. Made by (the last command that wrote the file: a search stopped by its budget\n\
         and resumed from its journal shows the resuming command)\n\n\
         ```text\ncargo run --release -p studies --bin {}\n```\n\n\
         | claim | required in the search | sets where it holds |\n|---|---|---|\n",
        s.git_commit,
        s.evaluations,
        s.rejected,
        s.cpu_seconds,
        if s.stopped_by_budget {
            ", stopped by its budget"
        } else {
            ""
        },
        s.seed,
        s.ranges.join(", "),
        s.command.replacen(' ', " -- ", 1),
    );
    for (id, holding) in s.claims.iter().zip(&s.holding) {
        let required = match &s.required {
            Some(r) if r.contains(id) => "yes",
            Some(_) => "no",
            None => "not recorded",
        };
        out.push_str(&format!(
            "| `{id}` | {required} | {holding} of {} |\n",
            s.evaluations
        ));
    }
    out.push('\n');
    if s.conflicts.is_empty() {
        out.push_str(
            "No two claims conflict: any two that each hold for some evaluated set hold together for one.\n",
        );
    } else {
        out.push_str(
            "The claims that conflict (each holds for some evaluated set, never together):\n\n",
        );
        for (a, b) in &s.conflicts {
            out.push_str(&format!("- `{a}` and `{b}`\n"));
        }
    }
    out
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
    let required: Vec<String> = fit
        .fitted
        .iter()
        .filter(|&&i| fit.set.claims[i].required)
        .map(|&i| fit.set.claims[i].id.clone())
        .collect();
    w.set_attr("/", REQUIRED_ATTR, required)?;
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
