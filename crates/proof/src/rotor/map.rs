//! The rotor's Poincaré map on `φ = φ₀ (mod 2π)` through a mode sequence, and the proof
//! of a periodic orbit:
//!
//! ```text
//! legs: mode M₀ until g₀(x) = 0, mode M₁ until g₁(x) = 0, …, mode M_last until φ = φ₀ + 2π,
//! G(s) = g(φ(s, x)),   G'(s) = ∇g(φ(s, x))·f(φ(s, x)) ∈ ∇g(E)·f(E)   (one step, a priori E),
//! Dτ = −∇gᵀV / (∇g·f),   V⁺ = S V⁻,   S = I + (f⁺ − f⁻) ∇gᵀ / (∇g·f⁻)   (each switching),
//! DP = (I − f e_φᵀ / φ') V   (at the section).
//! ```
//!
//! Why: a switching is a crossing of a smooth gap function, found by interval Newton as in
//! [`crate::events`] with the linear gap replaced by `g` (`G` is monotone on the step when
//! `0 ∉ ∇g(E)·f(E)`, proved or reported as [`ProofError::Transversality`]); the state is
//! continuous through it (no reset), so the saltation matrix is that of
//! [`crate::events::saltation`] with `R = id`. On every step each event that must *not*
//! happen (another pin touching, the ring touching, a slip reversing, the spin stopping)
//! is excluded by `0 ∉ g(E)`, or the proof stops with [`ProofError::Unexcluded`]. The
//! start section is `φ = φ₀ + 2π − [2π]` with `[2π]` the interval enclosure of `2π`, so
//! the start box contains the true section's points and the map is the true return map.

use crate::events::{self, Crossing, Direction, Section};
use crate::interval::{Interval, elementary};
use crate::krawczyk::{self, Krawczyk};
use crate::matrix::{self, IMat, IVec};
use crate::rotor::{DPHI, GapKind, PHI, PinMode, RotorConstants, RotorField};
use crate::taylor::enclosure;
use crate::taylor::lohner::LohnerSet;
use crate::taylor::series::{Dual, VectorField};
use crate::taylor::{C1Set, Integrator, ProofError, Step};

/// One leg of the mode sequence: a mode, and the switching that ends it (`None` for the
/// last leg, which ends on the section).
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// The pins' modes.
    pub modes: Vec<PinMode>,
    /// The gap whose zero ends the leg, and the direction it crosses zero in.
    pub end: Option<(GapKind, Direction)>,
}

/// The mode sequence of an orbit whose pins touch one at a time, slipping forward: for
/// each pin `j` of `pins` in order, a free flight ending on pin `j`'s contact (`g`
/// decreasing), then pin `j` slipping until it lifts off (`g` increasing); a last free leg
/// to the section. `None` if a pin is not below `n_pins`.
pub fn slip_sequence(pins: &[usize], n_pins: usize) -> Option<Vec<Leg>> {
    let open = vec![PinMode::Open; n_pins];
    let mut legs = Vec::new();
    for &j in pins {
        if j >= n_pins {
            return None;
        }
        legs.push(Leg {
            modes: open.clone(),
            end: Some((GapKind::Pin(j), Direction::Decreasing)),
        });
        let mut m = open.clone();
        m[j] = PinMode::Slip(true);
        legs.push(Leg {
            modes: m,
            end: Some((GapKind::Pin(j), Direction::Increasing)),
        });
    }
    legs.push(Leg {
        modes: open,
        end: None,
    });
    Some(legs)
}

/// The Poincaré map of the rotor through a mode sequence.
#[derive(Clone, Debug)]
pub struct RotorMap {
    /// The constants.
    pub c: RotorConstants,
    /// The section phase `φ₀` (the map goes from `φ = φ₀ − 2π` to `φ = φ₀`).
    pub phase: f64,
    /// The mode sequence.
    pub legs: Vec<Leg>,
    /// The validated integrator.
    pub integrator: Integrator,
    /// The longest return time tried.
    pub t_max: f64,
}

