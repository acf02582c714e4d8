//! `ndarray` arrays through the store: written in their logical (row-major) order
//! whatever their memory layout, read back as the same array by every engine, and the
//! same file as the slice API writes for the same values.

use ndarray::{Array2, Array3, ArrayD, Axis, Dimension, IxDyn, Slice};
use store::{Array, Engine, FileReader, FileWriter, StoreError};

/// The value at a logical index: each digit one index, so a misplaced value shows.
fn f(i: usize, j: usize, k: usize) -> f64 {
    (100 * i + 10 * j + k) as f64
}

fn cube() -> Array3<f64> {
    Array3::from_shape_fn((2, 3, 4), |(i, j, k)| f(i, j, k))
}

/// Every element of `back` is `expected(index)`, and `back` has `shape`.
fn check(back: &Array<f64>, shape: &[usize], expected: impl Fn(&[usize]) -> f64) {
    assert_eq!(back.shape, shape);
    let view = back.view().expect("consistent shape");
    for (index, &v) in view.indexed_iter() {
        let index = index.slice().to_vec();
        assert_eq!(v, expected(&index), "at {index:?}");
        assert_eq!(back.get(&index), Some(v), "get at {index:?}");
    }
}

#[test]
fn every_layout_is_written_in_logical_order_and_read_back_by_every_engine() {
    let dir = tempfile::tempdir().unwrap();
    let a = cube();
    for &writer in Engine::all() {
        let path = dir.path().join(format!("{writer:?}.h5"));
        let mut w = FileWriter::create_with(&path, writer).unwrap();
        w.write_array_f64("/standard", &a).unwrap();
        // Axes reversed: shape (4, 3, 2), element [k, j, i] = f(i, j, k), memory order
        // not row-major.
        w.write_array_f64("/permuted", a.view().permuted_axes([2, 1, 0]))
            .unwrap();
        // Every other element of the last axis from the second: shape (2, 3, 2),
        // element [i, j, k] = f(i, j, 1 + 2 k), a strided view.
        w.write_array_f64("/strided", a.slice_axis(Axis(2), Slice::new(1, None, 2)))
            .unwrap();
        let codes = Array2::from_shape_fn((3, 2), |(i, j)| (10 * i + j) as i64);
        w.write_array_i64("/codes", codes.t()).unwrap();
        w.commit().unwrap();

        for &reader in Engine::all() {
            let r = FileReader::open_with(&path, reader).unwrap();
            let ctx = format!("written by {writer:?}, read by {reader:?}");
            let standard = r.read_f64("/standard").unwrap();
            check(&standard, &[2, 3, 4], |x| f(x[0], x[1], x[2]));
            assert_eq!(standard.into_ndarray(), Some(a.clone().into_dyn()), "{ctx}");
            check(&r.read_f64("/permuted").unwrap(), &[4, 3, 2], |x| {
                f(x[2], x[1], x[0])
            });
            check(&r.read_f64("/strided").unwrap(), &[2, 3, 2], |x| {
                f(x[0], x[1], 1 + 2 * x[2])
            });
            let codes = r.read_i64("/codes").unwrap();
            assert_eq!(codes.shape, vec![2, 3], "{ctx}");
            // The transpose of codes[i, j] = 10 i + j, in row-major order.
            assert_eq!(codes.data, vec![0, 10, 20, 1, 11, 21], "{ctx}");
        }
    }
}

#[test]
fn an_ndarray_gives_the_same_file_as_the_slice_api() {
    let dir = tempfile::tempdir().unwrap();
    // The row-major values of the permuted cube, flattened by hand from the formula.
    let mut flat = Vec::new();
    for k in 0..4 {
        for j in 0..3 {
            for i in 0..2 {
                flat.push(f(i, j, k));
            }
        }
    }
    for &engine in Engine::all() {
        let by_slice = dir.path().join(format!("slice-{engine:?}.h5"));
        let mut w = FileWriter::create_with(&by_slice, engine).unwrap();
        w.write_f64("/x", &flat, &[4, 3, 2]).unwrap();
        w.commit().unwrap();
        let by_ndarray = dir.path().join(format!("ndarray-{engine:?}.h5"));
        let mut w = FileWriter::create_with(&by_ndarray, engine).unwrap();
        w.write_array_f64("/x", cube().permuted_axes([2, 1, 0]))
            .unwrap();
        w.commit().unwrap();
        let (a, b) = (
            FileReader::open_with(&by_slice, engine).unwrap(),
            FileReader::open_with(&by_ndarray, engine).unwrap(),
        );
        let (a, b) = (a.read_f64("/x").unwrap(), b.read_f64("/x").unwrap());
        assert_eq!(a, b, "{engine:?}");
        assert_eq!(a.data, flat, "{engine:?}");
        if engine == Engine::Pure {
            // The pure engine writes no time stamps: the files agree byte for byte.
            assert_eq!(
                std::fs::read(&by_slice).unwrap(),
                std::fs::read(&by_ndarray).unwrap()
            );
        }
    }
}

#[test]
fn an_owned_array_that_starts_inside_its_buffer_keeps_its_own_values() {
    // Dropping the first row leaves a standard-layout array whose first element is not
    // the first of its buffer.
    let rows = cube()
        .slice_axis_move(Axis(0), Slice::from(1..))
        .slice_axis_move(Axis(1), Slice::from(1..));
    assert!(rows.is_standard_layout());
    let a = Array::from_ndarray(rows.into_dyn());
    check(&a, &[1, 2, 4], |x| f(1 + x[0], 1 + x[1], x[2]));
    // A non-standard owned array is copied in logical order.
    let t = Array::from_ndarray(cube().reversed_axes());
    check(&t, &[4, 3, 2], |x| f(x[2], x[1], x[0]));
}

#[test]
fn inconsistent_shapes_and_indices_are_refused() {
    assert_eq!(Array::new(vec![2, 3], vec![0.0; 5]), None);
    assert_eq!(Array::new(vec![usize::MAX, 2], Vec::<f64>::new()), None);
    let a = Array::new(vec![2, 3], (0..6).map(f64::from).collect()).unwrap();
    assert_eq!(a.get(&[1, 2]), Some(5.0));
    assert_eq!(a.get(&[2, 0]), None, "row out of range");
    assert_eq!(a.get(&[0, 3]), None, "column out of range");
    assert_eq!(a.get(&[1]), None, "wrong rank");
    let broken = Array {
        shape: vec![4, 2],
        data: vec![0.0; 6],
    };
    assert!(broken.view().is_none());
    assert_eq!(broken.get(&[0, 0]), None);
    // An empty array of any shape that holds no element is consistent.
    let empty = Array::new(vec![0, 3], Vec::<i64>::new()).unwrap();
    assert_eq!(empty.view().unwrap().shape(), &[0, 3]);
    assert_eq!(
        Array::from(ArrayD::<i64>::zeros(IxDyn(&[0, 3]))),
        empty,
        "from ndarray"
    );
}

#[test]
fn a_zero_dimensional_array_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scalar.h5");
    let mut w = FileWriter::create(&path).unwrap();
    let scalar = ndarray::arr0(1.5);
    match w.write_array_f64("/s", &scalar) {
        Err(StoreError::EmptyShape { path }) => assert_eq!(path, "/s"),
        other => panic!("a 0-d array must be refused with EmptyShape: {other:?}"),
    }
    drop(w);
    assert!(!path.exists());
    assert!(!dir.path().join("scalar.h5.tmp").exists());
}
