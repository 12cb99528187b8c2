//! `charging::hold`: the gun current that holds a commanded potential against the
//! environment current, the kind each direction needs, the limit and the trapped beam,
//! each case worked by hand; `HoldingGunSettings` builds the guns its kind names.

use cdock_core::charging::{GunHold, HoldingGunChoice, HoldingGunSettings, HoldingGuns, hold};
use cdock_core::thruster::GunKind;

/// 30 keV, 3 mA guns (the defaults) of the kinds given.
fn guns(kinds: &[GunKind]) -> HoldingGuns {
    HoldingGuns::try_new(kinds, 30e3, 3e-3).unwrap()
}

#[test]
fn the_guns_cancel_the_environment_current_within_their_kind_and_limit() {
    let e = guns(&[GunKind::Electron]);
    let i = guns(&[GunKind::Ion]);
    let both = guns(&[GunKind::Electron, GunKind::Ion]);
    let none = HoldingGuns::default();
    let cases = [
        // (guns, V, I_env, emitted, into the craft, short)
        // Electrons arrive (-40 uA): the electron gun emits 40 uA, which raises it back.
        (e, 20e3, -40e-6, 40e-6, 40e-6, false),
        (both, 20e3, -40e-6, 40e-6, 40e-6, false),
        // Ions and photoelectrons raise it (+5 uA): only an ion gun lowers it.
        (e, -20e3, 5e-6, 0.0, 0.0, true),
        (i, -20e3, 5e-6, 5e-6, -5e-6, false),
        (both, -20e3, 5e-6, 5e-6, -5e-6, false),
        // Beyond the 3 mA limit: the gun runs at it.
        (both, 0.0, -5e-3, 3e-3, 3e-3, true),
        // An electron beam cannot leave a craft at +30 kV or more (E_g = 30 keV).
        (both, 30e3, -40e-6, 0.0, 0.0, true),
        // An ion beam cannot leave a craft at -30 kV or below.
        (both, -31e3, 5e-6, 0.0, 0.0, true),
        // No gun.
        (none, 0.0, -1e-6, 0.0, 0.0, true),
        // Nothing to hold: never short.
        (none, 0.0, 0.0, 0.0, 0.0, false),
    ];
    for (g, v, i_env, emitted, into, short) in cases {
        let h = hold(&g, v, i_env).unwrap();
        assert_eq!(
            h,
            GunHold {
                required_a: -i_env,
                emitted_a: emitted,
                into_craft_a: into,
                power_w: emitted * 30e3,
                short,
            },
            "{g:?} at {v} V against {i_env} A"
        );
        // When they hold, the craft's total current at V is zero.
        if !short {
            assert_eq!(i_env + h.into_craft_a, 0.0);
        }
    }
}

#[test]
fn the_settings_build_the_guns_of_their_kind() {
    let kinds = |kind| {
        let g = HoldingGunSettings {
            kind,
            ..HoldingGunSettings::default()
        }
        .guns()
        .unwrap();
        (
            g.electron
                .map(|x| (x.kind(), x.beam_energy_ev(), x.current_max_a())),
            g.ion.map(|x| x.kind()),
        )
    };
    assert_eq!(
        HoldingGunSettings::default().kind,
        HoldingGunChoice::Bipolar
    );
    assert_eq!(
        kinds(HoldingGunChoice::Bipolar),
        (Some((GunKind::Electron, 30e3, 3e-3)), Some(GunKind::Ion))
    );
    assert_eq!(kinds(HoldingGunChoice::Electron).1, None);
    assert_eq!(kinds(HoldingGunChoice::Ion).0, None);
    assert_eq!(kinds(HoldingGunChoice::None), (None, None));
}

#[test]
fn non_finite_input_is_a_typed_error() {
    let g = guns(&[GunKind::Electron]);
    for (v, i) in [(f64::NAN, 0.0), (0.0, f64::INFINITY)] {
        let err = hold(&g, v, i).unwrap_err();
        assert!(err.to_string().contains("finite"), "{err}");
    }
}
