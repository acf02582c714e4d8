//! The `bearings` study: one rotor, the same free clearance `R0 - lp`, the pinned bearing,
//! the ring alone and the ball bearing (and the free rotor as the reference) side by side
//! over T/Ta, each run from rest ([`rotor::bearings::run_from_rest`]).
//!
//! The sweep runs point `i = 4 k + b`: torque `r[k]`, bearing
//! [`Bearing::COMPARED`]`[b]`, journaled, in index order for any thread count.

use std::path::{Path, PathBuf};

use anyhow::Result;
use plot::{Color, Figure, LegendPosition, Line, Panel, Scatter};

use crate::cli::LoadedParams;
use crate::sweep::{self, SweepSpec};
use rotor::bearing::{BallKeys, Bearing};
use rotor::bearings::{BearingRun, RunSpec, run_from_rest};

/// The bearings compared, in the order of the sweep's points and the file's groups.
pub const BEARINGS: [Bearing; 4] = Bearing::COMPARED;

/// What the sweep computes.
#[derive(Clone, Debug)]
pub struct BearingsConfig {
    /// The torque ratios.
    pub r: Vec<f64>,
    /// How each run is integrated and how long.
    pub spec: RunSpec,
    /// The ball bearing's keys (`bb_clearance` is the rotor's `R0 - lp`).
    pub ball: BallKeys,
    /// Where the ball bearing's keys came from.
    pub ball_source: String,
    /// Show a progress bar (not part of the sweep's fingerprint).
    pub progress: bool,
}

/// The sweep's result: `runs[b][k]` for bearing [`BEARINGS`]`[b]` at torque `r[k]`.
#[derive(Clone, Debug)]
pub struct Bearings {
    /// The torque ratios.
    pub r: Vec<f64>,
    /// Per bearing, per torque.
    pub runs: Vec<Vec<BearingRun>>,
}

impl BearingsConfig {
    /// The journal specification of the sweep writing to `out`: its fingerprint covers
    /// the parameters, the ball bearing's keys, the grid and the run.
    pub fn sweep_spec(
        &self,
        loaded: &LoadedParams,
        out: &Path,
        fresh: bool,
        stop_after: Option<usize>,
    ) -> SweepSpec {
        let description = format!(
            "bearings v1\n{}\nball={:?}\nr={:?}\nspec={:?}",
            loaded.params.to_toml(),
            self.ball,
            self.r,
            self.spec
        );
        SweepSpec::new(
            "bearings",
            &description,
            out,
            fresh,
            stop_after,
            self.progress,
        )
    }

    /// The parameters of bearing `b` at torque ratio `r`.
    pub fn params(&self, loaded: &LoadedParams, b: Bearing, r: f64) -> model::Params {
        let mut p = b.apply_with(&loaded.params, &self.ball);
        p.torque_ratio = r;
        p
    }
}

/// Run the sweep, resuming from the journal next to `out`.
pub fn run(
    loaded: &LoadedParams,
    c: &BearingsConfig,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
) -> Result<Bearings> {
    let nb = BEARINGS.len();
    for b in BEARINGS {
        c.params(loaded, b, c.r[0])
            .validate()
            .map_err(|e| anyhow::anyhow!("the rotor in the {} bearing: {e}", b.name()))?;
    }
    let spec = c.sweep_spec(loaded, out, fresh, stop_after);
    let points = sweep::run(&spec, nb * c.r.len(), |i| {
        let (k, b) = (i / nb, BEARINGS[i % nb]);
        let p = c.params(loaded, b, c.r[k]);
        run_from_rest(&p, &c.spec).unwrap_or_else(|e| {
            eprintln!(
                "bearings: run at T/Ta = {} ({}) failed: {e:#}",
                c.r[k],
                b.name()
            );
            BearingRun::failed()
        })
    })?;
    let mut runs = vec![Vec::new(); nb];
    for (i, p) in points.into_iter().enumerate() {
        runs[i % nb].push(p);
    }
    Ok(Bearings {
        r: c.r.clone(),
        runs,
    })
}

/// A float dataset of each bearing's group: name, value of a run, unit, description.
type FloatColumn = (
    &'static str,
    fn(&BearingRun) -> f64,
    &'static str,
    &'static str,
);
/// An integer dataset of each bearing's group (unit `1`): name, value, description.
type IntColumn = (&'static str, fn(&BearingRun) -> i64, &'static str);

