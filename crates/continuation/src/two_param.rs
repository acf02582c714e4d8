//! Two-parameter curves of codimension-one points (fold, period doubling,
//! Neimark-Sacker, grazing) in a plane `(p, q)`.
//!
//! ```text
//!     C = { (p, q) : F(x, p, q) = P^k(x; p, q) - x - s = 0,  psi(x, p, q) = 0 },
//! ```
//!
//! `psi` the test function of the point's kind ([`crate::continuation`]). The curve is
//! followed with `q` as its parameter: at each `q_j` the one-parameter branch in `p` is
//! restarted a distance `backoff` before the previous point (on the side it was
//! approached from, where the orbit is known to exist), from the previous slice's orbit
//! there, and the
//! first point of the kind is located on it by the one-parameter machinery. This needs
//! the curve to be a graph over `q` between consecutive values (no turning point in `q`);
//! where that fails the curve stops and says so.

use crate::continuation::{
    Bifurcation, BifurcationKind, BranchPoint, ContSettings, Family, continue_branch,
};
use crate::error::Error;
use crate::section::Section;

/// A family of systems with two parameters.
pub trait Family2 {
    /// The system type.
    type System: integrator::TangentSystem + Clone;
    /// The system at `(p, q)`.
    fn build(&self, p: f64, q: f64) -> Self::System;
}

/// The one-parameter slice `q = const` of a [`Family2`].
struct Slice<'a, F> {
    fam: &'a F,
    q: f64,
}

impl<F: Family2> Family for Slice<'_, F> {
    type System = F::System;
    fn build(&self, p: f64) -> F::System {
        self.fam.build(p, self.q)
    }
}

/// Settings of a two-parameter curve.
#[derive(Clone, Debug)]
pub struct CurveSettings {
    /// The one-parameter continuation used at each `q` (its `p_min`/`p_max` are replaced by
    /// a window `[p - backoff, p + reach]` around the expected point).
    pub cont: ContSettings,
    /// How far before the previous point (in `p`, along the approach) each slice starts.
    pub backoff: f64,
    /// How far beyond the previous point each slice may search.
    pub reach: f64,
}

impl Default for CurveSettings {
    fn default() -> Self {
        CurveSettings {
            cont: ContSettings::default(),
            backoff: 0.05,
            reach: 0.5,
        }
    }
}

/// A point of a two-parameter curve.
#[derive(Clone, Debug)]
pub struct CurvePoint {
    /// The second parameter.
    pub q: f64,
    /// The located point (its `p` is the first parameter).
    pub point: BranchPoint,
    /// For a grazing: the grazed gap events.
    pub events: Vec<usize>,
}

/// A computed curve.
#[derive(Clone, Debug, Default)]
pub struct Curve {
    /// The points, in the order of the `q` values.
    pub points: Vec<CurvePoint>,
    /// Why the curve stopped before the last `q` value (`None`: it did not).
    pub stopped: Option<String>,
}

/// Follows the codimension-one point `start` (located at `q0` with the one-parameter
/// continuation, approached in the direction `approach` of `p`) through the values
/// `qs` (in order; the first should be near `q0`).
pub fn follow_curve<F: Family2>(
    fam: &F,
    section: &Section,
    start: &Bifurcation,
    q0: f64,
    approach: f64,
    qs: &[f64],
    set: &CurveSettings,
) -> Result<Curve, Error> {
    for (name, v) in [("backoff", set.backoff), ("reach", set.reach)] {
        if v.is_nan() || v <= 0.0 {
            return Err(Error::InvalidSetting { name, value: v });
        }
    }
    let dir = if approach < 0.0 { -1.0 } else { 1.0 };
    let kind = start.kind;
    let mut curve = Curve {
        points: vec![CurvePoint {
            q: q0,
            point: start.point.clone(),
            events: start.events.clone(),
        }],
        stopped: None,
    };
    for &q in qs {
        let last = &curve.points.last().expect("the curve has its start").point;
        let p_start = last.p - dir * set.backoff;
        let mut cont = set.cont.clone();
        let (a, b) = (last.p - dir * set.backoff, last.p + dir * set.reach);
        cont.p_min = a.min(b) - set.cont.h_max;
        cont.p_max = a.max(b) + set.cont.h_max;
        if kind == BifurcationKind::Grazing {
            cont.grazing = true;
        }
        // Only the slice's point is wanted: nothing past it.
        cont.stop_at = Some(kind);
        // The guess: the previous slice's orbit at the back-off point (on the side the
        // point was approached from, so clear of whatever happens at the point itself).
        let q_prev = curve.points.last().map_or(q0, |c| c.q);
        let prev_slice = Slice { fam, q: q_prev };
        let guess = match crate::shooting::find_orbit(
            &prev_slice.build(p_start),
            section,
            &last.x,
            &cont.shoot,
        ) {
            Ok(o) => o.x,
            // Newton straight from the point may not reach the back-off (from a grazing
            // state an iterate can hit the obstacle): walk back along the previous slice.
            Err(_) => back_off(&prev_slice, section, last, p_start, &cont)
                .unwrap_or_else(|| last.x.clone()),
        };
        let slice = Slice { fam, q };
        let found = continue_branch(&slice, section, &guess, p_start, dir, &cont).map(|br| {
            br.bifurcations
                .into_iter()
                .find(|b| b.kind == kind && (b.point.p - p_start) * dir >= 0.0)
        });
        match found {
            Ok(Some(b)) => curve.points.push(CurvePoint {
                q,
                point: b.point,
                events: b.events,
            }),
            Ok(None) => {
                curve.stopped = Some(format!(
                    "no {kind:?} point within p in [{}, {}] at q = {q}",
                    cont.p_min, cont.p_max
                ));
                break;
            }
            Err(e) => {
                curve.stopped = Some(format!("at q = {q}: {e}"));
                break;
            }
        }
    }
    Ok(curve)
}

/// The orbit of `slice` at `p_start`, reached by continuing from the curve point `last`
/// (an orbit of `slice`) toward `p_start` without bifurcation handling; `None` if the
/// continuation does not get there.
fn back_off<F: Family>(
    slice: &F,
    section: &Section,
    last: &BranchPoint,
    p_start: f64,
    cont: &ContSettings,
) -> Option<Vec<f64>> {
    let dir = (p_start - last.p).signum();
    let walk = ContSettings {
        p_min: last.p.min(p_start) - cont.h_max,
        p_max: last.p.max(p_start) + cont.h_max,
        grazing: false,
        stop_at: None,
        ..cont.clone()
    };
    let br = continue_branch(slice, section, &last.x, last.p, dir, &walk).ok()?;
    let near = br
        .points
        .iter()
        .min_by(|a, b| (a.p - p_start).abs().total_cmp(&(b.p - p_start).abs()))?;
    crate::shooting::find_orbit(&slice.build(p_start), section, &near.x, &cont.shoot)
        .ok()
        .map(|o| o.x)
}
