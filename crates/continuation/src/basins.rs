//! Basins of attraction on a grid of initial conditions, and basin entropy.
//!
//! Each initial condition `x0(u_i, w_j)` is integrated through `transient` returns to a
//! section and then `samples` more; the attractor is the shortest cycle of the section
//! points, `|y_{m+p} - y_m| <= cycle_tol` for all sampled `m`, period `p <= samples / 2`.
//! Attractors are matched by their section points (`match_tol`) and labelled in the
//! order of a canonical key (period, then the lexicographically least cycle point), so
//! labels do not depend on the order in which points were computed or on the number of
//! threads. The basin entropy (Daza et al. 2016) over boxes of `box_size^2` cells,
//!
//! ```text
//!     S_b  = (1/N) sum_boxes  sum_i -p_i ln p_i,
//!     S_bb = (1/N_b) sum_{boxes with > 1 label} sum_i -p_i ln p_i,
//! ```
//!
//! `p_i` the fraction of the box's cells in basin `i` (unresolved cells count as one
//! more label).

use std::cmp::Ordering;

use integrator::{HybridSystem, IntegrateOutcome, Integrator, Method, Settings};
use rayon::prelude::*;

use crate::error::Error;
use crate::section::{Section, Shot};

/// A rectangular grid of initial conditions in two coordinates `(u, w)`.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Range of `u` (columns).
    pub u: (f64, f64),
    /// Range of `w` (rows).
    pub w: (f64, f64),
    /// Number of columns.
    pub nu: usize,
    /// Number of rows.
    pub nw: usize,
}

impl Grid {
    /// The cell centre `(u, w)` of index `k = row * nu + col`.
    pub fn point(&self, k: usize) -> (f64, f64) {
        let (row, col) = (k / self.nu, k % self.nu);
        (
            cell_centre(self.u, self.nu, col),
            cell_centre(self.w, self.nw, row),
        )
    }
}

/// Basin settings.
#[derive(Clone, Debug)]
pub struct BasinSettings {
    /// Integrator settings.
    pub integration: Settings,
    /// Section returns discarded as transient.
    pub transient: usize,
    /// Section returns sampled after the transient.
    pub samples: usize,
    /// Cycle detection tolerance (max norm).
    pub cycle_tol: f64,
    /// Attractor matching tolerance (max norm).
    pub match_tol: f64,
    /// Give up on a point at this time.
    pub t_max: f64,
    /// Entropy box side in cells.
    pub box_size: usize,
}

impl Default for BasinSettings {
    fn default() -> Self {
        BasinSettings {
            integration: Settings::with_tolerances(1e-9, 1e-11),
            transient: 50,
            samples: 16,
            cycle_tol: 1e-5,
            match_tol: 1e-3,
            t_max: 1e5,
            box_size: 5,
        }
    }
}

/// An attractor: a cycle of section points.
#[derive(Clone, Debug, PartialEq)]
pub struct Attractor {
    /// Its period in section returns.
    pub period: usize,
    /// The cycle, starting at the lexicographically least point.
    pub points: Vec<Vec<f64>>,
}

