//! The dimensionless parameter set of MODEL.md §2 and §4, read from TOML and overridden
//! by name.
//!
//! Units: length `eps` (the unbalance eccentricity), time `1/omega` with
//! `omega = sqrt(k1/m)`, force `k1 eps`, torque `m Rg^2 omega^2`. The drive torque is
//!
//! ```text
//!     T(phi') = r Ta - cq phi'|phi'|,   Ta = 1.3 kappa^(4/3),   cq = cq_hat Ta
//! ```
//!
//! A parameters file and the `--set key=value` overrides go through one path,
//! [`Params::set`], so a key means the same thing everywhere and an unknown key is an
//! error that names it. [`Params::validate`] reports every bad value at once.

use std::collections::BTreeMap;
use std::f64::consts::{SQRT_2, TAU};
use std::fmt;
use std::path::Path;

use thiserror::Error;

/// Coefficient of the minimum passage torque, `Ta = TA_COEFFICIENT kappa^(4/3)` (paper, Eq. 7).
pub const TA_COEFFICIENT: f64 = 1.3;

/// The minimum torque to pass the critical speed, `Ta = 1.3 kappa^(4/3)` (paper, Eq. 7),
/// in the torque unit `m Rg^2 omega^2`.
pub fn minimum_torque(kappa: f64) -> f64 {
    TA_COEFFICIENT * kappa.powf(4.0 / 3.0)
}

/// The friction law at every contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionLaw {
    /// Exact Coulomb friction with slip reversal and stick as events (the default).
    Coulomb,
    /// Regularised `mu fN tanh(vt / v0)`: a comparison option, never the default.
    Tanh {
        /// Regularisation velocity `v0 > 0`.
        v0: f64,
    },
}

/// The drive law: the torque of a motor without speed control, as a function of speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveKind {
    /// `T = r Ta - cq phi'|phi'|`: constant torque with quadratic drag (the baseline).
    QuadraticDrag,
    /// `T = Ta (r - b phi')`: a linear DC-motor curve with stall torque `r Ta` and slope
    /// `b Ta` (key `motor_slope`).
    Linear,
}

/// The back-up bearing (key `bearing`).
///
/// `"pins"`, `"ring"` and `"none"` are the pinned bearing of the paper, whose pins and
/// ring the keys `n_pins`/`pin_angles` and `ring` set as they always did: `"ring"` is
/// `n_pins = 0, ring = true`, `"none"` is `n_pins = 0, ring = false`, `"pins"` has at
/// least one pin and the ring unless `ring = false`. `"turning_race"` is the ring on a
/// freely turning race ([`crate::contact::TurningRace`]), with the keys of
/// [`BearingKind::parameter_keys`] and [`BearingKind::initial_keys`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BearingKind {
    /// Pins (and the ring unless `ring = false`): the paper's bearing, the default.
    Pins,
    /// The ring alone (the paper's "pins removed", Fig. 9).
    Ring,
    /// No bearing: the free rotor (key value `"none"`).
    Free,
    /// The ring on a freely turning race.
    TurningRace,
    /// The ball bearing ([`crate::contact::BallBearing`]): the disk in the bore of an
    /// inner race on a set of balls (value `"ball"`).
    Ball,
}

impl BearingKind {
    /// Every bearing, in the order its name is listed in errors.
    pub const ALL: [BearingKind; 5] = [
        BearingKind::Pins,
        BearingKind::Ring,
        BearingKind::Free,
        BearingKind::TurningRace,
        BearingKind::Ball,
    ];

    /// The value of the key `bearing`.
    pub fn name(self) -> &'static str {
        match self {
            BearingKind::Pins => "pins",
            BearingKind::Ring => "ring",
            BearingKind::Free => "none",
            BearingKind::TurningRace => "turning_race",
            BearingKind::Ball => "ball",
        }
    }

    /// The bearing of a `bearing` value.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name() == name)
    }

    /// The accepted values, quoted and comma-separated.
    pub fn names() -> String {
        Self::ALL
            .iter()
            .map(|b| format!("\"{}\"", b.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The parameter keys the bearing's law declares (beyond the common keys), with
    /// their defaults.
    pub fn parameter_keys(self) -> &'static [(KeyInfo, f64)] {
        match self {
            BearingKind::TurningRace => &crate::contact::turning_race::PARAMETER_KEYS,
            BearingKind::Ball => &crate::contact::ball_bearing::PARAMETER_KEYS,
            _ => &[],
        }
    }

    /// The initial-value keys of the bearing law's own states, in the order of the states
    /// ([`crate::ContactLaw::extra_names`]), with their defaults.
    pub fn initial_keys(self) -> &'static [(KeyInfo, f64)] {
        match self {
            BearingKind::TurningRace => &crate::contact::turning_race::INITIAL_KEYS,
            BearingKind::Ball => &crate::contact::ball_bearing::INITIAL_KEYS,
            _ => &[],
        }
    }

    /// Whether the bearing's law declares `key`.
    pub fn declares(self, key: &str) -> bool {
        self.parameter_keys()
            .iter()
            .chain(self.initial_keys())
            .any(|(k, _)| k.key == key)
    }
}

