//! The torque sweep behind Figure 3 (peak impact forces) and Figure 4 (impact points).
//!
//! For each torque ratio `r_i = lo + (hi - lo) i/(n-1)` the rotor runs from its initial
//! state (rest by default) to its steady regime ([`rotor::steady`]); the peak normal
//! force and the disk centre of every steady impact are kept.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plot::{Figure, LegendPosition, Panel, Scatter};
use store::FileWriter;

use crate::cli::LoadedParams;
use crate::run::TorqueSweep;
use crate::sweep::{self, SweepSpec};
use rotor::signature::{OrbitKind, Signature, SignatureSettings, code_of, of_points};
use rotor::steady::Impact;
use rotor::torque_sweep::sweep_point;
pub use rotor::torque_sweep::{
    DotClass, Point, REGIME_LABELS, REGIME_MAPPING, RegimeInfo, Status, Summary, Sweep, Tolerances,
    compare_across_machines,
};
pub use rotor::whirl_direction::WHIRL_MAPPING;

/// The default of `--zoom`: the enlargements placed where the diagram has structure
/// ([`Zoom::auto`]).
pub const DEFAULT_ZOOM: &str = "auto";

/// The enlarged regions of the figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Zoom {
    /// `(lo, hi)` of each region, in T/Ta.
    pub regions: Vec<(f64, f64)>,
    /// Whether the regions were chosen from the diagram (`--zoom auto`).
    pub auto: bool,
}

impl Zoom {
    /// Parse `lo:hi,lo:hi,...` (finite bounds, `lo < hi`); `None` for `auto`.
    pub fn parse(s: &str) -> Result<Option<Zoom>> {
        if s.trim() == "auto" {
            return Ok(None);
        }
        let number = |a: &str| -> Result<f64> {
            let x: f64 = (a.trim().parse()).with_context(|| format!("--zoom: bad number {a:?}"))?;
            anyhow::ensure!(x.is_finite(), "--zoom {s}: the bound {x} must be finite");
            Ok(x)
        };
        let region = |part: &str| -> Result<(f64, f64)> {
            let (a, b) = (part.split_once(':'))
                .with_context(|| format!("--zoom: region {part:?} is not lo:hi"))?;
            let (a, b) = (number(a)?, number(b)?);
            anyhow::ensure!(a < b, "--zoom: region {part:?} must have lo < hi");
            Ok((a, b))
        };
        let regions = s.split(',').map(region).collect::<Result<Vec<_>>>()?;
        Ok(Some(Zoom {
            regions,
            auto: false,
        }))
    }

    /// Three enlargements, each a tenth of the swept range wide, where the force
    /// diagram has the most structure ([`plot::structure_windows`]: the most distinct
    /// branches, one spike counting for little), left to right. Without impacts, three
    /// evenly spaced windows.
    pub fn auto(s: &Sweep) -> Zoom {
        let (span, width) = ((s.lo, s.hi), (s.hi - s.lo) / 10.0);
        let dots: Vec<(f64, f64)> = s.force_dots().iter().map(|d| d.0).collect();
        let mut regions = plot::structure_windows(&dots, width, span, 3);
        if regions.len() < 3 {
            let at = |j: f64| s.lo + (s.hi - s.lo) * j / 6.0;
            regions = [1.0, 3.0, 5.0]
                .map(|j| (at(j) - width / 2.0, at(j) + width / 2.0))
                .to_vec();
        }
        regions.sort_by(|a, b| a.0.total_cmp(&b.0));
        Zoom {
            regions,
            auto: true,
        }
    }

