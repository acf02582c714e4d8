//! Pseudo-arclength continuation of periodic orbits in a parameter `p`.
//!
//! ```text
//!     F(x, p) = P^k(x; p) - x - s = 0,
//!     predictor:  y_pred = y_j + h tau_j,    [F_x  F_p] tau = 0,  |tau| = 1,
//!     corrector:  F(y) = 0,  tau_j . (y - y_pred) = 0      (Newton, Jacobian [F_x F_p; tau^T]),
//! ```
//!
//! `F_x = DP - I` (saltation-aware), `F_p` by central differences. Bifurcation test
//! functions on the reduced multipliers `lambda_i`:
//!
//! ```text
//!     fold:             tau_p  (the parameter component of the tangent; also det(M - I)),
//!     period doubling:  det(M + I) = prod (lambda_i + 1),
//!     Neimark-Sacker:   prod_{i<j} (lambda_i lambda_j - 1)   (real part),
//!     grazing:          s_i = least free gap, or -(least |dg_i/dt| at impacts)   ([`crate::grazing`]).
//! ```
//!
//! A sign change of the fold, period-doubling or Neimark-Sacker test between two branch
//! points is located by the Illinois (regula falsi) method in the arclength, re-correcting
//! at each trial point.
//!
//! Grazing changes the impact signature (which gap events fire on the orbit). It is
//! detected when the signature differs between two branch points, or when an impact's
//! normal velocity (or a least free gap) extrapolates to zero within the next step, and
//! located by a secant iteration on the least gap of the virtual free-flight family
//! (the grazed events masked), where the least gap is smooth in the parameter. The branch
//! then carries on beyond the grazing point with the new signature: along the
//! continuation itself when the corrector crossed it (compliant contacts, where the
//! section map is `C^1` at grazing), or restarted on the other branch that meets there
//! (rigid impacts, where the map has a square-root singularity).

use integrator::{HybridSystem, TangentSystem};

use crate::error::Error;
use crate::grazing::{GapState, gap_states};
use crate::linalg;
use crate::section::Section;
use crate::shooting::{self, SectionReturn, ShootSettings, multipliers, residual, section_map};

/// A family of systems with one parameter.
pub trait Family {
    /// The system type.
    type System: TangentSystem + Clone;
    /// The system at parameter value `p`.
    fn build(&self, p: f64) -> Self::System;
}

/// Continuation settings.
#[derive(Clone, Debug)]
pub struct ContSettings {
    /// Shooting settings (the corrector uses `tol` and `max_iter`).
    pub shoot: ShootSettings,
    /// Initial arclength step.
    pub h0: f64,
    /// Smallest step.
    pub h_min: f64,
    /// Largest step.
    pub h_max: f64,
    /// Number of steps.
    pub steps: usize,
    /// Stop when the parameter leaves `[p_min, p_max]`.
    pub p_min: f64,
    /// See `p_min`.
    pub p_max: f64,
    /// Relative step of the central difference for `F_p`.
    pub fd_step: f64,
    /// Locate bifurcations to this arclength.
    pub locate_tol: f64,
    /// Stop when the normal velocity of an impact (a firing gap event's least `|dg/dt|`)
    /// falls below this (0: never).
    pub graze_stop: f64,
    /// The inner events that are gaps, whose grazings are watched (`None`: every
    /// switching event of the system).
    pub gap_events: Option<Vec<usize>>,
    /// Locate grazings and continue past them (see the module documentation).
    pub grazing: bool,
    /// End the branch at the first located bifurcation of this kind (`None`: go on);
    /// a two-parameter curve needs only that point of each slice.
    pub stop_at: Option<BifurcationKind>,
}

impl Default for ContSettings {
    fn default() -> Self {
        ContSettings {
            shoot: ShootSettings::default(),
            h0: 0.01,
            h_min: 1e-8,
            h_max: 0.1,
            steps: 200,
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            fd_step: 1e-6,
            locate_tol: 1e-10,
            graze_stop: 0.0,
            gap_events: None,
            grazing: true,
            stop_at: None,
        }
    }
}

