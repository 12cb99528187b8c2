//! Which key a failure of the run is about: the run's failures (the check's first control
//! period, and a run that fails later) named by the key the user wrote, or by the key
//! whose value derived the bad one ("derived from"), with the time of the failure.
//!
//! A failure of the run is a [`RunFailure`] of the simulation (an error and its simulated
//! time); [`Scenario::run_failure`] makes it a [`ScenarioError`] about a key path, which
//! the load locates in the text ([`ScenarioError::located`]).

use nalgebra::Vector3;

use super::Built;
use super::builder::Builder;
use crate::allocation::AllocationError;
use crate::charging::{
    CannotFloat, ChargingError, Component, Craft, PlasmaPlan, PlasmaPreset, Unbalanced,
};
use crate::check::Num;
use crate::constants::K_COULOMB_N_M2_C2;
use crate::control::{AnyController, ControlError, Controller, PhiError, ptsmc::PtsmcSettings};
use crate::scenario::spec::{ControllerKind, LimitKind, Scenario, TargetReaction};
use crate::scenario::{ErrorKind, ScenarioError};
use crate::sim::{Actuation, RunFailure, SimError, SimulateError};

/// The key a failure is about, and how its value led there (when it is not the bad value
/// itself).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Blame {
    /// Dotted key path.
    pub key: String,
    /// `derived from ...`: how the key's value gave the value that failed.
    pub note: Option<String>,
}

impl Blame {
    fn key(key: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            note: None,
        }
    }

    fn derived(key: impl Into<String>, note: String) -> Self {
        Self {
            key: key.into(),
            note: Some(note),
        }
    }
}

/// A key of a model's table, its value when given, and the value it replaces.
type Candidate<'a> = (&'a str, Option<f64>, f64);

/// The preset's name in the file.
fn preset_name(p: PlasmaPreset) -> &'static str {
    match p {
        PlasmaPreset::None => "none",
        PlasmaPreset::GeoModerate => "geo_moderate",
        PlasmaPreset::GeoWorstCase => "geo_worst_case",
        PlasmaPreset::BasiliskDefault => "basilisk_default",
    }
}

/// How far a value given for a key is from the value it replaces (its preset's or
/// default), in orders of magnitude of e: `|ln(|v| / |d|)|`, and for a zero on either
/// side (a density of 0, a bulk speed where the preset has none) larger than any finite
/// ratio.
fn distance(value: f64, default: f64) -> f64 {
    let (v, d) = (value.abs(), default.abs());
    if v == d {
        0.0
    } else if v == 0.0 || d == 0.0 {
        f64::MAX
    } else {
        let r = (v.ln() - d.ln()).abs();
        if r.is_finite() { r } else { f64::MAX }
    }
}

impl Scenario {
    /// The failure `f` of a run of this scenario (built as `built`) as an error about the
    /// key behind it: `what` (`the run would fail`, `the run failed`) at its time, the
    /// simulation's message and, when the key derived the bad value, how.
    pub(crate) fn run_failure(&self, built: &Built, f: RunFailure, what: &str) -> ScenarioError {
        let RunFailure { t_s, error } = f;
        let blame = match &error {
            SimulateError::Sim(SimError::Cancelled { .. }) => Blame::key(""),
            e => self.blame(built, e, t_s),
        };
        let source = crate::Error::from(error);
        let mut err = ScenarioError::out_of_range(blame.key, source.clone());
        err.message = match &blame.note {
            Some(note) => format!("{what} at t = {t_s} s: {source} ({note})"),
            None => format!("{what} at t = {t_s} s: {source}"),
        };
        if matches!(source, crate::Error::Sim(SimError::Cancelled { .. })) {
            err.kind = ErrorKind::RunFailed;
            err.message = source.to_string();
        }
        err
    }

