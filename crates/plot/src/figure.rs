//! Figures: a layout of panels saved to PNG and SVG.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{PlotError, Result};
use crate::panel::Panel;
use crate::render;
use crate::view3d::Panel3d;

/// How panels are placed on the figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Layout {
    /// `rows` × `cols` equal cells, filled row by row.
    Grid {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
    /// The first panel across the top, taking `main_fraction` of the height; every
    /// further panel side by side in one row below (the enlargements of a paper figure).
    MainAndRow {
        /// Share of the height given to the main panel (0.2–0.9 is sensible).
        main_fraction: f64,
    },
}

impl std::fmt::Display for Layout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Layout::Grid { rows, cols } => write!(f, "grid {rows}x{cols}"),
            Layout::MainAndRow { main_fraction } => {
                write!(f, "main panel ({main_fraction}) and a row")
            }
        }
    }
}

/// How scatter dots are written to SVG.
///
/// Dots are first deduplicated on the pixel grid of the panel, so a vector SVG never
/// has more dot elements than the panel has pixels; still, a dense bifurcation
/// diagram can cover 10⁵ pixels, which makes a heavy SVG. Raster mode embeds the dots
/// of a panel as one PNG image (at the figure's pixel resolution) while axes, text and
/// lines stay vector; the grid lines are then drawn over the dots instead of under them.
/// 3D panels always use vector dots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SvgPoints {
    /// Vector dots while a panel has at most this many distinct dot pixels, else raster.
    Auto(usize),
    /// Always vector dots (one element per distinct pixel).
    Vector,
    /// Always an embedded raster image for the dots.
    Raster,
}

impl Default for SvgPoints {
    fn default() -> Self {
        SvgPoints::Auto(20_000)
    }
}

/// A panel of either kind.
#[derive(Debug, Clone)]
pub enum AnyPanel {
    /// A 2D chart.
    Flat(Panel),
    /// A 3D view.
    Solid(Panel3d),
}

impl From<Panel> for AnyPanel {
    fn from(p: Panel) -> Self {
        AnyPanel::Flat(p)
    }
}

impl From<Panel3d> for AnyPanel {
    fn from(p: Panel3d) -> Self {
        AnyPanel::Solid(p)
    }
}

/// A figure: size in pixels, optional title, a layout and its panels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Width in pixels (also the SVG's width in user units).
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Title across the top; empty for none.
    pub title: String,
    /// Placement of the panels.
    pub layout: Layout,
    /// The panels, in layout order.
    pub panels: Vec<AnyPanel>,
    /// Multiplies every font size (1.0: 13 px tick labels, 15 px axis labels).
    pub font_scale: f64,
    /// SVG dot policy.
    pub svg_points: SvgPoints,
}

/// The files written by [`Figure::save`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Saved {
    /// The PNG file.
    pub png: PathBuf,
    /// The SVG file.
    pub svg: PathBuf,
}

