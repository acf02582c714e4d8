//! Two-dimensional panels: plotters' `ChartBuilder` maps data to pixels (linear, or
//! `.log_scale()` on log axes: the map of [`crate::coords`]) and draws the mesh, the
//! ticks of [`crate::ticks`] and the legend; scatter dots are deduplicated on the pixel
//! grid ([`crate::raster`]), lines clipped to the plotting area ([`crate::clip`]),
//! points beyond a robust range marked on the edge ([`crate::marks`]), and marked
//! regions drawn as rectangles in data units with their labels beside them.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::clip::{Pt, clipped_runs};
use crate::coords::{from_axis_space, to_axis_space};
use crate::error::Result;
use crate::figure::SvgPoints;
use crate::legend::{draw_legend, panel_entries};
use crate::marks::Marks;
use crate::panel::{Layer, Panel, Scale};
use crate::ranges::{axis_name, resolve, usable, valid_on};
use crate::raster::{DotGrid, Dots, draw_dots, raster_image, scatter_color};
use crate::render::{Area, Backend, Ctx, Target, chart_builder};
use crate::ticks::{LinearLabels, TickedLinear, log_label};

/// Draws `panel` into `area`.
pub(crate) fn draw_panel<DB: Backend>(area: &Area<DB>, panel: &Panel, ctx: &Ctx) -> Result<()> {
    let xr = resolve(&panel.x, usable(panel).map(|p| (p.0, p.2)), || {
        axis_name(&panel.title, "x")
    })?;
    let yr = resolve(&panel.y, usable(panel).map(|p| (p.1, p.2)), || {
        axis_name(&panel.title, "y")
    })?;
    let ((x0, x1), (y0, y1)) = (xr, yr);
    let r = (xr, yr);
    let (lx, ly) = (TickedLinear::from(x0..x1), TickedLinear::from(y0..y1));
    match (panel.x.scale, panel.y.scale) {
        (Scale::Linear, Scale::Linear) => draw_chart(area, panel, ctx, lx, ly, r),
        (Scale::Log, Scale::Linear) => draw_chart(area, panel, ctx, (x0..x1).log_scale(), ly, r),
        (Scale::Linear, Scale::Log) => draw_chart(area, panel, ctx, lx, (y0..y1).log_scale(), r),
        (Scale::Log, Scale::Log) => {
            let (xs, ys) = ((x0..x1).log_scale(), (y0..y1).log_scale());
            draw_chart(area, panel, ctx, xs, ys, r)
        }
    }
}

