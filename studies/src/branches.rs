//! The `branches` study's file and figure: the branches of [`rotor::branches::explore`]
//! as HDF5 (datasets documented in `store::schema`) and drawn over a Figure 3 sweep.

use std::path::{Path, PathBuf};

use anyhow::Result;
use continuation::BifurcationKind;
use integrator::Method;
use plot::{Figure, LegendPosition, Line, Panel, Scatter, dashed, palette};
use rotor::branches::{BranchParameter, OrbitSettings, RotorBranch, RotorFamily, section_phase};

use crate::cli::LoadedParams;

/// The unit of a state row.
const STATE_UNIT: &str = "eps, eps omega, rad, omega";

/// Rows of `width` values each, padded with `pad`, flattened.
fn padded<T: Copy>(rows: impl Iterator<Item = Vec<T>>, width: usize, pad: T) -> Vec<T> {
    rows.flat_map(|mut v| {
        v.resize(width, pad);
        v
    })
    .collect()
}

/// Multipliers `(re, im)` as a flat row.
fn flat(mu: &[(f64, f64)]) -> Vec<f64> {
    mu.iter().flat_map(|(a, c)| [*a, *c]).collect()
}

/// Writes the seeds and every branch (`/branches/<i>`, with its bifurcations) to `path`.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    fam: &RotorFamily,
    oset: &OrbitSettings,
    branches: &[(f64, RotorBranch)],
    seeds: &[f64],
) -> Result<PathBuf> {
    let mut w = crate::output::create(path, loaded, Method::Dop853, &oset.shoot.integration)?;
    let key = fam.parameter.key();
    w.set_attr("/", "continuation_parameter", key)?;
    let seeds_doc = "seed values of the continuation parameter";
    w.put("/seeds", seeds, &[seeds.len()], "1", seeds_doc)?;
    let names = crate::output::state_names(&fam.base);
    for (i, (seed, b)) in branches.iter().enumerate() {
        let g = format!("/branches/{i}");
        let (n, nb) = (b.orbits.len(), b.bifurcations.len());
        let pv: Vec<f64> = b.orbits.iter().map(|o| o.p).collect();
        let doc = "continuation parameter at each point";
        w.put(&format!("{g}/{key}"), &pv, &[n], "1", doc)?;
        if key != "torque_ratio" {
            let tr = vec![fam.base.torque_ratio; n];
            let doc = "torque ratio (fixed)";
            w.put(&format!("{g}/torque_ratio"), &tr, &[n], "Ta", doc)?;
        }
        let dim = b.orbits[0].x.len();
        let (m, np) = (dim - 1, b.orbits.iter().map(|o| o.contacts.peaks.len()));
        let np = np.max().unwrap_or(0);
        let st: Vec<f64> = b.orbits.iter().flat_map(|o| o.x.clone()).collect();
        let doc = "orbit point on the section, columns as named in `columns`";
        w.put(&format!("{g}/state"), &st, &[n, dim], STATE_UNIT, doc)?;
        crate::output::set_state_columns(&mut w, &format!("{g}/state"), &names)?;
        let per: Vec<f64> = b.orbits.iter().map(|o| o.period).collect();
        let doc = "time of k section returns";
        w.put(&format!("{g}/period"), &per, &[n], "1/omega", doc)?;
        let mu = padded(
            b.orbits.iter().map(|o| flat(&o.multipliers)),
            2 * m,
            f64::NAN,
        );
        let doc = "Floquet multipliers (re, im), decreasing modulus";
        w.put(&format!("{g}/multipliers"), &mu, &[n, m, 2], "1", doc)?;
        let stable: Vec<i64> = b.orbits.iter().map(|o| i64::from(o.stable())).collect();
        w.write_i64(&format!("{g}/stable"), &stable, &[n])?;
        let doc = "1 if every multiplier is inside the unit circle";
        w.set_attr(&format!("{g}/stable"), "description", doc)?;
        let pf = padded(b.orbits.iter().map(|o| o.peak_forces()), np, f64::NAN);
        let doc =
            "peak normal force of each contact interval of the period, in time order (NaN padding)";
        w.put(&format!("{g}/peak_force"), &pf, &[n, np], "k1 eps", doc)?;
        let contacts = b.orbits.iter();
        let contacts = contacts.map(|o| o.contacts.peaks.iter().map(|p| p.contact).collect());
        let pc = padded(contacts, np, -2);
        w.write_i64(&format!("{g}/peak_contact"), &pc, &[n, np])?;
        let doc = "contact of each interval: pins 0..n_pins-1, ring -1, padding -2";
        w.set_attr(&format!("{g}/peak_contact"), "description", doc)?;
        w.set_attr(&g, "returns", b.k as i64)?;
        w.set_attr(&g, "section_phase", section_phase(&b.section))?;
        w.set_attr(&g, "seed", *seed)?;
        w.set_attr(&g, "stop", b.stop.as_str())?;
        let g = format!("{g}/bifurcations");
        let kinds: Vec<i64> = b.bifurcations.iter().map(|f| f.kind.code()).collect();
        w.write_i64(&format!("{g}/kind"), &kinds, &[nb])?;
        let mapping = BifurcationKind::mapping();
        w.set_attr(
            &format!("{g}/kind"),
            store::schema::ENUM_MAPPING_ATTR,
            mapping,
        )?;
        let bp: Vec<f64> = b.bifurcations.iter().map(|f| f.p).collect();
        w.put(
            &format!("{g}/{key}"),
            &bp,
            &[nb],
            "1",
            "located parameter value",
        )?;
        let cd: Vec<f64> = b.bifurcations.iter().map(|f| f.critical_distance).collect();
        let doc = "distance of the nearest multiplier to +1, -1 or the unit circle at the located point (large: a jump across it)";
        w.put(&format!("{g}/critical_distance"), &cd, &[nb], "1", doc)?;
        let bm = b.bifurcations.iter().map(|f| flat(&f.orbit.multipliers));
        let bm = padded(bm, 2 * m, f64::NAN);
        let doc = "Floquet multipliers at the located point";
        w.put(&format!("{g}/multipliers"), &bm, &[nb, m, 2], "1", doc)?;
        let bs: Vec<f64> = b
            .bifurcations
            .iter()
            .flat_map(|f| f.orbit.x.clone())
            .collect();
        let doc = "orbit point on the section at the located point";
        w.put(&format!("{g}/state"), &bs, &[nb, dim], STATE_UNIT, doc)?;
        crate::output::set_state_columns(&mut w, &format!("{g}/state"), &names)?;
    }
    w.set_attr("/", "n_branches", branches.len() as i64)?;
    Ok(w.commit()?)
}