    /// The key behind the run's error `e`.
    fn blame(&self, built: &Built, e: &SimulateError, t_s: f64) -> Blame {
        use SimulateError as E;
        let controller = match self.controller.kind {
            ControllerKind::Ptsmc => "controller.ptsmc",
            ControllerKind::Lyapunov => "controller.lyapunov",
        };
        match e {
            E::Sim(SimError::Controller { t_s, source }) => match source {
                ControlError::Phi(PhiError::Overflow { norm, exponent }) => {
                    self.phi_blame(built, *t_s, *norm, *exponent)
                }
                ControlError::Orbit(_) => self.orbit_blame(built, *t_s),
                _ => Blame::key(controller),
            },
            E::Control(ControlError::Orbit(_)) => self.orbit_blame(built, t_s),
            E::Control(_) => Blame::key(controller),
            E::Sim(SimError::Allocation { source, .. }) | E::Allocation(source) => {
                self.allocation_blame(built, source)
            }
            E::Thruster(_) => Blame::key("allocation"),
            E::Sim(SimError::Plasma { craft, source, .. }) => {
                self.plasma_blame(built, Some(*craft), None, Some(source))
            }
            E::Sim(SimError::MassExhausted { .. }) | E::Staging(_) => {
                let default = crate::staging::StagingSettings::default();
                if self.staging.separations > 0
                    && self.staging.stage_mass_kg != default.stage_mass_kg
                {
                    Blame::key("staging.stage_mass_kg")
                } else {
                    Blame::key("chaser.mass_kg")
                }
            }
            E::Perturbation(_) => self
                .perturbation_blame(built, 0.0, "zero")
                .unwrap_or_else(|| Blame::key("perturbations")),
            E::Coulomb(_) => Blame::key("geometry"),
            E::Integrate(_) => self
                .free_target_blame(built)
                .or_else(|| {
                    self.gravity(built).and_then(|g| {
                        self.perturbation_blame(
                            built,
                            1e-2 * g,
                            "a hundredth of the gravity mu / r^2",
                        )
                    })
                })
                .unwrap_or_else(|| Blame::key("simulation.integrator")),
            E::Orbit(_) | E::Sim(_) => self.orbit_blame(built, t_s),
        }
    }

    /// An exp() overflow of a PTSMC `Phi` at `t_s`: `Phi_1` acts on the position error
    /// over `L`, `Phi_2` on `z = tau sigma`. At `t = 0` the initial error decides
    /// (the controller builder's `phi_overflow_key`); later the overflowing function's scale, given or
    /// derived from `T1` (`tau = m1 q1 T1 / e`, and `L` of the initial distance).
    fn phi_blame(&self, built: &Built, t_s: f64, norm: f64, exponent: f64) -> Blame {
        let s = &self.controller.ptsmc;
        let AnyController::Ptsmc(c) = &built.controller else {
            return Blame::key("controller.lyapunov");
        };
        if t_s == 0.0 {
            let xi0 = (Vector3::from(self.chaser.offset_lvlh_m) - c.reference().at(0.0).position_m)
                .norm()
                / c.params().length_scale_m;
            return Blame::key(
                Builder::new(&self.controller, "controller")
                    .ptsmc()
                    .phi_overflow_key(xi0),
            );
        }
        let phi1 = crate::math::powf(norm, s.m1 * s.q1) == exponent;
        let default = PtsmcSettings::default();
        let p = c.params();
        // A relative perturbation beyond the disturbance the law rejects drives the error
        // off: that perturbation, before the gains.
        if let Some(b) = self.perturbation_blame(
            built,
            p.gamma_mps2,
            "the controller's disturbance bound gamma",
        ) {
            return b;
        }
        if phi1 {
            if s.length_scale_m.is_some() {
                return Blame::key("controller.ptsmc.length_scale_m");
            }
        } else if s.time_scale_s.is_some() {
            return Blame::key("controller.ptsmc.time_scale_s");
        }
        // The key among the gains that was given, T1 first (it sets tau); else T1.
        let key = if s.t1_s != default.t1_s || s.t2_s == default.t2_s {
            "controller.ptsmc.t1_s"
        } else {
            "controller.ptsmc.t2_s"
        };
        let f = |x: f64| Num(x).to_string();
        let note = if phi1 {
            format!(
                "Phi_1 acts on the position error over L = {} m, derived from the initial distance to the docking point; its gains T1 = {} s, T2 = {} s",
                f(p.length_scale_m),
                f(p.t1_s),
                f(p.t2_s)
            )
        } else {
            format!(
                "Phi_2 acts on z = tau sigma with tau = m1 q1 T1 / e = {} s derived from controller.ptsmc.t1_s = {} s; T2 = {} s",
                f(p.time_scale_s),
                f(p.t1_s),
                f(p.t2_s)
            )
        };
        Blame::derived(key, note)
    }