/// The image of a box under the map.
#[derive(Clone, Debug)]
pub struct MapImage {
    /// The crossing of the section (state, time, derivative of the map).
    pub crossing: Crossing,
    /// The time enclosures of the switchings, in order.
    pub switches: Vec<Interval>,
}

/// Index of the five section coordinates `(u, u', v, v', φ')` in the state.
pub const SECTION_COORDS: [usize; 5] = [0, 1, 2, 3, DPHI];

fn gap_gradient(c: &RotorConstants, g: GapKind, x: &[Interval]) -> (Interval, IVec) {
    let n = x.len();
    let d: Vec<Dual> = x
        .iter()
        .enumerate()
        .map(|(i, &xi)| Dual::variable(xi, i, n))
        .collect();
    let r = g.eval(c, &d);
    (r.v, r.d)
}

fn dot(a: &[Interval], b: &[Interval]) -> Interval {
    a.iter()
        .zip(b)
        .fold(Interval::ZERO, |s, (&x, &y)| s + x * y)
}

/// The crossing of the smooth gap `g` in one step (`Ok(None)` when excluded), with the
/// derivative of the flow at it (module docs).
pub fn gap_crossing(
    field: &RotorField,
    step: &Step,
    g: GapKind,
    direction: Direction,
) -> Result<Option<Crossing>, ProofError> {
    let c = &field.c;
    events::newton_crossing(
        field,
        step,
        direction,
        |x| g.eval(c, x),
        |x| {
            let (_, grad) = gap_gradient(c, g, x);
            move |w: &[Interval]| dot(&grad, w)
        },
    )
}

/// The saltation matrix `S = I + (f⁺ − f⁻) ∇gᵀ / (∇g·f⁻)` of a switching from `before`
/// to `after` on the gap `g` at the enclosure `x`.
pub fn switching_saltation(
    before: &RotorField,
    after: &RotorField,
    g: GapKind,
    x: &[Interval],
) -> IMat {
    let n = x.len();
    let (_, grad) = gap_gradient(&before.c, g, x);
    let fm = before.eval(x);
    let fp = after.eval(x);
    let nf = dot(&grad, &fm);
    let jump: IMat = (0..n)
        .map(|i| (0..n).map(|j| (fp[i] - fm[i]) * grad[j] / nf).collect())
        .collect();
    matrix::identity_plus(&jump)
}

/// Whether the modes `a` and `b` differ at pin `j` only, one open and one slipping. The
/// fields then differ by pin `j`'s contact force and torque, each a multiple of
/// `fNⱼ = −hⱼ kp` ([`RotorField`]), so they agree wherever `hⱼ = 0`: at a crossing of
/// `hⱼ = 0`, `f⁺ = f⁻` and the saltation matrix `I + (f⁺ − f⁻) ∇gᵀ / (∇g·f⁻)` is `I`.
fn differs_only_at(a: &[PinMode], b: &[PinMode], j: usize) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).enumerate().all(|(i, (x, y))| {
            if i == j {
                matches!(
                    (x, y),
                    (PinMode::Open, PinMode::Slip(_)) | (PinMode::Slip(_), PinMode::Open)
                )
            } else {
                x == y
            }
        })
}

/// The events that must not happen in a mode: every pin's gap but `except` (contact
/// onset or release), the slip of every slipping pin, the ring, the spin.
fn guards(c: &RotorConstants, modes: &[PinMode], except: Option<GapKind>) -> Vec<GapKind> {
    let mut g = Vec::new();
    for (j, m) in modes.iter().enumerate() {
        if Some(GapKind::Pin(j)) != except {
            g.push(GapKind::Pin(j));
        }
        if matches!(m, PinMode::Slip(_)) && Some(GapKind::Slip(j)) != except {
            g.push(GapKind::Slip(j));
        }
    }
    if c.ring.is_some() {
        g.push(GapKind::Ring);
    }
    g.push(GapKind::Speed);
    g
}

