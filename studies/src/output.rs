//! Opening a study's output file with everything every file carries: provenance, all
//! model parameters with units, the solver settings, and where the parameters came from.

use std::path::Path;

use anyhow::{Context, Result};
use integrator::{Method, Settings, Tolerance};
use store::{FileWriter, Parameter, Provenance, schema};

use crate::cli::LoadedParams;

/// The model parameters as store parameters (resolved values, units, meanings).
pub fn model_parameters(loaded: &LoadedParams) -> Vec<Parameter> {
    let p = &loaded.params;
    let mut out: Vec<Parameter> = p
        .resolved()
        .into_iter()
        .map(|(k, v)| Parameter::new(k.key, v, k.unit, k.meaning))
        .collect();
    out.push(Parameter::new(
        "bearing",
        p.bearing_kind().name(),
        "1",
        "back-up bearing: pins, ring, none or turning_race",
    ));
    out.push(Parameter::flag("ring", p.ring, "bearing ring present"));
    let drive = match p.drive {
        model::params::DriveKind::QuadraticDrag => "quadratic",
        model::params::DriveKind::Linear => "linear",
    };
    out.push(Parameter::new(
        "drive",
        drive,
        "1",
        "drive law: quadratic (r Ta - cq phi'|phi'|) or linear",
    ));
    out.push(Parameter::new(
        "pin_angles",
        p.pin_angle_list(),
        "rad",
        "angles of the pins",
    ));
    out.push(Parameter::new(
        "Ta",
        p.ta(),
        "m Rg^2 omega^2",
        "minimum passage torque 1.3 kappa^(4/3) (paper, Eq. 7)",
    ));
    out.push(Parameter::new(
        "params_source",
        loaded.source.as_str(),
        "1",
        "parameters file the run started from",
    ));
    out
}

fn tolerance_value(t: &Tolerance) -> f64 {
    match t {
        Tolerance::Scalar(v) => *v,
        Tolerance::PerComponent(v) => v.iter().copied().fold(f64::INFINITY, f64::min),
    }
}

/// The solver settings as store parameters.
pub fn solver_parameters(method: Method, s: &Settings) -> Vec<Parameter> {
    vec![
        Parameter::new(
            "method",
            format!("{method:?}"),
            "1",
            "embedded Runge-Kutta pair",
        ),
        Parameter::new("rtol", tolerance_value(&s.rtol), "1", "relative tolerance"),
        Parameter::new("atol", tolerance_value(&s.atol), "1", "absolute tolerance"),
        Parameter::new("h_max", s.h_max, "1/omega", "largest step"),
        Parameter::new(
            "event_time_tol",
            s.event_time_tol,
            "1",
            "event location tolerance, relative to max(1, |t|)",
        ),
        Parameter::new(
            "event_subintervals",
            s.event_subintervals as i64,
            "1",
            "sub-intervals scanned for hidden crossings",
        ),
        Parameter::new(
            "fixed_step",
            s.fixed_step.unwrap_or(0.0),
            "1/omega",
            "fixed step size (0: adaptive)",
        ),
    ]
}

/// Root attribute of a file written by `merge`: the shard files it was merged from, in
/// the order of their shards (a string array). Provenance, as the command line is.
pub const MERGED_SHARDS_ATTR: &str = "merged_shards";

/// The hidden option through which `merge` names the shard files to the study it runs.
pub const MERGED_FROM_OPTION: &str = "--merged-from";

/// The studies that run as shards (`--shard K/N`) and that `merge` merges.
pub const SHARDED_STUDIES: &[&str] = &["fig3", "fig6", "regimes", "basins", "branches"];

/// The shard files of this process's output, once [`record_merged_shards`] named them.
static MERGED_SHARDS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();

/// Records that this process's output is merged from the shard files `files` (in the
/// order of their shards): [`create`] writes them as [`MERGED_SHARDS_ATTR`]. Nothing
/// when `files` is empty; only the first call counts.
pub fn record_merged_shards(files: &[std::path::PathBuf]) {
    if !files.is_empty() {
        let names = files.iter().map(|f| f.display().to_string()).collect();
        let _ = MERGED_SHARDS.set(names);
    }
}