/// One point of a branch.
#[derive(Clone, Debug)]
pub struct BranchPoint {
    /// The state on the section.
    pub x: Vec<f64>,
    /// The parameter.
    pub p: f64,
    /// The unit tangent `(tau_x, tau_p)`.
    pub tangent: Vec<f64>,
    /// The period.
    pub period: f64,
    /// Floquet multipliers `(re, im)`.
    pub multipliers: Vec<(f64, f64)>,
    /// Test functions `[fold, period doubling, Neimark-Sacker, grazing]`; the grazing
    /// one is the signed distance `s_i` of least modulus over the gap events.
    pub tests: [f64; 4],
    /// Grazing state of each gap event ([`ContSettings::gap_events`], in that order).
    pub gaps: Vec<GapState>,
}

impl BranchPoint {
    /// The impact signature: for each gap event, whether it fires on the orbit.
    pub fn signature(&self) -> Vec<bool> {
        self.gaps.iter().map(|g| g.fired > 0).collect()
    }
}

/// Kinds of detected points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BifurcationKind {
    /// Turning point in the parameter, a multiplier through `+1`.
    Fold,
    /// A multiplier through `-1`.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    NeimarkSacker,
    /// An impact's normal velocity, or a least free-flight gap, reaching zero: the
    /// impact signature changes.
    Grazing,
}

impl BifurcationKind {
    /// Every kind, in the order of its [`code`](Self::code).
    pub const ALL: [BifurcationKind; 4] = [
        BifurcationKind::Fold,
        BifurcationKind::PeriodDoubling,
        BifurcationKind::NeimarkSacker,
        BifurcationKind::Grazing,
    ];

    /// The kind's name: `fold`, `period_doubling`, `neimark_sacker`, `grazing`.
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period_doubling",
            BifurcationKind::NeimarkSacker => "neimark_sacker",
            BifurcationKind::Grazing => "grazing",
        }
    }

    /// The kind's integer code in stored datasets: its index in [`ALL`](Self::ALL).
    pub fn code(self) -> i64 {
        Self::ALL.iter().position(|&k| k == self).unwrap_or(0) as i64
    }

    /// The code-to-name mapping of stored datasets: `0=fold,1=period_doubling,...`.
    pub fn mapping() -> String {
        let pairs: Vec<String> = Self::ALL
            .iter()
            .map(|k| format!("{}={k}", k.code()))
            .collect();
        pairs.join(",")
    }
}

impl std::fmt::Display for BifurcationKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A located bifurcation.
#[derive(Clone, Debug)]
pub struct Bifurcation {
    /// Its kind.
    pub kind: BifurcationKind,
    /// The branch point at the location (for a grazing: the grazing orbit, computed as
    /// the virtual free-flight orbit whose least gap is zero; its `gaps` are those of
    /// that virtual orbit).
    pub point: BranchPoint,
    /// For a grazing: the gap events (inner indices) that graze.
    pub events: Vec<usize>,
}

/// A computed branch.
#[derive(Clone, Debug, Default)]
pub struct Branch {
    /// The points in order.
    pub points: Vec<BranchPoint>,
    /// The located bifurcations in order.
    pub bifurcations: Vec<Bifurcation>,
    /// Why the branch ended before its step budget or the parameter window (the
    /// corrector failing down to the smallest step, say); `None` if it did not.
    pub stopped: Option<String>,
    /// Test-function sign changes or grazings that were detected but could not be
    /// located (the branch went on).
    pub warnings: Vec<String>,
}

struct Ctx<'a, F: Family> {
    fam: &'a F,
    section: &'a Section,
    set: &'a ContSettings,
    n: usize,
    /// Gap events watched for grazing (inner indices).
    gaps: Vec<usize>,
}

/// A grazing located on the virtual free-flight family.
struct Graze {
    /// The grazing orbit's section point and parameter.
    x: Vec<f64>,
    p: f64,
    /// `dL/dp` at the grazing (the free orbit is real where `L > 0`).
    slope: f64,
    /// The masked orbit's section return at the grazing.
    ret: SectionReturn,
    /// Positions (in `ctx.gaps`) of the grazed events.
    which: Vec<usize>,
}

