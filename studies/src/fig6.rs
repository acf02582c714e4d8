//! The sweep behind Figure 6: the final mean speed against the torque ratio, with the
//! pinned bearing, with the ring alone (pins removed) and with no bearing at all (the
//! paper's hypothetical case). Where the pinned rotor's speed equals the free rotor's,
//! it has reached the impactless circular orbit.
//!
//! With the ball bearing (`bearing = "ball"`) the ball bearing takes the pinned
//! bearing's place: the three runs are the ball bearing (group `/ball`), the ring alone
//! (the pinned bearing's ring at `R0`, `bearing = "ring"`) and no bearing.

use std::path::{Path, PathBuf};

use anyhow::Result;
use plot::{Color, Figure, LegendPosition, Panel, Scatter};

use crate::cli::LoadedParams;
use crate::run::TorqueSweep;
use crate::sweep::{self, Record};
use rotor::steady::steady_run;
use serde::{Deserialize, Serialize};

/// The three bearings compared ([`Bearing::ALL`]): the pinned bearing, the ring alone and
/// no bearing.
pub use rotor::bearing::Bearing;

/// What the sweep computes.
pub type Fig6Config = TorqueSweep;

/// One bearing's result at one torque value: also the sweep's journal record.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedPoint {
    /// 1 settled, 0 not settled by the limit, -1 failed.
    pub status: i64,
    /// Mean speed of the steady part.
    pub mean_speed: f64,
    /// Impacts in the steady part.
    pub impacts: usize,
    /// Whether the rotor touched the bearing at any time.
    pub touched: bool,
}

/// The sweep: `speeds[b][i]` for bearing `b` at torque `r[i]`.
#[derive(Clone, Debug)]
pub struct Fig6 {
    /// The torque ratios.
    pub r: Vec<f64>,
    /// Per bearing (in [`Bearing::compared`] order), per torque value.
    pub speeds: [Vec<SpeedPoint>; 3],
    /// The bearings compared ([`Bearing::compared`]).
    pub bearings: [Bearing; 3],
}

impl Record for SpeedPoint {
    const NAME: &'static str = "fig6.SpeedPoint";
    const SCHEMA: u32 = 1;
}

/// Run the sweep, resuming from the journal next to `out` (`stop_after`: see
/// [`sweep::SweepSpec::stop_after`]).
pub fn run(
    loaded: &LoadedParams,
    c: &Fig6Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
) -> Result<Fig6> {
    let spec = c.spec("fig6", loaded, out, fresh, stop_after);
    let points = sweep::run(&spec, 3 * c.n, point_of(loaded, c))?;
    let mut speeds: [Vec<SpeedPoint>; 3] = Default::default();
    for (i, p) in points.into_iter().enumerate() {
        speeds[i % 3].push(p);
    }
    Ok(Fig6 {
        r: c.grid(),
        speeds,
        bearings: Bearing::compared(&loaded.params),
    })
}

/// Run shard `shard` of the sweep only (resuming from the journal next to `out` if there
/// is one, [`sweep::run_shard`]): its points with their indices, in index order.
pub fn run_shard(
    loaded: &LoadedParams,
    c: &Fig6Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    shard: sweep::Shard,
) -> Result<Vec<(usize, SpeedPoint)>> {
    let spec = c.spec("fig6", loaded, out, fresh, stop_after);
    sweep::run_shard(&spec, 3 * c.n, shard, point_of(loaded, c))
}

/// The run of point `i = 3 k + b` of the sweep: from rest at the `k`-th torque ratio of
/// the grid with bearing `b` ([`Bearing::compared`]).
fn point_of<'a>(
    loaded: &'a LoadedParams,
    c: &'a Fig6Config,
) -> impl Fn(usize) -> SpeedPoint + Sync + 'a {
    let (r, bearings) = (c.grid(), Bearing::compared(&loaded.params));
    move |i| {
        let (k, b) = (i / 3, bearings[i % 3]);
        let mut p = b.apply(&loaded.params);
        p.torque_ratio = r[k];
        match steady_run(&p, c.method, &c.settings, &c.criteria) {
            Ok(s) => SpeedPoint {
                status: i64::from(s.settled),
                mean_speed: s.mean_speed,
                impacts: s.impacts.len(),
                touched: s.ever_touched,
            },
            Err(e) => {
                eprintln!("fig6: run at T/Ta = {} ({}) failed: {e:#}", r[k], b.name());
                SpeedPoint {
                    status: -1,
                    mean_speed: f64::NAN,
                    impacts: 0,
                    touched: false,
                }
            }
        }
    }
}

