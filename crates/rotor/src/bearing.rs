//! The back-up bearings the studies compare on one rotor: a rotor's parameters turned
//! into those of the same rotor in another bearing.
//!
//! Figure 6 (and Figure 9, the claims' checks) compare the paper's pinned bearing, the ring
//! alone with its pins removed (the clearance `R0`) and no bearing at all
//! ([`Bearing::FIGURE_6`]). The `bearings` study compares the pinned bearing with bearings
//! of **the same free clearance** `g = R0 - lp` (the gap of the pin tips with the disk
//! centred): the ring alone at radius `R0 - lp` ([`Bearing::Ring`]) and the ball bearing
//! whose bore clears the rim by `R0 - lp` ([`Bearing::Ball`]), with the free rotor as the
//! reference ([`Bearing::COMPARED`]).

use std::collections::BTreeMap;

use model::params::Value;
use model::{BearingKind, Params};

/// A back-up bearing of a rotor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bearing {
    /// Pins and ring, as in the parameters.
    Pinned = 0,
    /// The ring alone (`n_pins = 0`), at the parameters' `R0`: the paper's "pins
    /// removed".
    RingOnly = 1,
    /// No bearing (`n_pins = 0`, `ring = false`).
    Free = 2,
    /// The ring alone at the pinned bearing's free clearance: `n_pins = 0`,
    /// `R0 := R0 - lp`.
    Ring = 3,
    /// The ball bearing (`bearing = "ball"`) whose bore clears the rim by the pinned
    /// bearing's free clearance: `bb_clearance = R0 - lp`, its other keys from a
    /// [`BallKeys`].
    Ball = 4,
}

/// The ball bearing's own keys (every key `bearing = "ball"` declares but
/// `bb_clearance`, which [`Bearing::Ball`] sets to `R0 - lp`), with their values.
#[derive(Clone, Debug, PartialEq)]
pub struct BallKeys(pub BTreeMap<String, f64>);

impl BallKeys {
    /// The ball bearing's keys at the law's defaults (`model::contact::ball_bearing`).
    pub fn defaults() -> Self {
        let ball = BearingKind::Ball;
        let keys = (ball.parameter_keys().iter())
            .chain(ball.initial_keys())
            .filter(|(k, _)| k.key != "bb_clearance")
            .map(|(k, v)| (k.key.to_string(), *v))
            .collect();
        BallKeys(keys)
    }

    /// The ball bearing's keys of a parameter set with `bearing = "ball"` (a
    /// ball-bearing parameters file such as `data/params/ball-bearing.toml`): each as
    /// given there, or the law's default. The file's rotor keys and its `bb_clearance`
    /// are not taken.
    pub fn from_params(q: &Params) -> anyhow::Result<Self> {
        anyhow::ensure!(
            q.bearing_kind() == BearingKind::Ball,
            "the ball bearing's keys must come from parameters with bearing = \"ball\", not \"{}\"",
            q.bearing_kind().name()
        );
        let mut keys = Self::defaults().0;
        for (k, v) in keys.iter_mut() {
            if let Some(x) = q.law_value(k) {
                *v = x;
            }
        }
        Ok(BallKeys(keys))
    }
}

impl Bearing {
    /// The three bearings of Figure 6, in code order.
    pub const ALL: [Bearing; 3] = [Bearing::Pinned, Bearing::RingOnly, Bearing::Free];

    /// The three bearings of Figure 6 ([`Bearing::ALL`]).
    pub const FIGURE_6: [Bearing; 3] = Bearing::ALL;

    /// The bearings the `bearings` study compares on the same free clearance, and the free
    /// rotor as the reference.
    pub const COMPARED: [Bearing; 4] =
        [Bearing::Pinned, Bearing::Ring, Bearing::Ball, Bearing::Free];

    /// Short name (HDF5 group and legend).
    pub fn name(self) -> &'static str {
        match self {
            Bearing::Pinned => "pinned",
            Bearing::RingOnly => "ring_only",
            Bearing::Free => "free",
            Bearing::Ring => "ring",
            Bearing::Ball => "ball",
        }
    }

    /// The three bearings `fig6` and `fig9` compare on the parameters `p`:
    /// [`Bearing::ALL`], or, when `p` is a ball bearing (`bearing = "ball"`), the ball
    /// bearing in the pinned bearing's place, the ring alone and no bearing.
    pub fn compared(p: &Params) -> [Bearing; 3] {
        if p.bearing_kind() == BearingKind::Ball {
            [Bearing::Ball, Bearing::RingOnly, Bearing::Free]
        } else {
            Bearing::ALL
        }
    }

    /// The parameters of this bearing. [`Bearing::Ball`] keeps a ball bearing's own
    /// parameters as they are, and gives any other rotor the law's default keys
    /// ([`BallKeys::defaults`]); from a ball bearing's parameters the other bearings
    /// drop it (`bearing = "ring"` or `"none"`, without its keys).
    pub fn apply(self, p: &Params) -> Params {
        if self == Bearing::Ball && p.bearing_kind() == BearingKind::Ball {
            return p.clone();
        }
        self.apply_with(p, &BallKeys::defaults())
    }

    /// The parameters of this bearing, [`Bearing::Ball`] with the keys `ball` (the other
    /// bearings do not read them).
    pub fn apply_with(self, p: &Params, ball: &BallKeys) -> Params {
        let mut q = p.clone();
        let from_ball = p.bearing_kind() == BearingKind::Ball;
        let drop_ball = |q: &mut Params, kind: BearingKind| {
            if from_ball {
                q.ring = kind == BearingKind::Ring;
                q.bearing = Some(kind);
                q.law_values.clear();
            }
        };
        match self {
            Bearing::Pinned => {}
            Bearing::RingOnly => {
                q.n_pins = 0;
                q.pin_angles = None;
                drop_ball(&mut q, BearingKind::Ring);
            }
            Bearing::Free => {
                q.n_pins = 0;
                q.pin_angles = None;
                q.ring = false;
                drop_ball(&mut q, BearingKind::Free);
            }
            Bearing::Ring => {
                q.n_pins = 0;
                q.pin_angles = None;
                q.r0 = p.pin_gap();
                drop_ball(&mut q, BearingKind::Ring);
            }
            Bearing::Ball => {
                q.set("bearing", Value::Text("ball".into()))
                    .expect("\"ball\" is a bearing");
                for (k, v) in &ball.0 {
                    q.law_values.insert(k.clone(), *v);
                }
                q.law_values.insert("bb_clearance".into(), p.pin_gap());
            }
        }
        q
    }
}
