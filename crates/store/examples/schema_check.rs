//! Checks study output files against the schema registry (`store::schema::registry`).
//!
//! ```text
//! cargo run --release -p store --example schema_check -- STUDY FILE.h5 [FILE.h5 ...]
//! ```
//!
//! Prints the undocumented, mismatched and missing datasets of each file and exits 1 if
//! a file holds a dataset that is undocumented or documented with another type or unit.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((study, files)) = args.split_first().filter(|(_, f)| !f.is_empty()) else {
        eprintln!("usage: schema_check STUDY FILE.h5 [FILE.h5 ...]");
        return ExitCode::from(2);
    };
    let mut consistent = true;
    for f in files {
        let report = store::FileReader::open(f).and_then(|r| store::schema::check_file(study, &r));
        match report {
            Ok(r) => {
                for (what, list) in [
                    ("undocumented", &r.undocumented),
                    ("mismatched", &r.mismatched),
                    ("missing", &r.missing),
                ] {
                    for line in list {
                        println!("{f}: {what}: {line}");
                    }
                }
                consistent &= r.is_consistent();
            }
            Err(e) => {
                eprintln!("{f}: {e}");
                consistent = false;
            }
        }
    }
    if consistent {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
