//! Lines clipped to the plotting area.
//!
//! plotters does not clip series to the plotting area: a vertex outside is moved onto
//! the edge, which bends the line (plotters-rs/plotters#429; backend clipping is
//! plotters-rs/plotters#622, open). So each segment is clipped here with Liang–Barsky
//! in axis space (`t` of [`crate::coords`]): for `P(s) = a + s (b - a)`, `s ∈ [0, 1]`,
//! each side `p_k s ≤ q_k` narrows `[s0, s1]`, and the segment is kept when `s0 ≤ s1`.
//! Clipped segments are then joined into polylines in pixels.

use plotters::prelude::*;

use crate::error::Result;
use crate::render::{Area, Backend, Ctx};

/// A point in axis space or in data units.
pub(crate) type Pt = (f64, f64);

/// A clipped segment: both ends, and whether each was moved.
pub(crate) type Clipped = (Pt, Pt, bool, bool);

/// Liang–Barsky clip of the segment `a`–`b` to the box `x × y`; returns the clipped
/// ends and whether each end was moved, or `None` when nothing is inside.
pub(crate) fn clip(a: Pt, b: Pt, (x0, x1): Pt, (y0, y1): Pt) -> Option<Clipped> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

/// Polylines in pixels, built vertex by vertex; repeated pixels are dropped and runs of
/// fewer than two vertices are discarded.
#[derive(Default)]
pub(crate) struct Runs {
    done: Vec<Vec<(i32, i32)>>,
    cur: Vec<(i32, i32)>,
}

impl Runs {
    /// Appends a vertex to the current run.
    pub(crate) fn push(&mut self, p: (i32, i32)) {
        if self.cur.last() != Some(&p) {
            self.cur.push(p);
        }
    }
    /// Ends the current run.
    pub(crate) fn flush(&mut self) {
        if self.cur.len() >= 2 {
            self.done.push(std::mem::take(&mut self.cur));
        } else {
            self.cur.clear();
        }
    }
    /// Whether the current run is empty.
    pub(crate) fn is_open(&self) -> bool {
        !self.cur.is_empty()
    }
    /// Draws every run with `style`.
    pub(crate) fn draw<DB: Backend>(
        mut self,
        area: &Area<DB>,
        style: ShapeStyle,
        ctx: &Ctx,
    ) -> Result<()> {
        self.flush();
        for run in self.done {
            area.draw(&PathElement::new(run, style))
                .map_err(ctx.err())?;
        }
        Ok(())
    }
}

/// The polylines of `points` clipped to the box `(xr, yr)` of axis space: `ok` says
/// whether a point can be drawn, `t` maps it to axis space, `to_px` from axis space to
/// pixels.
pub(crate) fn clipped_runs(
    points: &[Pt],
    ok: &dyn Fn(Pt) -> bool,
    t: &dyn Fn(Pt) -> Pt,
    to_px: &dyn Fn(Pt) -> (i32, i32),
    (xr, yr): (Pt, Pt),
) -> Runs {
    let mut runs = Runs::default();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(ok(a) && ok(b)) {
            runs.flush();
            continue;
        }
        match clip(t(a), t(b), xr, yr) {
            None => runs.flush(),
            Some((ca, cb, moved_a, moved_b)) => {
                if moved_a || !runs.is_open() {
                    runs.flush();
                    runs.push(to_px(ca));
                }
                runs.push(to_px(cb));
                if moved_b {
                    runs.flush();
                }
            }
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_inside_and_across() {
        let b = ((0.0, 1.0), (0.0, 1.0));
        let (a, c, ma, mc) = clip((0.2, 0.2), (0.8, 0.8), b.0, b.1).unwrap();
        assert_eq!((a, c, ma, mc), ((0.2, 0.2), (0.8, 0.8), false, false));
        let (a, c, ma, mc) = clip((-1.0, 0.5), (2.0, 0.5), b.0, b.1).unwrap();
        assert!((a.0 - 0.0).abs() < 1e-12 && (c.0 - 1.0).abs() < 1e-12 && ma && mc);
        assert!(clip((2.0, 2.0), (3.0, 3.0), b.0, b.1).is_none());
    }
}
