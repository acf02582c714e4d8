//! The Krawczyk test for a zero of `F` (a fixed point of `P`, `F = P − id`) on a box `X`:
//!
//! ```text
//! K(X) = m − C F(m) + (I − C DF(X)) (X − m),   K(X) ⊂ int X  ⟹  a unique zero of F in X,
//! ```
//!
//! for `m ∈ X` and any invertible `C` (here `mid(DF(X))⁻¹` in floating point).
//! Why: `K(X)` encloses the image of `X` under the Newton-like map `x ↦ x − C F(x)` (mean
//! value theorem), which then maps `X` into its interior and is a contraction there
//! (Krawczyk 1969, Moore 1977). The multipliers of the fixed point are the eigenvalues of
//! `DP(x*)` with `x* ∈ X`, hence of a member of the enclosure `DP(X)`; Gershgorin's
//! theorem puts them in the union of the discs `|λ − aᵢᵢ| ≤ Σ_{j≠i} |aᵢⱼ|`.

use crate::interval::Interval;
use crate::matrix::{self, IMat, IVec};

/// The outcome of a Krawczyk test.
#[derive(Clone, Debug)]
pub struct Krawczyk {
    /// The Krawczyk operator `K(X)`.
    pub k: IVec,
    /// Whether `K(X) ⊂ int X`: a unique zero of `F` lies in `X` (and in `K(X)`).
    pub proved: bool,
}

/// `K(X)` from `F(m)` enclosed at the midpoint `m = mid X` and `DF(X)` enclosed on `X`.
/// `proved` is false (never an error) if `mid DF(X)` cannot be inverted.
pub fn krawczyk(x: &[Interval], f_mid: &[Interval], df: &IMat) -> Krawczyk {
    let m: IVec = x.iter().map(|xi| Interval::point(xi.mid())).collect();
    let Some(c) = matrix::inverse(&matrix::mid(df)) else {
        return Krawczyk {
            k: x.to_vec(),
            proved: false,
        };
    };
    let ci = matrix::point(&c);
    let cf = matrix::mat_vec(&ci, f_mid);
    let cdf = matrix::mat_mul(&ci, df);
    let a = matrix::identity_minus(&cdf);
    let dx = matrix::vec_sub(x, &m);
    let k = matrix::vec_add(&matrix::vec_sub(&m, &cf), &matrix::mat_vec(&a, &dx));
    let proved = k.iter().zip(x).all(|(ki, xi)| ki.interior(*xi));
    Krawczyk { k, proved }
}

/// The Krawczyk test for a fixed point of `P` on `X`, from `P(m)` and `DP(X)`.
pub fn krawczyk_fixed_point(x: &[Interval], p_mid: &[Interval], dp: &IMat) -> Krawczyk {
    let m: IVec = x.iter().map(|xi| Interval::point(xi.mid())).collect();
    let f_mid = matrix::vec_sub(p_mid, &m);
    let df: IMat = dp
        .iter()
        .enumerate()
        .map(|(i, r)| {
            r.iter()
                .enumerate()
                .map(|(j, &a)| if i == j { a - Interval::ONE } else { a })
                .collect()
        })
        .collect();
    krawczyk(x, &f_mid, &df)
}

/// Gershgorin discs `(centre aᵢᵢ, radius ≥ Σ_{j≠i} |aᵢⱼ|)`: every eigenvalue of every
/// member of the interval matrix lies in their union (a centre is an interval: the disc
/// about each of its points).
pub fn gershgorin(a: &IMat) -> Vec<(Interval, f64)> {
    a.iter()
        .enumerate()
        .map(|(i, r)| {
            let rad = r
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .fold(Interval::ZERO, |s, (_, x)| s + Interval::point(x.mag()));
            (r[i], rad.hi())
        })
        .collect()
}

/// An upper bound of the spectral radius of every member of `A` (the largest
/// `|aᵢᵢ| + radius` over the Gershgorin discs): below one proves every multiplier inside
/// the unit circle.
pub fn spectral_radius_bound(a: &IMat) -> f64 {
    gershgorin(a)
        .into_iter()
        .map(|(c, r)| (Interval::point(c.mag()) + Interval::point(r)).hi())
        .fold(0.0, f64::max)
}

/// An upper bound of the spectral radius of every member of `A` after a similarity that
/// nearly block-diagonalises `mid A` ([`matrix::real_eigenbasis`]):
///
/// ```text
/// B = Q⁻¹ A Q,   ρ(A) = ρ(B) ≤ ‖B‖ ≤ max_I Σ_J ‖B_IJ‖₂,
/// ```
///
/// with `Q⁻¹` enclosed by [`matrix::inverse_enclosure`], `B` in interval arithmetic, and
/// the blocks `B_IJ` of the eigenbasis's partition (sizes 1 and 2). The middle inequality
/// holds for the norm induced by `‖x‖ = max_I |x_I|₂`; a diagonal block's `‖·‖₂` is the
/// exact largest singular value of a `2 × 2` matrix `[[a, b], [c, d]]`,
/// `√(p² + q²) + √(r² + s²)`, `p = (a + d)/2`, `q = (c − b)/2`, `r = (a − d)/2`,
/// `s = (b + c)/2` (the sum of a rotation-scaling and a reflection-scaling part), which is
/// `|λ|` for the block `[[α, β], [−β, α]]` of a pair `α ± iβ`; an off-diagonal block's is
/// bounded by its Frobenius norm. Every member's spectrum is bounded, not the midpoint's
/// only. `None` if no basis is found or `Q` cannot be proved invertible.
pub fn similarity_spectral_bound(a: &IMat) -> Option<f64> {
    let (q, blocks) = matrix::real_eigenbasis(&matrix::mid(a))?;
    let c = matrix::inverse(&q)?;
    let q_inv = matrix::inverse_enclosure(&q, &c)?;
    let b = matrix::mat_mul(&q_inv, &matrix::mat_mul(a, &matrix::point(&q)));
    let mut parts = Vec::with_capacity(blocks.len());
    let mut start = 0;
    for &k in &blocks {
        parts.push(start..start + k);
        start += k;
    }
    let mut bound = 0.0_f64;
    for ri in &parts {
        let row = parts.iter().fold(Interval::ZERO, |s, cj| {
            let nb = if ri == cj {
                block_norm_2(&b, ri.start, ri.len())
            } else {
                let sq = ri
                    .clone()
                    .flat_map(|i| cj.clone().map(move |j| (i, j)))
                    .fold(Interval::ZERO, |s, (i, j)| {
                        s + Interval::point(b[i][j].mag()).sqr()
                    });
                sq.sqrt().hi()
            };
            s + Interval::point(nb)
        });
        bound = bound.max(row.hi());
    }
    bound.is_finite().then_some(bound)
}

/// An upper bound of `‖·‖₂` over the square diagonal block of size 1 or 2 at `i0`
/// (see [`similarity_spectral_bound`]).
fn block_norm_2(b: &IMat, i0: usize, k: usize) -> f64 {
    if k == 1 {
        return b[i0][i0].mag();
    }
    let (a, bb, c, d) = (b[i0][i0], b[i0][i0 + 1], b[i0 + 1][i0], b[i0 + 1][i0 + 1]);
    let half = Interval::point(0.5);
    let p = (a + d) * half;
    let q = (c - bb) * half;
    let r = (a - d) * half;
    let s = (bb + c) * half;
    ((p.sqr() + q.sqr()).sqrt() + (r.sqr() + s.sqr()).sqrt()).hi()
}