/// Computed basins.
#[derive(Clone, Debug)]
pub struct Basins {
    /// Labels in grid index order (`row * nu + col`); `None` where no cycle was found.
    pub labels: Vec<Option<usize>>,
    /// The attractors, in canonical order.
    pub attractors: Vec<Attractor>,
    /// Fraction of the grid in each attractor's basin.
    pub fractions: Vec<f64>,
    /// Fraction of unresolved cells.
    pub unresolved: f64,
    /// Basin entropy `S_b`.
    pub entropy: f64,
    /// Boundary basin entropy `S_bb`.
    pub boundary_entropy: f64,
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn lex(a: &[f64], b: &[f64]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        match x.total_cmp(y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

/// The attractor reached from `x0`, or `None` (no cycle).
fn attractor_of<S: HybridSystem + Clone>(
    system: &S,
    section: &Section,
    x0: &[f64],
    set: &BasinSettings,
) -> Result<Option<Attractor>, Error> {
    let mut x = x0.to_vec();
    section.project(&mut x);
    let total = set.transient + set.samples;
    let mut shot = Shot::new(system.clone(), section.clone(), &x, total);
    shot.record = true;
    let mut it = Integrator::new(shot, Method::Dop853, set.integration.clone(), 0.0, &x)?;
    let out = it.integrate(set.t_max, &mut ())?;
    let pts = &it.system().points;
    if !matches!(out, IntegrateOutcome::Terminated { .. }) || pts.len() < total {
        return Ok(None);
    }
    let mut ys: Vec<Vec<f64>> = pts[set.transient..].to_vec();
    for y in &mut ys {
        section.project(y);
        if let Section::Angle { index, phase, .. } = section {
            y[*index] = *phase;
        }
    }
    for p in 1..=set.samples / 2 {
        if (0..ys.len() - p).all(|m| dist(&ys[m + p], &ys[m]) <= set.cycle_tol) {
            let cyc = &ys[ys.len() - p..];
            let start = (0..p).min_by(|&a, &b| lex(&cyc[a], &cyc[b])).unwrap();
            let points = (0..p).map(|j| cyc[(start + j) % p].clone()).collect();
            return Ok(Some(Attractor { period: p, points }));
        }
    }
    Ok(None)
}

/// Computes the basins on `grid`, the initial state of cell `(u, w)` given by `state`.
/// Parallel over cells (rayon, the current pool); results in index order.
pub fn basins<S, F>(
    system: &S,
    section: &Section,
    grid: &Grid,
    state: F,
    set: &BasinSettings,
) -> Result<Basins, Error>
where
    S: HybridSystem + Clone + Sync,
    F: Fn(f64, f64) -> Vec<f64> + Sync,
{
    if grid.nu == 0 || grid.nw == 0 || set.samples < 2 || set.box_size == 0 {
        return Err(Error::InvalidSetting {
            name: "grid size, samples or box size",
            value: (grid.nu.min(grid.nw).min(set.samples).min(set.box_size)) as f64,
        });
    }
    let n = grid.nu * grid.nw;
    let found: Vec<Option<Attractor>> = (0..n)
        .into_par_iter()
        .map(|k| {
            let (u, w) = grid.point(k);
            attractor_of(system, section, &state(u, w), set)
        })
        .collect::<Result<_, _>>()?;
    // Distinct attractors, in index order of first appearance.
    let mut list: Vec<Attractor> = Vec::new();
    let mut raw: Vec<Option<usize>> = Vec::with_capacity(n);
    for a in &found {
        raw.push(a.as_ref().map(|a| {
            match list.iter().position(|b| {
                b.period == a.period
                    && b.points
                        .iter()
                        .any(|q| dist(q, &a.points[0]) <= set.match_tol)
            }) {
                Some(i) => i,
                None => {
                    list.push(a.clone());
                    list.len() - 1
                }
            }
        }));
    }
    // Canonical order.
    let mut order: Vec<usize> = (0..list.len()).collect();
    order.sort_by(|&a, &b| {
        list[a]
            .period
            .cmp(&list[b].period)
            .then(lex(&list[a].points[0], &list[b].points[0]))
    });
    let mut relabel = vec![0; list.len()];
    for (new, &old) in order.iter().enumerate() {
        relabel[old] = new;
    }
    let attractors: Vec<Attractor> = order.iter().map(|&i| list[i].clone()).collect();
    let labels: Vec<Option<usize>> = raw.iter().map(|l| l.map(|l| relabel[l])).collect();
    let na = attractors.len();
    let mut counts = vec![0usize; na + 1];
    for l in &labels {
        counts[l.unwrap_or(na)] += 1;
    }
    let fractions = counts[..na].iter().map(|&c| c as f64 / n as f64).collect();
    let unresolved = counts[na] as f64 / n as f64;
    let (entropy, boundary_entropy) = basin_entropy(&labels, grid.nu, grid.nw, set.box_size);
    Ok(Basins {
        labels,
        attractors,
        fractions,
        unresolved,
        entropy,
        boundary_entropy,
    })
}

/// The centre of cell `i` of `n` equal cells over `range`: `lo + (hi - lo) (i + 1/2) / n`.
pub fn cell_centre(range: (f64, f64), n: usize, i: usize) -> f64 {
    range.0 + (range.1 - range.0) * (i as f64 + 0.5) / n as f64
}

/// The basin entropy `S_b` and boundary basin entropy `S_bb` (module docs) of `labels`
/// (row-major, `ny` rows of `nx`) over the complete boxes of `b x b` cells. Any label
/// type: every distinct value is one basin, so an "unresolved" value (`None`, `-1`)
/// counts as one more label. Zero without complete boxes; NaN for `b = 0`.
pub fn basin_entropy<L: PartialEq + Copy>(
    labels: &[L],
    nx: usize,
    ny: usize,
    b: usize,
) -> (f64, f64) {
    let (mut sum, mut boxes, mut sum_b, mut boxes_b) = (0.0, 0usize, 0.0, 0usize);
    if b == 0 {
        return (f64::NAN, f64::NAN);
    }
    for br in 0..ny / b {
        for bc in 0..nx / b {
            let mut seen: Vec<(L, usize)> = Vec::new();
            for r in 0..b {
                for q in 0..b {
                    let l = labels[(br * b + r) * nx + bc * b + q];
                    match seen.iter_mut().find(|(m, _)| *m == l) {
                        Some(e) => e.1 += 1,
                        None => seen.push((l, 1)),
                    }
                }
            }
            let tot = (b * b) as f64;
            let s: f64 = seen
                .iter()
                .map(|&(_, v)| {
                    let p = v as f64 / tot;
                    -p * p.ln()
                })
                .sum();
            sum += s;
            boxes += 1;
            if seen.len() > 1 {
                sum_b += s;
                boxes_b += 1;
            }
        }
    }
    (
        if boxes > 0 { sum / boxes as f64 } else { 0.0 },
        if boxes_b > 0 {
            sum_b / boxes_b as f64
        } else {
            0.0
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basin_entropy_of_known_grids() {
        // One label: no uncertainty.
        assert_eq!(basin_entropy(&[3i64; 100], 10, 10, 5), (0.0, 0.0));
        // A checkerboard in boxes of 2 x 2: every box holds two labels half and half.
        let cb: Vec<i64> = (0..64).map(|k| ((k / 8 + k % 8) % 2) as i64).collect();
        let (s, sb) = basin_entropy(&cb, 8, 8, 2);
        assert!((s - 2f64.ln()).abs() < 1e-15 && (sb - 2f64.ln()).abs() < 1e-15);
        // Two halves split between box columns: no box on the boundary.
        let halves: Vec<i64> = (0..100).map(|k| i64::from(k % 10 >= 5)).collect();
        assert_eq!(basin_entropy(&halves, 10, 10, 5), (0.0, 0.0));
        // Unresolved cells are one more label: a box with 1/4 of each of four labels,
        // as `i64` with -1 and as `Option` with `None`.
        let four: Vec<i64> = (0..16)
            .map(|k| [-1, 0, 1, 2][(k / 4 / 2) * 2 + (k % 4) / 2])
            .collect();
        let (s, sb) = basin_entropy(&four, 4, 4, 4);
        assert!((s - 4f64.ln()).abs() < 1e-15 && (sb - 4f64.ln()).abs() < 1e-15);
        let opt: Vec<Option<usize>> = four.iter().map(|&l| usize::try_from(l).ok()).collect();
        assert_eq!(basin_entropy(&opt, 4, 4, 4), (s, sb));
        // Two of four boxes on a boundary (one label split 3:1 in each): S_bb is their
        // mean, S_b the mean over all four boxes; the incomplete last row and column
        // are left out.
        let mut l = vec![0i64; 25];
        l[0] = 1; // box (0, 0)
        l[3] = 1; // box (0, 1)
        l[4] = 2; // column 4: outside every complete box
        l[20] = 3; // row 4: likewise
        let (s, sb) = basin_entropy(&l, 5, 5, 2);
        let h = -(0.25f64 * 0.25f64.ln() + 0.75 * 0.75f64.ln());
        assert!(
            (sb - h).abs() < 1e-15 && (s - h / 2.0).abs() < 1e-15,
            "{s} {sb}"
        );
        assert!(basin_entropy(&l, 5, 5, 0).0.is_nan());
    }

    #[test]
    fn cell_centres_are_at_the_middle_of_equal_cells() {
        assert_eq!(cell_centre((-1.0, 3.0), 4, 0), -0.5);
        assert_eq!(cell_centre((-1.0, 3.0), 4, 3), 2.5);
        let g = Grid {
            u: (0.0, 2.0),
            w: (-1.0, 1.0),
            nu: 2,
            nw: 4,
        };
        // k = row * nu + col.
        assert_eq!(g.point(5), (1.5, 0.25));
    }
}
