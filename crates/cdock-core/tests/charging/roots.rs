//! The time constant against finite differences, the floating potential against an
//! independent bisection, no root as an error, and the sunlit fraction along an orbit.

use crate::common::*;

#[test]
fn slopes_and_time_constant_against_finite_differences() {
    // Maxwellian: every branch (attracted/repelled, thermal/ram, sunlit/eclipse).
    let rows = rows("spacecraftChargingDynamics");
    let mut crafts: Vec<MaxwellianCraft> = rows.iter().map(maxwellian_craft).collect();
    crafts.push(ram_craft(true));
    for craft in &crafts {
        let phi0 = floating_potential_v(craft, &RootSettings::default()).unwrap();
        for phi in [phi0, -3000.0, -7.3, -0.4, 0.6, 4.1, 2500.0] {
            let h = 1e-4 * (1.0 + phi.abs()).min(100.0);
            let fd = central_difference(|p| craft.total_current_a(p).unwrap(), phi, h);
            let slope = craft.total_slope_a_per_v(phi).unwrap();
            let c = 2.2e-10;
            if fd == 0.0 {
                // Ram ions, photoemission saturated, electrons repelled beyond exp(-1500).
                assert_eq!(slope, 0.0);
                assert!(matches!(
                    time_constant_s(c, slope),
                    Err(ChargingError::ZeroSlope)
                ));
                continue;
            }
            assert_rel(&format!("Maxwellian slope at {phi}"), slope, fd, 1e-6);
            assert_rel(
                "tau",
                time_constant_s(c, slope).unwrap(),
                c / fd.abs(),
                1e-6,
            );
        }
    }
    // Tabulated spectrum, each component, both signs of phi; and the beam terms.
    let t = tables(1.0, 1.0);
    let craft = spectrum_craft(&t, 50.264, 12.566);
    for phi in [
        -26297.19_f64,
        -5123.4,
        -47.3,
        -0.37,
        0.41,
        2.93,
        17.2,
        2211.0,
    ] {
        let h = 1e-5 * (1.0 + phi.abs());
        let slopes = craft.evaluate(phi).unwrap().slopes;
        let at = |p: f64| craft.currents(p).unwrap();
        for (name, f, s) in [
            (
                "electron",
                (|c: Currents| c.electron_a) as fn(Currents) -> f64,
                slopes.electron_a,
            ),
            ("ion", |c| c.ion_a, slopes.ion_a),
            ("see electron", |c| c.see_electron_a, slopes.see_electron_a),
            ("see ion", |c| c.see_ion_a, slopes.see_ion_a),
            ("backscatter", |c| c.backscatter_a, slopes.backscatter_a),
            ("photo", |c| c.photoelectron_a, slopes.photoelectron_a),
        ] {
            let fd = central_difference(|p| f(at(p)), phi, h);
            let scale = slopes.electron_a.abs();
            assert!(
                (s - fd).abs() <= 1e-5 * fd.abs() + 1e-9 * scale,
                "spectrum {name} slope at {phi}: {s:e} vs finite difference {fd:e}"
            );
        }
    }
    let beam = ElectronBeam::try_new(3000.0, 5e-6, 0.7)
        .unwrap()
        .with_turn_on_energy(200.0)
        .unwrap();
    for (ps, pt) in [(-1500.0, -2000.0), (100.0, -2500.0), (-300.0, 200.0)] {
        let h = 1e-3;
        let (_, ds) = servicer_current(&craft, &craft, Some(&beam), ps, pt).unwrap();
        let fd_s = central_difference(
            |p| {
                servicer_current(&craft, &craft, Some(&beam), p, pt)
                    .unwrap()
                    .0
            },
            ps,
            h,
        );
        assert_rel("servicer slope with beam", ds, fd_s, 1e-6);
        let (_, dt) = target_current(&craft, Some(&beam), ps, pt).unwrap();
        let fd_t = central_difference(
            |p| target_current(&craft, Some(&beam), ps, p).unwrap().0,
            pt,
            h,
        );
        assert_rel("target slope with beam", dt, fd_t, 1e-6);
    }
}