    /// The allocation's error: an environment current that the plasma's plan gave, the
    /// constant plan's current, else the `[allocation]` table.
    fn allocation_blame(&self, built: &Built, e: &AllocationError) -> Blame {
        let truth = self.environment.plasma.plan == PlasmaPlan::Truth
            && self.environment.plasma.preset != PlasmaPreset::None;
        match e {
            // The plan's I_env(V_c) is the plasma's current on the chaser.
            AllocationError::NonFinite(_)
            | AllocationError::ChargeBalanceInfeasible { .. }
            | AllocationError::EnvironmentCurrentOutOfReach { .. }
                if truth =>
            {
                self.plasma_blame(built, Some(Craft::Chaser), None, None)
            }
            AllocationError::ChargeBalanceInfeasible { .. }
            | AllocationError::EnvironmentCurrentOutOfReach { .. } => {
                Blame::key("allocation.environment_current_a")
            }
            _ => Blame::key("allocation"),
        }
    }

    /// The plasma key behind a failure of `craft`'s potential or currents (`None`: either
    /// craft), of its current `component` if known: of the plasma's numeric keys and the
    /// craft's areas that the file gives, the one farthest from the value it replaces
    /// (the preset's, or the sphere's area). Without one: the constant plan's `I_env`
    /// where the plasma alone would balance, the target's guns where they leave it
    /// floating, else the preset itself.
    pub(crate) fn plasma_blame(
        &self,
        built: &Built,
        craft: Option<Craft>,
        component: Option<Component>,
        e: Option<&ChargingError>,
    ) -> Blame {
        let p = &self.environment.plasma;
        if let Some(ChargingError::CannotFloat(CannotFloat {
            current_lo_a,
            current_hi_a,
            case:
                Unbalanced::Constant {
                    environment_current_a,
                    tolerance_a,
                },
            ..
        })) = e
        {
            if *environment_current_a != 0.0
                && current_lo_a > tolerance_a
                && current_hi_a < &-tolerance_a
            {
                return Blame::key("allocation.environment_current_a");
            }
        }
        let preset = p.preset.parameters();
        let geometry = built.config.geometry;
        let mut candidates: Vec<(String, Option<f64>, f64, &[Component])> = Vec::new();
        {
            use Component::{Electron, Ion, Photoelectron};
            let d =
                |f: fn(&crate::charging::PlasmaParameters) -> f64| preset.as_ref().map_or(0.0, f);
            let top: [(&str, Option<f64>, f64, &[Component]); 8] = [
                (
                    "electron_temperature_ev",
                    p.electron_temperature_ev,
                    d(|x| x.electron_temperature_ev),
                    &[Electron],
                ),
                (
                    "electron_density_m3",
                    p.electron_density_m3,
                    d(|x| x.electron_density_m3),
                    &[Electron],
                ),
                (
                    "ion_temperature_ev",
                    p.ion_temperature_ev,
                    d(|x| x.ion_temperature_ev),
                    &[Ion],
                ),
                (
                    "ion_density_m3",
                    p.ion_density_m3,
                    d(|x| x.ion_density_m3),
                    &[Ion],
                ),
                ("ion_mass_kg", p.ion_mass_kg, d(|x| x.ion_mass_kg), &[Ion]),
                (
                    "ion_bulk_speed_m_s",
                    p.ion_bulk_speed_m_s,
                    d(|x| x.ion_bulk_speed_m_s),
                    &[Ion],
                ),
                (
                    "photoelectron_current_density_a_m2",
                    p.photoelectron_current_density_a_m2,
                    d(|x| x.photoelectron_current_density_a_m2),
                    &[Photoelectron],
                ),
                (
                    "photoelectron_temperature_ev",
                    p.photoelectron_temperature_ev,
                    d(|x| x.photoelectron_temperature_ev),
                    &[Photoelectron],
                ),
            ];
            for (k, v, dflt, c) in top {
                candidates.push((format!("environment.plasma.{k}"), v, dflt, c));
            }
            let crafts: &[Craft] = match craft {
                Some(Craft::Chaser) => &[Craft::Chaser],
                Some(Craft::Target) => &[Craft::Target],
                None => &[Craft::Chaser, Craft::Target],
            };
            for &c in crafts {
                let (settings, r) = match c {
                    Craft::Chaser => (&p.chaser, geometry.radius_chaser_m()),
                    Craft::Target => (&p.target, geometry.radius_target_m()),
                };
                let disc = core::f64::consts::PI * r * r;
                let areas: [(&str, Option<f64>, f64, &[Component]); 3] = [
                    ("area_m2", settings.area_m2, 4.0 * disc, &[Electron, Ion]),
                    (
                        "sunlit_area_m2",
                        settings.sunlit_area_m2,
                        disc,
                        &[Photoelectron],
                    ),
                    ("ram_area_m2", settings.ram_area_m2, disc, &[Ion]),
                ];
                for (k, v, dflt, comps) in areas {
                    candidates.push((
                        format!("environment.plasma.{}.{k}", c.name()),
                        v,
                        dflt,
                        comps,
                    ));
                }
            }
        }
        let best = candidates
            .iter()
            .filter(|(_, v, _, comps)| v.is_some() && component.is_none_or(|c| comps.contains(&c)))
            .map(|(k, v, dflt, _)| (k, v.map_or(0.0, |v| distance(v, *dflt))))
            .fold(None::<(&String, f64)>, |best, (k, score)| match best {
                Some((_, s)) if s >= score => best,
                _ => Some((k, score)),
            });
        if let Some((key, _)) = best {
            return Blame::key(key.clone());
        }
        if craft == Some(Craft::Target)
            && self.target.gun.kind != crate::charging::HoldingGunChoice::Bipolar
        {
            return Blame::key("target.gun.kind");
        }
        Blame::derived(
            "environment.plasma.preset",
            format!(
                "with the parameters of preset = \"{}\"",
                preset_name(p.preset)
            ),
        )
    }

