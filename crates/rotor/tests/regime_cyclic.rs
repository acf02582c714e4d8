//! The regime of a bearing whose state has cyclic coordinates: the turning race's angle
//! `psi` enters neither the field nor an event (and its speed `psi'` neither while the
//! race is free of the disk), so it drifts on the section and carries zero exponents of
//! its own. The oracle is the pins bearing at the same torque: its periodic regime, of
//! the same period, is the race's (the free whirl below the pins' gap; the disk rolling
//! on the race at a steady speed).

use std::path::Path;

use model::Params;
use model::params::Value;
use model::state::ROTOR_DIM;
use poincare::Regime;
use rotor::regime::{RegimeSettings, analyse};

fn calibrated() -> Params {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/calibrated.toml");
    Params::from_toml_file(&path).unwrap()
}

fn regime(r: f64, race: bool) -> rotor::regime::RegimeReport {
    let mut p = calibrated();
    p.torque_ratio = r;
    if race {
        p.set("bearing", Value::Text("turning_race".into()))
            .unwrap();
    }
    analyse(&p, &RegimeSettings::default()).unwrap()
}

/// At T/Ta = 1 the disk never reaches a pin or the ring: the race stays at rest, `psi`
/// and `psi'` both cyclic; at T/Ta = 6.8 the disk rolls on the race, `psi'` is tied to
/// the disk's speed and only `psi` is cyclic.
#[test]
fn the_turning_race_has_the_period_of_the_pins_at_a_periodic_torque() {
    for (r, cyclic) in [
        (1.0, vec![ROTOR_DIM, ROTOR_DIM + 1]),
        (6.8, vec![ROTOR_DIM]),
    ] {
        let pins = regime(r, false);
        assert_eq!(
            pins.classification.regime,
            Regime::Periodic(1),
            "pins, T/Ta = {r}"
        );
        assert!(
            pins.cyclic.is_empty(),
            "pins, T/Ta = {r}: {:?}",
            pins.cyclic
        );
        let race = regime(r, true);
        assert_eq!(race.cyclic, cyclic, "race, T/Ta = {r}");
        assert_eq!(
            race.classification.regime,
            Regime::Periodic(1),
            "race, T/Ta = {r}: {:?}",
            race.classification
        );
    }
}
