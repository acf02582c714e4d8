//! The one-command report (`report`): the studies that make the paper's figures, each
//! run as a child process of its sibling binary with the same parameters, then
//! `paper/report.md`, each figure beside the paper's caption with one line of what ours
//! shows (read from the study's HDF5 output), and the claims table.
//!
//! The studies run one after the other ([`steps`]); a failing one stops the report with
//! its name and exit status, before any figure is copied or the page written, so the
//! previous page stays as it was. The page is written atomically.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result};
use store::FileReader;

/// Where the report reads and writes, and with what.
#[derive(Debug, Clone)]
pub struct ReportConfig {
    /// Every study in its quick form (`--quick`, `--cheap` for the claims).
    pub quick: bool,
    /// `--params FILE`, passed on to every study.
    pub params: Option<PathBuf>,
    /// `--set key=value`, passed on to every study.
    pub set: Vec<String>,
    /// `--threads N`, passed on to every study.
    pub threads: Option<usize>,
    /// The claims file (`--claims`).
    pub claims: PathBuf,
    /// A `calibrate_claims` output whose conflicts the claims page lists (`--search`).
    pub search: Option<PathBuf>,
    /// Directory of the studies' HDF5 outputs.
    pub data_dir: PathBuf,
    /// Directory the figures are copied to (the page refers to them relative to itself).
    pub figures_dir: PathBuf,
    /// The page.
    pub report: PathBuf,
}

/// One study of the report: its binary, its arguments (besides the common ones) and the
/// figures it draws (file names beside its output).
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The binary's name.
    pub study: &'static str,
    /// Its own arguments.
    pub args: Vec<String>,
    /// The PNG files it draws beside its output, by name.
    pub figures: Vec<String>,
}

/// The paper's figures the report sets ours beside: the figure's number, the caption
/// (the paper's words, shortened where marked) and the study that draws ours.
pub const FIGURES: &[(u32, &str, &str)] = &[
    (
        3,
        "Bifurcation diagram of the maximum impacting force with enlargements of selected areas.",
        "fig3",
    ),
    (
        4,
        "At left: RED: T̄ = 5. GREEN: T̄ = 10. BLACK: T̄ = 27.5.",
        "fig4",
    ),
    (
        5,
        "Double stable orbits. Applied torque is T/Ta = 14.45. Left: All initial conditions are zero. Right: X(t(0)) = 1",
        "fig5",
    ),
    (6, "Final angular velocity with and without pins.", "fig6"),
    (
        9,
        "Lateral and angular velocity of the rotor with and without the pins.",
        "fig9",
    ),
];

/// The claims page the claims study writes for the report: `claims.md` beside the page
/// in a full run, `claims-quick.md` in the data directory with `--quick`.
pub fn claims_page(cfg: &ReportConfig) -> PathBuf {
    if cfg.quick {
        cfg.data_dir.join("claims-quick.md")
    } else {
        cfg.report.with_file_name("claims.md")
    }
}

/// The output file of `study` in the data directory.
pub fn output_of(cfg: &ReportConfig, study: &str) -> PathBuf {
    cfg.data_dir.join(format!("{study}.h5"))
}

/// The studies of the report, in the order they run (`fig4` reads `fig3`'s sweep).
pub fn steps(cfg: &ReportConfig) -> Vec<Step> {
    let out = |s: &str| output_of(cfg, s).display().to_string();
    let quick = |mut v: Vec<String>| {
        if cfg.quick {
            v.insert(0, "--quick".into());
        }
        v
    };
    let fig = |s: &str| vec![format!("{s}.png")];
    let mut claims = vec![
        "--claims".into(),
        cfg.claims.display().to_string(),
        "--md".into(),
        claims_page(cfg).display().to_string(),
    ];
    if cfg.quick {
        claims.insert(0, "--cheap".into());
    }
    if let Some(s) = &cfg.search {
        claims.extend(["--search".into(), s.display().to_string()]);
    }
    vec![
        Step {
            study: "fig3",
            args: quick(vec![]),
            figures: fig("fig3"),
        },
        Step {
            study: "fig4",
            args: vec!["--from".into(), out("fig3")],
            figures: vec!["fig4.png".into(), "fig4_orbits.png".into()],
        },
        Step {
            study: "fig5",
            args: vec![],
            figures: fig("fig5"),
        },
        Step {
            study: "fig6",
            args: quick(vec![]),
            figures: fig("fig6"),
        },
        Step {
            study: "fig9",
            args: vec![],
            figures: fig("fig9"),
        },
        Step {
            study: "claims",
            args: claims,
            figures: vec![],
        },
    ]
}

/// The arguments every study gets: the parameters, the thread count, no progress bars.
fn common_args(cfg: &ReportConfig) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(p) = &cfg.params {
        v.extend(["--params".into(), p.display().to_string()]);
    }
    for s in &cfg.set {
        v.extend(["--set".into(), s.clone()]);
    }
    if let Some(t) = cfg.threads {
        v.extend(["--threads".into(), t.to_string()]);
    }
    v.push("--no-progress".into());
    v
}

