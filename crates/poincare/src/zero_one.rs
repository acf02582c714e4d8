//! The 0-1 test for chaos (Gottwald and Melbourne, SIAM J. Appl. Dyn. Syst. 8 (2009)
//! 129-145: the modified mean-square displacement with the correlation method).
//!
//! For an observable `phi(j)`, `j = 1..N`, and a frequency `c in (pi/5, 4 pi/5)`:
//!
//! ```text
//!     p_c(n) = sum_{j=1}^{n} phi(j) cos(j c),       q_c(n) = sum_{j=1}^{n} phi(j) sin(j c),
//!     M_c(n) = 1/(N - n) sum_{j=1}^{N-n} [ (p_c(j+n) - p_c(j))^2 + (q_c(j+n) - q_c(j))^2 ],
//!     D_c(n) = M_c(n) - (E phi)^2 (1 - cos(n c)) / (1 - cos c),        n = 1..n_cut,
//!     K_c    = corr(xi, D_c),  xi = (1, 2, ..., n_cut),               K = median_c K_c.
//! ```
//!
//! `K` is near 1 for chaotic and near 0 for regular (periodic or quasi-periodic)
//! dynamics. The subtracted oscillatory term removes the bounded oscillation that
//! dominates `M_c` at finite `N`. The frequencies are drawn uniformly from a seeded
//! generator; the median makes the result robust to the resonant `c` at which a regular
//! orbit's `p, q` grow linearly. The sampling time of a flow matters: heavy
//! oversampling makes a chaotic series look regular (sample at about the mean return
//! time, or use section points).

use std::f64::consts::PI;

use crate::error::Error;
use crate::rng::SplitMix64;

/// Settings of [`zero_one_test`].
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroOneSettings {
    /// Number of random frequencies `c` (default `100`).
    pub n_c: usize,
    /// Interval the frequencies are drawn from (default `(pi/5, 4 pi/5)`).
    pub c_range: (f64, f64),
    /// Largest lag `n_cut`; `None` (default) uses `N / 10`.
    pub n_cut: Option<usize>,
    /// Seed of the frequencies (default `2009`).
    pub seed: u64,
}

impl Default for ZeroOneSettings {
    fn default() -> Self {
        ZeroOneSettings {
            n_c: 100,
            c_range: (PI / 5.0, 4.0 * PI / 5.0),
            n_cut: None,
            seed: 2009,
        }
    }
}

/// The result of the 0-1 test.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroOneResult {
    /// The median `K` over the frequencies.
    pub k: f64,
    /// The frequencies used.
    pub c: Vec<f64>,
    /// `K_c` for each frequency.
    pub k_c: Vec<f64>,
    /// The largest lag used.
    pub n_cut: usize,
}

/// Shortest series accepted.
pub const MIN_SAMPLES: usize = 100;

/// Runs the 0-1 test on the scalar series `phi` (see the module docs).
pub fn zero_one_test(phi: &[f64], settings: &ZeroOneSettings) -> Result<ZeroOneResult, Error> {
    let n = phi.len();
    if n < MIN_SAMPLES {
        return Err(Error::SeriesTooShort {
            len: n,
            min: MIN_SAMPLES,
            what: "the 0-1 test",
        });
    }
    if let Some((index, &value)) = phi.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFiniteSample { index, value });
    }
    let (lo, hi) = settings.c_range;
    if !(lo > 0.0 && lo < hi && hi < PI) {
        return Err(Error::InvalidSetting {
            name: "c_range.0",
            value: lo,
            reason: "need 0 < c_lo < c_hi < pi",
        });
    }
    if settings.n_c == 0 {
        return Err(Error::InvalidSetting {
            name: "n_c",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    let n_cut = settings.n_cut.unwrap_or(n / 10);
    if n_cut < 3 || n_cut >= n / 2 {
        return Err(Error::InvalidSetting {
            name: "n_cut",
            value: n_cut as f64,
            reason: "must lie in 3..N/2",
        });
    }
    let mean = phi.iter().sum::<f64>() / n as f64;
    let scale = phi.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if phi
        .iter()
        .all(|v| (v - phi[0]).abs() <= 1e-14 * scale.max(1e-300))
    {
        return Err(Error::ConstantSeries { value: phi[0] });
    }
    let mut rng = SplitMix64::new(settings.seed);
    let cs: Vec<f64> = (0..settings.n_c).map(|_| rng.uniform(lo, hi)).collect();
    let mut p = vec![0.0; n + 1];
    let mut q = vec![0.0; n + 1];
    let mut d = vec![0.0; n_cut];
    // xi = 1..n_cut: mean and centred norm in closed form.
    let xi_mean = (n_cut as f64 + 1.0) / 2.0;
    let xi_ss: f64 = (1..=n_cut).map(|i| (i as f64 - xi_mean).powi(2)).sum();
    let k_c: Vec<f64> = cs
        .iter()
        .map(|&c| {
            for j in 1..=n {
                let (s, co) = (j as f64 * c).sin_cos();
                p[j] = p[j - 1] + phi[j - 1] * co;
                q[j] = q[j - 1] + phi[j - 1] * s;
            }
            for lag in 1..=n_cut {
                let m = n - lag;
                let mut acc = 0.0;
                for j in 1..=m {
                    let dp = p[j + lag] - p[j];
                    let dq = q[j + lag] - q[j];
                    acc += dp * dp + dq * dq;
                }
                let v_osc = mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos());
                d[lag - 1] = acc / m as f64 - v_osc;
            }
            let d_mean = d.iter().sum::<f64>() / n_cut as f64;
            let (mut sxy, mut syy) = (0.0, 0.0);
            for (i, v) in d.iter().enumerate() {
                let x = (i + 1) as f64 - xi_mean;
                let y = v - d_mean;
                sxy += x * y;
                syy += y * y;
            }
            if syy > 0.0 {
                sxy / (xi_ss * syy).sqrt()
            } else {
                0.0
            }
        })
        .collect();
    Ok(ZeroOneResult {
        k: median(&k_c),
        c: cs,
        k_c,
        n_cut,
    })
}

/// The median of a non-empty slice (NaNs sorted last).
pub(crate) fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len();
    if m % 2 == 1 {
        s[m / 2]
    } else {
        0.5 * (s[m / 2 - 1] + s[m / 2])
    }
}
