//! Period detection and rotation numbers on a sequence of section points `p_0, p_1, ...`.
//!
//! A sequence is periodic with period `k` (within `tol`) when, over the last
//! `repeats * k` points,
//!
//! ```text
//!     max_i  |p_{i+k} - p_i|_inf / max(1, |p|_inf)  <=  tol,
//! ```
//!
//! (angle coordinates compared modulo `2 pi`), and the detected period is the smallest
//! such `k <= k_max`. The rotation number of an angle variable `theta` on the section
//! is its mean advance per return, in turns,
//!
//! ```text
//!     rho = (theta_{N-1} - theta_0) / (2 pi (N - 1))          (theta unwrapped),
//! ```
//!
//! and the winding number of a 2D projection `(a, b)` around a centre `(a0, b0)` is the
//! same for `theta_k = atan2(b_k - b0, a_k - a0)`, each increment wrapped into
//! `(-pi, pi]`.

use std::f64::consts::PI;

use crate::error::Error;
use crate::section::wrap_difference;

/// Settings of [`detect_period`].
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodSettings {
    /// Largest period looked for (default `32`).
    pub k_max: usize,
    /// Relative tolerance of the comparison (default `1e-6`).
    pub tol: f64,
    /// Number of whole periods that must repeat (default `4`): the test looks at the
    /// last `repeats * k` points against their images `k` returns later.
    pub repeats: usize,
    /// Coordinates compared; `None` (default) compares all.
    pub coordinates: Option<Vec<usize>>,
    /// Coordinates compared modulo `2 pi` (e.g. the rotor angle when the section is not
    /// the angle section itself). Default none.
    pub angles: Vec<usize>,
}

impl Default for PeriodSettings {
    fn default() -> Self {
        PeriodSettings {
            k_max: 32,
            tol: 1e-6,
            repeats: 4,
            coordinates: None,
            angles: Vec::new(),
        }
    }
}

/// A detected period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Period {
    /// The smallest period `k` that passed.
    pub k: usize,
    /// The largest scaled mismatch `|p_{i+k} - p_i| / scale` found for it.
    pub mismatch: f64,
}

fn check_points<P: AsRef<[f64]>>(points: &[P]) -> Result<usize, Error> {
    let dim = points.first().map(|p| p.as_ref().len()).unwrap_or(0);
    for (index, p) in points.iter().enumerate() {
        let p = p.as_ref();
        if p.len() != dim {
            return Err(Error::PointLength {
                index,
                expected: dim,
                got: p.len(),
            });
        }
        if let Some(&value) = p.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFiniteSample { index, value });
        }
    }
    Ok(dim)
}

/// [`check_points`] on a series of at least two returns (the rotation and winding
/// numbers), `what` naming the quantity for the error.
fn check_returns<P: AsRef<[f64]>>(points: &[P], what: &'static str) -> Result<usize, Error> {
    if points.len() < 2 {
        return Err(Error::SeriesTooShort {
            len: points.len(),
            min: 2,
            what,
        });
    }
    check_points(points)
}

/// The smallest period `k <= k_max` of the tail of `points` (see the module docs), or
/// `None` when no period up to `k_max` repeats within the tolerance.
///
/// Periods longer than `points.len() / (repeats + 1)` cannot be tested and are not
/// reported; fewer than `2 (repeats + 1)` points is an error.
pub fn detect_period<P: AsRef<[f64]>>(
    points: &[P],
    settings: &PeriodSettings,
) -> Result<Option<Period>, Error> {
    if settings.repeats == 0 {
        return Err(Error::InvalidSetting {
            name: "repeats",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    if !(settings.tol > 0.0 && settings.tol.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "tol",
            value: settings.tol,
            reason: "must be positive and finite",
        });
    }
    let need = 2 * (settings.repeats + 1);
    if points.len() < need {
        return Err(Error::SeriesTooShort {
            len: points.len(),
            min: need,
            what: "period detection",
        });
    }
    let dim = check_points(points)?;
    let coords: Vec<usize> = match &settings.coordinates {
        Some(c) => c.clone(),
        None => (0..dim).collect(),
    };
    for &i in coords.iter().chain(&settings.angles) {
        if i >= dim {
            return Err(Error::IndexOutOfRange {
                name: "compared coordinate",
                index: i,
                dim,
            });
        }
    }
    let n = points.len();
    let k_top = settings.k_max.min(n / (settings.repeats + 1));
    for k in 1..=k_top {
        let w = settings.repeats * k;
        let start = n - k - w;
        let mut worst = 0.0f64;
        let mut ok = true;
        'pts: for i in start..n - k {
            let (a, b) = (points[i].as_ref(), points[i + k].as_ref());
            let scale = coords
                .iter()
                .map(|&c| {
                    if settings.angles.contains(&c) {
                        PI
                    } else {
                        a[c].abs().max(b[c].abs())
                    }
                })
                .fold(1.0, f64::max);
            for &c in &coords {
                let d = if settings.angles.contains(&c) {
                    wrap_difference(b[c] - a[c])
                } else {
                    b[c] - a[c]
                };
                let e = d.abs() / scale;
                worst = worst.max(e);
                if e > settings.tol {
                    ok = false;
                    break 'pts;
                }
            }
        }
        if ok {
            return Ok(Some(Period { k, mismatch: worst }));
        }
    }
    Ok(None)
}

/// Mean advance per return of the (unwrapped) angle `points[k][index]`, in turns.
pub fn rotation_number<P: AsRef<[f64]>>(points: &[P], index: usize) -> Result<f64, Error> {
    let dim = check_returns(points, "a rotation number")?;
    if index >= dim {
        return Err(Error::IndexOutOfRange {
            name: "rotation angle",
            index,
            dim,
        });
    }
    let n = points.len();
    let first = points[0].as_ref()[index];
    let last = points[n - 1].as_ref()[index];
    Ok((last - first) / (2.0 * PI * (n - 1) as f64))
}

/// Mean winding per return, in turns, of the projection `(points[k][i], points[k][j])`
/// around `centre`.
pub fn winding_number<P: AsRef<[f64]>>(
    points: &[P],
    i: usize,
    j: usize,
    centre: (f64, f64),
) -> Result<f64, Error> {
    let dim = check_returns(points, "a winding number")?;
    for idx in [i, j] {
        if idx >= dim {
            return Err(Error::IndexOutOfRange {
                name: "winding projection",
                index: idx,
                dim,
            });
        }
    }
    let angle = |p: &[f64]| (p[j] - centre.1).atan2(p[i] - centre.0);
    let total: f64 = points
        .windows(2)
        .map(|w| wrap_difference(angle(w[1].as_ref()) - angle(w[0].as_ref())))
        .sum();
    Ok(total / (2.0 * PI * (points.len() - 1) as f64))
}