/// The version of this program that shard files are stamped with and `merge` checks:
/// the commit the files' provenance records ([`Provenance::gather`]), followed by
/// ` (uncommitted changes)` when the source tree had some.
pub fn code_version() -> String {
    let p = Provenance::gather();
    let dirty = if p.git_dirty == Some(true) {
        " (uncommitted changes)"
    } else {
        ""
    };
    format!("{}{dirty}", p.git_commit)
}

/// Writes the shard file of shard `shard` of `study`'s sweep `spec` of `total` points
/// at `path` (atomically, [`sweep::shard::write`]): its `records` (point index, record),
/// the sweep's fingerprint, record type, [`code_version`] and the study's arguments
/// ([`crate::cli::shard_arguments`] of this process's); then removes the sweep's
/// journal.
pub fn finish_shard<R: sweep::Record>(
    path: &Path,
    study: &str,
    spec: &sweep::SweepSpec,
    total: usize,
    shard: sweep::Shard,
    records: &[(usize, R)],
) -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let info = sweep::shard::ShardInfo {
        study: study.to_string(),
        args: crate::cli::shard_arguments(&args),
        fingerprint: spec.fingerprint,
        record: R::NAME.to_string(),
        schema: R::SCHEMA,
        total: total as u64,
        shard,
        code_version: code_version(),
    };
    sweep::shard::write(path, &info, records)?;
    sweep::finish(spec)
}

/// A new output file at `path` (written atomically on commit) with provenance, model
/// parameters and solver settings already in it, and the shard files it is merged
/// from, if any ([`record_merged_shards`]).
pub fn create(
    path: &Path,
    loaded: &LoadedParams,
    method: Method,
    settings: &Settings,
) -> Result<FileWriter> {
    let mut w = FileWriter::create(path).with_context(|| format!("creating {}", path.display()))?;
    w.write_provenance(&Provenance::gather())?;
    if let Some(files) = MERGED_SHARDS.get() {
        w.set_attr("/", MERGED_SHARDS_ATTR, files.clone())?;
    }
    w.write_parameters(schema::MODEL_PARAMETERS_GROUP, &model_parameters(loaded))?;
    w.write_parameters(
        schema::SOLVER_PARAMETERS_GROUP,
        &solver_parameters(method, settings),
    )?;
    Ok(w)
}

/// The names of the state's columns of the system `p` builds
/// ([`model::RotorSystem::state_names`]): `u, du, v, dv, phi, dphi`, then the bearing
/// law's own states (`psi, dpsi` for the turning race).
pub fn state_names(p: &model::Params) -> Vec<String> {
    model::RotorSystem::from_params(p).0.state_names()
}

/// Sets the string attribute `columns` of the state dataset `name`: the state's column
/// names, comma-separated (`"u,du,v,dv,phi,dphi"`, ...).
pub fn set_state_columns(w: &mut FileWriter, name: &str, names: &[String]) -> Result<()> {
    w.set_attr(name, "columns", names.join(","))?;
    Ok(())
}

/// Writes state samples as the `[n, 1 + dim]` dataset `name`: each row the time `tau`
/// and the state at it (`rows` flat, row-major), with its `columns` (`tau` and the state
/// `names`, `dim` of them), unit and description.
pub fn write_samples(w: &mut FileWriter, name: &str, rows: &[f64], names: &[String]) -> Result<()> {
    let dim = names.len();
    let n = rows.len() / (1 + dim);
    w.write_f64(name, rows, &[n, 1 + dim])?;
    w.set_attr(name, "columns", format!("tau,{}", names.join(",")))?;
    w.set_unit(
        name,
        "1/omega, eps, eps omega, rad, omega",
        "evenly spaced samples of the dense output",
    )?;
    Ok(())
}