fn draw_chart<DB, XS, YS>(
    area: &Area<DB>,
    panel: &Panel,
    ctx: &Ctx,
    xs: XS,
    ys: YS,
    (xr, yr): (Pt, Pt),
) -> Result<()>
where
    DB: Backend,
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: ValueFormatter<f64>,
    YS::CoordDescType: ValueFormatter<f64>,
{
    let (aw, ah) = area.dim_in_pixel();
    let mut chart = chart_builder(area, &panel.title, 10.0, ctx)
        .x_label_area_size(ctx.px(46.0) as u32)
        .y_label_area_size(ctx.px(70.0) as u32)
        .build_cartesian_2d(xs, ys)
        .map_err(ctx.err())?;
    let pa = chart.plotting_area().strip_coord_spec();
    let base = pa.get_base_pixel();
    let (pw, ph) = pa.dim_in_pixel();
    let n_x = ((f64::from(aw) / ctx.px(110.0)) as usize).clamp(2, 10);
    let n_y = ((f64::from(ah) / ctx.px(60.0)) as usize).clamp(2, 10);
    let labels = |scale: Scale, (lo, hi): Pt, n: usize| -> Box<dyn Fn(&f64) -> String> {
        match scale {
            Scale::Log => Box::new(log_label),
            Scale::Linear => {
                let f = LinearLabels::new(lo, hi, n);
                Box::new(move |v| f.label(*v))
            }
        }
    };
    let fx = labels(panel.x.scale, xr, n_x);
    let fy = labels(panel.y.scale, yr, n_y);

    let (sx, sy) = (panel.x.scale, panel.y.scale);
    let t = |(x, y): Pt| (to_axis_space(sx, x), to_axis_space(sy, y));
    let inv = |(x, y): Pt| (from_axis_space(sx, x), from_axis_space(sy, y));
    let (txr, tyr) = (
        (to_axis_space(sx, xr.0), to_axis_space(sx, xr.1)),
        (to_axis_space(sy, yr.0), to_axis_space(sy, yr.1)),
    );
    let ok = |(x, y): Pt| valid_on(sx, x) && valid_on(sy, y);
    let to_px = |p: Pt| {
        let (bx, by) = chart.backend_coord(&p);
        (bx - base.0, by - base.1)
    };

    // Scatter layers, deduplicated on the pixel grid; points beyond a robust range
    // are collected for their marks on the edge.
    let mut grid = DotGrid::new(pw, ph);
    let mut marks = Marks::new(panel, (txr, tyr));
    let mut dots: Vec<Option<(Dots, f64)>> = Vec::with_capacity(panel.layers.len());
    for layer in &panel.layers {
        let Layer::Scatter(s) = layer else {
            dots.push(None);
            continue;
        };
        let color = scatter_color(s)?;
        let pts = &s.points;
        for (i, &p) in pts.iter().enumerate() {
            if ok(p) {
                marks.add(p, t(p), color(i));
            }
        }
        let map = |i: usize| {
            let p = pts[i];
            let (x, y) = t(p);
            let inside = x >= txr.0 && x <= txr.1 && y >= tyr.0 && y <= tyr.1;
            (ok(p) && inside).then(|| to_px(p))
        };
        dots.push(Some((grid.collect(pts.len(), map, color), s.size)));
    }
    let total: usize = dots.iter().flatten().map(|d| d.0.len()).sum();
    let raster = match ctx.target {
        Target::Bitmap | Target::Svg(SvgPoints::Vector) => false,
        Target::Svg(SvgPoints::Raster) => total > 0,
        Target::Svg(SvgPoints::Auto(cap)) => total > cap,
    };
    if raster {
        let series = dots.iter().flatten().map(|(d, size)| (d, *size));
        pa.draw(&raster_image(pw, ph, series, ctx)?)
            .map_err(ctx.err())?;
    }
    chart
        .configure_mesh()
        .x_desc(panel.x.label.as_str())
        .y_desc(panel.y.label.as_str())
        .label_style(ctx.font(13.0))
        .axis_desc_style(ctx.font(15.0))
        .x_labels(n_x)
        .y_labels(n_y)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(RGBColor(228, 228, 228))
        .light_line_style(RGBColor(244, 244, 244))
        .max_light_lines(4)
        .axis_style(RGBColor(60, 60, 60))
        .draw()
        .map_err(ctx.err())?;

    let to_px = |p: Pt| {
        let (bx, by) = chart.backend_coord(&p);
        (bx - base.0, by - base.1)
    };
    for (layer, d) in panel.layers.iter().zip(&dots) {
        match (layer, d) {
            (Layer::Scatter(_), Some((d, size))) if !raster => draw_dots(&pa, d, *size, ctx)?,
            (Layer::Line(l), _) => {
                let style = ShapeStyle::from(l.color.to_plotters()).stroke_width(l.width);
                let to_px = |q: Pt| to_px(inv(q));
                clipped_runs(&l.points, &ok, &t, &to_px, (txr, tyr)).draw(&pa, style, ctx)?;
            }
            _ => {}
        }
    }
    marks.draw(&pa, &|q| to_px(inv(q)), panel.legend, ctx)?;

    // Marked regions, clamped to the plotting area, with their labels beside them.
    let label_style = ctx.font(14.0);
    for r in &panel.regions {
        if !(ok((r.x.0, r.y.0)) && ok((r.x.1, r.y.1))) {
            continue;
        }
        let clamp = |(x, y): Pt| {
            let (u, v) = t((x, y));
            inv((u.clamp(txr.0, txr.1), v.clamp(tyr.0, tyr.1)))
        };
        let (tl, br) = (clamp((r.x.0, r.y.1)), clamp((r.x.1, r.y.0)));
        let style = ShapeStyle::from(r.color.to_plotters())
            .stroke_width(ctx.px(2.0).round().max(1.0) as u32);
        chart
            .draw_series(std::iter::once(Rectangle::new([tl, br], style)))
            .map_err(ctx.err())?;
        let rel = |(x, y): (i32, i32)| (x - base.0, y - base.1);
        let (a, b) = (rel(chart.backend_coord(&tl)), rel(chart.backend_coord(&br)));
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
        let white = Rectangle::new(
            [(lx - 1, ly - 1), (lx + tw + 1, ly + th + 1)],
            WHITE.filled(),
        );
        pa.draw(&white).map_err(ctx.err())?;
        let color = r.color.to_plotters();
        let style = label_style.clone().color(&color);
        pa.draw_text(
            &r.label,
            &style.pos(Pos::new(HPos::Left, VPos::Top)),
            (lx, ly),
        )
        .map_err(ctx.err())?;
    }

    draw_legend(&mut chart, &panel_entries(panel), panel.legend, ctx)
}