    /// `a=lo:hi,b=lo:hi,...`, as stored in the file.
    pub fn describe(&self) -> String {
        let letter = |i: usize| plot::region_letter(i).trim_matches(['(', ')']).to_string();
        let region = |(i, (a, b)): (usize, &(f64, f64))| format!("{}={a}:{b}", letter(i));
        self.regions
            .iter()
            .enumerate()
            .map(region)
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// What the sweep computes.
pub type Fig3Config = TorqueSweep;

/// The journal label of a sweep (that also classifies every run with `regimes`).
pub fn label(regimes: bool) -> &'static str {
    if regimes { "fig3+regimes" } else { "fig3" }
}

/// The journal specification of a sweep (without `--regimes`) writing to `out`.
pub fn sweep_spec(
    loaded: &LoadedParams,
    c: &Fig3Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
) -> SweepSpec {
    c.spec(label(false), loaded, out, fresh, stop_after)
}

/// Run the sweep (resuming from the journal next to `out` if there is one).
pub fn run(
    loaded: &LoadedParams,
    c: &Fig3Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    regimes: bool,
) -> Result<Sweep> {
    let spec = c.spec(label(regimes), loaded, out, fresh, stop_after);
    let points = sweep::run(&spec, c.n, point_of(loaded, c, regimes))?;
    Ok(Sweep {
        lo: c.lo,
        hi: c.hi,
        points,
    })
}

/// Run shard `shard` of the sweep only (resuming from the journal next to `out` if there
/// is one, [`sweep::run_shard`]): its points with their indices, in index order.
pub fn run_shard(
    loaded: &LoadedParams,
    c: &Fig3Config,
    out: &Path,
    fresh: bool,
    stop_after: Option<usize>,
    regimes: bool,
    shard: sweep::Shard,
) -> Result<Vec<(usize, Point)>> {
    let spec = c.spec(label(regimes), loaded, out, fresh, stop_after);
    sweep::run_shard(&spec, c.n, shard, point_of(loaded, c, regimes))
}

/// The run of point `i` of the sweep: from rest at the `i`-th torque ratio of the grid.
fn point_of<'a>(
    loaded: &'a LoadedParams,
    c: &Fig3Config,
    regimes: bool,
) -> impl Fn(usize) -> Point + Sync + 'a {
    let (grid, run) = (c.grid(), c.run_settings());
    move |i| {
        let mut p = loaded.params.clone();
        p.torque_ratio = grid[i];
        sweep_point(&p, &run, regimes, "fig3")
    }
}

/// The descriptions of `/sweep/*` and `/impacts/*` that are one number per run or impact.
type Column<'a, T> = (&'a str, Vec<T>, &'a str, &'a str);