    /// An orbit driven open or invalid during the run (at `t_s`): the free target's mass
    /// when the Coulomb reaction can outweigh its gravity, the separation speed when a
    /// separation before `t_s` kicks the chaser by more than its escape margin, `mu` when
    /// the file gives it, else the orbit's size.
    fn orbit_blame(&self, built: &Built, t_s: f64) -> Blame {
        if let Some(b) = self.free_target_blame(built) {
            return b;
        }
        if let Some(b) = self.separation_blame(built, t_s) {
            return b;
        }
        if let Some(b) = self.gravity(built).and_then(|g| {
            self.perturbation_blame(built, 1e-2 * g, "a hundredth of the gravity mu / r^2")
        }) {
            return b;
        }
        if self.orbit.mu_m3_s2 != crate::constants::MU_EARTH_M3_S2 {
            return Blame::key("orbit.mu_m3_s2");
        }
        match (&self.orbit.mee, &self.orbit.classical) {
            (Some(_), _) => Blame::key("orbit.mee.p_m"),
            (None, Some(_)) => Blame::key("orbit.classical.a_m"),
            (None, None) => Blame::key("orbit.mu_m3_s2"),
        }
    }

    /// The gravity `mu / r^2` at the target's start, m/s^2.
    fn gravity(&self, built: &Built) -> Option<f64> {
        let mu = built.config.mu_m3_s2;
        let r = built.config.target.to_cartesian(mu).ok()?.r_m.norm();
        Some(mu / (r * r))
    }

