//! Points beyond a robust range ([`crate::Range::Auto`]): each is drawn on the edge of
//! the plotting area it lies beyond, as a triangle pointing outwards in its colour, and
//! a note in the panel says how many lie beyond each edge and how far the farthest one
//! reaches, e.g. "1 point above (max 3000)".

use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::clip::Pt;
use crate::color::Color;
use crate::error::Result;
use crate::panel::{LegendPosition, Panel, Range};
use crate::render::{Area, Backend, Ctx};

/// The four edges: left, right, below, above.
const EDGES: [&str; 4] = ["left", "right", "below", "above"];

/// Points beyond the edges of a panel with robust ranges.
pub(crate) struct Marks {
    /// Whether the x and the y axis mark outliers (robust ranges only).
    on: (bool, bool),
    /// The plotting box in axis space.
    bounds: (Pt, Pt),
    /// Per edge: count and the farthest value in data units.
    edges: [(usize, f64); 4],
    /// Axis-space position on the edge, pointing direction (edge index), colour.
    points: Vec<(Pt, usize, Color)>,
}

impl Marks {
    /// Marks for `panel`, whose plotting box in axis space is `bounds`.
    pub(crate) fn new(panel: &Panel, bounds: (Pt, Pt)) -> Self {
        let robust = |r: Range| matches!(r, Range::Auto { .. });
        Self {
            on: (robust(panel.x.range), robust(panel.y.range)),
            bounds,
            edges: [(0, f64::NAN); 4],
            points: Vec::new(),
        }
    }

    /// Considers a drawable point `p` (data units) at `t` (axis space).
    pub(crate) fn add(&mut self, p: Pt, t: Pt, c: Color) {
        let ((x0, x1), (y0, y1)) = self.bounds;
        let edge = if self.on.1 && t.1 > y1 {
            Some((3, p.1, true))
        } else if self.on.1 && t.1 < y0 {
            Some((2, p.1, false))
        } else if self.on.0 && t.0 > x1 {
            Some((1, p.0, true))
        } else if self.on.0 && t.0 < x0 {
            Some((0, p.0, false))
        } else {
            None
        };
        let Some((k, v, high)) = edge else { return };
        // Beyond an edge along one axis, but also outside the other axis's fixed range:
        // not shown, like any point outside a fixed range.
        let (cx, cy) = (t.0.clamp(x0, x1), t.1.clamp(y0, y1));
        let other_in = if k >= 2 {
            (x0..=x1).contains(&t.0) || self.on.0
        } else {
            (y0..=y1).contains(&t.1) || self.on.1
        };
        if !other_in {
            return;
        }
        let e = &mut self.edges[k];
        e.0 += 1;
        e.1 = match (e.1.is_nan(), high) {
            (true, _) => v,
            (false, true) => e.1.max(v),
            (false, false) => e.1.min(v),
        };
        self.points.push(((cx, cy), k, c));
    }

    /// Draws the triangles (`to_px` maps axis space to pixels of `pa`) and the note,
    /// placed in the top-left corner, or the bottom-left one when the legend is there.
    pub(crate) fn draw<DB: Backend>(
        &self,
        pa: &Area<DB>,
        to_px: &dyn Fn(Pt) -> (i32, i32),
        legend: LegendPosition,
        ctx: &Ctx,
    ) -> Result<()> {
        if self.points.is_empty() {
            return Ok(());
        }
        let s = ctx.px(5.0).round().max(3.0) as i32;
        let mut seen = std::collections::HashSet::new();
        for &(q, k, c) in &self.points {
            let (x, y) = to_px(q);
            if !seen.insert((x, y, k)) {
                continue;
            }
            // Tip on the edge, base inside.
            let tri = match k {
                0 => [(x, y), (x + s, y - s), (x + s, y + s)],
                1 => [(x, y), (x - s, y - s), (x - s, y + s)],
                2 => [(x, y), (x - s, y - s), (x + s, y - s)],
                _ => [(x, y), (x - s, y + s), (x + s, y + s)],
            };
            pa.draw(&Polygon::new(tri.to_vec(), c.to_plotters().filled()))
                .map_err(ctx.err())?;
            pa.draw(&PathElement::new(
                vec![tri[0], tri[1], tri[2], tri[0]],
                BLACK.stroke_width(1),
            ))
            .map_err(ctx.err())?;
        }
        let note = self
            .edges
            .iter()
            .zip(EDGES)
            .filter(|(e, _)| e.0 > 0)
            .map(|(&(n, v), edge)| {
                let what = if n == 1 { "point" } else { "points" };
                let far = if edge == "left" || edge == "below" {
                    "min"
                } else {
                    "max"
                };
                format!("{n} {what} {edge} ({far} {})", short(v))
            })
            .collect::<Vec<_>>()
            .join("; ");
        let style = ctx.font(13.0);
        let (tw, th) = pa.estimate_text_size(&note, &style).map_err(ctx.err())?;
        let (_, ph) = pa.dim_in_pixel();
        let m = ctx.px(8.0) as i32;
        let (x, y) = if legend == LegendPosition::TopLeft {
            (m, ph as i32 - m - th as i32)
        } else {
            (m, m)
        };
        let bg = [(x - 3, y - 2), (x + tw as i32 + 3, y + th as i32 + 2)];
        pa.draw(&Rectangle::new(bg, WHITE.filled()))
            .map_err(ctx.err())?;
        pa.draw(&Rectangle::new(bg, RGBColor(160, 160, 160)))
            .map_err(ctx.err())?;
        pa.draw_text(&note, &style.pos(Pos::new(HPos::Left, VPos::Top)), (x, y))
            .map_err(ctx.err())
    }
}

/// Three significant digits, in scientific notation beyond `[1e-3, 1e5)`.
fn short(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}")
    } else {
        let d = if a == 0.0 {
            0
        } else {
            (2 - a.log10().floor() as i32).max(0) as usize
        };
        let s = format!("{v:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}