/// Every dimensionless parameter of the model and the initial state.
///
/// Optional fields are derived when absent: `rho = sqrt(2)/kappa` (uniform disk),
/// `kw = 10 kp`, `mu_ring = mu`. Use [`Params::resolved`] to read them.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// `kappa = eps/Rg`, the eccentricity ratio.
    pub kappa: f64,
    /// `zeta = c1/(2 m omega)`, the shaft damping ratio.
    pub zeta: f64,
    /// `r = T0/Ta`, the torque ratio of every figure ("T/Ta").
    pub torque_ratio: f64,
    /// `cq_hat = cq/Ta`, quadratic drag relative to `Ta`.
    pub cq_hat: f64,
    /// `rho = Rd/eps`, the disk radius; `None` means `sqrt(2)/kappa`.
    pub rho: Option<f64>,
    /// Radial clearance from the disk rim to the bearing ring.
    pub r0: f64,
    /// Pin length; pin tips sit `g = R0 - lp` from the rim.
    pub lp: f64,
    /// Pin stiffness `kp = Kp/k1`.
    pub kp: f64,
    /// Coulomb friction coefficient at the pins.
    pub mu: f64,
    /// Number of pins (0: the ring alone, the "pins removed" bearing).
    pub n_pins: usize,
    /// Angle of pin 0 (radians); the pins are spaced `2 pi / n_pins` apart.
    pub pin_angle0: f64,
    /// Explicit pin angles (radians), overriding `n_pins` and `pin_angle0` when set.
    pub pin_angles: Option<Vec<f64>>,
    /// Ring stiffness `kw = Kw/k1`; `None` means `10 kp`.
    pub kw: Option<f64>,
    /// Friction coefficient at the ring; `None` means `mu`.
    pub mu_ring: Option<f64>,
    /// Whether the bearing ring is present (`false`, with `n_pins = 0`: no bearing at all).
    pub ring: bool,
    /// The bearing as the key `bearing` gave it; `None` (the key absent): the pinned
    /// bearing `ring` and `n_pins` describe ([`Params::bearing_kind`]).
    pub bearing: Option<BearingKind>,
    /// Values given for keys a bearing law declares (`race_inertia`, `psi0`, ...); the
    /// keys left out take the law's defaults ([`Params::law_value`]).
    pub law_values: BTreeMap<String, f64>,
    /// Friction law at every contact.
    pub friction: FrictionLaw,
    /// Drive law.
    pub drive: DriveKind,
    /// Slope `b` of the linear motor curve `T = Ta (r - b phi')`.
    pub motor_slope: f64,
    /// Initial state of the rotor `(u, u', v, v', phi, phi')`; zero is "from rest". The
    /// bearing law's own states start from its initial-value keys ([`Params::law_initial`];
    /// [`Params::initial_state`] is the full state).
    pub initial: [f64; 6],
}

impl Default for Params {
    /// The provisional baseline of MODEL.md §4.
    fn default() -> Self {
        Self {
            kappa: 0.035,
            zeta: 0.01,
            torque_ratio: 5.0,
            cq_hat: 2.5,
            rho: None,
            r0: 4.47,
            lp: 1.56,
            kp: 1000.0,
            mu: 0.1,
            n_pins: 4,
            pin_angle0: 0.0,
            pin_angles: None,
            kw: None,
            mu_ring: None,
            ring: true,
            bearing: None,
            law_values: BTreeMap::new(),
            friction: FrictionLaw::Coulomb,
            drive: DriveKind::QuadraticDrag,
            motor_slope: 0.0,
            initial: [0.0; 6],
        }
    }
}

/// A value given for a parameter key: what TOML and the command line can both say.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A boolean.
    Bool(bool),
    /// A string.
    Text(String),
    /// A list of numbers.
    List(Vec<f64>),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{x}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Text(s) => write!(f, "{s:?}"),
            Value::List(v) => write!(f, "{v:?}"),
        }
    }
}

impl Value {
    /// Parse a command-line value: a number, `true`/`false`, a comma-separated list of
    /// numbers (optionally in brackets), or else a string.
    pub fn parse_cli(s: &str) -> Value {
        let t = s.trim();
        if let Ok(x) = t.parse::<f64>() {
            return Value::Number(x);
        }
        match t {
            "true" => return Value::Bool(true),
            "false" => return Value::Bool(false),
            _ => {}
        }
        let inner = t
            .strip_prefix('[')
            .and_then(|r| r.strip_suffix(']'))
            .unwrap_or(t);
        if inner.contains(',') || t.starts_with('[') {
            let parsed: Result<Vec<f64>, _> = inner
                .split(',')
                .map(str::trim)
                .filter(|p| !p.is_empty())
                .map(str::parse::<f64>)
                .collect();
            if let Ok(v) = parsed {
                return Value::List(v);
            }
        }
        Value::Text(t.to_string())
    }
}

/// One bad value found by validation.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The parameter key.
    pub key: String,
    /// The offending value, as given.
    pub value: String,
    /// Why it is rejected.
    pub reason: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.key, self.value, self.reason)
    }
}

