//! The file schema: conventions every store file follows, and the registry of
//! study datasets.
//!
//! # General conventions
//!
//! * One study run writes one HDF5 file, published atomically (see
//!   [`FileWriter`](crate::FileWriter)).
//! * Floating-point data are IEEE 64-bit, integers signed 64-bit, arrays in
//!   row-major (C) order with the slowest-varying dimension first. Shapes are
//!   documented below as `[n_events]`, `[n_points, n_state]`, ...
//! * Strings (attributes only) are variable-length UTF-8; h5py reads them as `str`.
//! * Every dataset carrying a physical quantity has a [`UNIT_ATTR`] attribute
//!   (`"s"`, `"rad"`, `"m"`, `"N m"`; `"1"` for dimensionless) and a
//!   [`DESCRIPTION_ATTR`] attribute, set with
//!   [`FileWriter::set_unit`](crate::FileWriter::set_unit). Units are SI written as
//!   UDUNITS-style strings.
//!
//! # Provenance (root attributes)
//!
//! Written by [`FileWriter::write_provenance`](crate::FileWriter::write_provenance)
//! from a [`Provenance`](crate::Provenance):
//!
//! | attribute | type | meaning |
//! |---|---|---|
//! | [`GIT_COMMIT_ATTR`] `git_commit` | string | commit hash of the source tree, or `"unknown"` |
//! | [`GIT_DIRTY_ATTR`] `git_dirty` | string | `"true"` if tracked files had uncommitted changes, `"false"`, or `"unknown"` |
//! | [`WORKBENCH_VERSION_ATTR`] `workbench_version` | string | workspace crate version |
//! | [`COMMAND_LINE_ATTR`] `command_line` | string | the program's arguments, shell-quoted and joined by spaces |
//! | [`CREATED_UTC_ATTR`] `created_utc` | string | creation time, ISO-8601 UTC, `YYYY-MM-DDTHH:MM:SSZ` |
//! | [`SCHEMA_VERSION_ATTR`] `schema_version` | i64 | [`SCHEMA_VERSION`] |
//!
//! Every file also gets [`HDF5_ENGINE_ATTR`] `hdf5_engine` (string) naming the
//! engine that wrote it, added at commit.
//!
//! # Parameters
//!
//! Model parameters and solver settings are attributes of a parameter group:
//! [`MODEL_PARAMETERS_GROUP`] `/parameters/model` and
//! [`SOLVER_PARAMETERS_GROUP`] `/parameters/solver` (a study may add further
//! groups under [`PARAMETERS_GROUP`] `/parameters`). For each parameter `key`:
//!
//! * attribute `key`: the value (f64, i64, string, or a 1-D array of them);
//! * attribute `key.unit` ([`PARAM_UNIT_SUFFIX`]): string unit, `"1"` if dimensionless;
//! * attribute `key.description` ([`PARAM_DESCRIPTION_SUFFIX`]): a short sentence.
//!
//! For example `/parameters/model` holds `kappa = 0.035`, `kappa.unit = "1"`,
//! `kappa.description = "..."`. HDF5 attributes cannot carry attributes, hence
//! the suffix companions. Keys may not contain `/` and are the same as in the
//! TOML parameter files. Booleans are stored as i64 0/1 with unit `"1"`.
//! `/parameters/model` also holds `bearing` (string): the back-up bearing that made the
//! file, `"pins"`, `"ring"`, `"none"` or `"turning_race"`.
//!
//! # State columns
//!
//! A state dataset (`[n, dim]`, `[dim]`, or `[n, 1 + dim]` with `tau` first) carries
//! every component of the state: the rotor's six `u, u', v, v', phi, phi'`, then the
//! bearing law's own (`psi, psi'` of the `turning_race`: `dim = 8`). Its string
//! attribute `columns` names them, comma-separated, as `RotorSystem::state_names` does:
//! `"u,du,v,dv,phi,dphi"` or `"u,du,v,dv,phi,dphi,psi,dpsi"` (`"tau,u,..."` for the
//! sampled ones). The extra states take the units of `phi`, `phi'` (`rad`, `omega`).
//!
//! # Integer enums
//!
//! A categorical value (contact mode, regime, event kind) is an i64 dataset with
//! a string attribute [`ENUM_MAPPING_ATTR`] `enum_mapping` of the form
//! `"0=free,1=pin,2=ring"` (see [`EnumMapping`]): codes are decimal integers,
//! names match `[A-Za-z0-9_]+`, entries are separated by commas, no spaces.
//! Write with [`FileWriter::write_enum`](crate::FileWriter::write_enum), which
//! refuses codes absent from the mapping.
//!
//! # Study datasets
//!
//! The registry below is `schema/datasets.md`, included here verbatim and parsed by
//! [`registry`]: a study's smoke test checks its output file against it with
//! [`check_file`], so a dataset written but not documented, documented with another
//! type or unit, or documented but not written fails a test.
//!
#![doc = include_str!("schema/datasets.md")]

use crate::error::{Result, StoreError};

mod registry;
pub use registry::{DatasetPattern, ElementType, Row, SchemaReport, check_file, matches, registry};

/// Version of this schema, stored as root attribute [`SCHEMA_VERSION_ATTR`].
/// Bump when a documented name, type or shape changes meaning.
pub const SCHEMA_VERSION: i64 = 1;

