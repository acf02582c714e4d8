//! The `regimes` study's orchestration: the map of [`rotor::regime_map`] over its cells,
//! journaled ([`crate::sweep`]; output in index order `j n_r + i`, identical for any
//! thread count), and its writer.

use std::path::Path;

use anyhow::Result;
use plot::{Figure, LegendPosition, Line, Panel, Scatter};
use store::FileWriter;

use crate::cli::LoadedParams;
use crate::sweep::{self, SweepSpec};
pub use rotor::regime_map::{Cell, RegimeMapConfig};

/// Refuses a gap axis `key` (`lp` or `R0`) that would not move the bearing of `p`: the
/// ball bearing's clearance `bb_clearance` follows `R0 - lp` only where the parameters
/// leave it out (`--set bearing=ball` on the calibrated rotor; not
/// `data/params/ball-bearing.toml`, which gives it).
///
/// # Errors
///
/// The ball bearing with `bb_clearance` given, naming the key, its value and why.
pub fn ensure_gap_moves_the_bearing(p: &model::Params, key: &str) -> Result<()> {
    if p.bearing_kind() == model::BearingKind::Ball
        && let Some(c) = p.law_values.get("bb_clearance")
    {
        anyhow::bail!(
            "bb_clearance = {c} is given in the parameters, so the gap axis {key} would not move the ball bearing's clearance (leave bb_clearance out: its default is R0 - lp)"
        );
    }
    Ok(())
}

/// The map, cells in index order `j n_r + i`.
#[derive(Clone, Debug)]
pub struct RegimeMap {
    /// Torque ratios.
    pub torques: Vec<f64>,
    /// Gap values.
    pub gaps: Vec<f64>,
    /// Cells.
    pub cells: Vec<Cell>,
}

/// The journal specification of the map `c` of `loaded`, writing to `out`.
pub fn spec(c: &RegimeMapConfig, loaded: &LoadedParams, out: &Path, fresh: bool) -> SweepSpec {
    let description = format!("regimes v1\n{}\nconfig={c:?}", loaded.params.to_toml());
    SweepSpec {
        journal: SweepSpec::journal_for(out),
        fingerprint: sweep::fingerprint(&description),
        label: "regimes".into(),
        fresh,
        stop_after: None,
        progress: true,
    }
}

/// Runs the map (resuming from the journal next to `out`; `stop_after`: see
/// [`SweepSpec::stop_after`]).
pub fn run(
    loaded: &LoadedParams,
    c: &RegimeMapConfig,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    progress: bool,
) -> Result<RegimeMap> {
    let cells = with_cells(
        loaded,
        c,
        out,
        fresh,
        stop_after,
        progress,
        |spec, n, work| sweep::run(spec, n, work),
    )?;
    Ok(RegimeMap {
        torques: c.torques(),
        gaps: c.gaps(),
        cells,
    })
}

/// Runs shard `shard` of the map only (resuming from the journal next to `out`,
/// [`sweep::run_shard`]): its cells with their indices, in index order.
pub fn run_shard(
    loaded: &LoadedParams,
    c: &RegimeMapConfig,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    progress: bool,
    shard: sweep::Shard,
) -> Result<Vec<(usize, Cell)>> {
    with_cells(
        loaded,
        c,
        out,
        fresh,
        stop_after,
        progress,
        |spec, n, work| sweep::run_shard(spec, n, shard, work),
    )
}

/// The map checked, then `run_sweep(spec, n, work)` with its journal specification, its
/// number of cells and the computation of cell `k`.
fn with_cells<T>(
    loaded: &LoadedParams,
    c: &RegimeMapConfig,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    progress: bool,
    run_sweep: impl FnOnce(&SweepSpec, usize, &(dyn Fn(usize) -> Cell + Sync)) -> Result<T>,
) -> Result<T> {
    let p = &loaded.params;
    c.check(p)?;
    let mut spec = spec(c, loaded, out, fresh);
    (spec.progress, spec.stop_after) = (progress, stop_after);
    run_sweep(&spec, c.len(), &|k| c.cell_at(p, k, &sweep::Notes))
}