impl<F: Family> Ctx<'_, F> {
    fn eval(&self, x: &[f64], p: f64) -> Result<(Vec<f64>, SectionReturn), Error> {
        let sys = self.fam.build(p);
        let ret = section_map(&sys, self.section, x, &self.set.shoot)?;
        Ok((residual(self.section, x, &ret, self.set.shoot.returns), ret))
    }

    fn fp(&self, x: &[f64], p: f64) -> Result<Vec<f64>, Error> {
        let h = self.set.fd_step * (1.0 + p.abs());
        let (a, _) = self.eval(x, p + h)?;
        let (b, _) = self.eval(x, p - h)?;
        Ok(a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect())
    }

    /// `[F_x F_p]`, row-major `n x (n+1)`.
    fn jac(&self, ret: &SectionReturn, fp: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut j = vec![0.0; n * (n + 1)];
        for i in 0..n {
            for k in 0..n {
                j[i * (n + 1) + k] = ret.dp[i * n + k] - if i == k { 1.0 } else { 0.0 };
            }
            j[i * (n + 1) + n] = fp[i];
        }
        j
    }

    fn tangent(&self, jac: &[f64], prev: &[f64]) -> Result<Vec<f64>, Error> {
        let m = self.n + 1;
        let mut a = jac.to_vec();
        a.extend_from_slice(prev);
        let mut rhs = vec![0.0; m];
        rhs[m - 1] = 1.0;
        let t = linalg::solve(&a, &rhs)?;
        let nt = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        let sgn = if t.iter().zip(prev).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
            -1.0
        } else {
            1.0
        };
        Ok(t.iter().map(|v| sgn * v / nt).collect())
    }

    /// Newton on `F = 0, tau.(y - y_pred) = 0`; returns the point and iterations.
    fn correct(&self, ypred: &[f64], tau: &[f64]) -> Result<(BranchPoint, usize), Error> {
        let n = self.n;
        let mut y = ypred.to_vec();
        self.section.project(&mut y[..n]);
        let shoot = &self.set.shoot;
        let mut last = f64::INFINITY;
        for iter in 0..=shoot.max_iter {
            let (r, ret) = self.eval(&y[..n], y[n])?;
            let c: f64 = tau
                .iter()
                .zip(y.iter().zip(ypred))
                .map(|(t, (a, b))| t * (a - b))
                .sum();
            let norm = r.iter().fold(c.abs(), |a, v| a.max(v.abs()));
            last = norm;
            let fp = self.fp(&y[..n], y[n])?;
            let jac = self.jac(&ret, &fp);
            if norm <= shoot.tol {
                let tangent = self.tangent(&jac, tau)?;
                let pt = self.point(y, tangent, &ret)?;
                return Ok((pt, iter));
            }
            let mut a = jac.clone();
            a.extend_from_slice(tau);
            let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
            rhs.push(-c);
            let d = linalg::solve(&a, &rhs)?;
            for (yi, di) in y.iter_mut().zip(&d) {
                *yi += di;
            }
            self.section.project(&mut y[..n]);
        }
        Err(Error::NewtonFailed {
            iterations: shoot.max_iter,
            residual: last,
        })
    }

    /// A converged orbit `(x, p)` with its tangent and return: multipliers, gap states,
    /// test functions.
    fn point(
        &self,
        y: Vec<f64>,
        tangent: Vec<f64>,
        ret: &SectionReturn,
    ) -> Result<BranchPoint, Error> {
        let n = self.n;
        let mu = multipliers(self.section, &ret.dp, n)?;
        let gaps = if self.gaps.is_empty() {
            Vec::new()
        } else {
            let sys = self.fam.build(y[n]);
            gap_states(&sys, self.section, &y[..n], &self.gaps, &self.set.shoot)?
        };
        let tests = test_functions(&mu, tangent[n], &gaps);
        Ok(BranchPoint {
            p: y[n],
            x: y[..n].to_vec(),
            tangent,
            period: ret.t,
            multipliers: mu,
            tests,
            gaps,
        })
    }

    /// The full point (tangent in the direction of `prev`) of a converged orbit.
    fn point_from_orbit(
        &self,
        x: &[f64],
        p: f64,
        ret: &SectionReturn,
        prev: &[f64],
    ) -> Result<BranchPoint, Error> {
        let fp = self.fp(x, p)?;
        let jac = self.jac(ret, &fp);
        let tangent = self.tangent(&jac, prev)?;
        let mut y = x.to_vec();
        y.push(p);
        self.point(y, tangent, ret)
    }

    /// Shooting settings with the gap events at positions `which` masked, and a Newton
    /// tolerance a hundred times tighter: the orbit's error is the residual times
    /// `|(DP - I)^-1|`, large where a multiplier nears 1 (a slow drive mode), and the
    /// least gap inherits it.
    fn masked(&self, which: &[usize]) -> ShootSettings {
        let mut set = self.set.shoot.clone();
        set.tol *= 1e-2;
        set.masked.extend(which.iter().map(|&k| self.gaps[k]));
        set
    }

    /// The virtual free-flight orbit at `p` (events `which` masked) from the guess `x`,
    /// and its least gap `L = min_k gamma_k` over the masked events.
    fn free_orbit(
        &self,
        x: &[f64],
        p: f64,
        which: &[usize],
    ) -> Result<(shooting::PeriodicOrbit, f64), Error> {
        let set = self.masked(which);
        let sys = self.fam.build(p);
        let orbit = shooting::find_orbit(&sys, self.section, x, &set)?;
        let events: Vec<usize> = which.iter().map(|&k| self.gaps[k]).collect();
        let st = gap_states(&sys, self.section, &orbit.x, &events, &set)?;
        let l = st.iter().fold(f64::INFINITY, |a, g| a.min(g.least_gap));
        Ok((orbit, l))
    }

    /// Secant iteration on `L(p) = 0` along the virtual free-flight family, from the two
    /// starts `(xa, pa)`, `(xb, pb)`.
    fn locate_graze(
        &self,
        (xa, pa): (&[f64], f64),
        (xb, pb): (&[f64], f64),
        which: &[usize],
    ) -> Result<Graze, Error> {
        let (oa, la) = self.free_orbit(xa, pa, which)?;
        let (ob, lb) = self.free_orbit(xb, pb, which)?;
        let (mut a, mut b) = ((oa, pa, la), (ob, pb, lb));
        for _ in 0..40 {
            let (pa, la) = (a.1, a.2);
            let (pb, lb) = (b.1, b.2);
            if lb == 0.0 || (pb - pa).abs() <= self.set.locate_tol * (1.0 + pb.abs()) {
                break;
            }
            if la == lb {
                return Err(Error::NoBracket { a: la, b: lb });
            }
            let pn = pb - lb * (pb - pa) / (lb - la);
            // Linear extrapolation of the section point as the next guess.
            let w = (pn - pb) / (pb - pa);
            let guess: Vec<f64> =
                b.0.x
                    .iter()
                    .zip(&a.0.x)
                    .map(|(xb, xa)| xb + w * (xb - xa))
                    .collect();
            let (on, ln) = self.free_orbit(&guess, pn, which)?;
            a = b;
            b = (on, pn, ln);
        }
        let slope = if b.1 != a.1 {
            (b.2 - a.2) / (b.1 - a.1)
        } else {
            0.0
        };
        Ok(Graze {
            x: b.0.x.clone(),
            p: b.1,
            slope,
            ret: b.0.ret,
            which: which.to_vec(),
        })
    }

    /// The grazing as a branch point and bifurcation record.
    fn graze_record(&self, g: &Graze, tangent: &[f64]) -> Result<Bifurcation, Error> {
        let mut y = g.x.clone();
        y.push(g.p);
        let mut point = self.point(y, tangent.to_vec(), &g.ret)?;
        // The grazing orbit's gap states on the virtual family (the real flow from a
        // grazing orbit may touch or not, by rounding).
        let sys = self.fam.build(g.p);
        point.gaps = gap_states(&sys, self.section, &g.x, &self.gaps, &self.masked(&g.which))?;
        point.tests = test_functions(&point.multipliers, point.tangent[self.n], &point.gaps);
        Ok(Bifurcation {
            kind: BifurcationKind::Grazing,
            point,
            events: g.which.iter().map(|&k| self.gaps[k]).collect(),
        })
    }

    /// The orbit beyond a located grazing whose signature differs from `before`, at
    /// `p_g +- delta`, by Newton from the grazing orbit `x_g` (which finds the real
    /// free-flight orbit on the side where `L > 0`), then by damped Newton from `x_g`
    /// (which finds an impacting orbit with a small impact velocity where full Newton
    /// steps leap across the square-root singularity of rigid impacts).
    fn beyond(
        &self,
        g: &Graze,
        before: &[bool],
        dir: f64,
        delta: f64,
    ) -> Option<(shooting::PeriodicOrbit, f64)> {
        let mut sides = vec![dir];
        if !sides.contains(&-dir) {
            sides.push(-dir);
        }
        if g.slope != 0.0 && g.slope.signum() != dir {
            sides.swap(0, 1);
        }
        let try_orbit = |guess: &[f64], p1: f64| -> Option<(shooting::PeriodicOrbit, bool)> {
            let sys = self.fam.build(p1);
            let orbit = shooting::find_orbit(&sys, self.section, guess, &self.set.shoot)
                .or_else(|_| {
                    shooting::find_orbit_damped(&sys, self.section, guess, &self.set.shoot)
                })
                .ok()?;
            let dist = orbit
                .x
                .iter()
                .zip(&g.x)
                .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
            if dist > 100.0 * delta.max(1e-6) {
                return None;
            }
            let st = gap_states(&sys, self.section, &orbit.x, &self.gaps, &self.set.shoot).ok()?;
            let sig: Vec<bool> = st.iter().map(|g| g.fired > 0).collect();
            let new = sig != before;
            Some((orbit, new))
        };
        for s in sides {
            let p1 = g.p + s * delta;
            let Some((free, new)) = try_orbit(&g.x, p1) else {
                continue;
            };
            if new {
                return Some((free, p1));
            }
            let sys = self.fam.build(p1);
            if let Ok(o) = shooting::find_orbit_damped(&sys, self.section, &g.x, &self.set.shoot)
                && let Some((orbit, true)) = try_orbit(&o.x, p1)
            {
                return Some((orbit, p1));
            }
        }
        None
    }
}

