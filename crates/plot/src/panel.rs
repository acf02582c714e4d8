//! Two-dimensional panels and their content.

use crate::color::{Color, palette};
use crate::error::{PlotError, Result};

/// How an axis maps values to positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis; non-positive values are skipped like NaN.
    Log,
}

/// How an axis range is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// From the finite data, widened on each side by `padding` times the span
    /// (for a log axis: the span of the decades).
    Auto {
        /// Fraction of the data span added on each side (0.05 is 5 %).
        padding: f64,
    },
    /// Exactly `[lo, hi]`.
    Fixed(f64, f64),
}

impl Default for Range {
    fn default() -> Self {
        Range::Auto { padding: 0.03 }
    }
}

/// One axis of a panel: its label, range and scale.
#[derive(Debug, Clone, Default)]
pub struct Axis {
    /// Text under (x) or beside (y) the axis; empty for none.
    pub label: String,
    /// How the range is chosen.
    pub range: Range,
    /// Linear or logarithmic.
    pub scale: Scale,
}

/// Colour of the points of a scatter series.
#[derive(Debug, Clone, PartialEq)]
pub enum PointColors {
    /// Every point has the same colour.
    Single(Color),
    /// One colour per point (same length as the points).
    PerPoint(Vec<Color>),
    /// One palette index per point (same length as the points); `labels[i]`, when
    /// given, names category `i` in the legend.
    Categories {
        /// Palette index of each point.
        index: Vec<u16>,
        /// Legend names of the categories, in palette order.
        labels: Vec<String>,
    },
}

/// A scatter series: many small dots.
///
/// Dots are deduplicated on the pixel grid before drawing (the last point that falls on
/// a pixel gives its colour), so a million points render in well under a second and
/// the cost of the SVG output is bounded by the panel area, not by the point count.
#[derive(Debug, Clone)]
pub struct Scatter {
    /// The `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Point colours.
    pub colors: PointColors,
    /// Dot diameter in pixels; below 2 a dot is one pixel.
    pub size: f64,
    /// Legend entry for a single-colour series.
    pub label: Option<String>,
}

impl Scatter {
    /// A single-colour scatter series (first palette colour, one-pixel dots).
    pub fn new(points: Vec<(f64, f64)>) -> Self {
        Self {
            points,
            colors: PointColors::Single(palette(0)),
            size: 1.0,
            label: None,
        }
    }
    /// Builds a series from separate x and y slices (the shorter length wins).
    pub fn from_xy(x: &[f64], y: &[f64]) -> Self {
        Self::new(x.iter().copied().zip(y.iter().copied()).collect())
    }
    /// Sets one colour for every point.
    pub fn color(mut self, c: Color) -> Self {
        self.colors = PointColors::Single(c);
        self
    }
    /// Sets one colour per point.
    pub fn colors(mut self, c: Vec<Color>) -> Self {
        self.colors = PointColors::PerPoint(c);
        self
    }
    /// Colours points by category (palette index); `labels` name the categories in
    /// the legend (may be empty).
    pub fn categories(mut self, index: Vec<u16>, labels: Vec<String>) -> Self {
        self.colors = PointColors::Categories { index, labels };
        self
    }
    /// Sets the dot diameter in pixels.
    pub fn size(mut self, px: f64) -> Self {
        self.size = px;
        self
    }
    /// Sets the legend label.
    pub fn label(mut self, text: impl Into<String>) -> Self {
        self.label = Some(text.into());
        self
    }
}

/// A polyline; a non-finite point breaks the line into separate pieces.
#[derive(Debug, Clone)]
pub struct Line {
    /// Vertices in order.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: Color,
    /// Stroke width in pixels.
    pub width: u32,
    /// Legend entry.
    pub label: Option<String>,
}

impl Line {
    /// A line with the first palette colour and width 1.
    pub fn new(points: Vec<(f64, f64)>) -> Self {
        Self {
            points,
            color: palette(0),
            width: 1,
            label: None,
        }
    }
    /// Builds a line from separate x and y slices (the shorter length wins).
    pub fn from_xy(x: &[f64], y: &[f64]) -> Self {
        Self::new(x.iter().copied().zip(y.iter().copied()).collect())
    }
    /// Sets the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = c;
        self
    }
    /// Sets the stroke width in pixels.
    pub fn width(mut self, px: u32) -> Self {
        self.width = px.max(1);
        self
    }
    /// Sets the legend label.
    pub fn label(mut self, text: impl Into<String>) -> Self {
        self.label = Some(text.into());
        self
    }
}

/// Something drawn inside a panel, in the order added.
#[derive(Debug, Clone)]
pub enum Layer {
    /// Dots.
    Scatter(Scatter),
    /// A polyline.
    Line(Line),
}

/// A rectangle marking a region of a panel (e.g. the part shown enlarged elsewhere).
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// `(x_min, x_max)` in data units.
    pub x: (f64, f64),
    /// `(y_min, y_max)` in data units.
    pub y: (f64, f64),
    /// Label written beside the rectangle, e.g. `"(a)"`.
    pub label: String,
    /// Rectangle and label colour.
    pub color: Color,
}

/// Where the legend goes inside the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// Top right corner.
    #[default]
    TopRight,
    /// Top left corner.
    TopLeft,
    /// Bottom right corner.
    BottomRight,
    /// Bottom left corner.
    BottomLeft,
    /// No legend.
    Hidden,
}

