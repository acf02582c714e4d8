//! Drawing figures with plotters, on the bitmap and the SVG backend alike.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::color::{Color, palette};
use crate::error::{PlotError, Result};
use crate::figure::{AnyPanel, Figure, Layout, SvgPoints};
use crate::panel::{Axis, Layer, LegendPosition, Line, Panel, PointColors, Range, Scale, Scatter};
use crate::view3d::Panel3d;

const FONT: &str = "sans-serif";

/// What the figure is being drawn for.
#[derive(Clone, Copy)]
enum Target {
    Bitmap,
    Svg(SvgPoints),
}

/// Per-render constants.
struct Ctx<'p> {
    name: &'p Path,
    target: Target,
    scale: f64,
}

impl Ctx<'_> {
    fn px(&self, base: f64) -> f64 {
        base * self.scale
    }
    fn font(&self, base: f64) -> TextStyle<'static> {
        TextStyle::from((FONT, self.px(base)).into_font()).color(&BLACK)
    }
    fn err<E: std::fmt::Display>(&self) -> impl Fn(E) -> PlotError + '_ {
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

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    ctx: &Ctx,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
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
            AnyPanel::Flat(p) => draw_panel(cell, p, ctx)?,
            AnyPanel::Solid(p) => draw_panel3d(cell, p, ctx)?,
        }
    }
    Ok(())
}

// ---------------------------------------------------------------- ranges

fn axis_name(panel_title: &str, axis: &str) -> String {
    if panel_title.is_empty() {
        axis.to_string()
    } else {
        format!("{axis} (panel '{panel_title}')")
    }
}

fn valid_on(scale: Scale, v: f64) -> bool {
    v.is_finite() && (scale == Scale::Linear || v > 0.0)
}

/// Resolves an axis range from its setting and the data values along it.
fn resolve(
    axis: &Axis,
    values: impl Iterator<Item = f64>,
    name: impl Fn() -> String,
) -> Result<(f64, f64)> {
    let bad = |lo, hi, reason| PlotError::InvalidRange {
        axis: name(),
        lo,
        hi,
        reason,
    };
    match axis.range {
        Range::Fixed(lo, hi) => {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(bad(lo, hi, "bounds must be finite"));
            }
            if lo >= hi {
                return Err(bad(lo, hi, "lower bound must be below upper bound"));
            }
            if axis.scale == Scale::Log && lo <= 0.0 {
                return Err(bad(lo, hi, "a log axis needs positive bounds"));
            }
            Ok((lo, hi))
        }
        Range::Auto { padding } => {
            if !(padding.is_finite() && padding >= 0.0) {
                return Err(PlotError::InvalidValue {
                    what: "range padding",
                    value: padding,
                });
            }
            let log = axis.scale == Scale::Log;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for v in values.filter(|&v| valid_on(axis.scale, v)) {
                let t = if log { v.log10() } else { v };
                lo = lo.min(t);
                hi = hi.max(t);
            }
            if lo > hi {
                (lo, hi) = (0.0, 1.0);
            } else if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
                let d = if log { 0.5 } else { (lo.abs() * 0.05).max(0.5) };
                (lo, hi) = (lo - d, hi + d);
            } else {
                let d = (hi - lo) * padding;
                (lo, hi) = (lo - d, hi + d);
            }
            if log {
                Ok((10f64.powf(lo), 10f64.powf(hi)))
            } else {
                Ok((lo, hi))
            }
        }
    }
}

/// The points of all layers that can be drawn: both coordinates finite (and positive
/// on a log axis). Only these decide automatic ranges.
fn usable(panel: &Panel) -> impl Iterator<Item = (f64, f64)> + '_ {
    let (sx, sy) = (panel.x.scale, panel.y.scale);
    panel
        .layers
        .iter()
        .flat_map(|l| layer_points(l).iter().copied())
        .filter(move |&(x, y)| valid_on(sx, x) && valid_on(sy, y))
}

fn layer_points(l: &Layer) -> &[(f64, f64)] {
    match l {
        Layer::Scatter(s) => &s.points,
        Layer::Line(l) => &l.points,
    }
}

