//! The options every study shares (`studies::cli::CommonArgs`): a study refuses those
//! that have no meaning for it, in one line naming the option, with a non-zero exit and
//! nothing written (not even the output directory), whatever `RUST_BACKTRACE` says.

mod common;

use std::process::Command;

/// Each study and the shared options it refuses, one a line; after `needs`, the
/// arguments it needs to start.
const REFUSED: &str = "
basins     --range
calibrate  --fresh --range
calibrate_claims --no-plot --range
claims     --quick --no-plot --fresh --range
fig4       --no-plot --fresh --range
fig5       --quick --no-plot --fresh --range
fig9       --quick --fresh --range
lyapunov   --quick --no-plot --fresh --range
orbit      --quick --fresh --range            needs --t-end 1
prove      --quick --no-plot --fresh --range
regimes    --range
ta         --fresh --range
";

#[test]
fn a_shared_option_without_meaning_for_a_study_is_refused() {
    for line in REFUSED.lines().filter(|l| !l.trim().is_empty()) {
        let (line, needs) = line.split_once(" needs ").unwrap_or((line, ""));
        let mut words = line.split_whitespace();
        let name = words.next().unwrap();
        let needs: Vec<&str> = needs.split_whitespace().collect();
        for option in words {
            let dir = tempfile::tempdir().unwrap();
            let mut cmd = Command::new(common::bin(name));
            cmd.current_dir(dir.path())
                .env("RUST_BACKTRACE", "1")
                .args(&needs)
                .args(["--no-progress", "--threads", "1", option]);
            if option == "--range" {
                cmd.arg("1:2");
            }
            let out = cmd.output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{name} {option}: accepted");
            assert_eq!(
                err,
                format!("error: {name}: {option} does not apply to this study\n"),
                "{name} {option}"
            );
            assert!(out.stdout.is_empty(), "{name} {option}: printed on stdout");
            let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
            assert!(left.is_empty(), "{name} {option}: wrote {left:?}");
        }
    }
}
