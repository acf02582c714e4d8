//! Saving figures: files, sizes, bad data, errors.

use std::path::Path;
use std::time::Instant;

use plot::{
    Color, Figure, Line, Panel, Panel3d, Plane, PlotError, Range, Scatter, Series3d, SvgPoints,
    View, palette, plane, project,
};

fn png_size(path: &Path) -> (u32, u32) {
    let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
    let reader = dec.read_info().unwrap();
    let info = reader.info();
    (info.width, info.height)
}

fn small_figure() -> Figure {
    let pts: Vec<(f64, f64)> = (0..200)
        .map(|i| (i as f64, (i as f64 * 0.1).sin()))
        .collect();
    let main = Panel::new()
        .title("main")
        .x_label("t")
        .y_label("y")
        .scatter(Scatter::new(pts.clone()).label("dots"))
        .line(Line::new(pts).color(palette(1)).label("line"))
        .mark_region((20.0, 60.0), (-0.5, 0.5), "");
    let zoom = main.enlargement(0).unwrap();
    Figure::new(640, 480)
        .main_and_row(0.6)
        .panel(main)
        .panel(zoom)
}

#[test]
fn save_writes_png_and_svg_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let saved = small_figure().save(dir.path().join("sub/fig3")).unwrap();
    assert_eq!(saved.png, dir.path().join("sub/fig3.png"));
    assert_eq!(saved.svg, dir.path().join("sub/fig3.svg"));
    assert!(std::fs::metadata(&saved.png).unwrap().len() > 1000);
    assert_eq!(png_size(&saved.png), (640, 480));
    let svg = std::fs::read_to_string(&saved.svg).unwrap();
    assert!(svg.starts_with("<svg width=\"640\" height=\"480\""));
    assert!(svg.contains("(a)"), "region label missing from SVG");
    // No temporary files are left behind.
    let names: Vec<String> = std::fs::read_dir(dir.path().join("sub"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn non_finite_points_are_skipped() {
    let good = vec![(1.0, 1.0), (2.0, 3.0), (3.0, 2.0)];
    let mut bad = good.clone();
    bad.insert(1, (f64::NAN, 5.0));
    bad.insert(2, (2.5, f64::INFINITY));
    bad.push((f64::NEG_INFINITY, f64::NAN));
    let fig = |pts: Vec<(f64, f64)>| {
        Figure::new(300, 200).panel(
            Panel::new()
                .scatter(Scatter::new(pts.clone()).size(3.0))
                .line(Line::new(pts)),
        )
    };
    let a = fig(good.clone()).to_png().unwrap();
    let b = fig(bad.clone()).to_png().unwrap();
    // Same picture except where NaN breaks the line: compare the scatter-only figure.
    let only_dots = |pts: Vec<(f64, f64)>| {
        Figure::new(300, 200)
            .panel(Panel::new().scatter(Scatter::new(pts)))
            .to_png()
            .unwrap()
    };
    assert!(
        only_dots(good) == only_dots(bad.clone()),
        "NaN/inf points changed the picture"
    );
    assert!(!a.is_empty() && !b.is_empty());
}

/// All-bad data renders as no data: the default range `[0, 1]` on both axes and no mark,
/// the same picture and the same SVG as the panel without its layers.
#[test]
fn all_non_finite_data_draws_nothing() {
    let nan = vec![(f64::NAN, f64::NAN); 10];
    let all_bad = || {
        Figure::new(300, 200).panel(
            Panel::new()
                .scatter(Scatter::new(nan.clone()))
                .line(Line::new(nan.clone())),
        )
    };
    let empty = || Figure::new(300, 200).panel(Panel::new());
    let svg = all_bad().to_svg().unwrap();
    assert!(svg.starts_with("<svg width=\"300\" height=\"200\""));
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
    assert_eq!(
        svg,
        empty().to_svg().unwrap(),
        "all-NaN layers drew something"
    );
    assert!(
        all_bad().to_png().unwrap() == empty().to_png().unwrap(),
        "all-NaN layers changed the picture"
    );
}

#[test]
fn unwritable_path_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("not-a-dir");
    std::fs::write(&file, b"x").unwrap();
    let target = file.join("fig");
    let err = small_figure().save(&target).unwrap_err();
    match &err {
        PlotError::Io { path, .. } => assert!(path.starts_with(&file), "{path:?}"),
        other => panic!("unexpected error {other:?}"),
    }
    assert!(err.to_string().contains("not-a-dir"));
}

#[test]
fn bad_settings_are_typed_errors() {
    let e = Figure::new(0, 100).to_png().unwrap_err();
    assert!(matches!(e, PlotError::InvalidSize { width: 0, .. }));

    let e = Figure::new(200, 200)
        .grid(1, 1)
        .panel(Panel::new())
        .panel(Panel::new())
        .to_png()
        .unwrap_err();
    assert!(matches!(
        e,
        PlotError::LayoutOverflow {
            cells: 1,
            panels: 2,
            ..
        }
    ));

    let e = Figure::new(200, 200)
        .panel(Panel::new().title("p").x_range(1.0, 1.0))
        .to_png()
        .unwrap_err();
    assert!(matches!(e, PlotError::InvalidRange { .. }));
    assert!(e.to_string().contains("panel 'p'"), "{e}");

    let e = Figure::new(200, 200)
        .panel(Panel::new().y_log().y_range(-1.0, 10.0))
        .to_svg()
        .unwrap_err();
    assert!(e.to_string().contains("-1"), "{e}");

    let e = Figure::new(200, 200)
        .panel(
            Panel::new().scatter(
                Scatter::new(vec![(0.0, 0.0); 3])
                    .colors(vec![Color::BLACK; 2])
                    .label("s"),
            ),
        )
        .to_png()
        .unwrap_err();
    assert!(matches!(
        e,
        PlotError::LengthMismatch {
            got: 2,
            expected: 3,
            ..
        }
    ));

    let e = Panel::new().enlargement(0).unwrap_err();
    assert!(matches!(e, PlotError::NoSuchRegion { index: 0, count: 0 }));
}

#[test]
fn enlargement_takes_the_region() {
    let pts: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, i as f64)).collect();
    let main = Panel::new()
        .scatter(Scatter::new(pts).categories(vec![1; 100], vec![]))
        .mark_region((60.0, 10.0), (10.0, 60.0), "")
        .mark_region((0.0, 5.0), (0.0, 5.0), "zoom");
    assert_eq!(main.regions[0].label, "(a)");
    assert_eq!(main.regions[0].x, (10.0, 60.0));
    assert_eq!(main.regions[1].label, "zoom");
    let z = main.enlargement(0).unwrap();
    assert_eq!(z.title, "(a)");
    assert_eq!(z.x.range, Range::Fixed(10.0, 60.0));
    match &z.layers[0] {
        plot::Layer::Scatter(s) => {
            assert_eq!(s.points.len(), 51);
            assert!(
                matches!(&s.colors, plot::PointColors::Categories { index, .. } if index.len() == 51)
            );
        }
        _ => panic!("expected scatter"),
    }
}

