//! Where a file came from: git state, version, command line, time.

use std::process::Command;
use std::time::{SystemTime, UNIX_EPOCH};

use crate::schema;
use crate::value::AttrValue;

/// Provenance of a run, gathered once at start-up and written as root
/// attributes (names in [`crate::schema`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Provenance {
    /// Commit hash of the source tree, or `"unknown"`.
    pub git_commit: String,
    /// Whether tracked files differ from the commit (`None` if unknown).
    pub git_dirty: Option<bool>,
    /// Workspace crate version.
    pub workbench_version: String,
    /// Shell-quoted command line.
    pub command_line: String,
    /// Creation time, `YYYY-MM-DDTHH:MM:SSZ`.
    pub created_utc: String,
    /// [`schema::SCHEMA_VERSION`].
    pub schema_version: i64,
}

impl Provenance {
    /// Gather provenance for this process.
    ///
    /// Git is asked about the source tree the crate was built from (falling back
    /// to the current directory if that tree is gone); if `git` is missing or the
    /// tree is not a repository the commit is `"unknown"` and the dirty flag `None`.
    /// The environment variables `WORKBENCH_GIT_COMMIT` and `WORKBENCH_GIT_DIRTY`
    /// (`true`/`false`), when set, take precedence (for builds from a tarball).
    pub fn gather() -> Self {
        let args: Vec<String> = std::env::args().collect();
        let (commit, dirty) = git_state();
        Provenance {
            git_commit: commit,
            git_dirty: dirty,
            workbench_version: env!("CARGO_PKG_VERSION").to_owned(),
            command_line: quote_command_line(&args),
            created_utc: format_utc(SystemTime::now()),
            schema_version: schema::SCHEMA_VERSION,
        }
    }

    /// The dirty flag in its attribute form.
    pub fn git_dirty_str(&self) -> &'static str {
        match self.git_dirty {
            Some(true) => "true",
            Some(false) => "false",
            None => "unknown",
        }
    }

    /// The `(name, value)` root attributes this provenance is written as.
    pub fn attributes(&self) -> Vec<(&'static str, AttrValue)> {
        vec![
            (schema::GIT_COMMIT_ATTR, self.git_commit.clone().into()),
            (schema::GIT_DIRTY_ATTR, self.git_dirty_str().into()),
            (
                schema::WORKBENCH_VERSION_ATTR,
                self.workbench_version.clone().into(),
            ),
            (schema::COMMAND_LINE_ATTR, self.command_line.clone().into()),
            (schema::CREATED_UTC_ATTR, self.created_utc.clone().into()),
            (schema::SCHEMA_VERSION_ATTR, self.schema_version.into()),
        ]
    }
}

fn git(dir: &std::path::Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

fn git_state() -> (String, Option<bool>) {
    let env_commit = std::env::var("WORKBENCH_GIT_COMMIT").ok();
    let env_dirty = std::env::var("WORKBENCH_GIT_DIRTY")
        .ok()
        .and_then(|v| v.parse::<bool>().ok());
    if let Some(c) = env_commit {
        return (c, env_dirty);
    }
    let built_from = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = if built_from.is_dir() {
        built_from.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default()
    };
    match git(&dir, &["rev-parse", "HEAD"]) {
        Some(commit) if !commit.is_empty() => {
            let dirty = git(&dir, &["status", "--porcelain", "--untracked-files=no"])
                .map(|s| !s.is_empty());
            (commit, env_dirty.or(dirty))
        }
        _ => ("unknown".to_owned(), env_dirty),
    }
}

/// Quote arguments so that the line can be pasted into a POSIX shell.
pub fn quote_command_line<S: AsRef<str>>(args: &[S]) -> String {
    args.iter()
        .map(|a| {
            let a = a.as_ref();
            let plain = !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
            if plain {
                a.to_owned()
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Format a time as ISO-8601 UTC with second resolution, `YYYY-MM-DDTHH:MM:SSZ`
/// (times before 1970 are clamped to the epoch).
pub fn format_utc(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

/// Days since 1970-01-01 to (year, month, day), proleptic Gregorian
/// (H. Hinnant's `civil_from_days`).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn utc_formatting_known_instants() {
        assert_eq!(format_utc(UNIX_EPOCH), "1970-01-01T00:00:00Z");
        // 2000-02-29T12:34:56Z (leap day) = 951827696
        let t = UNIX_EPOCH + Duration::from_secs(951_827_696);
        assert_eq!(format_utc(t), "2000-02-29T12:34:56Z");
        // 2026-12-31T23:59:59Z = 1798761599
        let t = UNIX_EPOCH + Duration::from_secs(1_798_761_599);
        assert_eq!(format_utc(t), "2026-12-31T23:59:59Z");
    }

    #[test]
    fn command_line_quoting() {
        assert_eq!(
            quote_command_line(&["fig3", "--set", "kappa=0.035", "a b", "it's"]),
            r"fig3 --set kappa=0.035 'a b' 'it'\''s'"
        );
    }
}