    /// The perturbation model whose acceleration at the start differs most between the
    /// two craft (what moves one against the other; a model on one craft only counts
    /// whole, the test disturbance by its bound), when that exceeds `bound` m/s^2
    /// (`bound_text` says what it is): of that model's keys on the craft it pushes
    /// harder, the one given farthest from its default, else its `enabled` key.
    fn perturbation_blame(&self, built: &Built, bound: f64, bound_text: &str) -> Option<Blame> {
        use crate::perturbation::{
            DisturbanceSettings, DragSettings, J2Settings, Perturbation, SrpSettings,
        };
        type OnCraft = (
            crate::perturbation::PerturbationSet,
            crate::orbit::CartesianState,
        );
        let c = &built.config;
        let mu = c.mu_m3_s2;
        let target = (c.target_perturbations, c.target.to_cartesian(mu).ok()?);
        let chaser = (c.chaser_perturbations, c.chaser.to_cartesian(mu).ok()?);
        // Per model: the acceleration on one craft, ECI.
        let at = |craft: &OnCraft, model: usize| -> Vector3<f64> {
            let (set, state) = (&craft.0, &craft.1);
            let a = match model {
                0 => set.j2.map(|m| m.acceleration_eci(0.0, state)),
                1 => set.drag.map(|m| m.acceleration_eci(0.0, state)),
                2 => set.srp.map(|m| m.acceleration_eci(0.0, state)),
                _ => set
                    .disturbance
                    .map(|d| Ok(Vector3::new(d.bound_m_s2(), 0.0, 0.0))),
            };
            a.and_then(Result::ok)
                .filter(|v| v.iter().all(|x| x.is_finite()))
                .unwrap_or_else(|| {
                    // A model that cannot be evaluated there is as strong as can be.
                    if a.is_some() {
                        Vector3::repeat(f64::MAX)
                    } else {
                        Vector3::zeros()
                    }
                })
        };
        let (model, relative) = (0..4)
            .map(|m| {
                let (t, ch) = (at(&target, m), at(&chaser, m));
                // The test disturbance acts on each craft on its own.
                let rel = if m == 3 {
                    t.norm().max(ch.norm())
                } else {
                    (ch - t).norm()
                };
                (m, rel)
            })
            .fold((0, 0.0_f64), |best, x| if x.1 > best.1 { x } else { best });
        if !(relative > bound) {
            return None;
        }
        let craft = if at(&chaser, model).norm() >= at(&target, model).norm() {
            "chaser"
        } else {
            "target"
        };
        let spec = match craft {
            "chaser" => &self.perturbations.chaser,
            _ => &self.perturbations.target,
        };
        let g = &c.geometry;
        let r = if craft == "chaser" {
            g.radius_chaser_m()
        } else {
            g.radius_target_m()
        };
        let disc = core::f64::consts::PI * r * r;
        let (name, keys): (&str, Vec<Candidate<'_>>) = match model {
            0 => {
                let (j, d) = (&spec.j2, J2Settings::default());
                (
                    "j2",
                    vec![
                        ("j2", Some(j.j2), d.j2),
                        ("r_eq_m", Some(j.r_eq_m), d.r_eq_m),
                        ("mu_m3_s2", j.mu_m3_s2, mu),
                    ],
                )
            }
            1 => {
                let (k, d) = (&spec.drag, DragSettings::default());
                (
                    "drag",
                    vec![
                        (
                            "drag_coefficient",
                            Some(k.drag_coefficient),
                            d.drag_coefficient,
                        ),
                        ("area_m2", k.area_m2, disc),
                        ("layer_density_kg_m3", k.layer_density_kg_m3, 1e-12),
                        ("layer_scale_height_m", k.layer_scale_height_m, 6e4),
                    ],
                )
            }
            2 => {
                let (k, d) = (&spec.srp, SrpSettings::default());
                (
                    "srp",
                    vec![
                        ("area_m2", k.area_m2, disc),
                        ("pressure_n_m2", Some(k.pressure_n_m2), d.pressure_n_m2),
                        ("reflectivity", Some(k.reflectivity), d.reflectivity),
                    ],
                )
            }
            _ => {
                let (k, d) = (&spec.disturbance, DisturbanceSettings::default());
                (
                    "disturbance",
                    vec![("bound_mps2", Some(k.bound_mps2), d.bound_mps2)],
                )
            }
        };
        let key = keys
            .iter()
            .filter_map(|(k, v, d)| v.map(|v| (*k, distance(v, *d))))
            .filter(|(_, score)| *score > 0.0)
            .fold(None::<(&str, f64)>, |best, (k, s)| match best {
                Some((_, b)) if b >= s => best,
                _ => Some((k, s)),
            })
            .map_or("enabled", |(k, _)| k);
        let f = |x: f64| Num(x).to_string();
        Some(Blame::derived(
            format!("perturbations.{craft}.{name}.{key}"),
            format!(
                "derived from perturbations.{craft}.{name}: its acceleration at the start differs between the craft by {} m/s^2, beyond {bound_text} = {} m/s^2",
                f(relative),
                f(bound)
            ),
        ))
    }

