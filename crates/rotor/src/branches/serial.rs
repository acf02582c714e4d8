//! Serde forms of the foreign types a [`super::RotorBranch`] holds (the section and its
//! direction, the shooting method's name), for the sweep records of
//! [`super::explore_with`]: a record read back is the branch computed, every float bit
//! for bit.

use integrator::Direction;
use poincare::Section;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// [`Direction`] as serde sees it.
#[derive(Serialize, Deserialize)]
#[serde(remote = "Direction")]
enum DirectionDef {
    Rising,
    Falling,
    Either,
}

/// [`Section`] as serde sees it.
#[derive(Serialize, Deserialize)]
#[serde(remote = "Section")]
pub(super) enum SectionDef {
    Hyperplane {
        normal: Vec<f64>,
        offset: f64,
        #[serde(with = "DirectionDef")]
        direction: Direction,
    },
    Angle {
        index: usize,
        phase: f64,
        #[serde(with = "DirectionDef")]
        direction: Direction,
    },
}

/// The names of the ways an orbit is found ([`super::RotorOrbit::method`]).
const METHODS: [&str; 2] = ["single shooting", "multiple shooting"];

/// Serde of [`super::RotorOrbit::method`]: its text, read back as one of [`METHODS`].
pub(super) mod method {
    use super::*;

    /// The method's name.
    pub fn serialize<S: Serializer>(m: &&'static str, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(m)
    }

    /// One of [`METHODS`], or an error naming the text.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
        let text = String::deserialize(d)?;
        METHODS
            .into_iter()
            .find(|m| *m == text)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown orbit method {text:?}")))
    }
}
