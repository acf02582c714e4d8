//! The `lyapunov` study's file: the regime report of one run
//! ([`rotor::regime::analyse`]) as the datasets `store::schema` documents.

use anyhow::Result;
use poincare::lyapunov::CloneEstimate;
use rotor::regime::RegimeReport;
use store::FileWriter;

/// Time then values: `rows` of `[t, v...]` flattened.
fn timed<'a>(rows: impl Iterator<Item = (f64, &'a [f64])>) -> Vec<f64> {
    rows.flat_map(|(t, v)| std::iter::once(t).chain(v.iter().copied()))
        .collect()
}

/// The indicators that disagree with the regime of `r`, comma-separated.
pub fn dissent(r: &RegimeReport) -> String {
    let d: Vec<String> = r
        .classification
        .dissent
        .iter()
        .map(|d| format!("{d:?}"))
        .collect();
    d.join(",")
}

/// Writes the spectrum, the clone estimate, the 0-1 test, the section points, the period
/// and the regime of `r` (`names`: the state's columns, `t_renorm` the re-orthonormalisation
/// interval); returns the period code written (`0` none, `-1` not tested).
pub fn write(
    w: &mut FileWriter,
    r: &RegimeReport,
    clone: &CloneEstimate,
    names: &[String],
    t_renorm: f64,
) -> Result<i64> {
    let (sp, dim) = (&r.spectrum, r.x_start.len());
    let doc = "Lyapunov exponents (QR of the tangent flow with saltation), in column order";
    w.put("/lyapunov/spectrum", &sp.exponents, &[dim], "omega", doc)?;
    let doc = "block-averaged standard error of each exponent";
    w.put("/lyapunov/std_error", &sp.std_error, &[dim], "omega", doc)?;
    let doc = "largest exponent from a perturbed copy (no Jacobian, no saltation)";
    w.put("/lyapunov/clone_max", &[clone.exponent], &[1], "omega", doc)?;
    w.set_attr("/lyapunov/clone_max", "std_error", clone.std_error)?;
    w.set_attr("/lyapunov/clone_max", "mismatched", clone.mismatched as i64)?;
    let rows = timed(sp.history.iter().map(|h| (h.t, &h.exponents[..])));
    let (n, unit) = (sp.history.len(), "1/omega, omega");
    let doc = "running estimates: column 0 the averaging time, then the exponents";
    w.put("/lyapunov/history", &rows, &[n, 1 + dim], unit, doc)?;
    let columns = "t_avg,lambda_1,...,lambda_dim";
    w.set_attr("/lyapunov/history", "columns", columns)?;
    let rows = timed(clone.history.iter().map(|h| (h.t, &h.exponents[..1])));
    let doc = "running clone estimate: averaging time, exponent";
    let n = clone.history.len();
    w.put("/lyapunov/clone_history", &rows, &[n, 2], unit, doc)?;
    w.set_attr("/lyapunov", "averaging_time", sp.averaging_time)?;
    w.set_attr("/lyapunov", "t_renorm", t_renorm)?;
    w.set_attr("/lyapunov", "t_start", r.t_start)?;
    w.set_attr("/lyapunov", "events", sp.events as i64)?;
    let flow = sp.flow_index.map(|i| i as i64).unwrap_or(-1);
    w.set_attr("/lyapunov", "flow_index", flow)?;
    let k = r.zero_one.as_ref().map(|z| z.k).unwrap_or(f64::NAN);
    let doc = "0-1 test K on the speed phi' at the section phi = 0 mod 2 pi (NaN: too few points)";
    w.put("/zero_one_k", &[k], &[1], "1", doc)?;
    let rows = timed(r.section_points.iter().map(|(t, x)| (*t, &x[..])));
    let (n, unit) = (
        r.section_points.len(),
        "1/omega, eps, eps omega, rad, omega",
    );
    let doc = "crossings of phi = 0 mod 2 pi (rising) over the steady part";
    w.put("/section/points", &rows, &[n, 1 + dim], unit, doc)?;
    let columns = format!("tau,{}", names.join(","));
    w.set_attr("/section/points", "columns", columns)?;
    let period = match r.period {
        Some(Some(p)) => p.k as i64,
        Some(None) => 0,
        None => -1,
    };
    w.write_i64("/period", &[period], &[1])?;
    let doc = "returns per period on the section (0: none up to k_max, -1: not tested)";
    w.set_attr("/period", "description", doc)?;
    w.set_attr("/", "regime", r.regime_name().as_str())?;
    w.set_attr("/", "regime_dissent", dissent(r))?;
    w.set_attr("/", "regime_support", r.classification.support as i64)?;
    w.set_attr("/", "mean_speed", r.mean_speed)?;
    w.set_attr("/", "settled", i64::from(r.settled))?;
    w.set_attr("/", "whirl", r.whirl.direction.name())?;
    Ok(period)
}