/// The test functions `[fold, PD, NS, grazing]` from multipliers, the parameter
/// component of the tangent and the gap states.
pub fn test_functions(mu: &[(f64, f64)], tau_p: f64, gaps: &[GapState]) -> [f64; 4] {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let mut pd = (1.0, 0.0);
    for &l in mu {
        pd = mul(pd, (l.0 + 1.0, l.1));
    }
    let mut ns = (1.0, 0.0);
    for i in 0..mu.len() {
        for j in i + 1..mu.len() {
            let l = mul(mu[i], mu[j]);
            ns = mul(ns, (l.0 - 1.0, l.1));
        }
    }
    let graze = gaps
        .iter()
        .map(GapState::signed_distance)
        .fold(f64::INFINITY, |a, s| if s.abs() < a.abs() { s } else { a });
    [tau_p, pd.0, ns.0, graze]
}

/// Widens a set of grazing gap events (positions) by every other gap event as close to
/// grazing at `a` or `b` (within twice the farthest of the set): simultaneous grazings
/// (symmetric obstacles) must all be masked, or the virtual orbit of the others touches.
fn widen(a: &BranchPoint, b: &BranchPoint, which: &[usize]) -> Vec<usize> {
    let reach = |p: &BranchPoint| {
        which
            .iter()
            .map(|&k| p.gaps[k].signed_distance().abs())
            .fold(0.0f64, f64::max)
    };
    let (ra, rb) = (2.0 * reach(a), 2.0 * reach(b));
    (0..a.gaps.len())
        .filter(|k| {
            which.contains(k)
                || a.gaps[*k].signed_distance().abs() <= ra
                || b.gaps[*k].signed_distance().abs() <= rb
        })
        .collect()
}