/// Write the sweep to `path` (atomically) and return the path written.
pub fn write(
    path: &Path,
    loaded: &LoadedParams,
    c: &Fig3Config,
    s: &Sweep,
    zoom: &Zoom,
) -> Result<PathBuf> {
    let mut w: FileWriter = crate::output::create(path, loaded, c.method, &c.settings)?;
    let ps = &s.points;
    let f = |g: fn(&Point) -> f64| ps.iter().map(g).collect::<Vec<f64>>();
    let i = |g: fn(&Point) -> i64| ps.iter().map(g).collect::<Vec<i64>>();
    let regime = |g: fn(&RegimeInfo) -> f64| -> Vec<f64> {
        ps.iter()
            .map(|p| p.regime.as_ref().map_or(f64::NAN, g))
            .collect()
    };
    let mut floats: Vec<Column<f64>> = vec![
        (
            "torque_ratio",
            f(|p| p.r),
            "Ta",
            "torque ratio T/Ta of each run",
        ),
        (
            "settle_time",
            f(|p| p.settle_time),
            "1/omega",
            "end of the transient",
        ),
        (
            "steady_duration",
            f(|p| p.duration),
            "1/omega",
            "length of the recorded steady part",
        ),
        (
            "mean_speed",
            f(|p| p.mean_speed),
            "omega",
            "mean rotor speed of the steady part",
        ),
        (
            "max_radius",
            f(|p| p.max_radius),
            "eps",
            "largest |B| of the steady part",
        ),
        (
            "max_radius_overall",
            f(|p| p.max_radius_overall),
            "eps",
            "largest |B| of the whole run",
        ),
    ];
    let mut ints: Vec<Column<i64>> = vec![
        (
            "status",
            i(|p| p.status as i64),
            "1",
            "transient criterion met (1), not met by the time limit (0), run failed (-1)",
        ),
        (
            "impact_count",
            i(|p| p.impacts.len() as i64),
            "1",
            "number of impacts in the steady part",
        ),
        (
            "touched",
            i(|p| i64::from(p.touched)),
            "1",
            "1 if the rotor touched the bearing at any time of the run",
        ),
    ];
    let regimes = ps.iter().any(|p| p.regime.is_some());
    if regimes {
        floats.push((
            "largest_exponent",
            regime(|r| r.largest_exponent),
            "omega",
            "largest Lyapunov exponent (QR with saltation)",
        ));
        floats.push((
            "zero_one_k",
            regime(|r| r.zero_one_k),
            "1",
            "0-1 test K on the section speed",
        ));
        ints.push(("regime", i(|p| p.regime.map_or(-1, |r| r.code)), "1", "regime of the steady part: two indicators agreeing (Lyapunov spectrum, 0-1 test, period)"));
        ints.push((
            "period",
            i(|p| p.regime.map_or(0, |r| r.period)),
            "1",
            "period on the rotor-angle section (returns); 0 if none",
        ));
        ints.push((
            "whirl",
            i(|p| p.regime.map_or(-1, |r| r.whirl)),
            "1",
            "whirl direction of the disk centre over the analysed steady part (rotor::whirl_direction)",
        ));
        floats.push((
            "whirl_ratio",
            regime(|r| r.whirl_ratio),
            "1",
            "whirl ratio w/W of the disk centre over the analysed steady part: +1 synchronous forward whirl, about -rho/R0 rolling dry whip",
        ));
    }
    let sigs = of_points(ps, &loaded.params, &SignatureSettings::default());
    let by_sig = |g: fn(&Signature) -> i64| -> Vec<i64> {
        sigs.iter().map(|x| x.as_ref().map_or(0, g)).collect()
    };
    let signature: Vec<i64> = sigs.iter().map(|x| code_of(x.as_ref())).collect();
    ints.push((
        "signature",
        signature,
        "1",
        "orbit signature of the steady part (rotor::signature; mapping in `kinds`), -1 failed run",
    ));
    ints.push((
        "signature_period",
        by_sig(|x| i64::from(x.period_revolutions)),
        "1",
        "rotor revolutions per period of the signature; 0 none",
    ));
    ints.push((
        "force_levels",
        by_sig(|x| x.force_levels as i64),
        "1",
        "distinct peak-force levels in one period (every impact without a period)",
    ));
    for (name, data, unit, desc) in floats {
        w.put(&format!("/sweep/{name}"), &data, &[data.len()], unit, desc)?;
    }
    for (name, data, unit, desc) in ints {
        w.put(&format!("/sweep/{name}"), &data, &[data.len()], unit, desc)?;
    }
    let mapping = store::schema::ENUM_MAPPING_ATTR;
    w.set_attr(
        "/sweep/status",
        mapping,
        "1=settled,0=not_settled,-1=failed",
    )?;
    if regimes {
        w.set_attr("/sweep/regime", mapping, REGIME_MAPPING)?;
        w.set_attr("/sweep/whirl", mapping, WHIRL_MAPPING)?;
    }
    w.set_attr("/sweep/signature", "kinds", OrbitKind::mapping())?;
    w.set_attr("/sweep/signature", mapping, OrbitKind::mapping())?;
    let mut offsets = vec![0i64];
    for p in ps {
        offsets.push(offsets[offsets.len() - 1] + p.impacts.len() as i64);
    }
    let desc = "impacts of run i are rows offsets[i]..offsets[i+1]";
    w.put("/impacts/offsets", &offsets, &[offsets.len()], "1", desc)?;
    let all: Vec<(f64, &Impact)> = (ps.iter())
        .flat_map(|p| p.impacts.iter().map(move |i| (p.r, i)))
        .collect();
    let m = all.len();
    let g = |f: fn(&(f64, &Impact)) -> f64| all.iter().map(f).collect::<Vec<f64>>();
    let impacts: [Column<f64>; 3] = [
        (
            "peak_force",
            g(|(_, i)| i.force),
            "k1 eps",
            "peak normal force of the contact interval",
        ),
        (
            "torque_ratio",
            g(|(r, _)| *r),
            "Ta",
            "torque ratio of the run",
        ),
        (
            "time",
            g(|(_, i)| i.time),
            "1/omega",
            "time of the force peak",
        ),
    ];
    for (name, data, unit, desc) in impacts {
        w.put(&format!("/impacts/{name}"), &data, &[m], unit, desc)?;
    }
    let pos: Vec<f64> = all.iter().flat_map(|(_, i)| [i.u, i.v]).collect();
    w.put(
        "/impacts/position",
        &pos,
        &[m, 2],
        "eps",
        "disk centre (u, v) at the force peak",
    )?;
    let contact: Vec<i64> = all.iter().map(|(_, i)| i.contact).collect();
    w.put(
        "/impacts/contact",
        &contact,
        &[m],
        "1",
        "contact: pins 0..n_pins-1, ring -1",
    )?;
    let sum = s.summary();
    for (what, span) in [("impacts", sum.impact_span), ("contact", sum.touch_span)] {
        let (a, b) = span.unwrap_or((f64::NAN, f64::NAN));
        w.set_attr("/", &format!("{what}_first_torque_ratio"), a)?;
        w.set_attr("/", &format!("{what}_last_torque_ratio"), b)?;
    }
    w.set_attr("/", "enlargements", zoom.describe())?;
    let chosen = if zoom.auto {
        "auto: where the diagram has the most structure"
    } else {
        "--zoom"
    };
    w.set_attr("/", "enlargements_chosen", chosen)?;
    w.set_attr("/", PLATFORM_ATTR, platform())?;
    let cr = &c.criteria;
    w.set_attr(
        "/",
        "steady_criterion",
        format!(
            "windows of {}; settled when two successive windows agree (speed {}, impact count max({}, {} n), mean peak force {}, radius growth {}) after tau >= {}; limit {}; then {} windows or {} impacts recorded, whichever first",
            cr.window,
            cr.speed_tol,
            cr.count_abs,
            cr.count_tol,
            cr.force_tol,
            cr.radius_tol,
            cr.min_time,
            cr.max_time,
            cr.record_windows,
            cr.max_impacts
        ),
    )?;
    Ok(w.commit()?)
}

