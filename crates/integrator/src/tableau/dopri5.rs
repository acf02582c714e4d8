//! Dormand–Prince 5(4) with its 4th-order continuous extension.
//!
//! Stages and update (Hairer–Nørsett–Wanner I, Table II.5.2):
//!
//! ```text
//!     k_i   = f(t + c_i h, x + h sum_{j<i} a_ij k_j),     i = 1..7,
//!     x_new = x + h sum_i b_i k_i          (b = a_7j: FSAL, k_7 = f(t + h, x_new)),
//!     e     = h sum_i (b_i - bhat_i) k_i   (embedded 4th-order error estimate).
//! ```
//!
//! Dense output (Hairer's `CONTD5`), with `s = (t - t_old)/h`:
//!
//! ```text
//!     x(s) = x_old + s (F0 + (1-s) (F1 + s (F2 + (1-s) F3))),
//!     F0 = x_new - x_old,  F1 = h k_1 - F0,  F2 = F0 - h k_7 - F1,  F3 = h sum_i d_i k_i.
//! ```
#![allow(clippy::excessive_precision)] // the published digits are kept verbatim

use super::{ErrorEstimate, Tableau};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

const A: [&[f64]; 7] = [
    &[],
    &[1.0 / 5.0],
    &[3.0 / 40.0, 9.0 / 40.0],
    &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
    &[
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ],
    &[
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
    &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// `b - bhat` over the 7 stages (the last one is the FSAL stage at `x_new`).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Coefficients `d_i` of the last dense-output term `F3`.
const D: [&[f64]; 1] = [&[
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
]];

/// The Dormand–Prince 5(4) tableau.
pub static DOPRI5: Tableau = TABLEAU;

/// The same as a constant, for code specialised to it at compile time.
pub(crate) const TABLEAU: Tableau = Tableau {
    name: "DOPRI5",
    order: 5,
    error_order: 5,
    c: &C,
    a: &A,
    n_main: 6,
    error: ErrorEstimate::Single(&E),
    dense_rows: &D,
};
