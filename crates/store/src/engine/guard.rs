//! Containing an engine that panics on malformed input.
//!
//! A reading engine may panic on a damaged file (an out-of-range offset, a length that
//! overflows) instead of returning an error. [`contain`] runs an engine call under
//! [`std::panic::catch_unwind`] and turns a panic into [`StoreError::Corrupt`] naming the
//! file. The panic message is not printed: a process-wide panic hook, installed once and
//! chained to the hook it replaces, stays silent while the current thread is inside
//! [`contain`] and defers to the previous hook otherwise.

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::sync::Once;

use crate::error::{Result, StoreError};

thread_local! {
    static CONTAINED: Cell<bool> = const { Cell::new(false) };
}

static HOOK: Once = Once::new();

fn install_hook() {
    HOOK.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if !CONTAINED.with(Cell::get) {
                previous(info);
            }
        }));
    });
}

/// The text of a panic payload.
fn payload_text(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())
        .unwrap_or("no message")
}

/// Runs `f`, an engine call reading `file` at `object`; a panic inside becomes
/// [`StoreError::Corrupt`] naming the file, and an engine error becomes one too.
pub(crate) fn contain<T>(file: &Path, object: &str, f: impl FnOnce() -> Result<T>) -> Result<T> {
    install_hook();
    let outer = CONTAINED.with(|c| c.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    CONTAINED.with(|c| c.set(outer));
    match result {
        Ok(Err(StoreError::Engine { message, .. })) => Err(StoreError::Corrupt {
            file: file.to_path_buf(),
            what: format!("reading `{object}`: {message}"),
        }),
        Ok(r) => r,
        Err(payload) => Err(StoreError::Corrupt {
            file: file.to_path_buf(),
            what: format!(
                "the HDF5 reader failed on `{object}` ({})",
                payload_text(payload.as_ref())
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Panics the hooks saw on the test's thread.
    static SEEN: AtomicUsize = AtomicUsize::new(0);

    #[test]
    fn a_contained_panic_is_an_error_naming_the_file_and_prints_nothing() {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if std::thread::current().name() == Some("contained") {
                SEEN.fetch_add(1, Ordering::SeqCst);
            } else {
                previous(info);
            }
        }));
        std::thread::Builder::new()
            .name("contained".into())
            .spawn(|| {
                let file = Path::new("out/run.h5");
                let e = contain(file, "/sweep/torque", || -> Result<()> {
                    panic!("index 9 out of range")
                })
                .unwrap_err();
                let text = e.to_string();
                assert!(
                    matches!(&e, StoreError::Corrupt { file: f, .. } if f == file),
                    "{e:?}"
                );
                for needle in ["out/run.h5", "/sweep/torque", "index 9 out of range"] {
                    assert!(text.contains(needle), "{needle:?} missing in {text}");
                }
                assert_eq!(SEEN.load(Ordering::SeqCst), 0, "the panic was reported");
                // An engine error names the file too.
                let e = contain(file, "/a", || -> Result<()> {
                    Err(StoreError::Engine {
                        engine: "test",
                        path: "/a".into(),
                        message: "checksum mismatch".into(),
                    })
                })
                .unwrap_err();
                assert!(
                    matches!(&e, StoreError::Corrupt { what, .. } if what.contains("checksum mismatch")),
                    "{e:?}"
                );
                // Outside `contain`, panics reach the previous hook again.
                let _ = panic::catch_unwind(|| panic!("a bug elsewhere"));
                assert_eq!(SEEN.load(Ordering::SeqCst), 1);
            })
            .unwrap()
            .join()
            .unwrap();
    }
}