/// Errors reading, overriding or validating parameters.
#[derive(Debug, Error)]
pub enum ParamError {
    /// A key that is not a parameter.
    #[error("unknown parameter key `{key}` (known keys: {known})")]
    UnknownKey {
        /// The key as given.
        key: String,
        /// The known keys, comma-separated.
        known: String,
    },
    /// A value of the wrong type for its key.
    #[error("parameter `{key}`: expected {expected}, got {value}")]
    WrongType {
        /// The key.
        key: String,
        /// What the key takes.
        expected: &'static str,
        /// The value as given.
        value: String,
    },
    /// An override not of the form `key=value`.
    #[error("override `{0}` is not of the form key=value")]
    BadOverride(String),
    /// One or more values failed validation.
    #[error("invalid parameters: {}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Invalid(Vec<Problem>),
    /// The parameters file could not be read.
    #[error("cannot read parameters file {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The parameters file is not valid TOML (or not UTF-8 text).
    #[error("parameters file {path} is not valid TOML: line {line}, column {column}: {message}")]
    Toml {
        /// The file.
        path: String,
        /// Line of the error (from 1).
        line: usize,
        /// Column of the error (from 1, in characters).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A key given twice in one file, in two tables (tables are flattened, so both
    /// would set the same parameter).
    #[error(
        "parameters file {path}: `{key}` is given twice, as `{first}` on line {first_line} and as `{second}` on line {second_line}"
    )]
    Duplicate {
        /// The file.
        path: String,
        /// The parameter key.
        key: String,
        /// The first occurrence, with its tables (`a.kappa`).
        first: String,
        /// Line of the first occurrence.
        first_line: usize,
        /// The second occurrence, with its tables.
        second: String,
        /// Line of the second occurrence.
        second_line: usize,
    },
    /// A bad key or value at a place in a parameters file.
    #[error("parameters file {path}, line {line} (`{dotted}`): {problem}")]
    InFile {
        /// The file.
        path: String,
        /// Line of the key (from 1).
        line: usize,
        /// The key with its tables (`bearing.kp`).
        dotted: String,
        /// What is wrong there.
        problem: Box<ParamError>,
    },
    /// The values of a parameters file failed validation.
    #[error("parameters file {path}: {problem}")]
    File {
        /// The file.
        path: String,
        /// What is wrong.
        problem: Box<ParamError>,
    },
}

/// A parameter key: its name, unit and meaning, as written to every output file.
#[derive(Clone, Copy, Debug)]
pub struct KeyInfo {
    /// The key, exactly as in files and `--set`.
    pub key: &'static str,
    /// Unit of the dimensionless value (in terms of the scales of MODEL.md §2).
    pub unit: &'static str,
    /// Meaning.
    pub meaning: &'static str,
}

/// Every numeric parameter key, in a fixed order (files, `--set`, HDF5 attributes).
pub const KEYS: &[KeyInfo] = &[
    KeyInfo {
        key: "kappa",
        unit: "1",
        meaning: "eccentricity ratio eps/Rg",
    },
    KeyInfo {
        key: "zeta",
        unit: "1",
        meaning: "shaft damping ratio c1/(2 m omega)",
    },
    KeyInfo {
        key: "torque_ratio",
        unit: "Ta",
        meaning: "drive torque ratio r = T0/Ta",
    },
    KeyInfo {
        key: "cq_hat",
        unit: "Ta",
        meaning: "quadratic drag coefficient cq/Ta",
    },
    KeyInfo {
        key: "rho",
        unit: "eps",
        meaning: "disk radius Rd/eps",
    },
    KeyInfo {
        key: "R0",
        unit: "eps",
        meaning: "radial clearance disk rim to bearing ring",
    },
    KeyInfo {
        key: "lp",
        unit: "eps",
        meaning: "pin length (tips at R0 - lp from the rim)",
    },
    KeyInfo {
        key: "kp",
        unit: "k1",
        meaning: "pin stiffness Kp/k1",
    },
    KeyInfo {
        key: "mu",
        unit: "1",
        meaning: "Coulomb friction coefficient at the pins",
    },
    KeyInfo {
        key: "n_pins",
        unit: "1",
        meaning: "number of pins",
    },
    KeyInfo {
        key: "pin_angle0",
        unit: "rad",
        meaning: "angle of pin 0",
    },
    KeyInfo {
        key: "kw",
        unit: "k1",
        meaning: "ring stiffness Kw/k1",
    },
    KeyInfo {
        key: "mu_ring",
        unit: "1",
        meaning: "Coulomb friction coefficient at the ring",
    },
    KeyInfo {
        key: "motor_slope",
        unit: "Ta",
        meaning: "slope b of the linear motor curve Ta (r - b phi')",
    },
    KeyInfo {
        key: "friction_v0",
        unit: "eps omega",
        meaning: "tanh regularisation velocity (0: exact Coulomb)",
    },
    KeyInfo {
        key: "u0",
        unit: "eps",
        meaning: "initial x/eps",
    },
    KeyInfo {
        key: "du0",
        unit: "eps omega",
        meaning: "initial u'",
    },
    KeyInfo {
        key: "v0",
        unit: "eps",
        meaning: "initial y/eps",
    },
    KeyInfo {
        key: "dv0",
        unit: "eps omega",
        meaning: "initial v'",
    },
    KeyInfo {
        key: "phi0",
        unit: "rad",
        meaning: "initial rotor angle",
    },
    KeyInfo {
        key: "dphi0",
        unit: "omega",
        meaning: "initial rotor speed phi'",
    },
];