fn describe(g: GapKind) -> String {
    match g {
        GapKind::Pin(j) => format!("a contact change at pin {j}"),
        GapKind::Slip(j) => format!("a slip reversal at pin {j}"),
        GapKind::Ring => "a ring contact".to_string(),
        GapKind::Speed => "a stop of the spin".to_string(),
    }
}

impl RotorMap {
    /// The start section's angle, `φ₀ − [2π]` (module docs).
    pub fn start_angle(&self) -> Interval {
        Interval::point(self.phase) - Interval::point(2.0) * elementary::pi()
    }

    /// The image of the box `x` (six coordinates, `φ` set to [`RotorMap::start_angle`])
    /// under the map, with its derivative if `variational`.
    pub fn image(&self, x: &[Interval], variational: bool) -> Result<MapImage, ProofError> {
        let mut start = x.to_vec();
        start[PHI] = self.start_angle();
        let mut cur = C1Set::from_box(&start, variational);
        let mut switches = Vec::new();
        let section = Section {
            normal: (0..6).map(|i| if i == PHI { 1.0 } else { 0.0 }).collect(),
            offset: self.phase,
            direction: Direction::Increasing,
        };
        let mut leaving: Option<(GapKind, Direction)> = None;
        for (li, leg) in self.legs.iter().enumerate() {
            let field = RotorField {
                c: self.c.clone(),
                modes: leg.modes.clone(),
            };
            let watch = guards(&self.c, &leg.modes, leg.end.map(|e| e.0));
            let mut h_try = self.integrator.h;
            loop {
                if cur.t.hi() > self.t_max {
                    return Err(ProofError::NoReturn { t_max: self.t_max });
                }
                let step = self.integrator.step(&field, &cur, h_try)?;
                let t_step = step.start.t + Interval::from_zero(step.h);
                for &g in &watch {
                    if !g.eval(&self.c, &step.e).contains(0.0) {
                        if leaving.is_some_and(|(g0, _)| g0 == g) {
                            leaving = None;
                        }
                        continue;
                    }
                    // The gap just switched on starts at zero: it stays away from zero
                    // while it moves strictly in the direction it crossed in.
                    if let Some((g0, d0)) = leaving
                        && g0 == g
                    {
                        let (_, grad) = gap_gradient(&self.c, g, &step.e);
                        let dg = dot(&grad, &field.eval(&step.e));
                        let away = match d0 {
                            Direction::Increasing => dg.is_positive(),
                            Direction::Decreasing => dg.is_negative(),
                        };
                        if away {
                            continue;
                        }
                    }
                    return Err(ProofError::Unexcluded {
                        t: t_step,
                        event: format!("{} (leg {li})", describe(g)),
                    });
                }
                let found = match leg.end {
                    Some((g, dir)) => gap_crossing(&field, &step, g, dir),
                    None => events::crossing_in_step(&field, &step, &section),
                };
                // A step whose end falls among the crossing times of the set (or whose
                // enclosure is too wide to prove transversality) is retried shorter: the
                // shorter step either excludes the crossing or holds all of it.
                let found = match found {
                    Err(ProofError::Crossing { .. } | ProofError::Transversality { .. })
                        if step.h * 0.5 >= self.integrator.h_min =>
                    {
                        h_try = step.h * 0.5;
                        continue;
                    }
                    other => other?,
                };
                match (leg.end, found) {
                    (_, None) => {}
                    (None, Some(cr)) => {
                        return Ok(MapImage {
                            crossing: cr,
                            switches,
                        });
                    }
                    (Some((g, dir)), Some(cr)) => {
                        switches.push(cr.t);
                        leaving = Some((g, dir));
                        let next = &self.legs[(li + 1).min(self.legs.len() - 1)];
                        let after = RotorField {
                            c: self.c.clone(),
                            modes: next.modes.clone(),
                        };
                        let local = cr.t - step.start.t;
                        let s_loc =
                            Interval::unchecked(local.lo().max(0.0), local.hi().min(step.h));
                        // A pin's onset or release changes the field by the pin's force,
                        // proportional to its gap, which is zero at the crossing: the field
                        // is continuous there and the saltation matrix is exactly `I`.
                        let continuous = matches!(g, GapKind::Pin(j) if differs_only_at(&leg.modes, &next.modes, j));
                        let vp = cr.v.as_ref().map(|v| {
                            if continuous {
                                v.clone()
                            } else {
                                matrix::mat_mul(&switching_saltation(&field, &after, g, &cr.x), v)
                            }
                        });
                        cur = match switch_through(
                            &field,
                            &after,
                            &step,
                            s_loc,
                            &self.integrator,
                            vp.as_ref(),
                        ) {
                            Ok(set) => set,
                            Err(_) => restart(&cr, vp),
                        };
                        break;
                    }
                }
                cur = step.advance(step.h)?;
                // The next step starts from twice the last accepted size (each rejected
                // size costs a full evaluation of the variational coefficients).
                h_try = self.integrator.h.min(2.0 * step.h);
            }
        }
        Err(ProofError::NoReturn { t_max: self.t_max })
    }
}