/// Positions `k` of gap events whose signed distance, extrapolated linearly in the
/// arclength from `a` to `b` (`h` apart), reaches zero within `ahead` beyond `b`.
fn imminent(a: &BranchPoint, b: &BranchPoint, h: f64, ahead: f64) -> Vec<usize> {
    let mut out = Vec::new();
    for (k, (ga, gb)) in a.gaps.iter().zip(&b.gaps).enumerate() {
        if (ga.fired > 0) != (gb.fired > 0) {
            continue;
        }
        let (sa, sb) = (ga.signed_distance(), gb.signed_distance());
        if !sa.is_finite() || !sb.is_finite() || sa.abs() <= sb.abs() {
            continue;
        }
        let rate = (sa.abs() - sb.abs()) / h;
        if sb.abs() <= rate * ahead {
            out.push(k);
        }
    }
    out
}

/// Continues the orbit through `x0` at `p0` (refined first by Newton) with
/// pseudo-arclength steps, initial direction of increasing (`direction = 1`) or
/// decreasing (`-1`) parameter; locates folds, period doublings, Neimark-Sacker points
/// and grazings on the way, and continues past grazings (see the module documentation).
///
/// Fails only if the first orbit cannot be found; a branch that cannot go on is returned
/// with the reason in [`Branch::stopped`], bifurcations it could not locate in
/// [`Branch::warnings`].
pub fn continue_branch<F: Family>(
    fam: &F,
    section: &Section,
    x0: &[f64],
    p0: f64,
    direction: f64,
    set: &ContSettings,
) -> Result<Branch, Error> {
    if set.h0.is_nan()
        || set.h0 <= 0.0
        || set.h_min.is_nan()
        || set.h_min <= 0.0
        || set.h_max < set.h0
    {
        return Err(Error::InvalidSetting {
            name: "h0",
            value: set.h0,
        });
    }
    let sys = fam.build(p0);
    let n = sys.dim();
    let gaps = match &set.gap_events {
        Some(g) => {
            if let Some(&bad) = g.iter().find(|&&i| i >= sys.n_events()) {
                return Err(Error::InvalidSetting {
                    name: "gap event index",
                    value: bad as f64,
                });
            }
            g.clone()
        }
        None => (0..sys.n_events()).filter(|&i| sys.switches(i)).collect(),
    };
    let orbit = shooting::find_orbit(&sys, section, x0, &set.shoot)?;
    let ctx = Ctx {
        fam,
        section,
        set,
        n,
        gaps,
    };
    let mut prev = vec![0.0; n + 1];
    prev[n] = direction.signum();
    let first = ctx.point_from_orbit(&orbit.x, p0, &orbit.ret, &prev)?;
    let mut branch = Branch {
        points: vec![first],
        ..Branch::default()
    };
    let mut h = set.h0;
    let mut steps = 0;
    // Arclength of the last accepted step (for grazing extrapolation).
    let mut last_h = 0.0;
    // A grazing was located with no orbit beyond it found by Newton: if the corrector
    // cannot go on either, the branch ends there (not an error).
    let mut graze_end = false;
    while steps < set.steps {
        let cur = branch.points.last().expect("a branch has a point").clone();
        let mut ycur = cur.x.clone();
        ycur.push(cur.p);
        let ypred: Vec<f64> = ycur
            .iter()
            .zip(&cur.tangent)
            .map(|(a, t)| a + h * t)
            .collect();
        match ctx.correct(&ypred, &cur.tangent) {
            Ok((pt, iters)) => {
                record_test_crossings(&ctx, &cur, &pt, h, &mut branch);
                let changed: Vec<usize> = (0..ctx.gaps.len())
                    .filter(|&k| (cur.gaps[k].fired > 0) != (pt.gaps[k].fired > 0))
                    .collect();
                if !changed.is_empty() {
                    graze_end = false;
                    if set.grazing {
                        record_crossed_grazing(&ctx, &cur, &pt, &changed, &mut branch);
                    }
                }
                let stop = pt.p < set.p_min
                    || pt.p > set.p_max
                    || pt
                        .gaps
                        .iter()
                        .any(|g| g.fired > 0 && g.min_rate < set.graze_stop);
                let soon = if set.grazing && steps > 0 {
                    let soon = imminent(&cur, &pt, h, h.max(last_h));
                    if soon.is_empty() {
                        soon
                    } else {
                        widen(&cur, &pt, &soon)
                    }
                } else {
                    Vec::new()
                };
                branch.points.push(pt);
                steps += 1;
                last_h = h;
                if stop || reached(set, &branch) {
                    break;
                }
                if !soon.is_empty() && !graze_end {
                    // A grazing the corrector may not cross (rigid impacts): locate it on
                    // the free-flight family and restart beyond it.
                    let pt = branch.points.last().expect("just pushed").clone();
                    let restart = graze_and_restart(&ctx, &cur, &pt, &soon, h, &mut branch)
                        .unwrap_or_else(|e| {
                            branch.warnings.push(format!(
                                "grazing ahead of parameter {} not handled: {e}",
                                pt.p
                            ));
                            Restart::NotFound
                        });
                    match restart {
                        Restart::Continued => {
                            h = set.h0.min(h);
                            continue;
                        }
                        // No orbit found beyond by Newton: carry on along the branch (a
                        // compliant contact's map is C^1 at grazing, and the corrector
                        // goes round the corner); if it cannot, the branch ends here.
                        Restart::Ended => graze_end = true,
                        Restart::NotFound => {}
                    }
                    if reached(set, &branch) {
                        break;
                    }
                }
                if iters <= 3 {
                    h = (h * 1.5).min(set.h_max);
                }
            }
            Err(_) => {
                h *= 0.5;
                if h < set.h_min {
                    if !graze_end {
                        let e = Error::StepTooSmall {
                            step: h,
                            min: set.h_min,
                            parameter: cur.p,
                        };
                        branch.stopped = Some(e.to_string());
                    }
                    break;
                }
            }
        }
    }
    Ok(branch)
}

