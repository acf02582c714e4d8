//! The `report` binary as a user runs it: `report --quick` runs the figures' studies and
//! writes the page with every figure it refers to, every caption and the claims table; a
//! failing study stops it with one line and leaves the previous page as it was.

mod common;

use common::{bin, run_ok, study, text};
use std::path::Path;

/// One cheap claim (a lemon at 14.45 from u(0) = 1), to keep the claims study short.
const CLAIMS: &str = "[[claim]]\nid = \"lemon\"\nwords = \"the disk impacts only in two pins\"\nsource = \"Fig. 5\"\npaper = \"lemon\"\nrequired = true\ncost = \"cheap\"\ncheck = { kind = \"signature\", torque_ratio = 14.45, u0 = 1.0, expect = \"lemon\" }\n";

/// The report command into `dir`: data in `dir/data`, the page `dir/paper/report.md`.
fn report(dir: &Path, claims: &Path) -> std::process::Command {
    let mut c = study(bin("report"));
    c.arg("--quick")
        .arg("--data-dir")
        .arg(dir.join("data"))
        .arg("--figures")
        .arg(dir.join("paper/figures"))
        .arg("--report")
        .arg(dir.join("paper/report.md"))
        .arg("--claims")
        .arg(claims);
    c
}

/// The targets of the page's images, the lines `![alt](target)`.
fn images(page: &str) -> Vec<String> {
    page.lines()
        .filter(|l| l.starts_with("!["))
        .map(|l| {
            let rest = &l[l.find("](").unwrap() + 2..];
            rest[..rest.find(')').unwrap()].to_string()
        })
        .collect()
}

#[test]
fn report_quick_writes_the_page_with_every_figure_caption_and_the_claims() {
    let dir = tempfile::tempdir().unwrap();
    let claims = dir.path().join("claims.toml");
    std::fs::write(&claims, CLAIMS).unwrap();
    let out = run_ok(&mut report(dir.path(), &claims));
    let stdout = String::from_utf8_lossy(&out.stdout);
    // One line of progress per study, with its time.
    for s in ["fig3", "fig4", "fig5", "fig6", "fig9", "claims"] {
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("report: {s} ")))
            .unwrap_or_else(|| panic!("no progress line for {s}: {stdout}"));
        assert!(line.trim_end().ends_with(" s"), "{line}");
    }
    let page_path = dir.path().join("paper/report.md");
    let page = std::fs::read_to_string(&page_path).unwrap();
    // Every caption, in the paper's words, with its figure number.
    for (number, caption) in [
        (3, "Bifurcation diagram of the maximum impacting force"),
        (4, "At left: RED: T̄ = 5. GREEN: T̄ = 10. BLACK: T̄ = 27.5."),
        (5, "Double stable orbits. Applied torque is T/Ta = 14.45."),
        (6, "Final angular velocity with and without pins."),
        (
            9,
            "Lateral and angular velocity of the rotor with and without the pins.",
        ),
    ] {
        let quoted = format!("> Figure {number}: \"{caption}");
        assert!(page.contains(&quoted), "{quoted:?} missing: {page}");
        assert!(page.contains(&format!("## Figure {number}\n")), "{page}");
    }
    // Every figure referred to exists, relative to the page; one per study at least.
    let targets = images(&page);
    assert!(targets.len() >= 6, "{targets:?}");
    for t in &targets {
        assert!(!t.starts_with('/'), "{t} is not relative");
        let file = page_path.parent().unwrap().join(t);
        assert!(file.is_file(), "{t}: {} missing", file.display());
    }
    for s in ["fig3", "fig4", "fig5", "fig6", "fig9"] {
        assert!(
            targets.iter().any(|t| t == &format!("figures/{s}.png")),
            "{s}: {targets:?}"
        );
        assert!(page.contains(&format!("Ours (`{s}`): ")), "{s}: {page}");
    }
    // The quick run says so; the claims table is there.
    assert!(page.contains("**Quick run**"), "{page}");
    assert!(
        page.contains("## The claims")
            && page.contains("| claim | where | required | paper | ours | verdict |")
            && page.contains("| `lemon` |"),
        "{page}"
    );
}

#[test]
fn report_stops_at_a_failing_study_leaving_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let claims = dir.path().join("claims.toml");
    std::fs::write(&claims, CLAIMS).unwrap();
    let page = dir.path().join("paper/report.md");
    std::fs::create_dir_all(page.parent().unwrap()).unwrap();
    std::fs::write(&page, "the previous report\n").unwrap();
    let out = report(dir.path(), &claims)
        .args(["--set", "no_such_key=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].starts_with("error: fig3 failed (exit status 1): ")
            && lines[0].contains("no_such_key"),
        "{stderr}"
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).trim().is_empty(),
        "{}",
        text(&out)
    );
    assert_eq!(
        std::fs::read_to_string(&page).unwrap(),
        "the previous report\n"
    );
    assert!(!dir.path().join("paper/figures").exists());
}
