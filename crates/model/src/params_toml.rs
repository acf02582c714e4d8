//! A parameters file with a note on chosen keys: the TOML a study writes for a set it
//! produced (e.g. `calibrate`'s `calibrated.toml`, each fitted key marked).

use crate::params::{DriveKind, Params};

/// Every key of the rotor's parameters file for `p` (MODEL.md §4), one `key = value` line
/// each, in the order of `baseline.toml`, followed on the lines of the numeric keys by
/// `note(key)` (e.g. `"  # fitted"`; `""` for none). Optional values that are absent
/// (`rho`, `kw`, `mu_ring`) are left out (with a comment for `rho`); explicit pin angles
/// replace `n_pins` and `pin_angle0`. The bearing law's own keys, the `bearing` key and
/// the friction law are not written: a set that uses them does not read back to itself
/// (check with [`Params::from_toml_str`]).
pub fn annotated<'a>(p: &Params, note: impl Fn(&str) -> &'a str) -> String {
    let numbers = |s: &mut String, keys: &[&str]| {
        for k in keys {
            let v = p.get(k).unwrap_or(f64::NAN);
            s.push_str(&format!("{k} = {v:?}{}\n", note(k)));
        }
    };
    let mut s = String::new();
    numbers(&mut s, &["kappa", "zeta", "torque_ratio", "cq_hat"]);
    match p.rho {
        Some(rho) => s.push_str(&format!("rho = {rho:?}\n")),
        None => s.push_str("# rho: default sqrt(2)/kappa (uniform disk)\n"),
    }
    let drive = match p.drive {
        DriveKind::QuadraticDrag => "quadratic",
        DriveKind::Linear => "linear",
    };
    s.push_str(&format!(
        "drive = \"{drive}\"\nmotor_slope = {:?}\n",
        p.motor_slope
    ));
    numbers(&mut s, &["R0", "lp"]);
    match &p.pin_angles {
        Some(a) => s.push_str(&format!("pin_angles = {a:?}\n")),
        None => s.push_str(&format!(
            "n_pins = {}\npin_angle0 = {:?}\n",
            p.n_pins, p.pin_angle0
        )),
    }
    numbers(&mut s, &["kp", "mu"]);
    if let Some(kw) = p.kw {
        s.push_str(&format!("kw = {kw:?}\n"));
    }
    if let Some(m) = p.mu_ring {
        s.push_str(&format!("mu_ring = {m:?}\n"));
    }
    s.push_str(&format!("ring = {}\n", p.ring));
    let v0 = p.get("friction_v0").unwrap_or(f64::NAN);
    s.push_str(&format!("friction_v0 = {v0:?}\n"));
    for (k, v) in ["u0", "du0", "v0", "dv0", "phi0", "dphi0"]
        .iter()
        .zip(p.initial)
    {
        s.push_str(&format!("{k} = {v:?}\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A set with every optional value given reads back to itself, and the notes stand
    /// on the keys they were asked for only.
    #[test]
    fn an_annotated_file_reads_back_with_its_notes() {
        let sets = [
            Params::baseline(),
            Params {
                rho: Some(50.0),
                kw: Some(2000.0),
                mu_ring: Some(0.2),
                pin_angles: Some(vec![0.1, 2.0, 4.0]),
                drive: DriveKind::Linear,
                motor_slope: 0.5,
                ring: false,
                initial: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                ..Params::baseline()
            },
        ];
        for p in sets {
            let text = annotated(&p, |k| if k == "kp" { "  # fitted" } else { "" });
            assert_eq!(
                Params::from_toml_str(&text, "annotated").unwrap(),
                p,
                "{text}"
            );
            let noted: Vec<&str> = text.lines().filter(|l| l.contains('#')).collect();
            let kp = format!("kp = {:?}  # fitted", p.kp);
            let expected: Vec<&str> = if p.rho.is_none() {
                vec!["# rho: default sqrt(2)/kappa (uniform disk)", &kp]
            } else {
                vec![&kp]
            };
            assert_eq!(noted, expected);
        }
    }
}