/// Write the orbit to group `g` of an output file: dataset `g/orbit` (`[n, 3]`:
/// `tau, u, v`) and the group attributes `impacts`, `revolutions`,
/// `impacts_per_revolution`, `mean_speed`, `t_start`, `settled`, `label`, and the orbit
/// signature of its steady part on the pins of `p` (`signature`, its name;
/// `signature_label`, [`rotor::signature::Signature::label`]).
pub fn write_steady_orbit(
    o: &rotor::regime::SteadyOrbit,
    p: &model::Params,
    w: &mut store::FileWriter,
    g: &str,
) -> store::Result<()> {
    let flat: Vec<f64> = o.path.iter().flatten().copied().collect();
    w.write_f64(&format!("{g}/orbit"), &flat, &[o.path.len(), 3])?;
    w.set_unit(
        &format!("{g}/orbit"),
        "1/omega, eps, eps",
        "steady part: tau, u, v",
    )?;
    w.set_attr(g, "impacts", o.impacts as i64)?;
    w.set_attr(g, "revolutions", o.revolutions)?;
    w.set_attr(g, "impacts_per_revolution", o.impacts_per_revolution())?;
    w.set_attr(g, "mean_speed", o.mean_speed)?;
    w.set_attr(g, "t_start", o.t_start)?;
    w.set_attr(g, "settled", i64::from(o.settled))?;
    w.set_attr(g, "label", o.label())?;
    let sig = orbit_signature(o, p);
    w.set_attr(g, "signature", sig.kind.name())?;
    w.set_attr(g, "signature_label", sig.label())
}

/// The orbit signature of a figure's steady orbit on the pins of `p`, with the default
/// settings ([`rotor::signature::of_steady_orbit`]).
pub fn orbit_signature(
    o: &rotor::regime::SteadyOrbit,
    p: &model::Params,
) -> rotor::signature::Signature {
    rotor::signature::of_steady_orbit(o, p, &rotor::signature::SignatureSettings::default())
}

/// The criterion as store parameters.
pub fn ta_criterion_parameters(c: &rotor::ta::Criterion) -> Vec<store::Parameter> {
    use store::Parameter as P;
    vec![
        P::new(
            "pass_speed",
            c.pass_speed,
            "omega",
            "speed that counts as past the critical speed",
        ),
        P::new(
            "confirm",
            c.confirm,
            "1",
            "confirmation window W = confirm / T after reaching pass_speed",
        ),
        P::new(
            "pass_slow",
            c.pass_slow,
            "1",
            "pass speed is max(pass_speed, 1 + pass_slow kappa^(2/3))",
        ),
        P::new(
            "fallback",
            c.fallback,
            "1",
            "least speed in the confirmation window eta_p - fallback (eta_p - 1)",
        ),
        P::new(
            "min_rise",
            c.min_rise,
            "1",
            "least mean acceleration over the window, fraction of T",
        ),
        P::new(
            "slow_times",
            c.slow_times,
            "kappa^(-2/3)/omega",
            "time limit eta_p/T + slow_times kappa^(-2/3)",
        ),
        P::new(
            "capture_slow",
            c.capture_slow,
            "1",
            "a captured run stays below 1 + capture_slow kappa^(2/3) over the capture window",
        ),
        P::new(
            "capture_window",
            c.capture_window,
            "kappa^(-2/3)/omega",
            "capture window at the end of a run",
        ),
    ]
}

/// Write one f64 dataset `group/name` of shape `shape` per row of `table`, each row
/// `"name [unit] description"`, with the data of the same row of `columns`.
pub fn put_table(
    w: &mut FileWriter,
    group: &str,
    shape: &[usize],
    table: &[&str],
    columns: &[Vec<f64>],
) -> Result<()> {
    anyhow::ensure!(
        table.len() == columns.len(),
        "{group}: table and columns differ"
    );
    for (row, data) in table.iter().zip(columns) {
        let parsed = row
            .split_once(" [")
            .and_then(|(name, rest)| rest.split_once("] ").map(|(u, d)| (name, u, d)));
        let (name, unit, description) =
            parsed.with_context(|| format!("{group}: bad table row {row:?}"))?;
        w.put(&format!("{group}/{name}"), data, shape, unit, description)?;
    }
    Ok(())
}

/// Writes the bearing seen by the disk centre ([`rotor::regime::bearing_outline`] of `p`)
/// as `/bearing/curve_<i>` `[n, 2]`: the ring, then each pin's contact arc.
pub fn write_bearing(w: &mut FileWriter, p: &model::Params) -> Result<Vec<Vec<(f64, f64)>>> {
    let outline = rotor::regime::bearing_outline(p);
    for (i, c) in outline.iter().enumerate() {
        let flat: Vec<f64> = c.iter().flat_map(|&(a, b)| [a, b]).collect();
        let doc = "disk-centre workspace: curve 0 the ring |B| = R0, then pin i's contact arc";
        w.put(
            &format!("/bearing/curve_{i}"),
            &flat,
            &[c.len(), 2],
            "eps",
            doc,
        )?;
    }
    Ok(outline)
}