/// Root attribute: git commit hash.
pub const GIT_COMMIT_ATTR: &str = "git_commit";
/// Root attribute: `"true"`, `"false"` or `"unknown"`.
pub const GIT_DIRTY_ATTR: &str = "git_dirty";
/// Root attribute: workspace crate version.
pub const WORKBENCH_VERSION_ATTR: &str = "workbench_version";
/// Root attribute: command line.
pub const COMMAND_LINE_ATTR: &str = "command_line";
/// Root attribute: creation time, ISO-8601 UTC.
pub const CREATED_UTC_ATTR: &str = "created_utc";
/// Root attribute: [`SCHEMA_VERSION`].
pub const SCHEMA_VERSION_ATTR: &str = "schema_version";
/// Root attribute: the engine that wrote the file.
pub const HDF5_ENGINE_ATTR: &str = "hdf5_engine";

/// Dataset/group attribute: unit string.
pub const UNIT_ATTR: &str = "unit";
/// Dataset/group attribute: description.
pub const DESCRIPTION_ATTR: &str = "description";
/// Dataset attribute: integer enum mapping.
pub const ENUM_MAPPING_ATTR: &str = "enum_mapping";

/// Parent group of all parameter groups.
pub const PARAMETERS_GROUP: &str = "/parameters";
/// Group of model parameters.
pub const MODEL_PARAMETERS_GROUP: &str = "/parameters/model";
/// Group of solver settings.
pub const SOLVER_PARAMETERS_GROUP: &str = "/parameters/solver";
/// Suffix of a parameter's unit companion attribute.
pub const PARAM_UNIT_SUFFIX: &str = ".unit";
/// Suffix of a parameter's description companion attribute.
pub const PARAM_DESCRIPTION_SUFFIX: &str = ".description";

/// Mapping between integer codes and names of a categorical dataset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnumMapping {
    entries: Vec<(i64, String)>,
}

fn valid_enum_name(n: &str) -> bool {
    !n.is_empty() && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl EnumMapping {
    /// Build from `(code, name)` pairs; codes and names must be unique and names
    /// match `[A-Za-z0-9_]+`.
    pub fn new<S: AsRef<str>>(entries: &[(i64, S)]) -> Result<Self> {
        let entries: Vec<(i64, String)> = entries
            .iter()
            .map(|(c, n)| (*c, n.as_ref().to_owned()))
            .collect();
        let m = EnumMapping { entries };
        m.check(&m.to_attr())?;
        Ok(m)
    }

    fn check(&self, text: &str) -> Result<()> {
        let bad = |reason| {
            Err(StoreError::BadEnumMapping {
                text: text.to_owned(),
                reason,
            })
        };
        if self.entries.is_empty() {
            return bad("no entries");
        }
        for (i, (c, n)) in self.entries.iter().enumerate() {
            if !valid_enum_name(n) {
                return bad("names must match [A-Za-z0-9_]+");
            }
            if self.entries[..i].iter().any(|(c2, n2)| c2 == c || n2 == n) {
                return bad("duplicate code or name");
            }
        }
        Ok(())
    }

    /// Parse the attribute form `"0=free,1=pin"`.
    pub fn parse(text: &str) -> Result<Self> {
        let mut entries = Vec::new();
        for item in text.split(',') {
            let Some((code, name)) = item.split_once('=') else {
                return Err(StoreError::BadEnumMapping {
                    text: text.to_owned(),
                    reason: "an entry lacks `=`",
                });
            };
            let code = code
                .parse::<i64>()
                .map_err(|_| StoreError::BadEnumMapping {
                    text: text.to_owned(),
                    reason: "a code is not a decimal integer",
                })?;
            entries.push((code, name.to_owned()));
        }
        let m = EnumMapping { entries };
        m.check(text)?;
        Ok(m)
    }

    /// The attribute form `"0=free,1=pin"`.
    pub fn to_attr(&self) -> String {
        self.entries
            .iter()
            .map(|(c, n)| format!("{c}={n}"))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Name of a code.
    pub fn name_of(&self, code: i64) -> Option<&str> {
        self.entries
            .iter()
            .find(|(c, _)| *c == code)
            .map(|(_, n)| n.as_str())
    }

    /// Code of a name.
    pub fn code_of(&self, name: &str) -> Option<i64> {
        self.entries
            .iter()
            .find(|(_, n)| n == name)
            .map(|(c, _)| *c)
    }

    /// The `(code, name)` pairs in order.
    pub fn entries(&self) -> &[(i64, String)] {
        &self.entries
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enum_mapping_round_trip_and_errors() {
        let m = EnumMapping::new(&[(0, "free"), (1, "pin"), (2, "ring")]).unwrap();
        assert_eq!(m.to_attr(), "0=free,1=pin,2=ring");
        assert_eq!(EnumMapping::parse(&m.to_attr()).unwrap(), m);
        assert_eq!(m.code_of("ring"), Some(2));
        assert!(EnumMapping::parse("0=a,0=b").is_err());
        assert!(EnumMapping::parse("x=a").is_err());
        assert!(EnumMapping::new(&[(0, "has space")]).is_err());
    }
}
