//! Shared fixture: one file exercising every feature of the writer.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use store::{
    AttrValue, Engine, EnumMapping, FileReader, FileWriter, Parameter, Provenance, schema,
};

/// Datasets the sample file holds.
pub const SAMPLE_DATASETS: &[&str] = &[
    "/empty",
    "/events/kind",
    "/events/time",
    "/grid/cube",
    "/grid/matrix",
    "/scalar_like",
];

pub fn mapping() -> EnumMapping {
    EnumMapping::new(&[(0, "free"), (1, "pin"), (2, "ring")]).unwrap()
}

/// Write the sample file at `path` with `engine`.
pub fn write_sample(path: &Path, engine: Engine) -> PathBuf {
    let mut w = FileWriter::create_with(path, engine).unwrap();
    w.write_provenance(&Provenance::gather()).unwrap();
    w.write_parameters(
        schema::MODEL_PARAMETERS_GROUP,
        &[
            Parameter::new("kappa", 0.035, "1", "stiffness ratio"),
            Parameter::new("n_pins", 4_i64, "1", "number of pins"),
            Parameter::new("contact_law", "hertz", "1", "contact law"),
            Parameter::new("omega", vec![1.0, 2.5], "rad/s", "drive speeds"),
        ],
    )
    .unwrap();
    w.write_parameters(
        schema::SOLVER_PARAMETERS_GROUP,
        &[
            Parameter::new("rtol", 1e-10, "1", "relative tolerance"),
            Parameter::flag("dense_output", true, "keep dense output"),
        ],
    )
    .unwrap();
    let t: Vec<f64> = (0..7).map(|i| 0.1 * f64::from(i) + 1e-17).collect();
    w.write_f64("/events/time", &t, &[7]).unwrap();
    w.set_unit("/events/time", "s", "impact times").unwrap();
    w.write_enum("/events/kind", &[0, 1, 2, 1, 0, 2, 2], &[7], &mapping())
        .unwrap();
    let m: Vec<f64> = (0..6).map(|i| f64::from(i) * -1.5).collect();
    w.write_f64("grid/matrix", &m, &[2, 3]).unwrap();
    let c: Vec<i64> = (0..24).map(|i| i * 1_000_000_007 - 5).collect();
    w.write_i64("/grid/cube", &c, &[2, 3, 4]).unwrap();
    w.set_attr("/grid", "note", "unicode ok: κ = 0.035, Ω")
        .unwrap();
    w.set_attr("/grid/cube", "offsets", vec![-1_i64, 0, i64::MAX])
        .unwrap();
    w.set_attr(
        "/grid/cube",
        "labels",
        vec!["a".to_owned(), "bb".to_owned()],
    )
    .unwrap();
    w.write_f64("/empty", &[], &[0]).unwrap();
    w.write_f64("/scalar_like", &[f64::NAN], &[1]).unwrap();
    w.set_attr("/", "special", vec![f64::INFINITY, -0.0, 5e-324])
        .unwrap();
    w.create_group("/empty_group/nested").unwrap();
    w.commit().unwrap()
}

/// The sample file written with `writer` in a fresh folder (returned with it, which
/// removes the file when dropped) and checked through `reader`.
pub fn sample_round_trip(writer: Engine, reader: Engine) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = write_sample(&dir.path().join("sample.h5"), writer);
    check_sample(&path, reader);
    (dir, path)
}

