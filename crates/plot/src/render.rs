//! Drawing a figure with plotters, on the bitmap and the SVG backend alike: the title,
//! the layout of the panels, and what every panel shares (fonts, sizes, errors).
//! The panels themselves are drawn by [`crate::chart2d`] and [`crate::chart3d`].

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, Result};
use crate::figure::{AnyPanel, Figure, Layout, SvgPoints};

const FONT: &str = "sans-serif";

/// A plotters backend whose errors can be kept in a [`PlotError`].
pub(crate) trait Backend: DrawingBackend<ErrorType: 'static> {}

impl<T: DrawingBackend> Backend for T where T::ErrorType: 'static {}

/// A drawing area in pixels of a backend.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;

/// What the figure is being drawn for.
#[derive(Clone, Copy)]
pub(crate) enum Target {
    /// The PNG.
    Bitmap,
    /// The SVG, with its dot policy.
    Svg(SvgPoints),
}

/// Per-render constants.
pub(crate) struct Ctx<'p> {
    /// The output being drawn, for error messages.
    pub(crate) name: &'p Path,
    /// PNG or SVG.
    pub(crate) target: Target,
    /// The figure's font scale.
    pub(crate) scale: f64,
}

impl Ctx<'_> {
    /// `base` pixels at the figure's font scale.
    pub(crate) fn px(&self, base: f64) -> f64 {
        base * self.scale
    }
    /// Black text of `base` pixels at the figure's font scale.
    pub(crate) fn font(&self, base: f64) -> TextStyle<'static> {
        TextStyle::from((FONT, self.px(base)).into_font()).color(&BLACK)
    }
    /// Turns a plotters error into a render error naming the output.
    pub(crate) fn err<E: std::fmt::Display>(&self) -> impl Fn(E) -> PlotError + '_ {
        move |e| PlotError::Render {
            path: self.name.to_path_buf(),
            message: e.to_string(),
        }
    }
}

pub(crate) fn render_rgb(fig: &Figure, name: &Path) -> Result<Vec<u8>> {
    crate::ensure_fonts(name)?;
    let ctx = Ctx {
        name,
        target: Target::Bitmap,
        scale: fig.font_scale,
    };
    let mut buf = vec![255u8; fig.width as usize * fig.height as usize * 3];
    {
        let root =
            BitMapBackend::with_buffer(&mut buf, (fig.width, fig.height)).into_drawing_area();
        draw_figure(&root, fig, &ctx)?;
        root.present().map_err(ctx.err())?;
    }
    Ok(buf)
}

pub(crate) fn render_svg(fig: &Figure, name: &Path) -> Result<String> {
    crate::ensure_fonts(name)?;
    let ctx = Ctx {
        name,
        target: Target::Svg(fig.svg_points),
        scale: fig.font_scale,
    };
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (fig.width, fig.height)).into_drawing_area();
        draw_figure(&root, fig, &ctx)?;
        root.present().map_err(ctx.err())?;
    }
    // plotters writes embedded images as "data:png"; the media type is image/png.
    Ok(s.replace("href=\"data:png;base64,", "href=\"data:image/png;base64,"))
}

fn draw_figure<DB: Backend>(root: &Area<DB>, fig: &Figure, ctx: &Ctx) -> Result<()> {
    root.fill(&WHITE).map_err(ctx.err())?;
    let mut area = root.clone();
    if !fig.title.is_empty() {
        let h = (ctx.px(20.0) * 1.9).round() as u32;
        let (top, rest) = area.split_vertically(h.min(fig.height / 2));
        let (w, th) = top.dim_in_pixel();
        let style = ctx.font(20.0).pos(Pos::new(HPos::Center, VPos::Center));
        top.draw_text(&fig.title, &style, ((w / 2) as i32, (th / 2) as i32))
            .map_err(ctx.err())?;
        area = rest;
    }
    let n = fig.panels.len();
    if n == 0 {
        return Ok(());
    }
    let cells: Vec<DrawingArea<DB, Shift>> = match fig.layout {
        Layout::Grid { rows, cols } => area.split_evenly((rows, cols)),
        Layout::MainAndRow { main_fraction } => {
            if n == 1 {
                vec![area]
            } else {
                let (_, h) = area.dim_in_pixel();
                let (top, bottom) =
                    area.split_vertically((f64::from(h) * main_fraction).round() as u32);
                let mut v = vec![top];
                v.extend(bottom.split_evenly((1, n - 1)));
                v
            }
        }
    };
    for (panel, cell) in fig.panels.iter().zip(cells.iter()) {
        match panel {
            AnyPanel::Flat(p) => crate::chart2d::draw_panel(cell, p, ctx)?,
            AnyPanel::Solid(p) => crate::chart3d::draw_panel3d(cell, p, ctx)?,
        }
    }
    Ok(())
}

/// The chart frame every panel starts from: margin and, when there is one, the title.
pub(crate) fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &'b str,
    margin: f64,
    ctx: &Ctx,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder.margin(ctx.px(margin) as u32);
    if !title.is_empty() {
        builder.caption(title, ctx.font(16.0));
    }
    builder
}
