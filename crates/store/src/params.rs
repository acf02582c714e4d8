//! Parameters written as attributes with units (convention in [`crate::schema`]).

use crate::error::{Result, StoreError};
use crate::schema;
use crate::tree::check_name;
use crate::value::AttrValue;

/// One parameter or solver setting: value, unit and description.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Name, as in the TOML parameter files (no `/`, must not end in `.unit` or `.description`).
    pub key: String,
    /// Value.
    pub value: AttrValue,
    /// Unit string (`"1"` if dimensionless).
    pub unit: String,
    /// Short description.
    pub description: String,
}

impl Parameter {
    /// A parameter with any value.
    pub fn new(
        key: impl Into<String>,
        value: impl Into<AttrValue>,
        unit: impl Into<String>,
        description: impl Into<String>,
    ) -> Self {
        Parameter {
            key: key.into(),
            value: value.into(),
            unit: unit.into(),
            description: description.into(),
        }
    }

    /// A boolean setting, stored as i64 0/1 with unit `"1"`.
    pub fn flag(key: impl Into<String>, value: bool, description: impl Into<String>) -> Self {
        Parameter::new(key, i64::from(value), "1", description)
    }

    pub(crate) fn validate(&self) -> Result<()> {
        check_name(&self.key, &self.key)?;
        if self.key.ends_with(schema::PARAM_UNIT_SUFFIX)
            || self.key.ends_with(schema::PARAM_DESCRIPTION_SUFFIX)
        {
            return Err(StoreError::InvalidPath {
                path: self.key.clone(),
                reason: "a parameter key may not end in `.unit` or `.description`",
            });
        }
        Ok(())
    }
}