/// The set just after every member of the step's start set has switched from `old` to
/// `new` within the step-local times `s`: the old mode's Lohner set advanced to
/// `s_lo + Δs` (`Δs ≥ width s`), widened by the distance between the old mode's solution
/// and the switched one, `‖x − y‖∞ ≤ M Δs / (1 − L Δs)` with `M = ‖f_new − f_old‖∞` and
/// `L = ‖Df_old‖∞` on an a priori enclosure `E'` of both (`|e|' ≤ M + L|e|`, `e(s_lo) =
/// 0`). The derivative `W(σ)` of the new flow over `σ ∈ [0, Δs]` carries `V⁺ = S V⁻` from
/// the switching to `s_lo + Δs`: `W(σ) = I + ∫₀^σ J W` with `J ∈ Df_new(E')` and
/// `W ∈ I + [−δ, δ]` (Grönwall, `δ = L' Δs / (1 − L' Δs)`, `L' = ‖Df_new(E')‖∞`), so
/// `W(σ) ∈ I + [0, Δs] Df_new(E') (I + [−δ, δ])` entry by entry (the integral's mean value
/// lies in the convex interval matrix): rows where the field's Jacobian is small widen
/// little, unlike the `∞`-norm ball `I + [−δ, δ]`. The set's Lohner form is kept, so no
/// re-boxing at the switching; the derivative `W V⁺` restarts as a doubleton
/// ([`LohnerSet::boxed_initial`]), its width carried by its linear image.
fn switch_through(
    old: &RotorField,
    new: &RotorField,
    step: &Step,
    s: Interval,
    integrator: &Integrator,
    vp: Option<&IMat>,
) -> Result<C1Set, ProofError> {
    let n = old.dim();
    let s_lo = s.lo();
    let ds = (Interval::point(s.hi()) - Interval::point(s_lo)).hi();
    let mut pre = step.advance(s_lo)?;
    pre.v = None;
    let t = pre.t;
    let err = ProofError::Crossing { t };
    if ds <= 0.0 {
        return Err(err);
    }
    let old_step = integrator.step(old, &pre, ds)?;
    if old_step.h != ds {
        return Err(err);
    }
    let y = old_step.advance(ds)?;
    let e_new = enclosure::a_priori(new, &old_step.e, ds).ok_or(err.clone())?;
    let fo = old.eval(&e_new);
    let fnew = new.eval(&e_new);
    let m = fo
        .iter()
        .zip(&fnew)
        .map(|(&a, &b)| (b - a).mag())
        .fold(0.0_f64, f64::max);
    let jac = |f: &RotorField| -> IMat {
        let d: Vec<Dual> = e_new
            .iter()
            .enumerate()
            .map(|(i, &xi)| Dual::variable(xi, i, n))
            .collect();
        f.eval(&d).into_iter().map(|r| r.d).collect()
    };
    let j_new = jac(new);
    let dsi = Interval::point(ds);
    let u = Interval::point(matrix::norm_inf(&jac(old))) * dsi;
    let u_new = Interval::point(matrix::norm_inf(&j_new)) * dsi;
    if u.hi() >= 0.5 || u_new.hi() >= 0.5 {
        return Err(err);
    }
    let gap = (Interval::point(m) * dsi / (Interval::ONE - u)).hi();
    let b = &y.x.b;
    let bt: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| b[j][i]).collect()).collect();
    let binv = matrix::inverse_enclosure(b, &bt).ok_or(err.clone())?;
    let ball: IMat = (0..n).map(|_| vec![Interval::symmetric(gap)]).collect();
    let shift = matrix::mat_mul(&binv, &ball);
    let r = matrix::mat_add(&y.x.r, &shift);
    let x = LohnerSet {
        c: y.x.c.clone(),
        b: b.clone(),
        r,
        initial: y.x.initial.clone(),
    };
    let v = vp.map(|vp| {
        let delta = (u_new / (Interval::ONE - u_new)).hi();
        let ball = matrix::identity_ball(n, delta);
        let drift = matrix::mat_mul(&j_new, &ball);
        let s_int = Interval::from_zero(ds);
        let scaled: IMat = drift
            .iter()
            .map(|row| row.iter().map(|&d| s_int * d).collect())
            .collect();
        let grow = matrix::identity_plus(&scaled);
        LohnerSet::boxed_initial(&matrix::mat_mul(&grow, vp))
    });
    Ok(C1Set { t: y.t, x, v })
}

