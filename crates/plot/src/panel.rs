//! Two-dimensional panels and their content: axes, scatter and line layers, legend
//! placement. Marked regions and enlargements are in [`crate::regions`].

use crate::builder::zip_xy;
use crate::color::{Color, palette};
use crate::regions::Region;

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
    /// The robust range of the finite scatter points ([`crate::robust_range`]: a few
    /// isolated extreme values are left out), extended to every line vertex (a curve is
    /// shown whole), widened on each side by `padding` times its span (for a log axis:
    /// the span of the decades). Points left out are drawn on the edge of the plotting
    /// area with a triangle pointing outwards, and a note in the panel says how many
    /// there are and how far they reach.
    Auto {
        /// Fraction of the data span added on each side (0.05 is 5 %).
        padding: f64,
    },
    /// From the smallest to the largest finite value, widened like [`Range::Auto`]:
    /// every point is inside, however far out.
    Full {
        /// Fraction of the data span added on each side.
        padding: f64,
    },
    /// Exactly `[lo, hi]`; points outside are not drawn.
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
        Self::new(zip_xy(x, y))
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
    setter!(
        /// Sets the dot diameter in pixels.
        size: f64 => size
    );
    setter!(
        /// Sets the legend label.
        label
    );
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
        Self::new(zip_xy(x, y))
    }
    setter!(
        /// Sets the colour.
        color: Color => color
    );
    /// Sets the stroke width in pixels.
    pub fn width(mut self, px: u32) -> Self {
        self.width = px.max(1);
        self
    }
    setter!(
        /// Sets the legend label.
        label
    );
}

/// Something drawn inside a panel, in the order added.
#[derive(Debug, Clone)]
pub enum Layer {
    /// Dots.
    Scatter(Scatter),
    /// A polyline.
    Line(Line),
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
    /// Robust automatic x range ([`Range::Auto`]) with the given padding fraction.
    pub fn x_auto(mut self, padding: f64) -> Self {
        self.x.range = Range::Auto { padding };
        self
    }
    /// Robust automatic y range ([`Range::Auto`]) with the given padding fraction.
    pub fn y_auto(mut self, padding: f64) -> Self {
        self.y.range = Range::Auto { padding };
        self
    }
    setter!(
        /// Sets how the x range is chosen, e.g. [`Range::Full`] to show every point.
        x_range_by: Range => x.range
    );
    setter!(
        /// Sets how the y range is chosen, e.g. [`Range::Full`] to show every point.
        y_range_by: Range => y.range
    );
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
    setter!(
        /// Sets the legend position.
        legend: LegendPosition => legend
    );
}