/// Runs `step` as a child process of the binary of that name in `bin_dir`, its output
/// to the data directory; returns its wall-clock seconds. A status other than 0 (and,
/// for `claims`, 2: a required claim fails, the table is still written) is an error
/// naming the study, its status and the last line of its standard error.
pub fn run_step(bin_dir: &Path, cfg: &ReportConfig, step: &Step) -> Result<f64> {
    let program = bin_dir.join(format!("{}{}", step.study, std::env::consts::EXE_SUFFIX));
    let started = Instant::now();
    let out = Command::new(&program)
        .args(&step.args)
        .args(common_args(cfg))
        .arg("--out")
        .arg(output_of(cfg, step.study))
        .output()
        .with_context(|| format!("{}: cannot start {}", step.study, program.display()))?;
    let seconds = started.elapsed().as_secs_f64();
    let ok = out.status.success() || (step.study == "claims" && out.status.code() == Some(2));
    if !ok {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let last = stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("no message");
        let last = last.strip_prefix("error: ").unwrap_or(last);
        let status = out.status.code().map_or_else(
            || "killed by a signal".to_string(),
            |c| format!("exit status {c}"),
        );
        anyhow::bail!("{} failed ({status}): {last}", step.study);
    }
    Ok(seconds)
}

fn attr_f64(f: &FileReader, path: &str, name: &str) -> Result<f64> {
    f.attr_f64(path, name)
        .with_context(|| format!("{}: {path} attribute {name}", f.path().display()))
}

fn attr_str(f: &FileReader, path: &str, name: &str) -> Result<String> {
    f.attr_str(path, name)
        .with_context(|| format!("{}: {path} attribute {name}", f.path().display()))
}

fn open(cfg: &ReportConfig, study: &str) -> Result<FileReader> {
    let path = output_of(cfg, study);
    FileReader::open(&path).with_context(|| format!("reading {}", path.display()))
}

/// A torque ratio as the page shows it (NaN: none).
fn ratio(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2}")
    } else {
        "none".into()
    }
}

/// One line of what our figure `study` shows, read from its output.
pub fn summary(cfg: &ReportConfig, study: &str) -> Result<String> {
    let f = open(cfg, study)?;
    Ok(match study {
        "fig3" => {
            let status = f.read_i64("/sweep/status")?.data;
            let settled = status.iter().filter(|&&s| s == 1).count();
            format!(
                "{} runs from rest ({settled} settled): first contact at T/Ta {}, last at {}; steady impacts from {} to {}.",
                status.len(),
                ratio(attr_f64(&f, "/", "contact_first_torque_ratio")?),
                ratio(attr_f64(&f, "/", "contact_last_torque_ratio")?),
                ratio(attr_f64(&f, "/", "impacts_first_torque_ratio")?),
                ratio(attr_f64(&f, "/", "impacts_last_torque_ratio")?),
            )
        }
        "fig4" => {
            let points = f.read_f64("/impacts/points")?.shape[0];
            let torques = f.read_f64("/orbits/torque_ratio")?.data;
            let mut orbits = Vec::new();
            for (i, r) in torques.iter().enumerate() {
                let label = attr_str(&f, &format!("/orbits/{i}"), "signature_label")?;
                orbits.push(format!("{r}: {label}"));
            }
            format!(
                "{points} steady impact points of the Figure 3 sweep; the orbits at T/Ta {}.",
                orbits.join("; ")
            )
        }
        "fig5" => {
            let r = f
                .parameters(store::schema::MODEL_PARAMETERS_GROUP)?
                .into_iter()
                .find(|p| p.key == "torque_ratio")
                .and_then(|p| p.value.as_f64())
                .context("fig5: no torque_ratio among the model parameters")?;
            format!(
                "At T/Ta {r}: from rest {}; from u(0) = {} {}.",
                attr_str(&f, "/rest", "signature_label")?,
                attr_f64(&f, "/displaced", "u0")?,
                attr_str(&f, "/displaced", "signature_label")?,
            )
        }
        "fig6" => {
            let torques = f.read_f64("/torque_ratio")?.data;
            let matches = f.read_i64("/pinned_matches_free")?.data;
            let pinned = f.read_f64("/pinned/mean_speed")?.data;
            let free = f.read_f64("/free/mean_speed")?.data;
            let faster = pinned.iter().zip(&free).filter(|(p, q)| p > q).count();
            format!(
                "{} torque values over T/Ta {}-{}: the pinned rotor ends impactless at the free rotor's speed at {}, faster than the free rotor at {faster}.",
                torques.len(),
                ratio(torques.first().copied().unwrap_or(f64::NAN)),
                ratio(torques.last().copied().unwrap_or(f64::NAN)),
                matches.iter().filter(|&&m| m == 1).count(),
            )
        }
        "fig9" => {
            let mut runs = Vec::new();
            for (g, name) in [
                ("pinned", "pins"),
                ("ring_only", "ring alone"),
                ("free", "no bearing"),
            ] {
                let g = format!("/{g}");
                runs.push(format!(
                    "{name} {} impacts, speed {:.4}",
                    f.attr_i64(&g, "impacts")?,
                    attr_f64(&f, &g, "late_mean_speed")?
                ));
            }
            format!(
                "Run-ups from rest at T/Ta {} (speeds: mean over the last quarter; critical 1): {}.",
                attr_f64(&f, "/", "torque_ratio")?,
                runs.join("; ")
            )
        }
        other => anyhow::bail!("no summary of study {other}"),
    })
}

