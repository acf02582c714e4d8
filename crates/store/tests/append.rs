//! Resumable streaming with the row log (pure engine).

use store::append::RowLog;
use store::{Engine, FileReader, StoreError};

#[test]
fn row_log_appends_survive_reopen() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sweep.log.h5");
    {
        let mut log = RowLog::create(&path, "rows", 3, 4).unwrap();
        assert_eq!(log.rows().unwrap(), 0);
        log.append_rows(&[1.0, 2.0, 3.0]).unwrap();
        log.append_rows(&[4.0, 5.0, 6.0, 7.0, 8.0, 9.0]).unwrap();
        assert_eq!(log.rows().unwrap(), 3);
        let err = log.append_rows(&[1.0]).unwrap_err();
        assert!(matches!(err, StoreError::ShapeMismatch { .. }), "{err}");
    } // a "crash": the process goes away between rows
    let mut log = RowLog::open(&path, "rows").unwrap();
    assert_eq!(log.rows().unwrap(), 3, "resume point");
    for i in 3..20 {
        let x = f64::from(i);
        log.append_rows(&[3.0 * x + 1.0, 3.0 * x + 2.0, 3.0 * x + 3.0])
            .unwrap();
    }
    drop(log);
    for &engine in Engine::all() {
        let r = FileReader::open_with(&path, engine).unwrap();
        let a = RowLog::read(&r, "rows").unwrap();
        assert_eq!(a.shape, [20, 3], "{engine:?}");
        let expect: Vec<f64> = (1..=60).map(f64::from).collect();
        assert_eq!(a.data, expect, "{engine:?}");
    }
}