/// One 2D chart: axes, layers, marked regions and a legend.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the panel; empty for none.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Content, drawn in order.
    pub layers: Vec<Layer>,
    /// Marked regions, drawn over the content.
    pub regions: Vec<Region>,
    /// Legend placement; a legend appears only when some layer has a label.
    pub legend: LegendPosition,
}

impl Panel {
    /// An empty panel with automatic ranges.
    pub fn new() -> Self {
        Self::default()
    }
    /// Sets the title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = t.into();
        self
    }
    /// Sets the x-axis label.
    pub fn x_label(mut self, t: impl Into<String>) -> Self {
        self.x.label = t.into();
        self
    }
    /// Sets the y-axis label.
    pub fn y_label(mut self, t: impl Into<String>) -> Self {
        self.y.label = t.into();
        self
    }
    /// Fixes the x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x.range = Range::Fixed(lo, hi);
        self
    }
    /// Fixes the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y.range = Range::Fixed(lo, hi);
        self
    }
    /// Automatic x range with the given padding fraction.
    pub fn x_auto(mut self, padding: f64) -> Self {
        self.x.range = Range::Auto { padding };
        self
    }
    /// Automatic y range with the given padding fraction.
    pub fn y_auto(mut self, padding: f64) -> Self {
        self.y.range = Range::Auto { padding };
        self
    }
    /// Makes the x axis logarithmic.
    pub fn x_log(mut self) -> Self {
        self.x.scale = Scale::Log;
        self
    }
    /// Makes the y axis logarithmic.
    pub fn y_log(mut self) -> Self {
        self.y.scale = Scale::Log;
        self
    }
    /// Adds a scatter series.
    pub fn scatter(mut self, s: Scatter) -> Self {
        self.layers.push(Layer::Scatter(s));
        self
    }
    /// Adds a line.
    pub fn line(mut self, l: Line) -> Self {
        self.layers.push(Layer::Line(l));
        self
    }
    /// Sets the legend position.
    pub fn legend(mut self, pos: LegendPosition) -> Self {
        self.legend = pos;
        self
    }
    /// Marks a region with a rectangle and a label. With an empty label the region is
    /// labelled `(a)`, `(b)`, `(c)`, … by its position in the list.
    pub fn mark_region(mut self, x: (f64, f64), y: (f64, f64), label: &str) -> Self {
        let label = if label.is_empty() {
            region_letter(self.regions.len())
        } else {
            label.to_string()
        };
        self.regions.push(Region {
            x: order(x),
            y: order(y),
            label,
            color: Color::RED,
        });
        self
    }

    /// A new panel showing marked region `index` of this one: same layers (scatter
    /// points outside the region dropped), fixed ranges equal to the region, axis
    /// labels kept and the region's label as title.
    pub fn enlargement(&self, index: usize) -> Result<Panel> {
        let r = self.regions.get(index).ok_or(PlotError::NoSuchRegion {
            index,
            count: self.regions.len(),
        })?;
        let inside = |&(x, y): &(f64, f64)| x >= r.x.0 && x <= r.x.1 && y >= r.y.0 && y <= r.y.1;
        let layers = self
            .layers
            .iter()
            .map(|l| match l {
                Layer::Line(l) => Layer::Line(l.clone()),
                Layer::Scatter(s) => {
                    let keep: Vec<bool> = s.points.iter().map(inside).collect();
                    let points = filter(&s.points, &keep);
                    let colors = match &s.colors {
                        PointColors::Single(c) => PointColors::Single(*c),
                        PointColors::PerPoint(c) if c.len() == s.points.len() => {
                            PointColors::PerPoint(filter(c, &keep))
                        }
                        PointColors::Categories { index, labels }
                            if index.len() == s.points.len() =>
                        {
                            PointColors::Categories {
                                index: filter(index, &keep),
                                labels: labels.clone(),
                            }
                        }
                        // Wrong lengths are reported when the original panel renders;
                        // here keep them wrong so the enlargement reports them too.
                        other => other.clone(),
                    };
                    Layer::Scatter(Scatter {
                        points,
                        colors,
                        size: s.size,
                        label: s.label.clone(),
                    })
                }
            })
            .collect();
        Ok(Panel {
            title: r.label.clone(),
            x: Axis {
                label: self.x.label.clone(),
                range: Range::Fixed(r.x.0, r.x.1),
                scale: self.x.scale,
            },
            y: Axis {
                label: self.y.label.clone(),
                range: Range::Fixed(r.y.0, r.y.1),
                scale: self.y.scale,
            },
            layers,
            regions: Vec::new(),
            legend: LegendPosition::Hidden,
        })
    }
}

/// `(a)`, `(b)`, … for 0, 1, …; past `(z)` it continues `(aa)`, `(ab)`, ….
pub fn region_letter(i: usize) -> String {
    let mut s = String::new();
    let mut n = i;
    loop {
        s.insert(0, char::from(b'a' + (n % 26) as u8));
        if n < 26 {
            break;
        }
        n = n / 26 - 1;
    }
    format!("({s})")
}

fn order((a, b): (f64, f64)) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

fn filter<T: Clone>(v: &[T], keep: &[bool]) -> Vec<T> {
    v.iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(x, _)| x.clone())
        .collect()
}