/// Check every value of the sample file through `engine`.
pub fn check_sample(path: &Path, engine: Engine) {
    let r = FileReader::open_with(path, engine).unwrap();
    assert_eq!(r.datasets().unwrap(), SAMPLE_DATASETS);
    assert_eq!(
        r.groups().unwrap(),
        [
            "/empty_group",
            "/empty_group/nested",
            "/events",
            "/grid",
            "/parameters",
            "/parameters/model",
            "/parameters/solver"
        ]
    );
    // provenance
    assert_eq!(
        r.attr_i64("/", schema::SCHEMA_VERSION_ATTR).unwrap(),
        schema::SCHEMA_VERSION
    );
    let created = r.attr_str("/", schema::CREATED_UTC_ATTR).unwrap();
    assert_eq!(created.len(), 20, "{created}");
    assert!(created.ends_with('Z'));
    for name in [
        schema::GIT_COMMIT_ATTR,
        schema::GIT_DIRTY_ATTR,
        schema::WORKBENCH_VERSION_ATTR,
        schema::COMMAND_LINE_ATTR,
        schema::HDF5_ENGINE_ATTR,
    ] {
        assert!(!r.attr_str("/", name).unwrap().is_empty(), "{name}");
    }
    match r.attr("/", "special").unwrap() {
        AttrValue::F64Array(v) => {
            assert_eq!(v[0], f64::INFINITY);
            assert!(v[1] == 0.0 && v[1].is_sign_negative());
            assert_eq!(v[2], 5e-324);
        }
        other => panic!("special: {other:?}"),
    }
    // parameters
    let model = r.parameters(schema::MODEL_PARAMETERS_GROUP).unwrap();
    let keys: Vec<&str> = model.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(keys, ["contact_law", "kappa", "n_pins", "omega"]);
    assert_eq!(
        model[1],
        Parameter::new("kappa", 0.035, "1", "stiffness ratio")
    );
    assert_eq!(model[2].value, AttrValue::I64(4));
    assert_eq!(model[0].value, AttrValue::Str("hertz".into()));
    assert_eq!(model[3].value, AttrValue::F64Array(vec![1.0, 2.5]));
    assert_eq!(model[3].unit, "rad/s");
    let solver = r.parameters(schema::SOLVER_PARAMETERS_GROUP).unwrap();
    assert_eq!(solver[0].key, "dense_output");
    assert_eq!(solver[0].value, AttrValue::I64(1));
    assert_eq!(
        r.attr_str(schema::MODEL_PARAMETERS_GROUP, "kappa.unit")
            .unwrap(),
        "1"
    );
    // datasets
    let t = r.read_f64("/events/time").unwrap();
    assert_eq!(t.shape, [7]);
    let expect: Vec<f64> = (0..7).map(|i| 0.1 * f64::from(i) + 1e-17).collect();
    assert_eq!(t.data, expect, "bit-exact f64");
    assert_eq!(r.attr_str("/events/time", "unit").unwrap(), "s");
    let (kind, map) = r.read_enum("/events/kind").unwrap();
    assert_eq!(kind.data, [0, 1, 2, 1, 0, 2, 2]);
    assert_eq!(map, mapping());
    let m = r.read_f64("/grid/matrix").unwrap();
    assert_eq!(m.shape, [2, 3]);
    assert_eq!(m.get(&[1, 2]), Some(-7.5));
    let c = r.read_i64("/grid/cube").unwrap();
    assert_eq!(c.shape, [2, 3, 4]);
    assert_eq!(c.data[23], 23 * 1_000_000_007 - 5);
    assert_eq!(
        r.attr("/grid/cube", "offsets").unwrap(),
        AttrValue::I64Array(vec![-1, 0, i64::MAX])
    );
    assert_eq!(
        r.attr("/grid/cube", "labels").unwrap(),
        AttrValue::StrArray(vec!["a".into(), "bb".into()])
    );
    assert_eq!(
        r.attr_str("/grid", "note").unwrap(),
        "unicode ok: κ = 0.035, Ω"
    );
    let e = r.read_f64("/empty").unwrap();
    assert_eq!(e.shape, [0]);
    assert!(e.data.is_empty());
    assert!(r.read_f64("/scalar_like").unwrap().data[0].is_nan());
    // typed errors on the read side
    assert!(matches!(
        r.read_i64("/events/time"),
        Err(store::StoreError::TypeMismatch { .. })
    ));
    assert!(matches!(
        r.read_f64("/nope"),
        Err(store::StoreError::NotFound { .. })
    ));
    assert!(matches!(
        r.attr("/grid", "nope"),
        Err(store::StoreError::AttrNotFound { .. })
    ));
}