// ---------------------------------------------------------------- tick labels

fn linear_formatter(lo: f64, hi: f64, n: usize) -> impl Fn(&f64) -> String {
    let step = (hi - lo) / n.max(1) as f64;
    let mag = hi.abs().max(lo.abs());
    let sci = mag >= 1e5 || (mag > 0.0 && mag < 1e-3);
    let decimals = if step > 0.0 {
        (-(step.log10().floor())).clamp(0.0, 12.0) as usize
    } else {
        2
    };
    move |v: &f64| {
        if sci {
            let s = format!("{v:.1e}");
            s.replace(".0e", "e")
        } else {
            let s = format!("{v:.decimals$}");
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                "0".to_string()
            } else {
                s
            }
        }
    }
}

fn log_formatter(v: &f64) -> String {
    let e = v.log10();
    if (e - e.round()).abs() < 1e-9 && !(-3.0..=4.0).contains(&e.round()) {
        format!("1e{}", e.round() as i64)
    } else if (-3.0..=4.0).contains(&e.round()) {
        let digits = (2.0 - e.floor()).clamp(0.0, 6.0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.1e}")
    }
}

// ---------------------------------------------------------------- 2D panels

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    ctx: &Ctx,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let xr = resolve(&panel.x, usable(panel).map(|p| p.0), || {
        axis_name(&panel.title, "x")
    })?;
    let yr = resolve(&panel.y, usable(panel).map(|p| p.1), || {
        axis_name(&panel.title, "y")
    })?;
    let (x0, x1) = xr;
    let (y0, y1) = yr;
    match (panel.x.scale, panel.y.scale) {
        (Scale::Linear, Scale::Linear) => draw_chart(area, panel, ctx, x0..x1, y0..y1, xr, yr),
        (Scale::Log, Scale::Linear) => {
            draw_chart(area, panel, ctx, (x0..x1).log_scale(), y0..y1, xr, yr)
        }
        (Scale::Linear, Scale::Log) => {
            draw_chart(area, panel, ctx, x0..x1, (y0..y1).log_scale(), xr, yr)
        }
        (Scale::Log, Scale::Log) => draw_chart(
            area,
            panel,
            ctx,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
            xr,
            yr,
        ),
    }
}

/// Pixel cells hit by a scatter series: `(x, y, colour)` relative to the plotting area.
type Dots = Vec<(i32, i32, Color)>;

/// Deduplicates scatter points on the pixel grid of the plotting area.
struct DotGrid {
    w: usize,
    h: usize,
    cells: Vec<u32>,
}