/// Read a sweep back from a file written by [`write()`].
pub fn read(path: &Path) -> Result<Sweep> {
    let r = store::FileReader::open(path).with_context(|| format!("opening {}", path.display()))?;
    let f = |name: &str| -> Result<Vec<f64>> {
        Ok(r.read_f64(name)
            .with_context(|| format!("{}: {name}", path.display()))?
            .data)
    };
    let i = |name: &str| -> Result<Vec<i64>> {
        Ok(r.read_i64(name)
            .with_context(|| format!("{}: {name}", path.display()))?
            .data)
    };
    let (tr, status, settle, dur, speed, rad, rad_all, touched) = (
        f("/sweep/torque_ratio")?,
        i("/sweep/status")?,
        f("/sweep/settle_time")?,
        f("/sweep/steady_duration")?,
        f("/sweep/mean_speed")?,
        f("/sweep/max_radius")?,
        f("/sweep/max_radius_overall")?,
        i("/sweep/touched")?,
    );
    let offsets = i("/impacts/offsets")?;
    let (force, time, pos, contact) = (
        f("/impacts/peak_force")?,
        f("/impacts/time")?,
        f("/impacts/position")?,
        i("/impacts/contact")?,
    );
    let n = tr.len();
    let regimes = if r.exists("/sweep/regime") {
        Some((
            i("/sweep/regime")?,
            i("/sweep/period")?,
            f("/sweep/largest_exponent")?,
            f("/sweep/zero_one_k")?,
        ))
    } else {
        None
    };
    // A file written before the whirl was classified has none: read as not computed
    // (-1, NaN).
    let whirls = if r.exists("/sweep/whirl") {
        Some((i("/sweep/whirl")?, f("/sweep/whirl_ratio")?))
    } else {
        None
    };
    anyhow::ensure!(
        offsets.len() == n + 1,
        "{}: /impacts/offsets has {} entries for {n} runs",
        path.display(),
        offsets.len()
    );
    let points = (0..n)
        .map(|k| {
            let impacts = (offsets[k] as usize..offsets[k + 1] as usize)
                .map(|m| Impact {
                    time: time[m],
                    force: force[m],
                    u: pos[2 * m],
                    v: pos[2 * m + 1],
                    contact: contact[m],
                })
                .collect();
            Point {
                r: tr[k],
                status: match status[k] {
                    1 => Status::Settled,
                    0 => Status::Unsettled,
                    _ => Status::Failed,
                },
                settle_time: settle[k],
                duration: dur[k],
                mean_speed: speed[k],
                max_radius: rad[k],
                max_radius_overall: rad_all[k],
                touched: touched[k] != 0,
                impacts,
                regime: regimes.as_ref().map(|(c, p, l, z)| RegimeInfo {
                    code: c[k],
                    period: p[k],
                    largest_exponent: l[k],
                    zero_one_k: z[k],
                    whirl: whirls.as_ref().map_or(-1, |(w, _)| w[k]),
                    whirl_ratio: whirls.as_ref().map_or(f64::NAN, |(_, q)| q[k]),
                }),
            }
        })
        .collect();
    let (lo, hi) = (
        tr.first().copied().unwrap_or(0.0),
        tr.last().copied().unwrap_or(1.0),
    );
    Ok(Sweep { lo, hi, points })
}