/// The set after a switching: the state enclosure at the crossing, its time, and the
/// derivative `V⁺` (if carried).
fn restart(cr: &Crossing, vp: Option<IMat>) -> C1Set {
    let mut next = C1Set::from_box(&cr.x, false);
    next.t = cr.t;
    next.v = vp.as_ref().map(LohnerSet::boxed_initial);
    next
}

/// The outcome of a proof attempt.
#[derive(Clone, Debug)]
pub struct OrbitProof {
    /// The box in the five section coordinates.
    pub x: IVec,
    /// The period: the return time of the box's centre (every return time of the box is
    /// in [`OrbitProof::period_box`]).
    pub period: Option<Interval>,
    /// The return times of the whole box.
    pub period_box: Option<Interval>,
    /// The switching times of the centre's return, in order.
    pub switches: Vec<Interval>,
    /// The Krawczyk operator on the box.
    pub k: Option<IVec>,
    /// Whether the Krawczyk test passed: a unique fixed point of the map in the box.
    pub exists: bool,
    /// The derivative of the map on the box (five coordinates).
    pub dp: Option<IMat>,
    /// Gershgorin discs `(centre, radius)` of `dp`.
    pub discs: Vec<(Interval, f64)>,
    /// A bound of the spectral radius of every member of `dp`: the least of
    /// `min_k ‖dpᵏ‖∞^{1/k}` and [`OrbitProof::similarity_bound`].
    pub spectral_bound: Option<f64>,
    /// The bound after the similarity to the midpoint's real eigenbasis
    /// ([`krawczyk::similarity_spectral_bound`]), if the basis was proved invertible.
    pub similarity_bound: Option<f64>,
    /// The bound from the interval powers, `min_k ‖dpᵏ‖∞^{1/k}` ([`spectral_bound`]).
    pub power_bound: Option<f64>,
    /// `Ok(())` for proved, or why not.
    pub verdict: Result<(), String>,
}

impl OrbitProof {
    /// `proved` or `not proved: why`.
    pub fn verdict_text(&self) -> String {
        match &self.verdict {
            Ok(()) => "proved".to_string(),
            Err(why) => format!("not proved: {why}"),
        }
    }
}