/// Write the sweep to `path` (atomically), then remove the sweep's journal.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    c: &BearingsConfig,
    f: &Bearings,
) -> Result<PathBuf> {
    let mut w = crate::output::create(path, loaded, c.spec.method, &c.spec.settings)?;
    let n = f.r.len();
    w.put("/torque_ratio", &f.r, &[n], "Ta", "torque ratio T/Ta")?;
    w.set_attr("/", "t_end", c.spec.t_end)?;
    w.set_attr("/", "window", c.spec.window)?;
    w.set_attr("/", "max_steps", c.spec.max_steps as i64)?;
    w.set_attr("/", "ball_keys_from", c.ball_source.clone())?;
    let floats: [FloatColumn; 13] = [
        (
            "pass_time",
            |r| r.pass_time,
            "1/omega",
            "first time the rotor speed reaches 1 (NaN if never)",
        ),
        (
            "first_contact",
            |r| r.first_contact,
            "1/omega",
            "first contact onset (NaN if none)",
        ),
        (
            "max_force",
            |r| r.max_force,
            "k1 eps",
            "largest contact normal force of the run",
        ),
        (
            "max_radius",
            |r| r.max_radius,
            "eps",
            "largest |B| of the run",
        ),
        (
            "dissipated",
            |r| r.dissipated,
            "k1 eps^2",
            "energy dissipated in the contacts (friction, drag, contact damping)",
        ),
        (
            "drive_work",
            |r| r.drive_work,
            "k1 eps^2",
            "work of the drive",
        ),
        (
            "energy_residual",
            |r| r.energy_residual,
            "1",
            "energy balance residual over the drive work",
        ),
        (
            "final_speed",
            |r| r.final_speed,
            "omega",
            "mean rotor speed of the final window",
        ),
        (
            "race_speed",
            |r| r.race_speed,
            "omega",
            "mean inner-race speed of the final window (NaN without a race)",
        ),
        (
            "whirl_ratio",
            |r| r.whirl_ratio,
            "1",
            "whirl ratio w/W of the final window",
        ),
        (
            "contact_fraction",
            |r| r.contact_fraction,
            "1",
            "fraction of the final window with a contact closed",
        ),
        (
            "t_reached",
            |r| r.t_reached,
            "1/omega",
            "time the run reached",
        ),
        (
            "steps",
            |r| r.steps as f64,
            "1",
            "integrator steps of the run (accepted and rejected)",
        ),
    ];
    let ints: [IntColumn; 6] = [
        (
            "status",
            |r| r.status,
            "run to t_end (1), stopped at the step cap (0), failed (-1)",
        ),
        (
            "passed",
            |r| i64::from(r.passed),
            "1 if the rotor speed stays above 1 over the final window",
        ),
        ("whirl", |r| r.whirl, "whirl direction of the final window"),
        (
            "regime",
            |r| r.regime,
            "orbit signature of the final window",
        ),
        (
            "impact_count",
            |r| r.impacts as i64,
            "impacts in the final window",
        ),
        (
            "touched",
            |r| i64::from(r.touched),
            "1 if the rotor touched the bearing",
        ),
    ];
    for (b, runs) in BEARINGS.iter().zip(&f.runs) {
        let at = |name: &str| format!("/{}/{name}", b.name());
        for (name, get, unit, desc) in floats {
            let data: Vec<f64> = runs.iter().map(get).collect();
            w.put(&at(name), &data, &[n], unit, desc)?;
        }
        for (name, get, desc) in ints {
            let data: Vec<i64> = runs.iter().map(get).collect();
            w.put(&at(name), &data, &[n], "1", desc)?;
        }
        let mapping = store::schema::ENUM_MAPPING_ATTR;
        w.set_attr(&at("status"), mapping, "1=finished,0=step_cap,-1=failed")?;
        w.set_attr(&at("whirl"), mapping, rotor::whirl_direction::WHIRL_MAPPING)?;
        w.set_attr(
            &at("regime"),
            mapping,
            rotor::signature::OrbitKind::mapping(),
        )?;
    }
    let written = w.commit()?;
    sweep::finish(&c.sweep_spec(loaded, path, false, None))?;
    Ok(written)
}

/// Draws the comparison to `stem.png` and `stem.svg`: final speed, time to pass, largest
/// contact force, dissipated energy, whirl ratio and race speed against T/Ta, one line per
/// bearing.
pub fn draw(f: &Bearings, stem: &Path) -> Result<()> {
    let style = [
        ("pins (and ring)", Color::rgb(30, 80, 200)),
        ("ring alone, clearance R0 - lp", Color::rgb(30, 150, 60)),
        ("ball bearing, clearance R0 - lp", Color::rgb(200, 120, 20)),
        ("no bearing", Color::rgb(210, 40, 40)),
    ];
    let (lo, hi) = (f.r[0], f.r[f.r.len() - 1]);
    let panel = |title: &str, y: &str, get: fn(&BearingRun) -> f64, legend: bool| {
        let mut p = Panel::new()
            .title(title)
            .x_label("torque ratio T/Ta")
            .y_label(y)
            .x_range(lo, hi)
            .y_auto(0.05);
        if legend {
            p = p.legend(LegendPosition::TopLeft);
        }
        for (runs, (label, color)) in f.runs.iter().zip(style) {
            let pts: Vec<(f64, f64)> = (f.r.iter().zip(runs)).map(|(r, x)| (*r, get(x))).collect();
            p = p.line(Line::new(pts.clone()).color(color).width(2));
            let s = Scatter::new(pts).color(color).size(4.0);
            p = p.scatter(if legend { s.label(label) } else { s });
        }
        p
    };
    Figure::new(1800, 1000)
        .title("One rotor, the same free clearance: pins, ring alone, ball bearing")
        .grid(2, 3)
        .panel(panel(
            "Final mean speed (critical speed 1)",
            "phi' (omega)",
            |r| r.final_speed,
            true,
        ))
        .panel(panel(
            "Time to pass the critical speed",
            "tau (1/omega)",
            |r| r.pass_time,
            false,
        ))
        .panel(panel(
            "Largest contact force",
            "fN (k1 eps)",
            |r| r.max_force,
            false,
        ))
        .panel(panel(
            "Energy dissipated in the contacts",
            "(k1 eps^2)",
            |r| r.dissipated,
            false,
        ))
        .panel(panel(
            "Whirl ratio w/W of the final window",
            "w/W",
            |r| r.whirl_ratio,
            false,
        ))
        .panel(panel("Largest |B|", "|B| (eps)", |r| r.max_radius, false))
        .save(stem)?;
    Ok(())
}