#[test]
fn log_axes_and_3d_panels_render() {
    let x: Vec<f64> = (1..50).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|v| v * v).collect();
    let pts: Vec<[f64; 3]> = (0..500)
        .map(|i| {
            let a = i as f64 * 0.1;
            [a.cos(), a.sin(), a]
        })
        .collect();
    let fig = Figure::new(800, 400)
        .grid(1, 2)
        .panel(
            Panel::new()
                .x_log()
                .y_log()
                .line(Line::from_xy(&x, &y))
                .scatter(Scatter::from_xy(&[0.0, -1.0], &[1.0, 1.0])),
        )
        .panel(
            Panel3d::new()
                .labels("x", "y", "z")
                .series(Series3d::dots(pts.clone()))
                .series(Series3d::line(pts).color(palette(2))),
        );
    let dir = tempfile::tempdir().unwrap();
    let saved = fig.save(dir.path().join("log3d")).unwrap();
    assert_eq!(png_size(&saved.png), (800, 400));
}

#[test]
fn million_points_render_quickly_and_svg_stays_bounded() {
    let n = 1_000_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            (t, (t * 12345.678).sin())
        })
        .collect();
    let fig = Figure::new(1200, 800).panel(Panel::new().scatter(Scatter::new(pts)));
    let t = Instant::now();
    let png = fig.to_png().unwrap();
    let png_time = t.elapsed();
    assert!(png_time.as_secs_f64() < 10.0, "PNG took {png_time:?}");
    assert!(!png.is_empty());
    let svg = fig.to_svg().unwrap();
    assert!(
        svg.contains("data:image/png;base64,"),
        "dense SVG should use a raster layer"
    );
    assert!(svg.len() < 5_000_000, "SVG is {} bytes", svg.len());
    let vector = fig.clone().svg_points(SvgPoints::Vector).to_svg().unwrap();
    assert!(!vector.contains("<image"));
}

