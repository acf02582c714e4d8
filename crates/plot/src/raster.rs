//! Scatter dots on the pixel grid: deduplication, drawing, and the embedded raster
//! image an SVG uses for dense panels.
//!
//! A point drawn at pixel `(px, py)` of a `w × h` plotting area occupies cell
//! `py · w + px`; of all points that fall on one cell the last one gives its colour,
//! and each cell is drawn once, so the cost is bounded by the area, not the point count.

use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::Color as _;

use crate::color::{Color, palette};
use crate::error::{PlotError, Result};
use crate::panel::{PointColors, Scatter};
use crate::render::{Area, Backend, Ctx};

/// Pixel cells hit by a scatter series: `(x, y, colour)` relative to the plotting area.
pub(crate) type Dots = Vec<(i32, i32, Color)>;

/// Deduplicates scatter points on the pixel grid of the plotting area.
pub(crate) struct DotGrid {
    w: usize,
    h: usize,
    cells: Vec<u32>,
}

impl DotGrid {
    pub(crate) fn new(w: u32, h: u32) -> Self {
        let (w, h) = (w.max(1) as usize, h.max(1) as usize);
        Self {
            w,
            h,
            cells: vec![0; w * h],
        }
    }
    /// Rasterises one series. `map` returns the pixel of a point relative to the
    /// plotting area, or `None` when it is not drawable.
    pub(crate) fn collect(
        &mut self,
        n: usize,
        map: impl Fn(usize) -> Option<(i32, i32)>,
        color: impl Fn(usize) -> Color,
    ) -> Dots {
        let mut hit = Vec::new();
        for i in 0..n {
            let Some((px, py)) = map(i) else { continue };
            let (px, py) = (
                px.clamp(0, self.w as i32 - 1) as usize,
                py.clamp(0, self.h as i32 - 1) as usize,
            );
            let k = py * self.w + px;
            if self.cells[k] == 0 {
                hit.push(k);
            }
            self.cells[k] = color(i).pack() | (1 << 24);
        }
        hit.sort_unstable();
        hit.iter()
            .map(|&k| {
                let c = Color::unpack(self.cells[k] & 0xFF_FFFF);
                self.cells[k] = 0;
                ((k % self.w) as i32, (k / self.w) as i32, c)
            })
            .collect()
    }
}

/// Draws dots of diameter `size` (one pixel below 2).
pub(crate) fn draw_dots<DB: Backend>(
    area: &Area<DB>,
    dots: &Dots,
    size: f64,
    ctx: &Ctx,
) -> Result<()> {
    if size.is_finite() && size >= 2.0 {
        let r = (size / 2.0).round().max(1.0) as u32;
        for &(x, y, c) in dots {
            area.draw(&Circle::new((x, y), r, c.to_plotters().filled()))
                .map_err(ctx.err())?;
        }
    } else {
        for &(x, y, c) in dots {
            area.draw_pixel((x, y), &c.to_plotters())
                .map_err(ctx.err())?;
        }
    }
    Ok(())
}

/// The dots of several series drawn on a white `w × h` bitmap, as one image element.
pub(crate) fn raster_image<'s>(
    w: u32,
    h: u32,
    series: impl Iterator<Item = (&'s Dots, f64)>,
    ctx: &Ctx,
) -> Result<BitMapElement<'static, (i32, i32)>> {
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let img = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        for (d, size) in series {
            draw_dots(&img, d, size, ctx)?;
        }
        img.present().map_err(ctx.err())?;
    }
    BitMapElement::with_owned_buffer((0, 0), (w, h), buf).ok_or_else(|| PlotError::Render {
        path: ctx.name.to_path_buf(),
        message: "raster buffer has the wrong size".into(),
    })
}

/// The colour of point `i` of a scatter series; an error when per-point colours do not
/// match the number of points.
pub(crate) fn scatter_color(s: &Scatter) -> Result<Box<dyn Fn(usize) -> Color + '_>> {
    let n = s.points.len();
    let mismatch = |got: usize| PlotError::LengthMismatch {
        what: format!(
            "scatter '{}' colours",
            s.label.as_deref().unwrap_or("(unlabelled)")
        ),
        got,
        expected: n,
    };
    Ok(match &s.colors {
        PointColors::Single(c) => {
            let c = *c;
            Box::new(move |_| c)
        }
        PointColors::PerPoint(v) => {
            if v.len() != n {
                return Err(mismatch(v.len()));
            }
            Box::new(move |i| v[i])
        }
        PointColors::Categories { index, .. } => {
            if index.len() != n {
                return Err(mismatch(index.len()));
            }
            Box::new(move |i| palette(usize::from(index[i])))
        }
    })
}
