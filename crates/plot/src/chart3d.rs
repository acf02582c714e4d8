//! Three-dimensional panels: plotters' 3D chart (`build_cartesian_3d` with a yaw and
//! pitch projection) draws the box, ticks and legend; dots are deduplicated on the pixel
//! grid, polylines broken where a point leaves the box, and the axis titles placed
//! beside the box edges that carry the tick labels.
//!
//! plotters' 3D charts have y up and ours z up, so our `(x, y, z)` is plotters'
//! `(x, z, y)`.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::clip::Runs;
use crate::error::Result;
use crate::legend::{draw_legend, panel3d_entries};
use crate::panel::{Axis, LegendPosition, Range, Scale};
use crate::ranges::{axis_name, resolve};
use crate::raster::{DotGrid, draw_dots};
use crate::render::{Area, Backend, Ctx, chart_builder};
use crate::ticks::{LinearLabels, TickedLinear};
use crate::view3d::Panel3d;

/// Draws `p` into `area`.
pub(crate) fn draw_panel3d<DB: Backend>(area: &Area<DB>, p: &Panel3d, ctx: &Ctx) -> Result<()> {
    let mut r = [(0.0, 1.0); 3];
    for (k, rk) in r.iter_mut().enumerate() {
        let axis = Axis {
            label: String::new(),
            range: match p.ranges[k] {
                Some((lo, hi)) => Range::Fixed(lo, hi),
                None => Range::Full { padding: 0.03 },
            },
            scale: Scale::Linear,
        };
        let finite = p
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(|q| q.iter().all(|v| v.is_finite())));
        *rk = resolve(&axis, finite.map(|q| (q[k], false)), || {
            axis_name(&p.title, ["x", "y", "z"][k])
        })?;
    }
    let mut chart = chart_builder(area, &p.title, 14.0, ctx)
        .build_cartesian_3d(
            TickedLinear::from(r[0].0..r[0].1),
            TickedLinear::from(r[2].0..r[2].1),
            TickedLinear::from(r[1].0..r[1].1),
        )
        .map_err(ctx.err())?;
    let (az, el) = (p.view.azimuth, p.view.elevation);
    chart.with_projection(|mut pb| {
        pb.yaw = az.to_radians();
        pb.pitch = el.to_radians();
        pb.scale = 0.75;
        pb.into_matrix()
    });
    let [fx, fy, fz] = r.map(|(lo, hi)| LinearLabels::new(lo, hi, 5));
    let (fx, fy, fz) = (
        |v: &f64| fx.label(*v),
        |v: &f64| fy.label(*v),
        |v: &f64| fz.label(*v),
    );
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
    let mut grid = DotGrid::new(w, h);
    for s in &p.series {
        if s.joined {
            let style = ShapeStyle::from(s.color.to_plotters())
                .stroke_width(s.size.clamp(1.0, 50.0) as u32);
            let mut runs = Runs::default();
            for q in &s.points {
                if inside(q) {
                    runs.push(to_px(q));
                } else {
                    runs.flush();
                }
            }
            runs.draw(area, style, ctx)?;
        } else {
            let c = s.color;
            let map = |i: usize| inside(&s.points[i]).then(|| to_px(&s.points[i]));
            let d = grid.collect(s.points.len(), map, |_| c);
            draw_dots(area, &d, s.size, ctx)?;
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
    draw_legend(
        &mut chart,
        &panel3d_entries(p),
        LegendPosition::TopRight,
        ctx,
    )
}
