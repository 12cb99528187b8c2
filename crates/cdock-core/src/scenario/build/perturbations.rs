//! `[perturbations.target]` and `[perturbations.chaser]`: the models acting on one craft,
//! as RTN accelerations (m/s^2) in the Gauss equations (docs/model.md section 2): J2 (`mu` in
//! m^3/s^2, the equatorial radius in m), exponential drag and solar radiation pressure
//! (areas in m^2, the craft's mass in kg, densities in kg/m^3, pressure in N/m^2, the Sun
//! direction ECI) and a bounded test disturbance (m/s^2, frequencies in Hz).

use core::f64::consts::PI;

use nalgebra::Vector3;

use super::builder::Builder;
use crate::perturbation::{
    Atmosphere, AtmosphereKind, AtmosphereLayer, BoundedDisturbance, DisturbanceParams,
    ExponentialDrag, J2Gravity, PerturbationSet, SolarRadiationPressure,
};
use crate::scenario::ScenarioError;
use crate::scenario::spec::CraftPerturbationsSpec;

impl Builder<'_, CraftPerturbationsSpec> {
    /// The perturbations of a craft of mass `mass_kg` (kg) and sphere radius `radius_m`
    /// (m: the default area `pi R^2`), `orbit_mu` (m^3/s^2) the default of J2's `mu`.
    pub(super) fn perturbations(
        &self,
        orbit_mu: f64,
        mass_kg: f64,
        radius_m: f64,
    ) -> Result<PerturbationSet, ScenarioError> {
        let spec = self.spec;
        let mut set = PerturbationSet::default();
        let j = &spec.j2;
        if j.enabled {
            let j2 = J2Gravity {
                mu_m3_s2: j.mu_m3_s2.unwrap_or(orbit_mu),
                j2: j.j2,
                r_eq_m: j.r_eq_m,
            };
            // Each key was checked against its range; what is left is the model's own check.
            j2.validate().map_err(|e| self.out_of_range("j2", e))?;
            set.j2 = Some(j2);
        }
        let area = |a: Option<f64>| a.unwrap_or(PI * radius_m * radius_m);
        let d = &spec.drag;
        if d.enabled {
            let atmosphere = match d.atmosphere {
                AtmosphereKind::Vallado => Atmosphere::ValladoTable,
                AtmosphereKind::SingleLayer => {
                    let need = |v: Option<f64>, key: &str| {
                        v.ok_or_else(|| {
                            self.missing(
                                &format!("drag.{key}"),
                                "required when atmosphere = \"single_layer\"",
                            )
                        })
                    };
                    Atmosphere::SingleLayer(AtmosphereLayer {
                        base_altitude_m: need(d.layer_base_altitude_m, "layer_base_altitude_m")?,
                        density_kg_m3: need(d.layer_density_kg_m3, "layer_density_kg_m3")?,
                        scale_height_m: need(d.layer_scale_height_m, "layer_scale_height_m")?,
                    })
                }
            };
            let drag = ExponentialDrag {
                drag_coefficient: d.drag_coefficient,
                area_m2: area(d.area_m2),
                mass_kg,
                atmosphere,
                earth_rate_rad_s: d.earth_rate_rad_s,
            };
            drag.validate().map_err(|e| self.out_of_range("drag", e))?;
            set.drag = Some(drag);
        }
        let s = &spec.srp;
        if s.enabled {
            let srp = SolarRadiationPressure {
                reflectivity: s.reflectivity,
                area_m2: area(s.area_m2),
                mass_kg,
                pressure_n_m2: s.pressure_n_m2,
                sun_direction_eci: Vector3::from(s.sun_direction_eci),
                cylindrical_shadow: s.cylindrical_shadow,
            };
            // The one check across keys: the Sun direction has unit norm.
            srp.validate()
                .map_err(|e| self.out_of_range("srp.sun_direction_eci", e))?;
            set.srp = Some(srp);
        }
        let w = &spec.disturbance;
        if w.enabled {
            let params = DisturbanceParams {
                seed: w.seed,
                bound_m_s2: w.bound_mps2,
                f_min_hz: w.f_min_hz,
                f_max_hz: w.f_max_hz,
            };
            // The one check across keys: `f_min <= f_max`.
            let dist = BoundedDisturbance::try_new(&params)
                .map_err(|e| self.out_of_range("disturbance.f_max_hz", e))?;
            set.disturbance = Some(dist);
        }
        Ok(set)
    }
}