/// Whether the branch holds the bifurcation it was asked to stop at.
fn reached(set: &ContSettings, branch: &Branch) -> bool {
    set.stop_at
        .is_some_and(|k| branch.bifurcations.iter().any(|b| b.kind == k))
}

/// Largest distance of a located fold's multiplier from +1: a turning point without one
/// is a corner of the branch, not a smooth fold.
pub const FOLD_MULTIPLIER_TOL: f64 = 1e-3;

/// Locates and records the fold, period-doubling and Neimark-Sacker test sign changes
/// between `cur` and `pt` (`h` apart in arclength).
fn record_test_crossings<F: Family>(
    ctx: &Ctx<F>,
    cur: &BranchPoint,
    pt: &BranchPoint,
    h: f64,
    branch: &mut Branch,
) {
    for (k, kind) in [
        (0, BifurcationKind::Fold),
        (1, BifurcationKind::PeriodDoubling),
        (2, BifurcationKind::NeimarkSacker),
    ] {
        if cur.tests[k] * pt.tests[k] >= 0.0 {
            continue;
        }
        match locate(ctx, cur, h, k) {
            // The NS test also vanishes where two real multipliers have product 1 (a
            // neutral saddle): keep only a complex pair on the unit circle.
            Ok(loc)
                if kind == BifurcationKind::NeimarkSacker
                    && !loc
                        .multipliers
                        .iter()
                        .any(|m| m.1.abs() > 1e-9 && (m.0.hypot(m.1) - 1.0).abs() < 1e-6) =>
            {
                branch.warnings.push(format!(
                    "neutral saddle (real multipliers with product 1) at parameter {}, not a Neimark-Sacker point",
                    loc.p
                ))
            }
            // The parameter also turns back at a corner of the branch (a non-smooth fold
            // where an impact grazes): a smooth fold has a multiplier at +1.
            Ok(loc)
                if kind == BifurcationKind::Fold
                    && !loc
                        .multipliers
                        .iter()
                        .any(|m| m.1.abs() < 1e-6 && (m.0 - 1.0).abs() < FOLD_MULTIPLIER_TOL) =>
            {
                branch.warnings.push(format!(
                    "the branch turns back at parameter {} without a multiplier at +1 (a corner, e.g. at a grazing), not a smooth fold",
                    loc.p
                ))
            }
            Ok(loc) => branch.bifurcations.push(Bifurcation {
                kind,
                point: loc,
                events: Vec::new(),
            }),
            Err(e) => branch.warnings.push(format!(
                "{kind:?} between parameter {} and {} not located: {e}",
                cur.p, pt.p
            )),
        }
    }
}

