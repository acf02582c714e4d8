//! The a priori enclosure of one step (Picard-Lindelöf):
//!
//! ```text
//! X + [0, h] · f(E) ⊂ int E   ⟹   φ(s, x) ∈ X + [0, h] · f(E) ⊆ E   for all x ∈ X, s ∈ [0, h].
//! ```
//!
//! The Picard operator `x ↦ x₀ + ∫₀ˢ f(x(σ)) dσ` maps the continuous curves with values in
//! `E` into curves with values in `X + [0, h] f(E)` (the integral is `s` times a mean value
//! of `f` on `E`, and `s ∈ [0, h]`); with the strict inclusion and `f` locally Lipschitz the
//! solution exists on `[0, h]` and stays in `E` (Lohner 1987, Nedialkov et al. 1999). The
//! candidate `E` comes from the first-order guess `X + [0, h] f(X)`, inflated until the
//! inclusion is verified; only the verified inclusion is used.

use crate::interval::Interval;
use crate::taylor::series::VectorField;

/// A verified enclosure of `{φ(s, x) : x ∈ X, s ∈ [0, h]}`, or `None` when the inclusion
/// could not be verified (the caller shrinks `h`).
pub fn a_priori<F: VectorField>(f: &F, x: &[Interval], h: f64) -> Option<Vec<Interval>> {
    let hs = Interval::from_zero(h);
    let step = |e: &[Interval]| -> Vec<Interval> {
        let fe = f.eval(e);
        x.iter().zip(fe).map(|(&xi, fi)| xi + hs * fi).collect()
    };
    let mut e = step(x);
    for _ in 0..12 {
        let cand: Vec<Interval> = e
            .iter()
            .map(|&ei| {
                let r = 0.1 * ei.width() + 1e-14 * (1.0 + ei.mag());
                ei + Interval::symmetric(r)
            })
            .collect();
        let y = step(&cand);
        if y.iter().zip(&cand).all(|(yi, ci)| yi.interior(*ci)) {
            return Some(y);
        }
        e = y;
    }
    None
}