impl DotGrid {
    fn new(w: u32, h: u32) -> Self {
        Self {
            w: w as usize,
            h: h as usize,
            cells: vec![0; w as usize * h as usize],
        }
    }
    /// Rasterises one series. `map` returns the pixel of a point relative to the
    /// plotting area, or `None` when it is not drawable.
    fn collect(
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

fn draw_dots<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    dots: &Dots,
    size: f64,
    ctx: &Ctx,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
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

fn scatter_color(s: &Scatter) -> Result<Box<dyn Fn(usize) -> Color + '_>> {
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

/// A clipped segment: both ends, and whether each was moved.
type Clipped = ((f64, f64), (f64, f64), bool, bool);

/// Liang–Barsky clip of the segment `a`–`b` to the box; returns the clipped ends and
/// whether each end was moved.
fn clip(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<Clipped> {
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

#[allow(clippy::too_many_arguments)]
fn draw_chart<DB, XS, YS>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    ctx: &Ctx,
    xs: XS,
    ys: YS,
    xr: (f64, f64),
    yr: (f64, f64),
) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: ValueFormatter<f64>,
    YS::CoordDescType: ValueFormatter<f64>,
{
    let (aw, ah) = area.dim_in_pixel();
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(ctx.px(10.0) as u32)
        .x_label_area_size(ctx.px(46.0) as u32)
        .y_label_area_size(ctx.px(70.0) as u32);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, ctx.font(16.0));
    }
    let mut chart = builder.build_cartesian_2d(xs, ys).map_err(ctx.err())?;
    let pa = chart.plotting_area().strip_coord_spec();
    let base = pa.get_base_pixel();
    let (pw, ph) = pa.dim_in_pixel();
    let n_x = ((f64::from(aw) / ctx.px(110.0)) as usize).clamp(2, 10);
    let n_y = ((f64::from(ah) / ctx.px(60.0)) as usize).clamp(2, 10);
    let fx = linear_formatter(xr.0, xr.1, n_x);
    let fy = linear_formatter(yr.0, yr.1, n_y);
    let fx: &dyn Fn(&f64) -> String = if panel.x.scale == Scale::Log {
        &log_formatter
    } else {
        &fx
    };
    let fy: &dyn Fn(&f64) -> String = if panel.y.scale == Scale::Log {
        &log_formatter
    } else {
        &fy
    };

    // Transformed-space helpers (log10 on log axes) for clipping and membership.
    let tx = |v: f64| {
        if panel.x.scale == Scale::Log {
            v.log10()
        } else {
            v
        }
    };
    let ty = |v: f64| {
        if panel.y.scale == Scale::Log {
            v.log10()
        } else {
            v
        }
    };
    let ix = |v: f64| {
        if panel.x.scale == Scale::Log {
            10f64.powf(v)
        } else {
            v
        }
    };
    let iy = |v: f64| {
        if panel.y.scale == Scale::Log {
            10f64.powf(v)
        } else {
            v
        }
    };
    let (txr, tyr) = ((tx(xr.0), tx(xr.1)), (ty(yr.0), ty(yr.1)));
    let ok = |(x, y): (f64, f64)| valid_on(panel.x.scale, x) && valid_on(panel.y.scale, y);
    let to_px = |x: f64, y: f64| {
        let (bx, by) = chart.backend_coord(&(x, y));
        (bx - base.0, by - base.1)
    };

    // Scatter layers, deduplicated on the pixel grid.
    let mut grid = DotGrid::new(pw.max(1), ph.max(1));
    let mut dots: Vec<Option<Dots>> = Vec::with_capacity(panel.layers.len());
    for layer in &panel.layers {
        if let Layer::Scatter(s) = layer {
            let color = scatter_color(s)?;
            let pts = &s.points;
            let d = grid.collect(
                pts.len(),
                |i| {
                    let p = pts[i];
                    if !ok(p) {
                        return None;
                    }
                    let (x, y) = (tx(p.0), ty(p.1));
                    if x < txr.0 || x > txr.1 || y < tyr.0 || y > tyr.1 {
                        return None;
                    }
                    Some(to_px(p.0, p.1))
                },
                color,
            );
            dots.push(Some(d));
        } else {
            dots.push(None);
        }
    }
    let total: usize = dots.iter().flatten().map(Vec::len).sum();
    let raster = match ctx.target {
        Target::Bitmap => false,
        Target::Svg(SvgPoints::Vector) => false,
        Target::Svg(SvgPoints::Raster) => total > 0,
        Target::Svg(SvgPoints::Auto(cap)) => total > cap,
    };

    let draw_mesh = |chart: &mut ChartContext<'_, DB, _>| -> Result<()> {
        chart
            .configure_mesh()
            .x_desc(panel.x.label.as_str())
            .y_desc(panel.y.label.as_str())
            .label_style(ctx.font(13.0))
            .axis_desc_style(ctx.font(15.0))
            .x_labels(n_x)
            .y_labels(n_y)
            .x_label_formatter(fx)
            .y_label_formatter(fy)
            .bold_line_style(RGBColor(228, 228, 228))
            .light_line_style(RGBColor(244, 244, 244))
            .max_light_lines(4)
            .axis_style(RGBColor(60, 60, 60))
            .draw()
            .map_err(ctx.err())
    };