impl Fig6 {
    /// Where the pinned rotor (or the one in the ball bearing) ends impactless at the
    /// free rotor's speed (within 0.1 %): the impactless orbit.
    pub fn pinned_matches_free(&self) -> Vec<bool> {
        let (pinned, free) = (&self.speeds[0], &self.speeds[2]);
        (pinned.iter().zip(free))
            .map(|(a, b)| {
                let (x, y) = (a.mean_speed, b.mean_speed);
                (x - y).abs() <= 1e-3 * y.abs().max(0.1) && a.impacts == 0
            })
            .collect()
    }
}

/// Write the sweep to `path` (atomically), then remove the sweep's journal.
pub fn write(path: &Path, loaded: &LoadedParams, c: &Fig6Config, f: &Fig6) -> Result<PathBuf> {
    let mut w = crate::output::create(path, loaded, c.method, &c.settings)?;
    let n = f.r.len();
    w.put("/torque_ratio", &f.r, &[n], "Ta", "torque ratio T/Ta")?;
    for (s, b) in f.speeds.iter().zip(f.bearings) {
        let at = |name: &str| format!("/{}/{name}", b.name());
        let speed: Vec<f64> = s.iter().map(|p| p.mean_speed).collect();
        w.put(
            &at("mean_speed"),
            &speed,
            &[n],
            "omega",
            "mean rotor speed of the steady part",
        )?;
        let i = |g: fn(&SpeedPoint) -> i64| s.iter().map(g).collect::<Vec<i64>>();
        for (name, data, desc) in [
            (
                "status",
                i(|p| p.status),
                "settled (1), not settled by the time limit (0), failed (-1)",
            ),
            (
                "impact_count",
                i(|p| p.impacts as i64),
                "impacts in the steady part",
            ),
            (
                "touched",
                i(|p| i64::from(p.touched)),
                "1 if the rotor touched the bearing at any time",
            ),
        ] {
            w.put(&at(name), &data, &[n], "1", desc)?;
        }
        let mapping = store::schema::ENUM_MAPPING_ATTR;
        w.set_attr(&at("status"), mapping, "1=settled,0=not_settled,-1=failed")?;
    }
    let same: Vec<i64> = f.pinned_matches_free().into_iter().map(i64::from).collect();
    let desc = "1 where the pinned rotor ends impactless at the free rotor's speed (within 0.1 %)";
    w.put("/pinned_matches_free", &same, &[n], "1", desc)?;
    let written = w.commit()?;
    sweep::finish(&c.spec("fig6", loaded, path, false, None))?;
    Ok(written)
}

/// Draws the three bearings' final mean speeds to `stem.png` and `stem.svg`.
pub fn draw(f: &Fig6, stem: &Path) -> Result<()> {
    let first = match f.bearings[0] {
        Bearing::Ball => "ball bearing",
        _ => "with pins (and ring)",
    };
    let style = [
        (first, Color::rgb(30, 80, 200), 5.0),
        ("ring only (pins removed)", Color::rgb(30, 150, 60), 3.5),
        ("no bearing", Color::rgb(210, 40, 40), 2.5),
    ];
    let (lo, hi) = (f.r[0], f.r[f.r.len() - 1]);
    let mut panel = Panel::new()
        .title("Final mean speed, each run from rest")
        .x_label("torque ratio T/Ta")
        .y_label("mean speed phi' (omega)")
        .x_range(lo, hi)
        .legend(LegendPosition::TopLeft);
    for (speeds, (label, color, size)) in f.speeds.iter().zip(style) {
        let pts = (f.r.iter().zip(speeds))
            .map(|(r, s)| (*r, s.mean_speed))
            .collect();
        panel = panel.scatter(Scatter::new(pts).color(color).size(size).label(label));
    }
    Figure::new(1400, 800).panel(panel).save(stem)?;
    Ok(())
}
