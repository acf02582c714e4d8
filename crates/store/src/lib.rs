//! HDF5 files for the rotor workbench: schema, provenance, writers and readers.
//!
//! Studies write one file per run through [`FileWriter`] and read files back
//! through [`FileReader`]. The HDF5 implementation (the *engine*) is hidden
//! behind this API:
//!
//! * default build: the pure-Rust [`hdf5-pure`](https://docs.rs/hdf5-pure)
//!   crate, so `cargo run` needs nothing but the Rust toolchain;
//! * feature `libhdf5`: the reference C library through `hdf5-metno`
//!   (needs the system `libhdf5`, e.g. Debian's `libhdf5-dev`); it becomes
//!   the default engine (`Engine::LibHdf5`) and the pure engine stays available as
//!   [`Engine::Pure`].
//!
//! Files written by either engine open in the other, in h5py and in h5dump
//! (checked by the crate's tests and by `.ci/check_hdf5.py`).
//!
//! The layout conventions (units, provenance attribute names, parameters,
//! integer enums) and the registry of study datasets are in [`schema`].
//! Streaming rows to an HDF5 file as they are computed is in [`append`].
//!
//! ```
//! use store::{FileWriter, FileReader, Parameter, Provenance, schema};
//! # fn main() -> store::Result<()> {
//! # let dir = tempfile::tempdir().unwrap();
//! # let path = dir.path().join("run.h5");
//! let mut w = FileWriter::create(&path)?;
//! w.write_provenance(&Provenance::gather())?;
//! w.write_parameters(schema::MODEL_PARAMETERS_GROUP, &[
//!     Parameter::new("kappa", 0.035, "1", "stiffness ratio"),
//! ])?;
//! w.write_f64("/trajectory/t", &[0.0, 0.5, 1.0], &[3])?;
//! w.set_unit("/trajectory/t", "s", "time")?;
//! w.commit()?;
//!
//! let r = FileReader::open(&path)?;
//! assert_eq!(r.attr_f64(schema::MODEL_PARAMETERS_GROUP, "kappa")?, 0.035);
//! assert_eq!(r.read_f64("/trajectory/t")?.data, vec![0.0, 0.5, 1.0]);
//! # Ok(()) }
//! ```

pub mod append;
pub mod compare;
mod engine;
mod error;
mod params;
mod provenance;
mod reader;
pub mod schema;
mod tree;
mod value;
mod writer;

pub use compare::{Agreement, DatasetComparison, Difference, ValueDifference};
pub use engine::Engine;
pub use error::{Result, StoreError};
pub use params::Parameter;
pub use provenance::{Provenance, format_utc, quote_command_line};
pub use reader::FileReader;
pub use schema::EnumMapping;
pub use value::{Array, AttrValue, DType, DatasetInfo};
pub use writer::{Element, FileWriter};
