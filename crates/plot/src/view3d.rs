//! Three-dimensional views and helpers that project 3D points onto a plane.

use crate::color::{Color, palette};

/// Viewing direction of a 3D panel, in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Rotation about the vertical (z) axis.
    pub azimuth: f64,
    /// Angle of the eye above the x-y plane.
    pub elevation: f64,
}

impl Default for View {
    fn default() -> Self {
        Self {
            azimuth: 35.0,
            elevation: 25.0,
        }
    }
}

/// A series of 3D points drawn as dots or as a polyline.
#[derive(Debug, Clone)]
pub struct Series3d {
    /// The points; non-finite ones are skipped (and break a polyline).
    pub points: Vec<[f64; 3]>,
    /// Colour.
    pub color: Color,
    /// Dot diameter (dots) or stroke width (lines) in pixels.
    pub size: f64,
    /// `true` to join the points by a polyline instead of drawing dots.
    pub joined: bool,
    /// Legend entry.
    pub label: Option<String>,
}

impl Series3d {
    /// Dots, first palette colour, 2 px.
    pub fn dots(points: Vec<[f64; 3]>) -> Self {
        Self {
            points,
            color: palette(0),
            size: 2.0,
            joined: false,
            label: None,
        }
    }
    /// A polyline, first palette colour, 1 px.
    pub fn line(points: Vec<[f64; 3]>) -> Self {
        Self {
            points,
            color: palette(0),
            size: 1.0,
            joined: true,
            label: None,
        }
    }
    setter!(
        /// Sets the colour.
        color: Color => color
    );
    setter!(
        /// Sets the dot diameter or stroke width in pixels.
        size: f64 => size
    );
    setter!(
        /// Sets the legend label.
        label
    );
}

/// A 3D chart: a box with three labelled axes seen from `view`.
/// Ranges are taken from the finite data, with a little padding.
#[derive(Debug, Clone, Default)]
pub struct Panel3d {
    /// Title above the panel.
    pub title: String,
    /// Axis labels for x, y and z.
    pub labels: [String; 3],
    /// Content.
    pub series: Vec<Series3d>,
    /// Viewing direction.
    pub view: View,
    /// Fixed ranges per axis (`None`: automatic).
    pub ranges: [Option<(f64, f64)>; 3],
}

impl Panel3d {
    /// An empty 3D panel with the default view.
    pub fn new() -> Self {
        Self::default()
    }
    /// Sets the title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = t.into();
        self
    }
    /// Sets the three axis labels.
    pub fn labels(mut self, x: &str, y: &str, z: &str) -> Self {
        self.labels = [x.into(), y.into(), z.into()];
        self
    }
    /// Sets the viewing direction in degrees.
    pub fn view(mut self, azimuth: f64, elevation: f64) -> Self {
        self.view = View { azimuth, elevation };
        self
    }
    /// Fixes the range of axis `axis` (0 = x, 1 = y, 2 = z; others are ignored).
    pub fn range(mut self, axis: usize, lo: f64, hi: f64) -> Self {
        if let Some(r) = self.ranges.get_mut(axis) {
            *r = Some((lo, hi));
        }
        self
    }
    /// Adds a series.
    pub fn series(mut self, s: Series3d) -> Self {
        self.series.push(s);
        self
    }
}

/// A coordinate plane, for [`plane`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// Keep (x, y).
    XY,
    /// Keep (x, z).
    XZ,
    /// Keep (y, z).
    YZ,
}

/// Drops one coordinate: the orthogonal projection onto a coordinate plane.
pub fn plane(points: &[[f64; 3]], p: Plane) -> Vec<(f64, f64)> {
    points
        .iter()
        .map(|q| match p {
            Plane::XY => (q[0], q[1]),
            Plane::XZ => (q[0], q[2]),
            Plane::YZ => (q[1], q[2]),
        })
        .collect()
}

/// Orthographic projection onto the screen plane of a camera at `view`.
///
/// The first coordinate runs to the right on screen, the second upwards; z is up
/// in the scene. At azimuth 0 and elevation 0 the result is `(x, z)`; at elevation 90
/// it is `(x, y)` seen from above (for azimuth 0). Non-finite input gives non-finite
/// output, which panels skip.
pub fn project(points: &[[f64; 3]], view: View) -> Vec<(f64, f64)> {
    let (sa, ca) = view.azimuth.to_radians().sin_cos();
    let (se, ce) = view.elevation.to_radians().sin_cos();
    points
        .iter()
        .map(|&[x, y, z]| {
            let u = ca * x + sa * y;
            let depth = -sa * x + ca * y;
            let v = ce * z + se * depth;
            (u, v)
        })
        .collect()
}