/// The corrector crossed a grazing of the gap events `changed` between `cur` and `pt`:
/// locates and records it (once), the branch carrying on from `pt`.
fn record_crossed_grazing<F: Family>(
    ctx: &Ctx<F>,
    cur: &BranchPoint,
    pt: &BranchPoint,
    changed: &[usize],
    branch: &mut Branch,
) {
    let which = widen(cur, pt, changed);
    let Ok(g) = ctx.locate_graze((&cur.x, cur.p), (&pt.x, pt.p), &which) else {
        branch.warnings.push(format!(
            "grazing between parameter {} and {} not located",
            cur.p, pt.p
        ));
        return;
    };
    let known = branch.bifurcations.iter().any(|b| {
        b.kind == BifurcationKind::Grazing && (b.point.p - g.p).abs() <= 1e-6 * (1.0 + g.p.abs())
    });
    if known {
        return;
    }
    match ctx.graze_record(&g, &pt.tangent) {
        Ok(b) => branch.bifurcations.push(b),
        Err(e) => branch
            .warnings
            .push(format!("grazing at parameter {} not recorded: {e}", g.p)),
    }
}

/// What [`graze_and_restart`] did.
enum Restart {
    /// A grazing was located and the branch goes on beyond it.
    Continued,
    /// A grazing was located but Newton found no orbit beyond it: the branch goes on
    /// along the corrector if it can, and ends there if it cannot.
    Ended,
    /// No grazing near: carry on.
    NotFound,
}