/// Root attribute naming the platform a file was computed on ([`platform`]).
pub const PLATFORM_ATTR: &str = "platform";

/// What the bits of a sweep depend on beside its inputs and the program: the target
/// (architecture, OS, C library), the C library's version (its `libm` computes the
/// `sin`, `cos`, `exp`, `ln`, `pow` of every step) and, on x86-64, whether the CPU has the
/// FMA and AVX2 units (glibc picks other implementations of those functions on CPUs
/// without them). Two files with the same inputs and the same platform hold the same bits:
/// the program itself is compiled without fast-math, so its floating-point operations are
/// neither reordered nor fused (that is why the toolchain's version is not part of this).
///
/// Example: `x86_64-linux-gnu, glibc 2.36, fma avx2`.
pub fn platform() -> String {
    let libc = std::process::Command::new("getconf")
        .arg("GNU_LIBC_VERSION")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "libc unknown".into());
    let env = if cfg!(target_env = "gnu") {
        "gnu"
    } else if cfg!(target_env = "musl") {
        "musl"
    } else if cfg!(target_env = "msvc") {
        "msvc"
    } else {
        "other"
    };
    #[cfg(target_arch = "x86_64")]
    let features = {
        let mut f = Vec::new();
        if std::arch::is_x86_feature_detected!("fma") {
            f.push("fma");
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            f.push("avx2");
        }
        if f.is_empty() {
            "no fma".to_string()
        } else {
            f.join(" ")
        }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let features = String::from("-");
    format!(
        "{}-{}-{env}, {libc}, {features}",
        std::env::consts::ARCH,
        std::env::consts::OS
    )
}