    if raster {
        let mut buf = vec![255u8; pw as usize * ph as usize * 3];
        {
            let img = BitMapBackend::with_buffer(&mut buf, (pw, ph)).into_drawing_area();
            for (layer, d) in panel.layers.iter().zip(&dots) {
                if let (Layer::Scatter(s), Some(d)) = (layer, d) {
                    draw_dots(&img, d, s.size, ctx)?;
                }
            }
            img.present().map_err(ctx.err())?;
        }
        let elem = BitMapElement::with_owned_buffer((0, 0), (pw, ph), buf).ok_or_else(|| {
            PlotError::Render {
                path: ctx.name.to_path_buf(),
                message: "raster buffer has the wrong size".into(),
            }
        })?;
        pa.draw(&elem).map_err(ctx.err())?;
        draw_mesh(&mut chart)?;
    } else {
        draw_mesh(&mut chart)?;
    }

    // The mesh borrowed the chart mutably; map coordinates afresh.
    let to_px = |x: f64, y: f64| {
        let (bx, by) = chart.backend_coord(&(x, y));
        (bx - base.0, by - base.1)
    };
    for (layer, d) in panel.layers.iter().zip(&dots) {
        match layer {
            Layer::Scatter(s) => {
                if !raster && let Some(d) = d {
                    draw_dots(&pa, d, s.size, ctx)?;
                }
            }
            Layer::Line(l) => draw_line(
                &pa,
                l,
                ctx,
                &|p| ok(p),
                &|(x, y)| (tx(x), ty(y)),
                &|(x, y)| to_px(ix(x), iy(y)),
                (txr, tyr),
            )?,
        }
    }

    // Marked regions.
    let label_style = ctx.font(14.0);
    for r in &panel.regions {
        let cx = |v: f64| ix(tx(v).clamp(txr.0, txr.1));
        let cy = |v: f64| iy(ty(v).clamp(tyr.0, tyr.1));
        if !(ok((r.x.0, r.y.0)) && ok((r.x.1, r.y.1))) {
            continue;
        }
        let a = to_px(cx(r.x.0), cy(r.y.1));
        let b = to_px(cx(r.x.1), cy(r.y.0));
        let style = ShapeStyle::from(r.color.to_plotters())
            .stroke_width(ctx.px(2.0).round().max(1.0) as u32);
        pa.draw(&Rectangle::new([a, b], style)).map_err(ctx.err())?;
        let color = r.color.to_plotters();
        let (tw, th) = pa
            .estimate_text_size(&r.label, &label_style)
            .map_err(ctx.err())?;
        let (tw, th) = (tw as i32, th as i32);
        // Above the top-left corner if there is room, else right of the top-right
        // corner, else below the bottom-left corner.
        let (lx, ly) = if a.1 - th - 4 >= 0 {
            (a.0 + 2, a.1 - th - 3)
        } else if b.0 + 4 + tw <= pw as i32 {
            (b.0 + 4, a.1 + 2)
        } else {
            (a.0 + 2, b.1 + 3)
        };
        pa.draw(&Rectangle::new(
            [(lx - 1, ly - 1), (lx + tw + 1, ly + th + 1)],
            WHITE.filled(),
        ))
        .map_err(ctx.err())?;
        pa.draw_text(
            &r.label,
            &label_style
                .clone()
                .color(&color)
                .pos(Pos::new(HPos::Left, VPos::Top)),
            (lx, ly),
        )
        .map_err(ctx.err())?;
    }

    draw_legend(&pa, panel, ctx)
}

type Pt = (f64, f64);