/// Keys that are not numbers: `ring` (bool), `drive` (`"quadratic"` or `"linear"`),
/// `pin_angles` (list of radians), `bearing` (a [`BearingKind`] name).
pub const OTHER_KEYS: &[&str] = &["ring", "drive", "pin_angles", "bearing"];

/// What the key `bearing` takes.
const BEARING_EXPECTED: &str = "one of \"pins\", \"ring\", \"none\", \"turning_race\", \"ball\"";

/// The passes over a parameters file: `bearing` first, then every other key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pass {
    Bearing,
    Rest,
}

const STATE_KEYS: [&str; 6] = ["u0", "du0", "v0", "dv0", "phi0", "dphi0"];

/// Whether some bearing's law declares `key`.
fn law_key(key: &str) -> bool {
    BearingKind::ALL.iter().any(|b| b.declares(key))
}

fn known_keys() -> String {
    let mut keys: Vec<&str> = KEYS
        .iter()
        .map(|k| k.key)
        .chain(OTHER_KEYS.iter().copied())
        .collect();
    for b in BearingKind::ALL {
        for (k, _) in b.parameter_keys().iter().chain(b.initial_keys()) {
            if !keys.contains(&k.key) {
                keys.push(k.key);
            }
        }
    }
    keys.join(", ")
}

/// Where a key sits in a parameters file.
#[derive(Clone, Debug)]
struct KeyPlace {
    /// The key itself (what [`Params::set`] sees).
    leaf: String,
    /// The key with its tables, `a.b.kappa`.
    dotted: String,
    /// Line of the key (from 1).
    line: usize,
}

/// Every non-table key of `table` with its place, in the order of the file.
fn key_places(table: &toml::de::DeTable<'_>, prefix: &str, text: &str, out: &mut Vec<KeyPlace>) {
    let mut here = Vec::new();
    for (key, value) in table {
        let dotted = format!("{prefix}{}", key.get_ref());
        match value.get_ref() {
            toml::de::DeValue::Table(t) => key_places(t, &format!("{dotted}."), text, out),
            _ => here.push(KeyPlace {
                leaf: key.get_ref().to_string(),
                dotted,
                line: line_column(text, key.span().start).0,
            }),
        }
    }
    out.extend(here);
    out.sort_by_key(|p| p.line);
}

/// Line and column (both from 1, the column in characters) of byte `at` of `text`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let at = (0..=at.min(text.len()))
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

impl Params {
    /// The baseline parameters (MODEL.md §4).
    pub fn baseline() -> Self {
        Self::default()
    }

