//! The `fig4` study's input, file and figures: the steady impact points of a fig3 sweep
//! in `(T/Ta, u, v)` and the steady orbits at chosen torques in the bearing.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plot::{Figure, Line, Panel, Panel3d, Plane, Scatter, Series3d, palette, plane};
use rotor::regime::SteadyOrbit;
use store::FileWriter;

/// The steady impacts of a sweep: `(T/Ta, u, v)` and the contact of each.
pub type Impacts = (Vec<[f64; 3]>, Vec<i64>);

/// The steady impacts of the fig3 file at `path` (`/impacts/*`, run by run).
pub fn read(path: &Path) -> Result<Impacts> {
    anyhow::ensure!(
        path.is_file(),
        "{} not found: make it with `cargo run --release -p studies --bin fig3` \
         (or pass --quick for a small sweep, or --from FILE)",
        path.display()
    );
    Ok(impacts_of(&crate::fig3::read(path)?))
}

/// The steady impacts of a fig3 sweep's points.
pub fn impacts_of(sweep: &crate::fig3::Sweep) -> Impacts {
    let impacts = sweep
        .points
        .iter()
        .flat_map(|p| p.impacts.iter().map(|i| (p.r, i)));
    impacts.map(|(r, i)| ([r, i.u, i.v], i.contact)).unzip()
}

/// Writes the impacts (`/impacts/*`, `source` naming where they come from), the bearing
/// and the orbits (`/orbits/torque_ratio`, `/orbits/<i>`); returns the bearing outline.
pub fn write(
    w: &mut FileWriter,
    (points, contact): &Impacts,
    source: String,
    p: &model::Params,
    orbits: &[(f64, SteadyOrbit)],
) -> Result<Vec<Vec<(f64, f64)>>> {
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    let doc = "steady impacts of the sweep: torque ratio, disk centre (u, v) at the force peak";
    w.put(
        "/impacts/points",
        &flat,
        &[points.len(), 3],
        "Ta, eps, eps",
        doc,
    )?;
    w.set_attr("/impacts/points", "source", source)?;
    w.write_i64("/impacts/contact", contact, &[contact.len()])?;
    let doc = "pins 0..n_pins-1, ring -1";
    w.set_attr("/impacts/contact", "description", doc)?;
    let outline = crate::output::write_bearing(w, p)?;
    let ratios: Vec<f64> = orbits.iter().map(|o| o.0).collect();
    let doc = "torque ratio of each orbit group";
    w.put("/orbits/torque_ratio", &ratios, &[ratios.len()], "Ta", doc)?;
    for (i, (_, o)) in orbits.iter().enumerate() {
        crate::output::write_steady_orbit(o, p, w, &format!("/orbits/{i}"))?;
    }
    Ok(outline)
}

/// The impact points (a 3D view and its three projections, coloured by contact) saved as
/// `stem`, and the orbits in the bearing as `<stem>_orbits`, each titled with its orbit
/// signature on the pins of `p`.
pub fn draw(
    p: &model::Params,
    (points, contact): &Impacts,
    outline: &[Vec<(f64, f64)>],
    orbits: &[(f64, SteadyOrbit)],
    stem: &Path,
) -> Result<()> {
    let colors: Vec<_> = contact
        .iter()
        .map(|&c| palette(c.try_into().unwrap_or(7)))
        .collect();
    let view = Panel3d::new()
        .title("Steady impact points")
        .labels("T/Ta", "u", "v")
        .series(Series3d::dots(points.clone()).size(1.5));
    let proj = |pl: Plane, xl: &str, yl: &str| {
        let dots = Scatter::new(plane(points, pl)).colors(colors.clone());
        Panel::new().x_label(xl).y_label(yl).scatter(dots.size(1.5))
    };
    let mut fig = Figure::new(1400, 1200).grid(2, 2);
    fig.push(view);
    fig.push(proj(Plane::XY, "T/Ta", "u = x/eps").title("(T/Ta, u)"));
    fig.push(proj(Plane::XZ, "T/Ta", "v = y/eps").title("(T/Ta, v)"));
    let mut xy = proj(Plane::YZ, "u = x/eps", "v = y/eps").title("(u, v), colour: contact");
    for c in outline {
        xy = xy.line(Line::new(c.clone()).color(palette(7)).width(1));
    }
    fig.push(xy);
    fig.save(stem)
        .with_context(|| format!("drawing {}", stem.display()))?;
    let cols = 3.min(orbits.len().max(1));
    let rows = orbits.len().div_ceil(cols).max(1);
    let mut ofig = Figure::new(450 * cols as u32, 450 * rows as u32).grid(rows, cols);
    for (i, (r, o)) in orbits.iter().enumerate() {
        let xy = o.path.iter().map(|p| (p[1], p[2])).collect();
        let panel = crate::orbit::bearing_panel(outline, xy, palette(i), &[]);
        let sig = crate::output::orbit_signature(o, p);
        let title = format!("T/Ta = {r}: {}, {}", sig.kind.name(), o.label());
        ofig.push(panel.title(title));
    }
    let ostem = PathBuf::from(format!("{}_orbits", stem.display()));
    ofig.save(&ostem)
        .with_context(|| format!("drawing {}", ostem.display()))?;
    Ok(())
}
