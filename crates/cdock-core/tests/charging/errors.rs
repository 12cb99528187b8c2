//! Every bad input as a typed error, and the errors in the crate error.

use crate::common::*;

#[test]
fn bad_environment_parameters_are_typed_errors() {
    bad(
        MaxwellianPlasma::try_new(-1.0, 2.0, 1e6, 2.0),
        "electron density n_e",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 0.0, 1e6, 2.0),
        "electron temperature T_e",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 2.0, f64::NAN, 2.0),
        "ion density n_i",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 2.0, 1e6, -3.0),
        "ion temperature T_i",
    );
    bad(
        MaxwellianPlasma::try_new(1e6, 2.0, 1e6, 2.0)
            .unwrap()
            .with_ion_mass(0.0),
        "ion mass m_i",
    );
    bad(
        Photoemission::try_new(-1e-6, 2.0),
        "photoelectron current density j_ph",
    );
    bad(
        Photoemission::try_new(1e-6, f64::INFINITY),
        "photoelectron temperature T_ph",
    );
    bad(Surface::try_new(0.0, 0.0, 0.0), "surface area A");
    bad(Surface::try_new(10.0, 11.0, 1.0), "sunlit area A_sun");
    bad(Surface::try_new(10.0, 1.0, -1.0), "ram area A_ram");
    bad(Surface::sphere(-2.0), "sphere radius R");
    bad(Surface::sphere(1.0).unwrap().lit(1.5), "sunlit fraction");
    let plasma = MaxwellianPlasma::try_new(1e6, 2.0, 1e6, 2.0).unwrap();
    let photo = Photoemission::try_new(1e-6, 2.0).unwrap();
    let surface = Surface::sphere(1.0).unwrap();
    bad(
        MaxwellianCraft::try_new(plasma, photo, surface, -1.0),
        "ion flow speed",
    );
    bad(ElectronBeam::try_new(-1.0, 1e-6, 1.0), "beam energy E_EB");
    bad(ElectronBeam::try_new(1e3, -1e-6, 1.0), "beam current I_EB");
    bad(
        ElectronBeam::try_new(1e3, 1e-6, 1.2),
        "beam landing fraction alpha",
    );
    bad(
        ElectronBeam::try_new(1e3, 1e-6, 1.0)
            .unwrap()
            .with_turn_on_energy(0.0),
        "beam turn-on energy T_EB",
    );
    bad(time_constant_s(0.0, 1e-6), "capacitance C");
    bad(time_constant_s(1e-10, f64::NAN), "current slope");
    let craft = MaxwellianCraft::try_new(plasma, photo, surface, 0.0).unwrap();
    for (settings, name) in [
        (
            RootSettings {
                lo_v: 5.0,
                hi_v: 5.0,
                ..RootSettings::default()
            },
            "bracket upper end",
        ),
        (
            RootSettings {
                lo_v: f64::NAN,
                ..RootSettings::default()
            },
            "bracket lower end",
        ),
        (
            RootSettings {
                tol_v: 0.0,
                ..RootSettings::default()
            },
            "root tolerance",
        ),
        (
            RootSettings {
                max_iterations: 0,
                ..RootSettings::default()
            },
            "root iteration limit",
        ),
    ] {
        bad(floating_potential_v(&craft, &settings), name);
    }
    // The message names the value, unit and range.
    let msg = MaxwellianPlasma::try_new(-1.0, 2.0, 1e6, 2.0)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "electron density n_e = -1 m^-3 is out of range: must be >= 0"
    );
}

#[test]
fn bad_spectra_and_yields_are_typed_errors() {
    let e = [1.0, 10.0, 100.0];
    let f = [1.0, 2.0, 3.0];
    assert!(matches!(
        Spectrum::try_new(&e[..1], &f[..1], &f[..1]),
        Err(ChargingError::TooFewEnergies { len: 1 })
    ));
    let err = Spectrum::try_new(&[1.0, 10.0, 10.0], &f, &f).unwrap_err();
    assert!(
        matches!(err, ChargingError::EnergiesNotIncreasing { index: 2, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("energies_ev[2] = 10 eV"), "{err}");
    let err = Spectrum::try_new(&[0.0, 10.0, 100.0], &f, &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "energies_ev",
            index: 0,
            ..
        }
    ));
    let err = Spectrum::try_new(&e, &[1.0, -2.0, 3.0], &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "electron_flux",
            index: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("electron_flux[1] = -2"), "{err}");
    let err = Spectrum::try_new(&e, &f, &[1.0, f64::NAN, 3.0]).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "ion_flux",
            ..
        }
    ));
    let err = Spectrum::try_new(&e, &f[..2], &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::TableLength {
            name: "electron_flux",
            len: 2,
            expected: 3
        }
    ));
    let s = Spectrum::try_new(&e, &f, &f).unwrap();
    let err = Yields::try_new(&s, &f, &f, &[0.1, 0.2]).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::TableLength {
            name: "yield_backscatter",
            ..
        }
    ));
    let err = Yields::try_new(&s, &[0.0, -0.1, 0.0], &f, &f).unwrap_err();
    assert!(matches!(
        err,
        ChargingError::BadTableEntry {
            name: "yield_see_electron",
            ..
        }
    ));
    let photo = Photoemission::try_new(1e-6, 2.0).unwrap();
    let surface = Surface::sphere(1.0).unwrap();
    for (settings, name) in [
        (
            SpectrumSettings {
                see_temperature_ev: 0.0,
                ..SpectrumSettings::default()
            },
            "secondary electron temperature T_SEE",
        ),
        (
            SpectrumSettings {
                backscatter_temperature_ev: -1.0,
                ..SpectrumSettings::default()
            },
            "backscatter electron temperature T_BS",
        ),
        (
            SpectrumSettings {
                min_energy_ev: 100.0,
                ..SpectrumSettings::default()
            },
            "minimum integration energy",
        ),
        (
            SpectrumSettings {
                trapezoids: 0,
                ..SpectrumSettings::default()
            },
            "number of trapezoids",
        ),
        (
            SpectrumSettings {
                elementary_charge_c: 1.7e-19,
                ..SpectrumSettings::default()
            },
            "elementary charge q",
        ),
    ] {
        bad(
            SpectrumCraft::try_new(s, None, photo, surface, settings),
            name,
        );
    }
}

#[test]
fn charging_errors_convert_into_the_crate_error() {
    fn f() -> Result<f64, cdock_core::Error> {
        Ok(time_constant_s(-1.0, 1.0)?)
    }
    let err = f().unwrap_err();
    assert!(matches!(err, cdock_core::Error::Charging(_)), "{err:?}");
    assert!(err.to_string().contains("capacitance C"));
}
