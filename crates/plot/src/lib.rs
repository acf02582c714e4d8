//! Figures for the rotor workbench: bifurcation diagrams with enlargements, orbit plots,
//! 3D views of impact points — independent of any study.
//!
//! A [`Figure`] holds panels in a [`Layout`] (a grid, or a main panel above a row of
//! enlargements) and is saved to PNG and SVG in one call with [`Figure::save`]. A
//! [`Panel`] holds [`Scatter`] and [`Line`] layers, axis labels, ranges (automatic with
//! padding, or fixed), optional log scales, a legend, and marked [`Region`]s labelled
//! (a), (b), … whose enlargements [`Panel::enlargement`] builds. A [`Panel3d`] shows
//! `(x, y, z)` points from an azimuth and elevation; [`project`] and [`plane`] give 2D
//! projections for ordinary panels.
//!
//! Non-finite points (and non-positive ones on log axes) are skipped, never an error.
//! Text uses the vendored DejaVu Sans, so no system font is needed.
//!
//! ```no_run
//! use plot::{Figure, Panel, Scatter};
//! let pts: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64, (i as f64).sin())).collect();
//! let main = Panel::new()
//!     .x_label("t")
//!     .y_label("sin t")
//!     .scatter(Scatter::new(pts))
//!     .mark_region((100.0, 200.0), (-1.0, 1.0), "");
//! let zoom = main.enlargement(0)?;
//! Figure::new(1200, 900).main_and_row(0.6).panel(main).panel(zoom).save("out/sine")?;
//! # Ok::<(), plot::PlotError>(())
//! ```

#[macro_use]
mod builder;
mod chart2d;
mod chart3d;
mod clip;
mod color;
mod coords;
mod dashed;
mod error;
mod figure;
mod legend;
mod marks;
mod panel;
mod ranges;
mod raster;
mod regions;
mod render;
mod structure;
mod ticks;
mod view3d;

use std::path::Path;
use std::sync::OnceLock;

pub use color::{Color, PALETTE, palette};
pub use coords::{AxisMap, from_axis_space, to_axis_space};
pub use dashed::dashed;
pub use error::{PlotError, Result};
pub use figure::{AnyPanel, Figure, Layout, Saved, SvgPoints};
pub use panel::{Axis, Layer, LegendPosition, Line, Panel, PointColors, Range, Scale, Scatter};
pub use ranges::{RobustRange, full_range, robust_range};
pub use regions::{Region, region_letter};
pub use structure::{structure_window, structure_windows};
pub use ticks::{Tick, ticks};
pub use view3d::{Panel3d, Plane, Series3d, View, plane, project};

/// DejaVu Sans (Bitstream Vera licence, see `fonts/LICENSE`).
static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Registers the vendored font with plotters once per process.
fn ensure_fonts(name: &Path) -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        ["sans-serif", "serif", "monospace"].iter().all(|family| {
            plotters::style::register_font(family, plotters::style::FontStyle::Normal, FONT_BYTES)
                .is_ok()
        })
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Render {
            path: name.to_path_buf(),
            message: "the vendored font could not be loaded".into(),
        })
    }
}