#[test]
fn floating_potential_against_independent_bisection() {
    let t = tables(1.0, 1.0);
    let mut crafts: Vec<Box<dyn CraftCurrents + '_>> = rows("spacecraftChargingDynamics")
        .iter()
        .map(|r| Box::new(maxwellian_craft(r)) as Box<dyn CraftCurrents>)
        .collect();
    crafts.push(Box::new(ram_craft(true)));
    crafts.push(Box::new(spectrum_craft(&t, 50.264, 0.0)));
    crafts.push(Box::new(spectrum_craft(&t, 50.264, 12.566)));
    for craft in &crafts {
        let phi = floating_potential_v(craft.as_ref(), &RootSettings::default()).unwrap();
        let want = bisect(|p| craft.total_current_a(p).unwrap(), -4e5, 4e5);
        assert_abs("floating potential", phi, want, 1e-8);
        // A narrower bracket around the root finds the same root.
        let narrow = RootSettings {
            lo_v: want - 1.0,
            hi_v: want + 3.0,
            ..RootSettings::default()
        };
        assert_abs(
            "narrow bracket",
            floating_potential_v(craft.as_ref(), &narrow).unwrap(),
            want,
            1e-8,
        );
    }
}

#[test]
fn no_root_is_a_clear_error_never_nan() {
    let row = &rows("spacecraftChargingDynamics")[0];
    let craft = maxwellian_craft(row); // floats at -5007.7 V
    let settings = RootSettings {
        lo_v: -100.0,
        hi_v: 100.0,
        ..RootSettings::default()
    };
    let err = floating_potential_v(&craft, &settings).unwrap_err();
    match err {
        ChargingError::NoSignChange {
            lo_v,
            hi_v,
            current_lo_a,
            current_hi_a,
        } => {
            assert_eq!((lo_v, hi_v), (-100.0, 100.0));
            assert!(current_lo_a < 0.0 && current_hi_a < 0.0);
        }
        other => panic!("{other}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("no floating potential in [-100, 100] V"),
        "{msg}"
    );
    // A pair whose target cannot balance inside the bracket reports it, too.
    let (s, t, beam) = weak_beam_pair();
    let err = pair_floating_potentials(&s, &t, Some(&beam), &settings, BeamCoupling::Coupled)
        .unwrap_err();
    assert!(matches!(err, ChargingError::NoSignChange { .. }), "{err}");
    // An iteration limit too small to converge.
    let tight = RootSettings {
        max_iterations: 2,
        tol_v: 1e-12,
        ..RootSettings::default()
    };
    let err = floating_potential_v(&craft, &tight).unwrap_err();
    assert!(
        matches!(err, ChargingError::RootNotConverged { .. }),
        "{err}"
    );
    // A NaN potential is refused, not propagated.
    let err = craft.currents(f64::NAN).unwrap_err();
    assert!(err.to_string().contains("craft potential phi"), "{err}");
    // Zero slope: the potential would not relax.
    let err = time_constant_s(1e-10, 0.0).unwrap_err();
    assert!(matches!(err, ChargingError::ZeroSlope), "{err}");
}

#[test]
fn sunlit_fraction_switches_photoemission_along_an_orbit() {
    let sun = Vector3::x();
    let r = R_EARTH_M + 500e3;
    let plasma = MaxwellianPlasma::try_new(1e6, 2000.0, 1e6, 2000.0).unwrap();
    let photo = Photoemission::try_new(2e-5, 2.0).unwrap();
    let full = Surface::sphere(2.0).unwrap();
    let mut lit_count = 0;
    for k in 0..72 {
        let angle = f64::from(k) * 5f64.to_radians();
        let pos = Vector3::new(r * angle.cos(), r * angle.sin(), 0.0);
        let fraction = sunlit_fraction(&pos, &sun).unwrap();
        // Independent geometry: behind the Earth (x < 0) and within R_E of the x axis.
        let shadow = pos.x < 0.0 && pos.y.abs() < R_EARTH_M;
        assert_eq!(fraction, if shadow { 0.0 } else { 1.0 }, "angle {angle}");
        let craft =
            MaxwellianCraft::try_new(plasma, photo, full.lit(fraction).unwrap(), 0.0).unwrap();
        let phi = floating_potential_v(&craft, &RootSettings::default()).unwrap();
        let photo_a = craft.currents(phi).unwrap().photoelectron_a;
        if shadow {
            assert_eq!(photo_a, 0.0);
            assert!(phi < -1000.0, "eclipse at {angle}: {phi} V");
        } else {
            lit_count += 1;
            assert!(photo_a > 0.0);
            assert!(phi > 0.0 && phi < 10.0, "sunlit at {angle}: {phi} V");
        }
    }
    assert!(lit_count > 36 && lit_count < 72, "{lit_count} lit of 72");
    let err =
        sunlit_fraction(&Vector3::new(r, 0.0, 0.0), &Vector3::new(2.0, 0.0, 0.0)).unwrap_err();
    assert!(err.to_string().contains("Sun direction"), "{err}");
    let err = sunlit_fraction(&Vector3::new(f64::NAN, 0.0, 0.0), &sun).unwrap_err();
    assert!(err.to_string().contains("position"), "{err}");
}