/// A dataset of one value per cell: name, value, unit (or enum mapping), description.
type Column<T, U> = (&'static str, fn(&Cell) -> T, U, &'static str);

/// Writes the map to `path` (atomically).
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    c: &RegimeMapConfig,
    m: &RegimeMap,
    grazing: Option<&rotor::curves::GrazingCurve>,
) -> Result<std::path::PathBuf> {
    let mut w: FileWriter = crate::output::create(path, loaded, c.method, &c.settings)?;
    let (nr, ng) = (m.torques.len(), m.gaps.len());
    let r = "/regimes";
    w.put(
        "/regimes/torque_ratio",
        &m.torques,
        &[nr],
        "Ta",
        "torque ratio of each column",
    )?;
    w.put(
        "/regimes/gap",
        &m.gaps,
        &[ng],
        "eps",
        "gap parameter of each row",
    )?;
    w.set_attr("/regimes/gap", "parameter", c.gap_param.key())?;
    let per_cell: [Column<f64, &str>; 8] = [
        (
            "impacts_per_revolution",
            |c| c.impacts_per_revolution,
            "1",
            "impacts per revolution of the steady part",
        ),
        (
            "mean_speed",
            |c| c.mean_speed,
            "omega",
            "mean speed of the steady part",
        ),
        (
            "largest_exponent",
            |c| c.largest_exponent,
            "omega",
            "largest Lyapunov exponent (QR with saltation)",
        ),
        (
            "zero_one_k",
            |c| c.zero_one_k,
            "1",
            "0-1 test K on the section speed",
        ),
        (
            "max_multiplier",
            |c| c.max_multiplier,
            "1",
            "largest Floquet multiplier modulus of the periodic orbit (P^k for periodic(k), P for a contact-free steady part; NaN: neither, or the shooting failed)",
        ),
        (
            "window_events",
            |c| c.window_events,
            "1",
            "switching events in the Lyapunov averaging window",
        ),
        (
            "settle_time",
            |c| c.settle_time,
            "1/omega",
            "end of the transient of the steady run",
        ),
        (
            "whirl_ratio",
            |c| c.whirl_ratio,
            "1",
            "whirl ratio w/W of the disk centre over the analysed steady part: +1 synchronous forward whirl, about -rho/R0 rolling dry whip; NaN if the analysis failed",
        ),
    ];
    for (name, get, unit, desc) in per_cell {
        let data: Vec<f64> = m.cells.iter().map(get).collect();
        w.put(&format!("{r}/{name}"), &data, &[ng, nr], unit, desc)?;
    }
    let codes: [Column<i64, Option<&str>>; 4] = [
        (
            "regime",
            |c| c.regime,
            Some(crate::fig3::REGIME_MAPPING),
            "regime of the steady part, as fig3 --regimes",
        ),
        (
            "period",
            |c| c.period,
            None,
            "period on the rotor-angle section, 0 if none",
        ),
        (
            "status",
            |c| c.status,
            Some("1=settled,0=not_settled,-1=failed"),
            "steady criterion of the run met, not met by the limit, run failed",
        ),
        (
            "whirl",
            |c| c.whirl,
            Some(rotor::whirl_direction::WHIRL_MAPPING),
            "whirl direction of the disk centre over the analysed steady part (rotor::whirl_direction)",
        ),
    ];
    for (name, get, mapping, desc) in codes {
        let path = format!("{r}/{name}");
        let data: Vec<i64> = m.cells.iter().map(get).collect();
        w.write_i64(&path, &data, &[ng, nr])?;
        if let Some(mapping) = mapping {
            w.set_attr(&path, store::schema::ENUM_MAPPING_ATTR, mapping)?;
        }
        w.set_attr(&path, "description", desc)?;
    }
    if let Some(g) = grazing {
        let (n, base) = (g.gap.len(), "/regimes/whirl_grazing");
        let curves = [
            (
                "gap",
                &g.gap,
                "eps",
                "gap parameter along the whirl's grazing curve",
            ),
            (
                "torque_ratio",
                &g.torque_ratio,
                "Ta",
                "T/Ta where the contact-free whirl grazes the pins (continuation)",
            ),
            ("speed", &g.speed, "omega", "speed of the grazing whirl"),
            (
                "closed_form",
                &g.closed_form,
                "Ta",
                "T/Ta of the grazing from the closed-form whirl (rotor::curves)",
            ),
        ];
        for (name, data, unit, desc) in curves {
            w.put(&format!("{base}/{name}"), data, &[n], unit, desc)?;
        }
        w.set_attr(&format!("{base}/gap"), "parameter", g.key.as_str())?;
        let stopped = g.stopped.join("; ");
        w.set_attr(&format!("{base}/torque_ratio"), "stopped", stopped.as_str())?;
    }
    Ok(w.commit()?)
}

