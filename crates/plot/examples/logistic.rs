//! A synthetic bifurcation diagram of the logistic map x → r x (1 − x) over
//! r ∈ [2.8, 4], with three marked regions shown enlarged below the main panel,
//! plus a second figure with an orbit, a log-axis panel and a 3D view.
//!
//! `cargo run -p plot --example logistic [OUT_DIR]` (default: the system temp dir).

use std::path::PathBuf;
use std::time::Instant;

use plot::{
    Figure, Layer, LegendPosition, Line, Panel, Panel3d, Scatter, Series3d, View, palette, project,
};

/// Long-run iterates of the logistic map for `n_r` values of r in `[r0, r1]`, keeping
/// `keep` iterates after `skip` transients, each with a category: 0 period 1,
/// 1 period 2, 2 period 4, 3 period 3, 4 otherwise.
fn logistic(r0: f64, r1: f64, n_r: usize, skip: usize, keep: usize) -> (Vec<(f64, f64)>, Vec<u16>) {
    let mut pts = Vec::with_capacity(n_r * keep);
    let mut cat = Vec::with_capacity(n_r * keep);
    for i in 0..n_r {
        let r = r0 + (r1 - r0) * i as f64 / (n_r - 1).max(1) as f64;
        let mut x = 0.3;
        for _ in 0..skip {
            x = r * x * (1.0 - x);
        }
        let mut orbit = Vec::with_capacity(keep);
        for _ in 0..keep {
            x = r * x * (1.0 - x);
            orbit.push(x);
        }
        let periodic = |p: usize| orbit.windows(p + 1).all(|w| (w[0] - w[p]).abs() < 1e-6);
        let c = if periodic(1) {
            0
        } else if periodic(2) {
            1
        } else if periodic(4) {
            2
        } else if periodic(3) {
            3
        } else {
            4
        };
        for &x in &orbit {
            pts.push((r, x));
            cat.push(c);
        }
    }
    (pts, cat)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("plot-examples"));
    let labels: Vec<String> = ["period 1", "period 2", "period 4", "period 3", "other"]
        .iter()
        .map(|s| s.to_string())
        .collect();

    let t = Instant::now();
    let (pts, cat) = logistic(2.8, 4.0, 2400, 600, 420);
    println!("{} points computed in {:.2?}", pts.len(), t.elapsed());

    let main = Panel::new()
        .title("Logistic map: bifurcation diagram")
        .x_label("r")
        .y_label("x")
        .x_range(2.8, 4.0)
        .y_range(0.0, 1.0)
        .scatter(Scatter::new(pts).categories(cat, labels.clone()))
        .legend(LegendPosition::TopLeft)
        .mark_region((3.44, 3.60), (0.78, 0.91), "")
        .mark_region((3.822, 3.858), (0.44, 0.56), "")
        .mark_region((3.735, 3.747), (0.25, 0.99), "");

    // Each enlargement takes the region's ranges, then gets denser data of its own.
    let mut fig = Figure::new(1500, 1100).main_and_row(0.6);
    let regions = main.regions.clone();
    fig.push(main.clone());
    for (i, r) in regions.iter().enumerate() {
        let mut zoom = main.enlargement(i)?;
        let (p, c) = logistic(r.x.0, r.x.1, 1200, 2000, 600);
        zoom.layers = vec![Layer::Scatter(Scatter::new(p).categories(c, Vec::new()))];
        fig.push(zoom);
    }
    let t = Instant::now();
    let saved = fig.save(out.join("logistic"))?;
    println!(
        "wrote {} and {} in {:.2?}",
        saved.png.display(),
        saved.svg.display(),
        t.elapsed()
    );

    // Gallery: orbit x-y, a log axis, and impact points in 3D.
    let orbit: Vec<(f64, f64)> = (0..4000)
        .map(|i| {
            let t = i as f64 * 0.01;
            let r = 1.0 + 0.3 * (3.1 * t).sin();
            (r * t.cos(), r * t.sin())
        })
        .collect();
    let wall: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let a = i as f64 / 200.0 * std::f64::consts::TAU;
            (1.3 * a.cos(), 1.3 * a.sin())
        })
        .collect();
    let orbit_panel = Panel::new()
        .title("Orbit")
        .x_label("x")
        .y_label("y")
        .line(Line::new(orbit).label("rotor centre"))
        .line(
            Line::new(wall)
                .color(palette(3))
                .width(2)
                .label("clearance"),
        )
        .legend(LegendPosition::TopRight);
    let torque: Vec<f64> = (1..=60).map(|i| i as f64 * 0.05).collect();
    let omega: Vec<f64> = torque.iter().map(|t| 0.2 * t.powf(1.8) + 1e-3).collect();
    let omega_panel = Panel::new()
        .title("Angular velocity")
        .x_label("torque ratio")
        .y_label("ω (log)")
        .y_log()
        .line(Line::from_xy(&torque, &omega).color(palette(2)))
        .scatter(
            Scatter::from_xy(&torque, &omega)
                .color(palette(2))
                .size(5.0),
        );
    let impacts: Vec<[f64; 3]> = (0..3000)
        .map(|i| {
            let a = i as f64 * 0.37;
            [a.cos(), a.sin(), (i % 300) as f64 / 300.0]
        })
        .collect();
    let view = View {
        azimuth: 40.0,
        elevation: 25.0,
    };
    let solid = Panel3d::new()
        .title("Impact points (3D)")
        .labels("x", "y", "time")
        .view(view.azimuth, view.elevation)
        .series(
            Series3d::dots(impacts.clone())
                .color(palette(1))
                .label("impacts"),
        );
    let flat = Panel::new()
        .title("Orthographic projection of the same points")
        .x_label("screen u")
        .y_label("screen v")
        .scatter(
            Scatter::new(project(&impacts, view))
                .color(palette(1))
                .size(2.0),
        );
    let gallery = Figure::new(1400, 1000)
        .title("Gallery")
        .grid(2, 2)
        .panel(orbit_panel)
        .panel(omega_panel)
        .panel(solid)
        .panel(flat);
    let saved = gallery.save(out.join("gallery"))?;
    println!("wrote {} and {}", saved.png.display(), saved.svg.display());
    Ok(())
}