/// Locates a grazing of the gap events `soon` ahead of `pt` (from `cur`, `h` behind) on
/// the free-flight family and restarts the branch on the orbit beyond it.
fn graze_and_restart<F: Family>(
    ctx: &Ctx<F>,
    cur: &BranchPoint,
    pt: &BranchPoint,
    soon: &[usize],
    h: f64,
    branch: &mut Branch,
) -> Result<Restart, Error> {
    // Parameter of the extrapolated zero of the signed distance.
    let (sa, sb) = soon.iter().fold((0.0f64, f64::INFINITY), |acc, &k| {
        let (a, b) = (
            cur.gaps[k].signed_distance().abs(),
            pt.gaps[k].signed_distance().abs(),
        );
        if b < acc.1 { (a, b) } else { acc }
    });
    let w = if sa > sb { sb / (sa - sb) } else { 1.0 };
    let p_est = pt.p + w * (pt.p - cur.p);
    let Ok(g) = ctx.locate_graze((&pt.x, pt.p), (&pt.x, p_est), soon) else {
        return Ok(Restart::NotFound);
    };
    // Accept only a grazing within reach of the extrapolation.
    let reach = 2.0 * (1.0 + w) * (pt.p - cur.p).abs() + 10.0 * ctx.set.locate_tol;
    if (g.p - pt.p).abs() > reach {
        return Ok(Restart::NotFound);
    }
    let record = ctx.graze_record(&g, &pt.tangent)?;
    branch.bifurcations.push(record);
    if ctx.set.stop_at == Some(BifurcationKind::Grazing) {
        return Ok(Restart::Ended);
    }
    let before = pt.signature();
    let dir = (pt.p - cur.p).signum();
    let delta = 0.5 * h.min((pt.p - cur.p).abs().max(ctx.set.h_min));
    match ctx.beyond(&g, &before, dir, delta) {
        Some((orbit, p1)) => {
            let n = ctx.n;
            let mut prev = vec![0.0; n + 1];
            prev[n] = (p1 - g.p).signum();
            let first = ctx.point_from_orbit(&orbit.x, p1, &orbit.ret, &prev)?;
            branch.points.push(first);
            Ok(Restart::Continued)
        }
        None => Ok(Restart::Ended),
    }
}

/// Illinois on the arclength `s in (0, h)` from `cur` along its tangent for test `k`.
fn locate<F: Family>(
    ctx: &Ctx<F>,
    cur: &BranchPoint,
    h: f64,
    k: usize,
) -> Result<BranchPoint, Error> {
    let mut y0 = cur.x.clone();
    y0.push(cur.p);
    let at = |s: f64| -> Result<BranchPoint, Error> {
        let yp: Vec<f64> = y0
            .iter()
            .zip(&cur.tangent)
            .map(|(a, t)| a + s * t)
            .collect();
        Ok(ctx.correct(&yp, &cur.tangent)?.0)
    };
    let (mut a, mut fa) = (0.0, cur.tests[k]);
    let mut pb = at(h)?;
    let (mut b, mut fb) = (h, pb.tests[k]);
    if fa * fb > 0.0 {
        return Err(Error::NoBracket { a: fa, b: fb });
    }
    for _ in 0..60 {
        if (b - a).abs() <= ctx.set.locate_tol {
            break;
        }
        let s = (a * fb - b * fa) / (fb - fa);
        let pt = at(s)?;
        let fs = pt.tests[k];
        if fs * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = s;
        fb = fs;
        pb = pt;
        if fs == 0.0 {
            break;
        }
    }
    Ok(pb)
}

#[cfg(test)]
mod kind_tests {
    use super::BifurcationKind;

    /// The stored mapping is the one `store::schema` documents for `bifurcations/kind`,
    /// and each kind's code is its place in it.
    #[test]
    fn the_mapping_is_the_documented_one() {
        assert_eq!(
            BifurcationKind::mapping(),
            "0=fold,1=period_doubling,2=neimark_sacker,3=grazing"
        );
        for (i, k) in BifurcationKind::ALL.iter().enumerate() {
            assert_eq!(k.code(), i as i64);
            assert_eq!(k.to_string(), k.name());
        }
    }
}
