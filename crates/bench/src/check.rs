//! The SciPy peer's check values (`--emit-check`): `Rotor::field` of the baseline rotor at
//! `r = 14.45` at six fixed states, closed contacts slipping along `sgn(vt)` as the peer
//! has them ([`crate::rk4::modes_of`]), printed as the Python literal `CHECK` of
//! `peers/scipy_rotor.py`, whose `--check` compares its right-hand side with them.

use std::fmt::Write;

use anyhow::Result;
use model::{ContactMode, Rotor};

/// The check states: a label and the state `(u, u', v, v', phi, phi')`.
pub const STATES: [(&str, [f64; 6]); 6] = [
    ("rest", [0.0; 6]),
    ("free whirl", [1.3, -0.4, -0.7, 2.1, 0.9, 1.7]),
    ("pin 0, vt > 0", [2.95, 0.8, 0.3, 1.5, 2.0, 1.2]),
    ("pin 1, vt < 0", [0.2, 1.1, 2.98, -0.5, -1.0, -0.05]),
    ("pins 0 and 1", [3.1, -0.3, 3.1, 0.6, 0.4, 0.6]),
    ("pins 0, 3 and ring", [3.3, 0.9, -3.2, 1.4, 3.0, 2.2]),
];

/// The Python literal of the check values.
pub fn check_literal() -> Result<String> {
    let p = crate::baseline(crate::R_MAIN)?;
    let rotor = Rotor::from_params(&p);
    let nc = rotor.n_contacts();
    let fmt = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|a| format!("{a:?}")).collect();
        items.join(", ")
    };
    let mut out = format!("CHECK_R = {}\nCHECK = [\n", crate::R_MAIN);
    for (label, x) in STATES {
        let (mut modes, mut gaps) = (vec![ContactMode::Open; nc], vec![0.0; nc]);
        crate::rk4::modes_of(&rotor, &x, &mut modes, &mut gaps);
        let mut dx = [0.0; 6];
        rotor.field(&x, &modes, &mut dx);
        let (xs, dxs) = (fmt(&x), fmt(&dx));
        writeln!(
            out,
            "    (\"{label}\", [{xs}], [{dxs}]),  # modes {modes:?}"
        )?;
    }
    out.push(']');
    Ok(out)
}