/// `min_{k ≤ k_max} ‖Aᵏ‖∞^{1/k}` (upward): `ρ(A)ᵏ = ρ(Aᵏ) ≤ ‖Aᵏ‖∞` for every member `A`,
/// and the interval power encloses every member's power.
pub fn spectral_bound(a: &IMat, k_max: usize) -> f64 {
    let mut p = a.clone();
    let mut best = matrix::norm_inf(a);
    for k in 2..=k_max {
        p = matrix::mat_mul(&p, a);
        let nrm = matrix::norm_inf(&p);
        // A candidate for nrm^{1/k}, a few ulps above the float root, kept only if its
        // k-th power is proved (in interval arithmetic) to be at least nrm.
        let r = nrm.powf(1.0 / k as f64) * (1.0 + 4.0 * f64::EPSILON);
        if Interval::point(r).powi(k as u32).lo() >= nrm && r < best {
            best = r;
        }
    }
    best
}

/// The proof for the box `centre ± radius` (five section coordinates): Krawczyk on `P −
/// id`, the return time, and the multipliers.
pub fn prove(map: &RotorMap, centre: &[f64; 5], radius: &[f64; 5]) -> OrbitProof {
    let x: IVec = centre
        .iter()
        .zip(radius)
        .map(|(&c, &r)| Interval::point(c) + Interval::symmetric(r))
        .collect();
    let full = |v: &[Interval]| -> IVec {
        let mut s = vec![Interval::ZERO; 6];
        for (k, &i) in SECTION_COORDS.iter().enumerate() {
            s[i] = v[k];
        }
        s
    };
    let mut out = OrbitProof {
        x: x.clone(),
        period: None,
        period_box: None,
        switches: Vec::new(),
        k: None,
        exists: false,
        dp: None,
        discs: Vec::new(),
        spectral_bound: None,
        similarity_bound: None,
        power_bound: None,
        verdict: Err(String::new()),
    };
    let m: IVec = centre.iter().map(|&c| Interval::point(c)).collect();
    let pm = match map.image(&full(&m), false) {
        Ok(i) => i,
        Err(e) => {
            out.verdict = Err(format!("the centre's return: {e}"));
            return out;
        }
    };
    out.period = Some(pm.crossing.t);
    out.switches = pm.switches.clone();
    let pb = match map.image(&full(&x), true) {
        Ok(i) => i,
        Err(e) => {
            out.verdict = Err(format!("the box's return: {e}"));
            return out;
        }
    };
    out.period_box = Some(pb.crossing.t);
    let Some(dp6) = pb.crossing.dp.as_ref() else {
        out.verdict = Err("no derivative".to_string());
        return out;
    };
    let dp: IMat = SECTION_COORDS
        .iter()
        .map(|&i| SECTION_COORDS.iter().map(|&j| dp6[i][j]).collect())
        .collect();
    let p_mid: IVec = SECTION_COORDS.iter().map(|&i| pm.crossing.x[i]).collect();
    let kr: Krawczyk = krawczyk::krawczyk_fixed_point(&x, &p_mid, &dp);
    out.k = Some(kr.k.clone());
    out.exists = kr.proved;
    out.discs = krawczyk::gershgorin(&dp);
    let powers = spectral_bound(&dp, 64);
    let similar = krawczyk::similarity_spectral_bound(&dp);
    let rho = similar.map_or(powers, |b| b.min(powers));
    out.power_bound = Some(powers);
    out.similarity_bound = similar;
    out.spectral_bound = Some(rho);
    out.dp = Some(dp);
    out.verdict = if !kr.proved {
        Err("the Krawczyk operator is not inside the box".to_string())
    } else if rho >= 1.0 {
        Err(format!(
            "the multipliers are not proved inside the unit circle (bound {rho})"
        ))
    } else {
        Ok(())
    };
    out
}