fn draw_line<DB: DrawingBackend>(
    pa: &DrawingArea<DB, Shift>,
    l: &Line,
    ctx: &Ctx,
    ok: &dyn Fn(Pt) -> bool,
    t: &dyn Fn(Pt) -> Pt,
    to_px: &dyn Fn(Pt) -> (i32, i32),
    (xr, yr): (Pt, Pt),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let style = ShapeStyle::from(l.color.to_plotters()).stroke_width(l.width);
    let mut runs: Vec<Vec<(i32, i32)>> = Vec::new();
    let mut cur: Vec<(i32, i32)> = Vec::new();
    let push = |cur: &mut Vec<(i32, i32)>, p: (i32, i32)| {
        if cur.last() != Some(&p) {
            cur.push(p);
        }
    };
    let flush = |cur: &mut Vec<(i32, i32)>, runs: &mut Vec<Vec<(i32, i32)>>| {
        if cur.len() >= 2 {
            runs.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    for w in l.points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(ok(a) && ok(b)) {
            flush(&mut cur, &mut runs);
            continue;
        }
        match clip(t(a), t(b), xr, yr) {
            None => flush(&mut cur, &mut runs),
            Some((ca, cb, moved_a, moved_b)) => {
                if moved_a || cur.is_empty() {
                    flush(&mut cur, &mut runs);
                    push(&mut cur, to_px(ca));
                }
                push(&mut cur, to_px(cb));
                if moved_b {
                    flush(&mut cur, &mut runs);
                }
            }
        }
    }
    flush(&mut cur, &mut runs);
    for run in runs {
        pa.draw(&PathElement::new(run, style)).map_err(ctx.err())?;
    }
    Ok(())
}

enum Swatch {
    Dot,
    Stroke,
}

fn draw_legend<DB: DrawingBackend>(
    pa: &DrawingArea<DB, Shift>,
    panel: &Panel,
    ctx: &Ctx,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    if panel.legend == LegendPosition::Hidden {
        return Ok(());
    }
    let mut entries: Vec<(String, Color, Swatch)> = Vec::new();
    for l in &panel.layers {
        match l {
            Layer::Scatter(s) => match &s.colors {
                PointColors::Categories { labels, .. } if !labels.is_empty() => {
                    for (i, t) in labels.iter().enumerate() {
                        entries.push((t.clone(), palette(i), Swatch::Dot));
                    }
                }
                PointColors::Single(c) => {
                    if let Some(t) = &s.label {
                        entries.push((t.clone(), *c, Swatch::Dot));
                    }
                }
                _ => {
                    if let Some(t) = &s.label {
                        entries.push((t.clone(), Color::GREY, Swatch::Dot));
                    }
                }
            },
            Layer::Line(l) => {
                if let Some(t) = &l.label {
                    entries.push((t.clone(), l.color, Swatch::Stroke));
                }
            }
        }
    }
    draw_legend_entries(pa, &entries, panel.legend, ctx)
}

fn draw_legend_entries<DB: DrawingBackend>(
    pa: &DrawingArea<DB, Shift>,
    entries: &[(String, Color, Swatch)],
    pos: LegendPosition,
    ctx: &Ctx,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    if entries.is_empty() || pos == LegendPosition::Hidden {
        return Ok(());
    }
    let style = ctx.font(13.0);
    let row = ctx.px(19.0) as i32;
    let sw = ctx.px(22.0) as i32;
    let pad = ctx.px(6.0) as i32;
    let mut tw = 0i32;
    for (t, _, _) in entries {
        let (w, _) = pa.estimate_text_size(t, &style).map_err(ctx.err())?;
        tw = tw.max(w as i32);
    }
    let bw = pad * 3 + sw + tw;
    let bh = pad * 2 + row * entries.len() as i32;
    let (pw, ph) = pa.dim_in_pixel();
    let (pw, ph) = (pw as i32, ph as i32);
    let m = ctx.px(8.0) as i32;
    let (x0, y0) = match pos {
        LegendPosition::TopLeft => (m, m),
        LegendPosition::BottomLeft => (m, ph - m - bh),
        LegendPosition::BottomRight => (pw - m - bw, ph - m - bh),
        _ => (pw - m - bw, m),
    };
    pa.draw(&Rectangle::new(
        [(x0, y0), (x0 + bw, y0 + bh)],
        WHITE.filled(),
    ))
    .map_err(ctx.err())?;
    pa.draw(&Rectangle::new(
        [(x0, y0), (x0 + bw, y0 + bh)],
        RGBColor(160, 160, 160),
    ))
    .map_err(ctx.err())?;
    for (i, (t, c, kind)) in entries.iter().enumerate() {
        let cy = y0 + pad + row * i as i32 + row / 2;
        let sx = x0 + pad;
        let color = c.to_plotters();
        match kind {
            Swatch::Dot => pa
                .draw(&Circle::new(
                    (sx + sw / 2, cy),
                    ctx.px(4.0).max(2.0) as u32,
                    color.filled(),
                ))
                .map_err(ctx.err())?,
            Swatch::Stroke => pa
                .draw(&PathElement::new(
                    vec![(sx, cy), (sx + sw, cy)],
                    ShapeStyle::from(color).stroke_width(2),
                ))
                .map_err(ctx.err())?,
        }
        pa.draw_text(
            t,
            &style.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            (sx + sw + pad, cy),
        )
        .map_err(ctx.err())?;
    }
    Ok(())
}

// ---------------------------------------------------------------- 3D panels

fn draw_panel3d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel3d,
    ctx: &Ctx,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let mut r = [(0.0, 1.0); 3];
    for (k, rk) in r.iter_mut().enumerate() {
        let axis = Axis {
            label: String::new(),
            range: match p.ranges[k] {
                Some((lo, hi)) => Range::Fixed(lo, hi),
                None => Range::Auto { padding: 0.03 },
            },
            scale: Scale::Linear,
        };
        *rk = resolve(
            &axis,
            p.series
                .iter()
                .flat_map(|s| s.points.iter().filter(|q| q.iter().all(|v| v.is_finite())))
                .map(|q| q[k]),
            || axis_name(&p.title, ["x", "y", "z"][k]),
        )?;
    }
    let mut builder = ChartBuilder::on(area);
    builder.margin(ctx.px(14.0) as u32);
    if !p.title.is_empty() {
        builder.caption(&p.title, ctx.font(16.0));
    }
    // plotters' 3D charts have y up; ours have z up, so plotters (x, y, z) = our (x, z, y).
    let mut chart = builder
        .build_cartesian_3d(r[0].0..r[0].1, r[2].0..r[2].1, r[1].0..r[1].1)
        .map_err(ctx.err())?;
    let (az, el) = (p.view.azimuth, p.view.elevation);
    chart.with_projection(|mut pb| {
        pb.yaw = az.to_radians();
        pb.pitch = el.to_radians();
        pb.scale = 0.75;
        pb.into_matrix()
    });
    let fx = linear_formatter(r[0].0, r[0].1, 5);
    let fy = linear_formatter(r[1].0, r[1].1, 5);
    let fz = linear_formatter(r[2].0, r[2].1, 5);
    chart
        .configure_axes()
        .label_style(ctx.font(12.0))
        .x_formatter(&fx)
        .y_formatter(&fz)
        .z_formatter(&fy)
        .x_labels(5)
        .y_labels(5)
        .z_labels(5)
        .max_light_lines(0)
        .bold_grid_style(RGBColor(215, 215, 215))
        .axis_panel_style(RGBColor(248, 248, 248).filled())
        .draw()
        .map_err(ctx.err())?;

    let base = area.get_base_pixel();
    let (w, h) = area.dim_in_pixel();
    let to_px = |q: &[f64; 3]| {
        let (bx, by) = chart.plotting_area().map_coordinate(&(q[0], q[2], q[1]));
        (bx - base.0, by - base.1)
    };
    let inside = |q: &[f64; 3]| {
        q.iter().all(|v| v.is_finite()) && (0..3).all(|k| q[k] >= r[k].0 && q[k] <= r[k].1)
    };
    let mut grid = DotGrid::new(w.max(1), h.max(1));
    let mut entries = Vec::new();
    for s in &p.series {
        if s.joined {
            let style = ShapeStyle::from(s.color.to_plotters())
                .stroke_width(s.size.clamp(1.0, 50.0) as u32);
            let mut cur: Vec<(i32, i32)> = Vec::new();
            let mut runs = Vec::new();
            for q in &s.points {
                if inside(q) {
                    let px = to_px(q);
                    if cur.last() != Some(&px) {
                        cur.push(px);
                    }
                } else if !cur.is_empty() {
                    runs.push(std::mem::take(&mut cur));
                }
            }
            runs.push(cur);
            for run in runs.into_iter().filter(|r| r.len() >= 2) {
                area.draw(&PathElement::new(run, style))
                    .map_err(ctx.err())?;
            }
        } else {
            let c = s.color;
            let d = grid.collect(
                s.points.len(),
                |i| inside(&s.points[i]).then(|| to_px(&s.points[i])),
                |_| c,
            );
            draw_dots(area, &d, s.size, ctx)?;
        }
        if let Some(t) = &s.label {
            entries.push((
                t.clone(),
                s.color,
                if s.joined {
                    Swatch::Stroke
                } else {
                    Swatch::Dot
                },
            ));
        }
    }

    // Axis titles beside the box edges that carry the tick labels: for the two
    // horizontal axes the lowest edge on screen, for the vertical axis the leftmost,
    // pushed away from the box centre.
    let mid = |k: usize| 0.5 * (r[k].0 + r[k].1);
    let centre = to_px(&[mid(0), mid(1), mid(2)]);
    let style = ctx.font(14.0).pos(Pos::new(HPos::Center, VPos::Center));
    for k in 0..3 {
        if p.labels[k].is_empty() {
            continue;
        }
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let mut best: Option<(i32, i32)> = None;
        for ea in [r[a].0, r[a].1] {
            for eb in [r[b].0, r[b].1] {
                let mut q = [0.0; 3];
                q[k] = mid(k);
                q[a] = ea;
                q[b] = eb;
                let e = to_px(&q);
                let better = match best {
                    None => true,
                    Some(o) if k == 2 => e.0 < o.0,
                    Some(o) => e.1 > o.1,
                };
                if better {
                    best = Some(e);
                }
            }
        }
        let Some((ex, ey)) = best else { continue };
        let (dx, dy) = (f64::from(ex - centre.0), f64::from(ey - centre.1));
        let n = dx.hypot(dy).max(1.0);
        let off = ctx.px(if k == 2 { 58.0 } else { 44.0 });
        let pos = (
            (f64::from(ex) + dx / n * off).round() as i32,
            (f64::from(ey) + dy / n * off).round() as i32,
        );
        area.draw_text(&p.labels[k], &style, pos)
            .map_err(ctx.err())?;
    }
    draw_legend_entries(area, &entries, LegendPosition::TopRight, ctx)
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

    #[test]
    fn auto_range_skips_bad_values() {
        let axis = Axis::default();
        let (lo, hi) = resolve(
            &axis,
            [1.0, f64::NAN, 3.0, f64::INFINITY].into_iter(),
            || "x".into(),
        )
        .unwrap();
        assert!(lo < 1.0 && hi > 3.0 && hi < 3.2);
        let log = Axis {
            scale: Scale::Log,
            ..Axis::default()
        };
        let (lo, hi) = resolve(&log, [-1.0, 0.0, 10.0, 1000.0].into_iter(), || "y".into()).unwrap();
        assert!(lo < 10.0 && lo > 5.0 && hi > 1000.0);
        let empty = resolve(&axis, std::iter::empty(), || "x".into()).unwrap();
        assert_eq!(empty, (0.0, 1.0));
    }

    #[test]
    fn fixed_range_errors_name_the_axis() {
        let axis = Axis {
            range: Range::Fixed(2.0, 1.0),
            ..Axis::default()
        };
        let e = resolve(&axis, std::iter::empty(), || "y (panel 'main')".into()).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("y (panel 'main')") && msg.contains('2') && msg.contains('1'));
    }

    #[test]
    fn tick_labels_are_tidy() {
        let f = linear_formatter(2.8, 4.0, 6);
        assert_eq!(f(&3.0), "3.0");
        assert_eq!(f(&-0.0), "0");
        assert_eq!(log_formatter(&100.0), "100");
        assert_eq!(log_formatter(&1e-6), "1e-6");
        assert_eq!(log_formatter(&0.01), "0.01");
    }
}