impl Figure {
    /// A figure of `width` × `height` pixels with a 1×1 grid.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            title: String::new(),
            layout: Layout::Grid { rows: 1, cols: 1 },
            panels: Vec::new(),
            font_scale: 1.0,
            svg_points: SvgPoints::default(),
        }
    }
    /// Sets the title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = t.into();
        self
    }
    /// Uses a `rows` × `cols` grid.
    pub fn grid(mut self, rows: usize, cols: usize) -> Self {
        self.layout = Layout::Grid { rows, cols };
        self
    }
    /// Uses a main panel on top (`main_fraction` of the height) and a row below.
    pub fn main_and_row(mut self, main_fraction: f64) -> Self {
        self.layout = Layout::MainAndRow { main_fraction };
        self
    }
    /// Adds a panel (2D [`Panel`] or 3D [`Panel3d`]).
    pub fn panel(mut self, p: impl Into<AnyPanel>) -> Self {
        self.panels.push(p.into());
        self
    }
    /// Adds a panel through a mutable reference.
    pub fn push(&mut self, p: impl Into<AnyPanel>) -> &mut Self {
        self.panels.push(p.into());
        self
    }
    setter!(
        /// Sets the font scale.
        font_scale: f64 => font_scale
    );
    setter!(
        /// Sets the SVG dot policy.
        svg_points: SvgPoints => svg_points
    );

    /// Checks size, layout and font scale.
    pub fn validate(&self) -> Result<()> {
        let ok = |v: u32| (16..=16384).contains(&v);
        if !ok(self.width) || !ok(self.height) {
            return Err(PlotError::InvalidSize {
                width: self.width,
                height: self.height,
            });
        }
        if !(self.font_scale.is_finite() && self.font_scale > 0.0 && self.font_scale <= 20.0) {
            return Err(PlotError::InvalidValue {
                what: "font scale",
                value: self.font_scale,
            });
        }
        let cells = match self.layout {
            Layout::Grid { rows, cols } => rows.saturating_mul(cols),
            Layout::MainAndRow { main_fraction } => {
                if !(main_fraction.is_finite() && main_fraction > 0.0 && main_fraction < 1.0) {
                    return Err(PlotError::InvalidValue {
                        what: "main panel fraction",
                        value: main_fraction,
                    });
                }
                usize::MAX
            }
        };
        if cells == 0 || self.panels.len() > cells {
            return Err(PlotError::LayoutOverflow {
                layout: self.layout.to_string(),
                cells,
                panels: self.panels.len(),
            });
        }
        Ok(())
    }

    /// Renders to PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        self.png_bytes(Path::new("<memory>.png"))
    }

    /// Renders to an SVG document.
    pub fn to_svg(&self) -> Result<String> {
        self.svg_text(Path::new("<memory>.svg"))
    }

    fn png_bytes(&self, name: &Path) -> Result<Vec<u8>> {
        self.validate()?;
        let rgb = render::render_rgb(self, name)?;
        encode_png(&rgb, self.width, self.height, name)
    }

    fn svg_text(&self, name: &Path) -> Result<String> {
        self.validate()?;
        render::render_svg(self, name)
    }

    /// Writes the PNG to `path` (atomically: a temporary file beside it, then a rename).
    /// Missing parent directories are created.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let bytes = self.png_bytes(path)?;
        write_atomic(path, &bytes)
    }

    /// Writes the SVG to `path`, atomically like [`Figure::save_png`].
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = self.svg_text(path)?;
        write_atomic(path, text.as_bytes())
    }

    /// Writes `<stem>.png` and `<stem>.svg` (e.g. `save("out/fig3")` writes
    /// `out/fig3.png` and `out/fig3.svg`). Both are rendered before either is
    /// written, and each is written atomically.
    pub fn save(&self, stem: impl AsRef<Path>) -> Result<Saved> {
        let stem = stem.as_ref();
        let png = with_suffix(stem, "png");
        let svg = with_suffix(stem, "svg");
        let png_bytes = self.png_bytes(&png)?;
        let svg_text = self.svg_text(&svg)?;
        write_atomic(&png, &png_bytes)?;
        write_atomic(&svg, svg_text.as_bytes())?;
        Ok(Saved { png, svg })
    }
}

/// `stem` + `.ext`, keeping any dots already in the stem's name (`fig.3` → `fig.3.png`).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn encode_png(rgb: &[u8], width: u32, height: u32, name: &Path) -> Result<Vec<u8>> {
    let err = |e: png::EncodingError| PlotError::Encode {
        path: name.to_path_buf(),
        message: e.to_string(),
    };
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        let mut w = enc.write_header().map_err(err)?;
        w.write_image_data(rgb).map_err(err)?;
        w.finish().map_err(err)?;
    }
    Ok(out)
}

/// Writes `bytes` to a temporary file next to `path`, then renames it over `path`.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| PlotError::Io { path: p, source }
    };
    let name = path.file_name().ok_or_else(|| PlotError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "no file name"),
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir).map_err(io(&dir))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp{}", std::process::id()));
    let tmp = dir.join(tmp_name);
    let result = (|| {
        let mut f = fs::File::create(&tmp).map_err(io(&tmp))?;
        f.write_all(bytes).map_err(io(&tmp))?;
        f.sync_all().map_err(io(&tmp))?;
        drop(f);
        fs::rename(&tmp, path).map_err(io(path))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}
