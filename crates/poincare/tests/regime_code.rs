//! The regime's stored code and its name: the one mapping datasets use, against the
//! table of the datasets' `regime` attribute (`-1=failed,0=undetermined,1=periodic,
//! 2=quasi_periodic,3=chaotic`, the period beside it), and a round trip over every
//! regime.

use poincare::Regime;
use proptest::prelude::*;

fn regime() -> impl Strategy<Value = Regime> {
    prop_oneof![
        (0..=i64::MAX as usize).prop_map(Regime::Periodic),
        Just(Regime::QuasiPeriodic),
        Just(Regime::Chaotic),
        Just(Regime::Undetermined),
    ]
}

#[test]
fn codes_and_names_are_the_datasets_table() {
    let table = [
        (Regime::Undetermined, (0, 0), "undetermined"),
        (Regime::Periodic(1), (1, 1), "periodic(1)"),
        (Regime::Periodic(7), (1, 7), "periodic(7)"),
        (Regime::QuasiPeriodic, (2, 0), "quasi-periodic"),
        (Regime::Chaotic, (3, 0), "chaotic"),
    ];
    for (r, code, name) in table {
        assert_eq!(r.code(), code, "{r:?}");
        assert_eq!(Regime::from_code(code.0, code.1), Some(r), "{code:?}");
        assert_eq!(r.to_string(), name, "{r:?}");
    }
    // -1 is "analysis failed", no regime; neither is a period beside a code that has
    // none, nor a negative period.
    for (c, p) in [
        (-1, 0),
        (4, 0),
        (0, 1),
        (2, 3),
        (3, -1),
        (1, -2),
        (i64::MIN, 0),
    ] {
        assert_eq!(Regime::from_code(c, p), None, "({c}, {p})");
    }
}

proptest! {
    #[test]
    fn code_round_trips(r in regime()) {
        let (c, p) = r.code();
        prop_assert_eq!(Regime::from_code(c, p), Some(r));
    }

    #[test]
    fn from_code_is_a_left_inverse(c in -2i64..6, p in prop_oneof![-3i64..10, any::<i64>()]) {
        if let Some(r) = Regime::from_code(c, p) {
            prop_assert_eq!(r.code(), (c, p));
        }
    }

    #[test]
    fn names_are_distinct(a in regime(), b in regime()) {
        prop_assert_eq!(a == b, a.to_string() == b.to_string());
    }
}