    /// A stage separation at or before `t_s` whose kick on the chaser, `(m_s / m_after)
    /// v_sep` (at least, with no propellant used), exceeds the escape margin
    /// `sqrt(2 mu / r) - v` of the target's orbit at the start.
    fn separation_blame(&self, built: &Built, t_s: f64) -> Option<Blame> {
        let staging = built.config.staging?;
        let first = staging.schedule.separation_time_s(1).ok()?;
        if t_s < first {
            return None;
        }
        let dv = staging
            .schedule
            .separation_dv_mps(1, staging.v_sep_mps, 0.0)
            .ok()?;
        let mu = built.config.mu_m3_s2;
        let start = built.config.target.to_cartesian(mu).ok()?;
        let margin = crate::math::sqrt(2.0 * mu / start.r_m.norm()) - start.v_mps.norm();
        (dv > margin).then(|| {
            let f = |x: f64| Num(x).to_string();
            Blame::derived(
                "staging.v_sep_mps",
                format!(
                    "derived from staging.v_sep_mps = {} m/s: each separation kicks the chaser by at least {} m/s, beyond the escape margin {} m/s of its orbit",
                    f(staging.v_sep_mps),
                    f(dv),
                    f(margin)
                ),
            )
        })
    }

    /// A free target on which the largest Coulomb force the allocation may command at
    /// the start, `R_t R_c V_t,max V_c,max / (k_c d^2)` over its mass, outweighs the
    /// gravity `mu / r^2` there: its mass (the reaction `-F / m_t` moves its orbit).
    fn free_target_blame(&self, built: &Built) -> Option<Blame> {
        if self.target.reaction != TargetReaction::Free
            || self.actuator.limit != LimitKind::Allocated
        {
            return None;
        }
        let Actuation::Allocated(a) = &built.config.actuation else {
            return None;
        };
        let g = &built.config.geometry;
        let d = Vector3::from(self.chaser.offset_lvlh_m).norm();
        let force_n = g.radius_target_m()
            * g.radius_chaser_m()
            * a.config.target_voltage_max_v
            * a.config.chaser_voltage_limit_v()
            / (K_COULOMB_N_M2_C2 * d * d);
        let m_t = self.target.mass_kg;
        let mu = built.config.mu_m3_s2;
        let r = built.config.target.to_cartesian(mu).ok()?.r_m.norm();
        let gravity = mu / (r * r);
        (force_n / m_t > gravity).then(|| {
            let f = |x: f64| Num(x).to_string();
            Blame::derived(
                "target.mass_kg",
                format!(
                    "derived from target.mass_kg = {} kg with target.reaction = \"free\": the Coulomb reaction -F/m_t on the target, up to {} m/s^2 at the start, outweighs its gravity {} m/s^2",
                    f(m_t),
                    f(force_n / m_t),
                    f(gravity)
                ),
            )
        })
    }
}