/// The path of `target` relative to the directory of `page`, `/`-separated, when
/// `target` lies under it; else `target` as given.
pub fn relative_to_page(page: &Path, target: &Path) -> String {
    let dir = page.parent().unwrap_or(Path::new(""));
    let rel = target.strip_prefix(dir).unwrap_or(target);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

/// The page: the paper's captions, our figures and one line each, then the claims table
/// (`claims`, the claims study's Markdown page, its heading dropped). `timings` are the
/// studies' wall-clock seconds, in the order of [`steps`].
pub fn page(cfg: &ReportConfig, claims: &str, timings: &[(String, f64)]) -> Result<String> {
    let mut s = String::from("# The paper's figures, reproduced\n\n");
    s.push_str(
        "Made by `cargo run --release -p studies --bin report`, which runs the studies below \
         one after the other and writes this page; the measurements behind each figure are \
         in [`reproduction.md`](reproduction.md).",
    );
    let source = open(cfg, "fig3")?
        .parameters(store::schema::MODEL_PARAMETERS_GROUP)?
        .into_iter()
        .find(|p| p.key == "params_source")
        .and_then(|p| p.value.as_str().map(str::to_string))
        .context("fig3: no params_source among the model parameters")?;
    s.push_str(&format!(" Parameters: `{source}`"));
    if !cfg.set.is_empty() {
        s.push_str(&format!(" with `--set {}`", cfg.set.join(" --set ")));
    }
    s.push_str(".\n");
    if cfg.quick {
        s.push_str(
            "\n**Quick run** (`report --quick`): every study ran in its quick form (coarse \
             grids, the cheap claims only); the figures and numbers below are from those \
             runs, not the paper-scale ones.\n",
        );
    }
    let times: Vec<String> = timings
        .iter()
        .map(|(n, t)| format!("{n} {t:.1} s"))
        .collect();
    s.push_str(&format!("\nStudies run: {}.\n", times.join(", ")));
    let all = steps(cfg);
    for (number, caption, study) in FIGURES {
        s.push_str(&format!(
            "\n## Figure {number}\n\n> Figure {number}: \"{caption}\" (paper)\n\n"
        ));
        let step = all
            .iter()
            .find(|st| st.study == *study)
            .with_context(|| format!("no study {study} in the report"))?;
        for png in &step.figures {
            let target = cfg.figures_dir.join(png);
            s.push_str(&format!(
                "![Ours, `{study}`]({})\n\n",
                relative_to_page(&cfg.report, &target)
            ));
        }
        s.push_str(&format!("Ours (`{study}`): {}\n", summary(cfg, study)?));
    }
    s.push_str("\n## The claims\n\n");
    let body = claims
        .lines()
        .skip_while(|l| !l.starts_with("| claim"))
        .take_while(|l| !l.starts_with("## "))
        .collect::<Vec<_>>()
        .join("\n");
    anyhow::ensure!(
        !body.trim().is_empty(),
        "the claims page holds no table (a line starting `| claim`)"
    );
    s.push_str(&format!(
        "The claims of `{}`, as the `claims` study checks them (the rules in \
         [`claims.md`](claims.md)):\n\n{}\n",
        cfg.claims.display(),
        body.trim_end()
    ));
    Ok(s)
}

/// Runs every study of [`steps`] (one line of progress each on standard output), copies
/// their figures to the figures directory and writes the page atomically. Nothing is
/// copied or written when a study fails.
pub fn run(cfg: &ReportConfig, bin_dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(&cfg.data_dir)
        .with_context(|| format!("creating {}", cfg.data_dir.display()))?;
    let mut timings = Vec::new();
    let all = steps(cfg);
    for step in &all {
        let seconds = run_step(bin_dir, cfg, step)?;
        println!("report: {:<7} {seconds:7.1} s", step.study);
        timings.push((step.study.to_string(), seconds));
    }
    let claims_md = claims_page(cfg);
    let claims = std::fs::read_to_string(&claims_md)
        .with_context(|| format!("reading {}", claims_md.display()))?;
    let text = page(cfg, &claims, &timings)?;
    std::fs::create_dir_all(&cfg.figures_dir)
        .with_context(|| format!("creating {}", cfg.figures_dir.display()))?;
    for step in &all {
        for png in &step.figures {
            let from = cfg.data_dir.join(png);
            let to = cfg.figures_dir.join(png);
            let bytes =
                std::fs::read(&from).with_context(|| format!("reading {}", from.display()))?;
            crate::cli::write_atomically(&to, &bytes)?;
        }
    }
    crate::cli::write_atomically(&cfg.report, text.as_bytes())?;
    Ok(cfg.report.clone())
}