/// How [`compare_files`] compared two fig3 files.
#[derive(Clone, Debug, PartialEq)]
pub enum Comparison {
    /// Both files were made on the same platform: every dataset bit for bit.
    Bits,
    /// The platforms differ (or the reference does not say): [`compare_across_machines`].
    AcrossMachines {
        /// The reference's platform (`"unknown"` if not recorded).
        reference: String,
        /// The new file's.
        new: String,
    },
}

/// Compare the fig3 file `new` with the `reference` file: the same datasets (paths,
/// types, shapes) in both, then, when both were made on the same [`platform`], every
/// dataset bit for bit; otherwise every run within `tol` ([`compare_across_machines`]).
/// Returns how it compared and every difference, one line each.
pub fn compare_files(
    reference: &Path,
    new: &Path,
    tol: &Tolerances,
) -> Result<(Comparison, Vec<String>)> {
    let open =
        |p: &Path| store::FileReader::open(p).with_context(|| format!("opening {}", p.display()));
    let (ra, rb) = (open(reference)?, open(new)?);
    let pf = |r: &store::FileReader| {
        r.attr_str("/", PLATFORM_ATTR)
            .unwrap_or_else(|_| "unknown".into())
    };
    let (pa, pb) = (pf(&ra), pf(&rb));
    let mut out = Vec::new();
    let (la, lb) = (ra.datasets()?, rb.datasets()?);
    for d in la.iter().filter(|d| !lb.contains(d)) {
        out.push(format!("{d}: only in the reference"));
    }
    for d in lb.iter().filter(|d| !la.contains(d)) {
        out.push(format!("{d}: not in the reference"));
    }
    if pa == pb && pa != "unknown" {
        out.extend(
            ra.compare_datasets(&rb, store::compare::Agreement::Bits)?
                .iter()
                .filter(|c| c.difference.is_some())
                .map(store::compare::DatasetComparison::describe),
        );
        return Ok((Comparison::Bits, out));
    }
    for d in la.iter().filter(|d| lb.contains(d)) {
        let (ia, ib) = (ra.info(d)?, rb.info(d)?);
        if ia.dtype != ib.dtype || ia.shape.len() != ib.shape.len() {
            out.push(format!("{d}: {ia:?} in the reference, {ib:?} now"));
        }
    }
    let (b, i) = (
        |n: &str| rb.read_f64(n).map(|a| a.data),
        |n: &str| rb.read_i64(n).map(|a| a.data),
    );
    let (grid, counts, offsets, at) = (
        b("/sweep/torque_ratio")?,
        i("/sweep/impact_count")?,
        i("/impacts/offsets")?,
        b("/impacts/torque_ratio")?,
    );
    let mut sum = 0;
    let mut consistent = offsets.len() == counts.len() + 1 && offsets.first() == Some(&0);
    for (k, c) in counts.iter().enumerate() {
        sum += c;
        let from = offsets.get(k).copied().unwrap_or(sum);
        consistent &= offsets.get(k + 1) == Some(&sum)
            && (from..sum).all(|m| {
                at.get(m as usize)
                    .is_some_and(|r| r.to_bits() == grid[k].to_bits())
            });
    }
    if !consistent || at.len() as i64 != sum {
        out.push(
            "/impacts/offsets, /impacts/torque_ratio: not the running sum of /sweep/impact_count and the runs' grid values".into(),
        );
    }
    out.extend(compare_across_machines(&read(reference)?, &read(new)?, tol));
    Ok((
        Comparison::AcrossMachines {
            reference: pa,
            new: pb,
        },
        out,
    ))
}

/// What the dots of the force diagram are coloured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Colouring {
    /// Pin impact, ring contact, run not settled ([`DotClass`]).
    Contact,
    /// The run's regime (needs the sweep's `--regimes`).
    Regime,
    /// The run's orbit signature ([`rotor::signature`]), the kinds present in the legend.
    Signature,
}

