//! Attractor identification: the cycle of a run's section points, whether a tail is
//! still converging, whether two runs are on the same attractor, and the labels,
//! fractions and entropies of the runs of a grid (see the [module docs](super)).

use std::cmp::Ordering;

use poincare::PeriodSettings;

use super::{AttractorCriteria, Endpoint, GridSpec};

pub(super) fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

pub(super) fn lex(a: &[f64], b: &[f64]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        match x.total_cmp(y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

/// The mean of the points, summed in order (empty with no points).
fn centroid(points: &[Vec<f64>]) -> Vec<f64> {
    let mut m = vec![0.0; points.first().map_or(0, Vec::len)];
    for p in points {
        for (a, v) in m.iter_mut().zip(p) {
            *a += v / points.len() as f64;
        }
    }
    m
}

/// Mean distance of each point to its nearest other point (0 with fewer than 2).
pub(super) fn spread(a: &[Vec<f64>]) -> f64 {
    if a.len() < 2 {
        return 0.0;
    }
    (0..a.len())
        .map(|i| {
            (0..a.len())
                .filter(|&j| j != i)
                .map(|j| dist(&a[i], &a[j]))
                .fold(f64::INFINITY, f64::min)
        })
        .sum::<f64>()
        / a.len() as f64
}

/// The cycle of the section points, if their tail repeats (see the module docs).
pub fn cycle(points: &[Vec<f64>], c: &AttractorCriteria) -> Option<usize> {
    let need = 2 * (c.repeats + 1);
    if points.len() < need {
        return None;
    }
    let set = PeriodSettings {
        k_max: c.max_period,
        tol: c.cycle_tol,
        repeats: c.repeats,
        ..PeriodSettings::default()
    };
    let from = points.len().saturating_sub((c.repeats + 1) * c.max_period);
    poincare::detect_period(&points[from..], &set)
        .ok()
        .flatten()
        .map(|p| p.k)
}

/// The least divisor `d` of the cycle's length `k` under which the cycle repeats within
/// `tol` (max norm): a slowly spiralling approach to a fixed point can pass the cycle test
/// first at a multiple of the true period.
pub fn least_period(cyc: &[Vec<f64>], tol: f64) -> usize {
    let k = cyc.len();
    (1..k)
        .filter(|&d| k.is_multiple_of(d))
        .find(|&d| (0..k).all(|j| dist(&cyc[(j + d) % k], &cyc[j]) <= tol))
        .unwrap_or(k)
}

/// Whether a tail of section points is still converging onto a cycle. Cut into blocks
/// of `b = k_max` returns, either
///
/// * onto a fixed point: with `A_b = max_{p in block b} |p - mean_b|` (max norm) the
///   block's amplitude, the last block's is below `0.8` times the first's (at least
///   three blocks); or
/// * onto a `k`-cycle (`k <= k_max`): with `E_b(k) = max_{p_i in block b} |p_i - p_{i-k}|`
///   the block's defect, the last block's is below `0.8` times the first's and below
///   `0.05` times the amplitude of the whole tail (nearly closed already; at least two
///   blocks after the first `k_max` returns);
///
/// an approach that is still shrinking, not the steady scatter of a chaotic or
/// quasi-periodic tail (whose defects are of the size of the set for every `k`).
pub fn converging(points: &[Vec<f64>], c: &AttractorCriteria) -> bool {
    converging_to_point(points, c) || converging_to_cycle(points, c)
}

fn converging_to_cycle(points: &[Vec<f64>], c: &AttractorCriteria) -> bool {
    let b = c.max_period.max(2);
    let n = points.len();
    // Blocks after the first `k_max` points (each point needs its predecessor k back).
    let nb = n.saturating_sub(b) / b;
    if nb < 2 {
        return false;
    }
    let mean = centroid(points);
    let size = points.iter().map(|p| dist(p, &mean)).fold(0.0f64, f64::max);
    let defect = |k: usize, from: usize| {
        (from..from + b)
            .map(|i| dist(&points[i], &points[i - k]))
            .fold(0.0f64, f64::max)
    };
    (1..=c.max_period).any(|k| {
        let first = defect(k, n - nb * b);
        let last = defect(k, n - b);
        last < 0.8 * first && last < 0.05 * size
    })
}

fn converging_to_point(points: &[Vec<f64>], c: &AttractorCriteria) -> bool {
    let b = c.max_period.max(2);
    let nb = points.len() / b;
    if nb < 3 {
        return false;
    }
    let amp = |blk: &[Vec<f64>]| {
        let m = centroid(blk);
        blk.iter().map(|p| dist(p, &m)).fold(0.0f64, f64::max)
    };
    let n = points.len();
    let first = amp(&points[n - nb * b..n - (nb - 1) * b]);
    let last = amp(&points[n - b..]);
    last < 0.8 * first
}

/// Whether two resolved endpoints are on the same attractor (see the module docs).
pub fn same_attractor(a: &Endpoint, b: &Endpoint, c: &AttractorCriteria) -> bool {
    if a.touches() != b.touches() {
        return false;
    }
    let s = a.mean_speed.abs().max(b.mean_speed.abs()).max(0.1);
    if (a.mean_speed - b.mean_speed).abs() > c.speed_tol * s {
        return false;
    }
    if a.touches() {
        let (na, nb) = (a.impacts_per_revolution, b.impacts_per_revolution);
        if (na - nb).abs() > IMPACT_TOL * na.max(nb) {
            return false;
        }
    }
    match (a.points.is_empty(), b.points.is_empty()) {
        (true, true) => true,
        (false, false) if a.period > 0 && b.period > 0 => {
            a.period == b.period
                && a.points
                    .iter()
                    .any(|q| dist(q, &b.points[0]) <= c.match_tol)
        }
        (false, false) => within_box(a, b, c.match_tol) && within_box(b, a, c.match_tol),
        _ => false,
    }
}

/// Relative tolerance on the impacts per revolution of two impacting attractors.
pub const IMPACT_TOL: f64 = 0.25;

/// Whether the centroid of `a`'s section points lies in the box of `b`'s, widened by
/// `tol` on every side.
fn within_box(a: &Endpoint, b: &Endpoint, tol: f64) -> bool {
    let m = centroid(&a.points);
    (0..m.len()).all(|i| {
        let lo = b.points.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = b
            .points
            .iter()
            .map(|p| p[i])
            .fold(f64::NEG_INFINITY, f64::max);
        m[i] >= lo - tol && m[i] <= hi + tol
    })
}

/// Basins on one grid.
#[derive(Clone, Debug)]
pub struct Basins {
    /// The grid.
    pub grid: GridSpec,
    /// Every run, in grid index order (`row * nx + col`).
    pub endpoints: Vec<Endpoint>,
    /// The attractor of each run, in grid index order: its index in `attractors`, or
    /// `-1` where the run was unresolved or failed.
    pub labels: Vec<i64>,
    /// The attractors (each the first run found on it), in canonical order: by mean
    /// speed, then by the least section point, whatever the order the runs completed in.
    pub attractors: Vec<Endpoint>,
    /// Number of cells in each attractor's basin.
    pub counts: Vec<usize>,
    /// Fraction `N_i / N` of the grid in each attractor's basin (unresolved cells
    /// count in `N`).
    pub fractions: Vec<f64>,
    /// Fraction of unresolved or failed cells.
    pub unresolved: f64,
    /// Basin entropy `S_b` over the boxes of `box_size^2` cells (see the module docs).
    pub entropy: f64,
    /// Boundary basin entropy `S_bb`: the mean over the boxes with more than one
    /// label only.
    pub boundary_entropy: f64,
}

/// Labels, fractions and entropies of runs on `grid` (see the module docs).
pub fn classify(grid: &GridSpec, endpoints: Vec<Endpoint>, c: &AttractorCriteria) -> Basins {
    let n = endpoints.len();
    let mut reps: Vec<usize> = Vec::new();
    let mut raw: Vec<Option<usize>> = Vec::with_capacity(n);
    for (k, e) in endpoints.iter().enumerate() {
        if !e.status.resolved() {
            raw.push(None);
            continue;
        }
        match reps
            .iter()
            .position(|&r| same_attractor(&endpoints[r], e, c))
        {
            Some(i) => raw.push(Some(i)),
            None => {
                reps.push(k);
                raw.push(Some(reps.len() - 1));
            }
        }
    }
    let mut order: Vec<usize> = (0..reps.len()).collect();
    order.sort_by(|&a, &b| {
        let (ea, eb) = (&endpoints[reps[a]], &endpoints[reps[b]]);
        ea.mean_speed.total_cmp(&eb.mean_speed).then_with(|| {
            match (ea.points.first(), eb.points.first()) {
                (Some(p), Some(q)) => lex(p, q),
                _ => Ordering::Equal,
            }
        })
    });
    let mut relabel = vec![0usize; reps.len()];
    for (new, &old) in order.iter().enumerate() {
        relabel[old] = new;
    }
    let labels: Vec<i64> = raw
        .iter()
        .map(|l| l.map_or(-1, |l| relabel[l] as i64))
        .collect();
    let attractors: Vec<Endpoint> = order.iter().map(|&i| endpoints[reps[i]].clone()).collect();
    let na = attractors.len();
    let mut counts = vec![0usize; na];
    let mut unresolved = 0usize;
    for &l in &labels {
        if l >= 0 {
            counts[l as usize] += 1;
        } else {
            unresolved += 1;
        }
    }
    let fractions = counts.iter().map(|&k| k as f64 / n.max(1) as f64).collect();
    let (entropy, boundary_entropy) =
        continuation::basins::basin_entropy(&labels, grid.nx, grid.ny, c.box_size);
    Basins {
        grid: grid.clone(),
        endpoints,
        labels,
        attractors,
        counts,
        fractions,
        unresolved: unresolved as f64 / n.max(1) as f64,
        entropy,
        boundary_entropy,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A period-2 cycle `a, b, a, b, ...` with a perturbation `eps q^m`.
    fn approach(eps: f64, q: f64, n: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|m| {
                let base = if m % 2 == 0 { 1.0 } else { -1.0 };
                let e = eps * q.powi(m as i32);
                vec![base + e, 0.5 * base - e, 0.0, 0.2, 2.4]
            })
            .collect()
    }

    #[test]
    fn an_approach_to_a_two_cycle_is_converging_a_closed_cycle_or_chaos_is_not() {
        let c = AttractorCriteria::default();
        // Contracting by 0.9 per return: still shrinking after 24 returns.
        assert!(converging(&approach(0.01, 0.9, 24), &c));
        // Closed: nothing left to wait for.
        assert!(!converging(&approach(0.0, 0.9, 24), &c));
        // Not contracting (a neutral, quasi-periodic-like drift of constant size).
        assert!(!converging(&approach(0.01, 1.0, 24), &c));
        // The logistic map at r = 4 (chaotic), embedded in the first coordinate: its
        // defects are of the size of the set for every k.
        let mut x = 0.3;
        let chaos: Vec<Vec<f64>> = (0..24)
            .map(|_| {
                x = 4.0 * x * (1.0 - x);
                vec![x, 0.0, 0.0, 0.0, 2.4]
            })
            .collect();
        assert!(!converging(&chaos, &c));
    }
}
