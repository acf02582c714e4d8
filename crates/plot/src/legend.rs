//! Legends, drawn by plotters (`draw_series(..).label(..).legend(..)` and
//! `configure_series_labels`): one entry per labelled layer, or per named category
//! of a categorical scatter, with a dot or a stroke as swatch.

use plotters::chart::{ChartContext, SeriesLabelPosition};
use plotters::coord::CoordTranslate;
use plotters::prelude::*;
use plotters::style::Color as _;

use crate::color::{Color, palette};
use crate::error::Result;
use crate::panel::{Layer, LegendPosition, Panel, PointColors};
use crate::render::{Backend, Ctx};
use crate::view3d::Panel3d;

/// What a legend entry shows beside its text.
#[derive(Clone, Copy)]
pub(crate) enum Swatch {
    /// A filled dot (scatter series).
    Dot,
    /// A short stroke (lines).
    Stroke,
}

/// One legend entry.
pub(crate) type Entry = (String, Color, Swatch);

/// The entries of a 2D panel, in layer order.
pub(crate) fn panel_entries(panel: &Panel) -> Vec<Entry> {
    let mut entries = Vec::new();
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
    entries
}

/// The entries of a 3D panel, in series order.
pub(crate) fn panel3d_entries(p: &Panel3d) -> Vec<Entry> {
    p.series
        .iter()
        .filter_map(|s| {
            let kind = if s.joined {
                Swatch::Stroke
            } else {
                Swatch::Dot
            };
            s.label.as_ref().map(|t| (t.clone(), s.color, kind))
        })
        .collect()
}

/// Draws the legend of `entries` at `pos` inside the chart's plotting area.
pub(crate) fn draw_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    entries: &[Entry],
    pos: LegendPosition,
    ctx: &Ctx,
) -> Result<()>
where
    DB: Backend + 'a,
    CT: CoordTranslate,
    CT::From: Clone + 'static,
{
    let pos = match pos {
        LegendPosition::Hidden => return Ok(()),
        LegendPosition::TopRight => SeriesLabelPosition::UpperRight,
        LegendPosition::TopLeft => SeriesLabelPosition::UpperLeft,
        LegendPosition::BottomRight => SeriesLabelPosition::LowerRight,
        LegendPosition::BottomLeft => SeriesLabelPosition::LowerLeft,
    };
    if entries.is_empty() {
        return Ok(());
    }
    let sw = ctx.px(22.0) as i32;
    let r = ctx.px(4.0).max(2.0) as u32;
    for (text, color, kind) in entries {
        let c = color.to_plotters();
        // An empty series carries the entry: the data are drawn separately.
        let anno = chart
            .draw_series(std::iter::empty::<PathElement<CT::From>>())
            .map_err(ctx.err())?;
        anno.label(text.as_str());
        match kind {
            Swatch::Dot => {
                anno.legend(move |(x, y)| Circle::new((x + sw / 2, y), r, c.filled()));
            }
            Swatch::Stroke => {
                anno.legend(move |(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + sw, y)],
                        ShapeStyle::from(c).stroke_width(2),
                    )
                });
            }
        }
    }
    chart
        .configure_series_labels()
        .position(pos)
        .margin(ctx.px(6.0) as u32)
        .legend_area_size((sw as f64 + ctx.px(6.0)) as u32)
        .label_font(ctx.font(13.0))
        .background_style(WHITE.filled())
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(ctx.err())
}