/// Each dot's category and the legend's labels, by the run's orbit signature: the kinds
/// of the sweep's runs, in code order, each with its number of runs (the whirls, which
/// have no dots, are named with their count too).
fn signature_classes(sweep: &Sweep, p: &model::Params) -> (Vec<u16>, Vec<String>) {
    let sigs = of_points(&sweep.points, p, &SignatureSettings::default());
    let kinds: Vec<Option<OrbitKind>> = sigs.iter().map(|x| x.as_ref().map(|x| x.kind)).collect();
    let runs = |k: OrbitKind| kinds.iter().filter(|x| **x == Some(k)).count();
    let present: Vec<OrbitKind> = (OrbitKind::ALL.into_iter())
        .filter(|&k| runs(k) > 0)
        .collect();
    let labels = present
        .iter()
        .map(|&k| {
            let n = runs(k);
            let s = if n == 1 { "" } else { "s" };
            match k {
                OrbitKind::Whirl => format!("whirl ({n} run{s}, no impacts)"),
                _ => format!("{} ({n} run{s})", k.name()),
            }
        })
        .collect();
    let classes = (sweep.points.iter().zip(&kinds))
        .flat_map(|(pt, k)| {
            let c = k.and_then(|k| present.iter().position(|&q| q == k));
            std::iter::repeat_n(c.unwrap_or(0) as u16, pt.impacts.len())
        })
        .collect();
    (classes, labels)
}

/// Draws the force diagram with its enlargements to `stem.png` and `stem.svg`, the dots
/// coloured as `colouring` says (the signatures on the pins of `p`).
pub fn draw(
    sweep: &Sweep,
    zoom: &Zoom,
    stem: &Path,
    colouring: Colouring,
    p: &model::Params,
) -> Result<()> {
    let dots = sweep.force_dots();
    let points: Vec<(f64, f64)> = dots.iter().map(|d| d.0).collect();
    let text = |l: &[&str]| l.iter().map(|s| s.to_string()).collect::<Vec<String>>();
    let (classes, labels): (Vec<u16>, Vec<String>) = match colouring {
        Colouring::Regime => {
            let code = |p: &Point| {
                p.regime
                    .map_or(4, |r| if r.code < 0 { 4 } else { r.code as u16 })
            };
            let classes = (sweep.points.iter())
                .flat_map(|p| std::iter::repeat_n(code(p), p.impacts.len()))
                .collect();
            (classes, text(&REGIME_LABELS))
        }
        Colouring::Contact => (
            dots.iter().map(|d| d.1 as u16).collect(),
            text(&DotClass::LABELS),
        ),
        Colouring::Signature => signature_classes(sweep, p),
    };
    let mut main = Panel::new()
        .title("Peak impact force in the steady regime, each run from rest")
        .x_label("torque ratio T/Ta")
        .y_label("peak normal force (k1 eps)")
        .x_range(sweep.lo, sweep.hi)
        .y_auto(0.05)
        .scatter(Scatter::new(points).categories(classes, labels).size(1.5))
        .legend(LegendPosition::TopRight);
    // Each enlargement spans the robust range of the forces in its window, so that a
    // spike (marked on the main panel's edge) does not flatten it.
    for &(a, b) in &zoom.regions {
        let forces: Vec<f64> = dots
            .iter()
            .filter(|d| d.0.0 >= a && d.0.0 <= b)
            .map(|d| d.0.1)
            .collect();
        let r = plot::robust_range(&forces, 0.08);
        main = main.mark_region((a, b), (r.lo, r.hi), "");
    }
    let mut fig = Figure::new(1600, 1150).main_and_row(0.58);
    fig.push(main.clone());
    for i in 0..zoom.regions.len() {
        fig.push(main.enlargement(i)?.legend(LegendPosition::Hidden));
    }
    fig.save(stem)?;
    Ok(())
}