/// The peak force of each contact along the branches (solid stable, dashed unstable)
/// over the dots of a Figure 3 `sweep` (torque only), with an enlargement to the
/// branches when their forces are far below the sweep's; saved as `stem`.png/.svg.
pub fn draw(
    branches: &[(f64, RotorBranch)],
    sweep: Option<&crate::fig3::Sweep>,
    (lo, hi): (f64, f64),
    parameter: BranchParameter,
    stem: &Path,
) -> Result<()> {
    let mut fmax: f64 = 1.0;
    let mut panel = Panel::new()
        .title("Branches of periodic orbits: peak force of each contact per period (solid stable, dashed unstable)")
        .x_label(match parameter {
            BranchParameter::TorqueRatio => "torque ratio T/Ta",
            BranchParameter::R0 => "clearance R0 (eps)",
            BranchParameter::Lp => "pin length lp (eps)",
        })
        .y_label("peak normal force (k1 eps)")
        .x_range(lo, hi);
    if let Some(s) = sweep
        && parameter == BranchParameter::TorqueRatio
    {
        let pts: Vec<(f64, f64)> = s.force_dots().iter().map(|d| d.0).collect();
        fmax = pts.iter().map(|p| p.1).fold(fmax, f64::max);
        let grey = plot::Color::rgb(150, 150, 150);
        let dots = Scatter::new(pts).color(grey).size(1.5);
        panel = panel.scatter(dots.label("fig3 sweep (from rest)"));
    }
    let mut bmax: f64 = 0.0;
    let (mut pmin, mut pmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for o in branches.iter().flat_map(|(_, b)| &b.orbits) {
        let f = o.peak_forces().into_iter().filter(|v| v.is_finite());
        let f = f.fold(0.0, f64::max);
        if f > 0.0 {
            pmin = pmin.min(o.p);
            pmax = pmax.max(o.p);
        }
        bmax = bmax.max(f);
    }
    fmax = fmax.max(bmax);
    for (i, (seed, b)) in branches.iter().enumerate() {
        let mut label = Some(format!("period {} (seed {seed:.3})", b.k));
        // Pieces of constant stability and contact count.
        for piece in b.pieces() {
            let first = &b.orbits[piece.start];
            let nc = first.contacts.peaks.len();
            for c in 0..nc {
                let mut pts: Vec<(f64, f64)> = b.orbits[piece.clone()]
                    .iter()
                    .filter(|o| o.contacts.peaks.len() == nc)
                    .map(|o| (o.p, o.contacts.peaks[c].force))
                    .collect();
                if pts.len() == 1 {
                    pts.push(pts[0]);
                }
                if !first.stable() {
                    pts = dashed(&pts, hi - lo, fmax, 0.01);
                }
                let mut l = Line::new(pts).color(palette(i + 1)).width(2);
                if let Some(text) = label.take() {
                    l = l.label(text);
                }
                panel = panel.line(l);
            }
        }
    }
    let full = panel.clone().y_range(0.0, fmax * 1.05);
    let full = full.legend(LegendPosition::TopRight);
    // The branches' forces are often far below the sweep's: an enlargement to them.
    let fig = if bmax > 0.0 && bmax < 0.3 * fmax {
        let pad = 0.05 * (pmax - pmin).max(0.2 * (hi - lo) / 10.0);
        let zoom = panel
            .title(format!(
                "Enlarged to the branches with contacts: T/Ta {pmin:.3} to {pmax:.3}, peak forces up to {bmax:.3}"
            ))
            .x_range((pmin - pad).max(lo), (pmax + pad).min(hi))
            .y_range(0.0, bmax * 1.2)
            .legend(LegendPosition::TopRight);
        Figure::new(1600, 1500).grid(2, 1).panel(full).panel(zoom)
    } else {
        Figure::new(1600, 900).panel(full)
    };
    fig.save(stem)?;
    Ok(())
}