fn view(azimuth: f64, elevation: f64) -> View {
    View { azimuth, elevation }
}

#[test]
fn projections() {
    let p = [[1.0, 2.0, 3.0]];
    assert_eq!(plane(&p, Plane::XZ), vec![(1.0, 3.0)]);
    assert_eq!(plane(&p, Plane::YZ), vec![(2.0, 3.0)]);
    let front = project(&p, view(0.0, 0.0));
    assert!((front[0].0 - 1.0).abs() < 1e-12 && (front[0].1 - 3.0).abs() < 1e-12);
    let top = project(&p, view(0.0, 90.0));
    assert!((top[0].0 - 1.0).abs() < 1e-12 && (top[0].1 - 2.0).abs() < 1e-12);
    let side = project(&p, view(90.0, 0.0));
    assert!((side[0].0 - 2.0).abs() < 1e-12);
}

/// One spike far above a diagram in [0, 10) (x in [0, 0.6], so every number above 1
/// written in the SVG is a y tick): the automatic range leaves it out, so the
/// y ticks stay within the diagram, and the panel marks it on the edge with a note giving
/// its count and value; with the full range the ticks reach the spike.
#[test]
fn a_spike_is_marked_on_the_edge_instead_of_flattening_the_diagram() {
    let mut pts: Vec<(f64, f64)> = (0..600)
        .map(|i| (i as f64 * 0.001, 10.0 * ((i * 37 % 600) as f64) / 600.0))
        .collect();
    pts.push((0.3, 3000.0));
    let panel = Panel::new().scatter(Scatter::new(pts));
    let svg = |p: Panel| {
        Figure::new(600, 400)
            .svg_points(SvgPoints::Vector)
            .panel(p)
            .to_svg()
            .unwrap()
    };
    // The numbers written as text, i.e. the tick labels and the note's values.
    let numbers = |svg: &str| -> Vec<f64> {
        svg.split('>')
            .filter_map(|s| s.split('<').next())
            .filter_map(|t| t.trim().parse::<f64>().ok())
            .collect()
    };
    let robust = svg(panel.clone());
    assert!(robust.contains("1 point above (max 3000)"), "no note");
    let top = numbers(&robust).into_iter().fold(f64::MIN, f64::max);
    assert!(
        top <= 10.5,
        "a y tick at {top}: the spike flattened the diagram"
    );
    // A line is shown whole: the same spike as a line vertex widens the range.
    let line = Line::new(vec![(0.0, 5.0), (0.3, 3000.0), (0.6, 5.0)]);
    let with_line = svg(panel.clone().line(line));
    assert!(
        !with_line.contains("point above"),
        "the spike is inside now"
    );
    let top = numbers(&with_line).into_iter().fold(f64::MIN, f64::max);
    assert!(
        top >= 2500.0,
        "the line's vertex at 3000 is cut, top tick {top}"
    );
    let full = svg(panel.y_range_by(Range::Full { padding: 0.03 }));
    assert!(!full.contains("point above"));
    let top = numbers(&full).into_iter().fold(f64::MIN, f64::max);
    assert!(
        top >= 2500.0,
        "the full range should reach the spike, top tick {top}"
    );
}