    /// Read a TOML parameters file on top of the baseline and validate it.
    ///
    /// Every key (tables are flattened: `[bearing] kp = 1` is `kp`) goes through
    /// [`Params::set`]. Errors name the file and, where there is one, the line: a file that
    /// is not UTF-8 TOML, an unknown key or a value of the wrong type (with its tables,
    /// `bearing.kp`), a key given in two tables, values that fail validation.
    pub fn from_toml_file(path: &Path) -> Result<Self, ParamError> {
        let origin = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| ParamError::Io {
            path: origin.clone(),
            source,
        })?;
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
                let (line, column) = line_column(&String::from_utf8_lossy(good), good.len());
                return Err(ParamError::Toml {
                    path: origin,
                    line,
                    column,
                    message: "the file is not UTF-8 text".into(),
                });
            }
        };
        Self::from_toml_str(&text, &origin)
    }

    /// Read TOML text (see [`Params::from_toml_file`]); `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ParamError> {
        let syntax = |e: toml::de::Error| {
            let at = e.span().map_or(0, |s| s.start);
            let (line, column) = line_column(text, at);
            ParamError::Toml {
                path: origin.to_string(),
                line,
                column,
                message: e.message().trim().replace('\n', "; "),
            }
        };
        let spanned = toml::de::DeTable::parse(text).map_err(syntax)?;
        let table: toml::Table = text.parse().map_err(syntax)?;
        let mut places = Vec::new();
        key_places(spanned.get_ref(), "", text, &mut places);
        // Tables are flattened: the same key in two tables would silently set one value.
        for (i, a) in places.iter().enumerate() {
            if let Some(b) = places[..i].iter().find(|b| b.leaf == a.leaf) {
                return Err(ParamError::Duplicate {
                    path: origin.to_string(),
                    key: a.leaf.clone(),
                    first: b.dotted.clone(),
                    first_line: b.line,
                    second: a.dotted.clone(),
                    second_line: a.line,
                });
            }
        }
        let mut p = Self::baseline();
        // `bearing` first: it sets `ring` and `n_pins`, which the file may then only
        // confirm (a contradiction is refused by validation, whatever the order).
        p.apply_table(&table, "", &places, origin, Pass::Bearing)?;
        p.apply_table(&table, "", &places, origin, Pass::Rest)?;
        p.validate().map_err(|e| ParamError::File {
            path: origin.to_string(),
            problem: Box::new(e),
        })?;
        Ok(p)
    }

    fn apply_table(
        &mut self,
        table: &toml::Table,
        prefix: &str,
        places: &[KeyPlace],
        origin: &str,
        pass: Pass,
    ) -> Result<(), ParamError> {
        for (key, value) in table {
            let dotted = format!("{prefix}{key}");
            if !value.is_table() && (key == "bearing") != (pass == Pass::Bearing) {
                continue;
            }
            let v = match value {
                toml::Value::Float(x) => Value::Number(*x),
                toml::Value::Integer(i) => Value::Number(*i as f64),
                toml::Value::Boolean(b) => Value::Bool(*b),
                toml::Value::String(s) => Value::Text(s.clone()),
                toml::Value::Array(a) => {
                    let nums: Option<Vec<f64>> = a
                        .iter()
                        .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
                        .collect();
                    match nums {
                        Some(v) => Value::List(v),
                        None => Value::Text(value.to_string()),
                    }
                }
                toml::Value::Table(t) => {
                    self.apply_table(t, &format!("{dotted}."), places, origin, pass)?;
                    continue;
                }
                other => Value::Text(other.to_string()),
            };
            self.set(key, v).map_err(|e| ParamError::InFile {
                path: origin.to_string(),
                line: places
                    .iter()
                    .find(|p| p.dotted == dotted)
                    .map_or(0, |p| p.line),
                dotted: dotted.clone(),
                problem: Box::new(e),
            })?;
        }
        Ok(())
    }

    /// Apply `key=value` overrides (the studies' `--set`), then validate.
    ///
    /// A `bearing` override is applied before the others, so that `ring`, `n_pins` or a
    /// law's key among the same overrides are checked against it, whatever their order.
    pub fn apply_overrides<S: AsRef<str>>(&mut self, overrides: &[S]) -> Result<(), ParamError> {
        let mut split = Vec::with_capacity(overrides.len());
        for o in overrides {
            let o = o.as_ref();
            let (k, v) = o
                .split_once('=')
                .ok_or_else(|| ParamError::BadOverride(o.to_string()))?;
            split.push((k.trim(), v));
        }
        for bearing_pass in [true, false] {
            for (k, v) in &split {
                if (*k == "bearing") == bearing_pass {
                    self.set(k, Value::parse_cli(v))?;
                }
            }
        }
        self.validate()
    }

    /// Set one parameter by its key. Does not validate (call [`Params::validate`]).
    ///
    /// `bearing` sets `ring` and `n_pins` to the bearing's (`"pins"`: the ring, the pins
    /// kept) and forgets values of law keys the new bearing does not declare.
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), ParamError> {
        let num = |expected: &'static str| -> Result<f64, ParamError> {
            match &value {
                Value::Number(x) => Ok(*x),
                other => Err(ParamError::WrongType {
                    key: key.to_string(),
                    expected,
                    value: other.to_string(),
                }),
            }
        };
        match key {
            "kappa" => self.kappa = num("a number")?,
            "zeta" => self.zeta = num("a number")?,
            "torque_ratio" => self.torque_ratio = num("a number")?,
            "cq_hat" => self.cq_hat = num("a number")?,
            "rho" => self.rho = Some(num("a number")?),
            "R0" => self.r0 = num("a number")?,
            "lp" => self.lp = num("a number")?,
            "kp" => self.kp = num("a number")?,
            "mu" => self.mu = num("a number")?,
            "n_pins" => {
                let x = num("a whole number")?;
                if x < 0.0 || x.fract() != 0.0 || !x.is_finite() || x > 10_000.0 {
                    return Err(ParamError::Invalid(vec![Problem {
                        key: key.into(),
                        value: value.to_string(),
                        reason: "must be a whole number from 0 to 10000".into(),
                    }]));
                }
                self.n_pins = x as usize;
                self.pin_angles = None;
            }
            "pin_angle0" => self.pin_angle0 = num("a number")?,
            "pin_angles" => match &value {
                Value::List(v) => self.pin_angles = Some(v.clone()),
                Value::Number(x) => self.pin_angles = Some(vec![*x]),
                other => {
                    return Err(ParamError::WrongType {
                        key: key.into(),
                        expected: "a list of angles in radians",
                        value: other.to_string(),
                    });
                }
            },
            "kw" => self.kw = Some(num("a number")?),
            "mu_ring" => self.mu_ring = Some(num("a number")?),
            "motor_slope" => self.motor_slope = num("a number")?,
            "friction_v0" => {
                let v0 = num("a number")?;
                self.friction = if v0 == 0.0 {
                    FrictionLaw::Coulomb
                } else {
                    FrictionLaw::Tanh { v0 }
                };
            }
            "ring" => match &value {
                Value::Bool(b) => self.ring = *b,
                other => {
                    return Err(ParamError::WrongType {
                        key: key.into(),
                        expected: "true or false",
                        value: other.to_string(),
                    });
                }
            },
            "bearing" => match &value {
                Value::Text(s) if BearingKind::from_name(s).is_some() => {
                    let b = BearingKind::from_name(s).expect("checked");
                    self.bearing = Some(b);
                    self.ring = b != BearingKind::Free;
                    if b != BearingKind::Pins {
                        self.n_pins = 0;
                        self.pin_angles = None;
                    }
                    self.law_values.retain(|k, _| b.declares(k));
                }
                other => {
                    return Err(ParamError::WrongType {
                        key: key.into(),
                        expected: BEARING_EXPECTED,
                        value: other.to_string(),
                    });
                }
            },
            "drive" => match &value {
                Value::Text(s) if s == "quadratic" => self.drive = DriveKind::QuadraticDrag,
                Value::Text(s) if s == "linear" => self.drive = DriveKind::Linear,
                other => {
                    return Err(ParamError::WrongType {
                        key: key.into(),
                        expected: "\"quadratic\" or \"linear\"",
                        value: other.to_string(),
                    });
                }
            },
            _ => {
                if let Some(i) = STATE_KEYS.iter().position(|k| *k == key) {
                    self.initial[i] = num("a number")?;
                } else if crate::contact::ball_bearing::FLAG_KEYS.contains(&key) {
                    let x = match &value {
                        Value::Bool(b) => f64::from(u8::from(*b)),
                        Value::Number(x) if *x == 0.0 || *x == 1.0 => *x,
                        other => {
                            return Err(ParamError::WrongType {
                                key: key.into(),
                                expected: "true or false",
                                value: other.to_string(),
                            });
                        }
                    };
                    self.law_values.insert(key.to_string(), x);
                } else if law_key(key) {
                    let x = num("a number")?;
                    self.law_values.insert(key.to_string(), x);
                } else {
                    return Err(ParamError::UnknownKey {
                        key: key.to_string(),
                        known: known_keys(),
                    });
                }
            }
        }
        Ok(())
    }

    /// The value of a numeric key, derived values resolved (`rho`, `kw`, `mu_ring`).
    pub fn get(&self, key: &str) -> Option<f64> {
        Some(match key {
            "kappa" => self.kappa,
            "zeta" => self.zeta,
            "torque_ratio" => self.torque_ratio,
            "cq_hat" => self.cq_hat,
            "rho" => self.disk_radius(),
            "R0" => self.r0,
            "lp" => self.lp,
            "kp" => self.kp,
            "mu" => self.mu,
            "n_pins" => self.pin_angle_list().len() as f64,
            "pin_angle0" => self.pin_angle0,
            "kw" => self.ring_stiffness(),
            "mu_ring" => self.ring_friction(),
            "motor_slope" => self.motor_slope,
            "friction_v0" => match self.friction {
                FrictionLaw::Coulomb => 0.0,
                FrictionLaw::Tanh { v0 } => v0,
            },
            _ => match STATE_KEYS.iter().position(|k| *k == key) {
                Some(i) => self.initial[i],
                None => self.law_value(key)?,
            },
        })
    }

    /// Every numeric key with its resolved value, in the order of [`KEYS`], then the keys
    /// the bearing's law declares (its parameters, then its initial values).
    pub fn resolved(&self) -> Vec<(KeyInfo, f64)> {
        let b = self.bearing_kind();
        KEYS.iter()
            .chain(
                b.parameter_keys()
                    .iter()
                    .chain(b.initial_keys())
                    .map(|(k, _)| k),
            )
            .filter_map(|k| self.get(k.key).map(|v| (*k, v)))
            .collect()
    }

    /// The bearing: the one the key `bearing` gave, or else the pinned bearing `ring`
    /// and the pins describe (`"pins"` with any pin, `"ring"` with the ring alone,
    /// `"none"` with neither).
    pub fn bearing_kind(&self) -> BearingKind {
        match self.bearing {
            Some(b) => b,
            None => match (self.pin_angle_list().is_empty(), self.ring) {
                (false, _) => BearingKind::Pins,
                (true, true) => BearingKind::Ring,
                (true, false) => BearingKind::Free,
            },
        }
    }

    /// The value of a key the bearing's law declares: as given, or the law's default;
    /// `None` if the bearing does not declare it.
    pub fn law_value(&self, key: &str) -> Option<f64> {
        let b = self.bearing_kind();
        let (_, default) = b
            .parameter_keys()
            .iter()
            .chain(b.initial_keys())
            .find(|(k, _)| k.key == key)?;
        if let Some(v) = self.law_values.get(key) {
            return Some(*v);
        }
        if b == BearingKind::Ball && key == "bb_clearance" {
            // The ball bearing's default clearance: the free area of the pin tips.
            return Some(self.pin_gap());
        }
        Some(*default)
    }

    /// Initial values of the bearing law's own states (none for rigid obstacles; the ball
    /// bearing's race without translation has only `psi, psi'`).
    pub fn law_initial(&self) -> Vec<f64> {
        let b = self.bearing_kind();
        let n = if b == BearingKind::Ball {
            crate::contact::ball_bearing::state_count(self)
        } else {
            b.initial_keys().len()
        };
        b.initial_keys()
            .iter()
            .take(n)
            .map(|(k, d)| self.law_values.get(k.key).copied().unwrap_or(*d))
            .collect()
    }

    /// The full initial state: the rotor's six ([`Params::initial`]), then the bearing
    /// law's own states ([`Params::law_initial`]).
    pub fn initial_state(&self) -> Vec<f64> {
        self.full_state(&self.initial)
    }

    /// A rotor state `(u, u', v, v', phi, phi')` completed with the bearing law's initial
    /// states: the full state of the system these parameters build.
    pub fn full_state(&self, rotor: &[f64; 6]) -> Vec<f64> {
        let mut x = rotor.to_vec();
        x.extend(self.law_initial());
        x
    }

    /// `Ta = 1.3 kappa^(4/3)`.
    pub fn ta(&self) -> f64 {
        minimum_torque(self.kappa)
    }

    /// `k = kappa^2`, the coupling of translation into rotation.
    pub fn k(&self) -> f64 {
        self.kappa * self.kappa
    }

    /// Disk radius `rho` (default `sqrt(2)/kappa`, a uniform disk).
    pub fn disk_radius(&self) -> f64 {
        self.rho.unwrap_or(SQRT_2 / self.kappa)
    }

    /// Ring stiffness `kw` (default `10 kp`).
    pub fn ring_stiffness(&self) -> f64 {
        self.kw.unwrap_or(10.0 * self.kp)
    }

    /// Ring friction coefficient (default `mu`).
    pub fn ring_friction(&self) -> f64 {
        self.mu_ring.unwrap_or(self.mu)
    }

    /// Gap from the disk rim to the pin tips, `g = R0 - lp`.
    pub fn pin_gap(&self) -> f64 {
        self.r0 - self.lp
    }

    /// The pin angles in radians.
    pub fn pin_angle_list(&self) -> Vec<f64> {
        match &self.pin_angles {
            Some(v) => v.clone(),
            None => (0..self.n_pins)
                .map(|i| self.pin_angle0 + TAU * i as f64 / self.n_pins as f64)
                .collect(),
        }
    }

    /// Check every value; report all problems at once, each naming key, value and reason.
    pub fn validate(&self) -> Result<(), ParamError> {
        let mut problems = Vec::new();
        let mut bad = |key: &str, value: f64, reason: &str| {
            problems.push(Problem {
                key: key.into(),
                value: format!("{value}"),
                reason: reason.into(),
            });
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        if !(positive(self.kappa) && self.kappa < 1.0) {
            bad(
                "kappa",
                self.kappa,
                "must be a finite number in (0, 1): eps is smaller than Rg",
            );
        }
        for (key, x) in [
            ("zeta", self.zeta),
            ("cq_hat", self.cq_hat),
            ("mu", self.mu),
            ("motor_slope", self.motor_slope),
        ] {
            if !non_negative(x) {
                bad(key, x, "must be finite and non-negative");
            }
        }
        if !self.torque_ratio.is_finite() {
            bad("torque_ratio", self.torque_ratio, "must be finite");
        }
        if let Some(rho) = self.rho
            && !positive(rho)
        {
            bad("rho", rho, "the disk radius must be finite and positive");
        }
        if !positive(self.r0) {
            bad("R0", self.r0, "the clearance must be finite and positive");
        }
        if !non_negative(self.lp) {
            bad(
                "lp",
                self.lp,
                "the pin length must be finite and non-negative",
            );
        } else if self.lp >= self.r0 && self.r0.is_finite() {
            bad(
                "lp",
                self.lp,
                &format!(
                    "the pins must be shorter than the clearance R0 = {}",
                    self.r0
                ),
            );
        }
        if !positive(self.kp) {
            bad(
                "kp",
                self.kp,
                "the pin stiffness must be finite and positive",
            );
        }
        if let Some(kw) = self.kw
            && !positive(kw)
        {
            bad("kw", kw, "the ring stiffness must be finite and positive");
        }
        if let Some(m) = self.mu_ring
            && !non_negative(m)
        {
            bad("mu_ring", m, "must be finite and non-negative");
        }
        if let FrictionLaw::Tanh { v0 } = self.friction
            && !positive(v0)
        {
            bad(
                "friction_v0",
                v0,
                "must be positive (or 0 for exact Coulomb friction)",
            );
        }
        if !self.pin_angle0.is_finite() {
            bad("pin_angle0", self.pin_angle0, "must be finite");
        }
        for (key, x) in STATE_KEYS.iter().zip(self.initial) {
            if !x.is_finite() {
                bad(key, x, "the initial state must be finite");
            }
        }
        let angles = self.pin_angle_list();
        for (i, a) in angles.iter().enumerate() {
            if !a.is_finite() {
                bad(
                    "pin_angles",
                    *a,
                    &format!("angle of pin {i} must be finite"),
                );
            }
        }
        for i in 0..angles.len() {
            for j in i + 1..angles.len() {
                let d = (angles[i] - angles[j]).rem_euclid(TAU);
                if d.min(TAU - d) < 1e-9 {
                    bad(
                        "pin_angles",
                        angles[j],
                        &format!("pins {i} and {j} overlap (same angle)"),
                    );
                }
            }
        }
        // The disk at rest (B = 0) must not start inside a contact it cannot leave.
        let (u, v) = (self.initial[0], self.initial[2]);
        if self.ring && (u * u + v * v).sqrt() >= self.r0 && self.r0.is_finite() {
            bad(
                "u0",
                u,
                &format!(
                    "the initial position lies outside the ring clearance R0 = {}",
                    self.r0
                ),
            );
        }
        self.validate_bearing(&mut problems);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(ParamError::Invalid(problems))
        }
    }

    /// The bearing's consistency with `ring` and the pins, and its law's keys.
    fn validate_bearing(&self, problems: &mut Vec<Problem>) {
        let b = self.bearing_kind();
        let named = format!("\"{}\"", b.name());
        let mut conflict = |reason: String| {
            problems.push(Problem {
                key: "bearing".into(),
                value: named.clone(),
                reason,
            });
        };
        if self.bearing.is_some() {
            let pins = self.pin_angle_list().len();
            let with_pins = || match &self.pin_angles {
                Some(a) => format!("pin_angles = {a:?}"),
                None => format!("n_pins = {}", self.n_pins),
            };
            match b {
                BearingKind::Pins if pins == 0 => conflict(format!(
                    "conflicts with {}: the pins bearing needs a pin (bearing \"ring\" is the ring alone, \"none\" no bearing)",
                    with_pins()
                )),
                BearingKind::Ring
                | BearingKind::Free
                | BearingKind::TurningRace
                | BearingKind::Ball
                    if pins > 0 =>
                {
                    conflict(format!(
                        "conflicts with {}: this bearing has no pins (bearing \"pins\" has)",
                        with_pins()
                    ))
                }
                _ => {}
            }
            let wants_ring = b != BearingKind::Free;
            if b != BearingKind::Pins && self.ring != wants_ring {
                conflict(format!(
                    "conflicts with ring = {}: this bearing {}",
                    self.ring,
                    if wants_ring {
                        "has the ring"
                    } else {
                        "has no ring"
                    }
                ));
            }
        }
        for (key, value) in &self.law_values {
            if !b.declares(key) {
                let owners: Vec<String> = BearingKind::ALL
                    .iter()
                    .filter(|o| o.declares(key))
                    .map(|o| format!("\"{}\"", o.name()))
                    .collect();
                problems.push(Problem {
                    key: key.clone(),
                    value: format!("{value}"),
                    reason: format!(
                        "not a key of bearing {named} (a key of bearing {})",
                        owners.join(", ")
                    ),
                });
            } else if !value.is_finite() {
                problems.push(Problem {
                    key: key.clone(),
                    value: format!("{value}"),
                    reason: "must be finite".into(),
                });
            } else if key == "race_inertia" && *value <= 0.0 {
                problems.push(Problem {
                    key: key.clone(),
                    value: format!("{value}"),
                    reason: "the race's inertia must be positive".into(),
                });
            }
        }
        if b == BearingKind::Ball {
            crate::contact::ball_bearing::validate(self, problems);
        }
    }

    /// The parameters as TOML text that [`Params::from_toml_str`] reads back to `self`.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        for (info, value) in self.resolved() {
            if info.key == "n_pins" && self.pin_angles.is_some() {
                continue;
            }
            if info.key == "n_pins" {
                s.push_str(&format!("{} = {}\n", info.key, value as usize));
            } else if crate::contact::ball_bearing::FLAG_KEYS.contains(&info.key) {
                s.push_str(&format!("{} = {}\n", info.key, value != 0.0));
            } else {
                s.push_str(&format!("{} = {:?}\n", info.key, value));
            }
        }
        if let Some(a) = &self.pin_angles {
            s.push_str(&format!("pin_angles = {a:?}\n"));
        }
        s.push_str(&format!("ring = {}\n", self.ring));
        if let Some(b) = self.bearing {
            s.push_str(&format!("bearing = \"{}\"\n", b.name()));
        }
        let drive = match self.drive {
            DriveKind::QuadraticDrag => "quadratic",
            DriveKind::Linear => "linear",
        };
        s.push_str(&format!("drive = \"{drive}\"\n"));
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_key_is_named() {
        let mut p = Params::baseline();
        let e = p.apply_overrides(&["kapa=0.03"]).unwrap_err().to_string();
        assert!(e.contains("`kapa`"), "{e}");
    }

    #[test]
    fn every_problem_is_reported() {
        let e = Params::from_toml_str("kp = -1.0\nlp = 5.0\nrho = nan\n", "test")
            .unwrap_err()
            .to_string();
        for needle in [
            "kp = -1",
            "lp = 5",
            "rho = NaN",
            "shorter than the clearance R0 = 4.47",
        ] {
            assert!(e.contains(needle), "missing {needle:?} in {e}");
        }
    }

    #[test]
    fn toml_round_trip() {
        let mut p = Params::baseline();
        p.apply_overrides(&[
            "kappa=0.02",
            "n_pins=6",
            "ring=false",
            "drive=linear",
            "motor_slope=0.5",
        ])
        .unwrap();
        let q = Params::from_toml_str(&p.to_toml(), "round trip").unwrap();
        for (a, b) in p.resolved().iter().zip(q.resolved()) {
            assert_eq!(a.1, b.1, "{}", a.0.key);
        }
        assert!(!q.ring);
        assert_eq!(q.drive, DriveKind::Linear);
    }

    #[test]
    fn overlapping_pins_rejected() {
        let mut p = Params::baseline();
        let e = p
            .apply_overrides(&["pin_angles=0,1.0,6.283185307179586"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("pins 0 and 2 overlap"), "{e}");
    }

    #[test]
    fn derived_values_follow_kappa() {
        let mut p = Params::baseline();
        p.apply_overrides(&["kappa=0.02"]).unwrap();
        assert!((p.disk_radius() - SQRT_2 / 0.02).abs() < 1e-12);
        assert_eq!(p.ring_stiffness(), 10.0 * p.kp);
    }
}
