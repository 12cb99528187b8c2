//! `charging::hold`: the gun current that holds a commanded potential against the
//! environment current, its kind's sign, its limit and the trapped beam, each case worked
//! by hand.

use cdock_core::charging::{GunHold, hold};
use cdock_core::thruster::{ChargeGun, GunKind};

fn gun(kind: GunKind) -> ChargeGun {
    // 30 keV, 3 mA (the defaults).
    ChargeGun::try_new(kind, 30e3, 3e-3).unwrap()
}

#[test]
fn the_gun_cancels_the_environment_current_within_its_kind_and_limit() {
    let (e, i) = (gun(GunKind::Electron), gun(GunKind::Ion));
    let cases = [
        // (gun, V, I_env, emitted, into the craft, short)
        // Electrons arrive (-40 uA): the electron gun emits 40 uA, which raises it back.
        (Some(e), 20e3, -40e-6, 40e-6, 40e-6, false),
        // Ions and photoelectrons raise it (+5 uA): only an ion gun lowers it.
        (Some(e), -20e3, 5e-6, 0.0, 0.0, true),
        (Some(i), -20e3, 5e-6, 5e-6, -5e-6, false),
        // Beyond the 3 mA limit: the gun runs at it.
        (Some(e), 0.0, -5e-3, 3e-3, 3e-3, true),
        // An electron beam cannot leave a craft at +30 kV or more (E_g = 30 keV).
        (Some(e), 30e3, -40e-6, 0.0, 0.0, true),
        // An ion beam cannot leave a craft at -30 kV or below.
        (Some(i), -31e3, 5e-6, 0.0, 0.0, true),
        // No gun.
        (None, 0.0, -1e-6, 0.0, 0.0, true),
        // Nothing to hold: never short.
        (None, 0.0, 0.0, 0.0, 0.0, false),
    ];
    for (g, v, i_env, emitted, into, short) in cases {
        let h = hold(g.as_ref(), v, i_env).unwrap();
        assert_eq!(
            h,
            GunHold {
                required_a: -i_env,
                emitted_a: emitted,
                into_craft_a: into,
                short,
            },
            "{g:?} at {v} V against {i_env} A"
        );
        // When it holds, the craft's total current at V is zero.
        if !short {
            assert_eq!(i_env + h.into_craft_a, 0.0);
        }
    }
}

#[test]
fn non_finite_input_is_a_typed_error() {
    let e = gun(GunKind::Electron);
    for (v, i) in [(f64::NAN, 0.0), (0.0, f64::INFINITY)] {
        let err = hold(Some(&e), v, i).unwrap_err();
        assert!(err.to_string().contains("finite"), "{err}");
    }
}