/// Draws the map's regimes and impacts per revolution (`stem.png`, `stem.svg`).
pub fn draw(
    m: &RegimeMap,
    c: &RegimeMapConfig,
    grazing: Option<&rotor::curves::GrazingCurve>,
    stem: &Path,
) -> Result<()> {
    let (nr, ng) = (m.torques.len(), m.gaps.len());
    let pts: Vec<(f64, f64)> = (0..nr * ng)
        .map(|k| (m.torques[k % nr], m.gaps[k / nr]))
        .collect();
    let dx = (c.torque.1 - c.torque.0) / (nr.max(2) - 1) as f64;
    let dy = (c.gap.1 - c.gap.0) / (ng.max(2) - 1) as f64;
    let size = (900.0 / nr as f64).min(600.0 / ng as f64) * 1.1;
    let base = |title: &str| {
        Panel::new()
            .title(title.to_string())
            .x_label("torque ratio T/Ta")
            .y_label(c.gap_param.key())
            .x_range(c.torque.0 - dx / 2.0, c.torque.1 + dx / 2.0)
            .y_range(c.gap.0 - dy / 2.0, c.gap.1 + dy / 2.0)
            .legend(LegendPosition::TopRight)
    };
    let regime: Vec<u16> = m
        .cells
        .iter()
        .map(|c| if c.regime < 0 { 4 } else { c.regime as u16 })
        .collect();
    let labels: Vec<String> = crate::fig3::REGIME_LABELS
        .iter()
        .map(|s| s.to_string())
        .collect();
    let bins = [
        "no impacts",
        "(0, 1] impacts/rev",
        "(1, 2]",
        "(2, 4]",
        "(4, 8]",
        "> 8",
        "run failed",
    ];
    let ipr: Vec<u16> = m
        .cells
        .iter()
        .map(|c| {
            let n = c.impacts_per_revolution;
            if !n.is_finite() {
                6
            } else if n == 0.0 {
                0
            } else if n <= 1.0 {
                1
            } else if n <= 2.0 {
                2
            } else if n <= 4.0 {
                3
            } else if n <= 8.0 {
                4
            } else {
                5
            }
        })
        .collect();
    let curve = |panel: Panel| match grazing {
        Some(g) if !g.gap.is_empty() => panel.line(
            Line::from_xy(&g.torque_ratio, &g.gap)
                .color(plot::Color::BLACK)
                .width(3)
                .label("whirl grazes the pins"),
        ),
        _ => panel,
    };
    let mut fig = Figure::new(1400, 1500).grid(2, 1);
    fig.push(curve(
        base("Regime of the steady part, each run from rest").scatter(
            Scatter::new(pts.clone())
                .categories(regime, labels)
                .size(size),
        ),
    ));
    fig.push(curve(
        base("Impacts per revolution of the steady part").scatter(
            Scatter::new(pts)
                .categories(ipr, bins.iter().map(|s| s.to_string()).collect())
                .size(size),
        ),
    ));
    fig.save(stem)?;
    Ok(())
}
