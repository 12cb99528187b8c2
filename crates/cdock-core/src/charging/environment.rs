//! The plasma environment of a run, as the scenario declares it (`[environment.plasma]`):
//! a preset Maxwellian plasma with every parameter as an optional override, and each
//! craft's charging surface and capacitance (`[environment.plasma.chaser]`,
//! `[environment.plasma.target]`), defaulting to its sphere.
//!
//! [`PlasmaSettings::resolve`] checks the table and gives the [`PlasmaEnvironment`] (none
//! for `preset = "none"`, today's runs); [`PlasmaEnvironment::craft`] turns it, a craft's
//! settings, sphere radius, speed and sunlit fraction into the [`MaxwellianCraft`] whose
//! currents the floating-potential solver balances.
//!
//! | preset | `n_e` (m^-3) | `T_e` (eV) | `n_i` (m^-3) | `T_i` (eV) | ions | bulk speed (m/s) | `j_ph` (A/m^2) | `T_ph` (eV) |
//! |---|---|---|---|---|---|---|---|---|
//! | `geo_moderate` | 1e6 | 2000 | 1e6 | 2000 | protons | 0 | 2e-5 | 2 |
//! | `geo_worst_case` (NASA-TP-2361 single Maxwellian) | 1.12e6 | 12000 | 2.36e5 | 29500 | protons | 0 | 2e-5 | 2 |
//! | `basilisk_default` (`spacecraftChargingDynamics` defaults) | 9.5e5 | 2 | 9.5e5 | 2 | Basilisk's proton mass | 4e5 | 1e-6 | 2 |
//!
//! An isolated sphere in eclipse floats near -5.0 kV in `geo_moderate` and near -47 kV in
//! `geo_worst_case`.

use nalgebra::Vector3;

use super::{
    CannotFloat, ChargingError, Component, Craft, CraftCurrents, HoldingGuns, MaxwellianCraft,
    MaxwellianPlasma, Photoemission, Surface, Unbalanced,
};
use crate::check::check_param;
use crate::constants::{K_COULOMB_N_M2_C2, PROTON_MASS_KG};
use crate::param::DefaultKind::{Computed, Value};
use crate::param::{Range, Settings, settings};

use super::BASILISK_PROTON_MASS_KG;

/// Which plasma surrounds both craft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum PlasmaPreset {
    /// No plasma: the potentials are what the allocator commands (the charge balance uses
    /// `allocation.environment_current_a` only).
    #[default]
    None,
    /// Moderate GEO plasma: `n = 1e6 m^-3`, `T_e = T_i = 2 keV`.
    GeoModerate,
    /// NASA-TP-2361 worst-case GEO single Maxwellian: `n_e = 1.12e6 m^-3`,
    /// `T_e = 12 keV`, `n_i = 2.36e5 m^-3`, `T_i = 29.5 keV`.
    GeoWorstCase,
    /// Basilisk 2.12.1 `spacecraftChargingDynamics` defaults: `n = 9.5e5 m^-3`,
    /// `T = 2 eV`, `j_ph = 1e-6 A/m^2`, ion bulk speed `4e5 m/s`.
    BasiliskDefault,
}

crate::param::choice!(PlasmaPreset);

/// The environment current the allocation plans the chaser's charge balance with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum PlasmaPlan {
    /// The constant `allocation.environment_current_a` (today's `I_env`), whatever the
    /// planned potential.
    #[default]
    Constant,
    /// The plasma model's own current on the chaser at the planned potential,
    /// `I_env(V_c)` (the plan knows the truth plasma: `crate::onboard`'s
    /// `PotentialRules::allocate_in_environment`).
    Truth,
}

crate::param::choice!(PlasmaPlan);

/// How the Sun lights both craft (their sunlit areas and photoemission).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Illumination {
    /// The cylindrical Earth shadow along `sun_direction_eci`: dark inside it, lit outside
    /// ([`super::sunlit_fraction`]).
    #[default]
    Shadow,
    /// Always in full sunlight (no shadow).
    Sunlit,
    /// Always in eclipse: no photoemission all run long (the charging worst case).
    Eclipse,
}

crate::param::choice!(Illumination);

/// The parameters of a Maxwellian plasma and its photoemission, SI with temperatures in
/// eV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasmaParameters {
    /// Electron density `n_e`, m^-3.
    pub electron_density_m3: f64,
    /// Electron temperature `T_e`, eV.
    pub electron_temperature_ev: f64,
    /// Ion density `n_i`, m^-3.
    pub ion_density_m3: f64,
    /// Ion temperature `T_i`, eV.
    pub ion_temperature_ev: f64,
    /// Ion mass `m_i`, kg.
    pub ion_mass_kg: f64,
    /// Speed of the ion bulk flow, m/s (the flow relative to a craft is
    /// `| |v_craft| - v_bulk |`, as Basilisk takes it).
    pub ion_bulk_speed_m_s: f64,
    /// Saturated photoelectron current density `j_ph`, A/m^2 of sunlit area.
    pub photoelectron_current_density_a_m2: f64,
    /// Photoelectron temperature `T_ph`, eV.
    pub photoelectron_temperature_ev: f64,
}

impl PlasmaPreset {
    /// The preset's parameters; `None` for [`PlasmaPreset::None`].
    #[must_use]
    pub fn parameters(self) -> Option<PlasmaParameters> {
        let geo = |n_e, t_e, n_i, t_i| PlasmaParameters {
            electron_density_m3: n_e,
            electron_temperature_ev: t_e,
            ion_density_m3: n_i,
            ion_temperature_ev: t_i,
            ion_mass_kg: PROTON_MASS_KG,
            ion_bulk_speed_m_s: 0.0,
            photoelectron_current_density_a_m2: 2e-5,
            photoelectron_temperature_ev: 2.0,
        };
        match self {
            Self::None => None,
            Self::GeoModerate => Some(geo(1e6, 2_000.0, 1e6, 2_000.0)),
            Self::GeoWorstCase => Some(geo(1.12e6, 12_000.0, 2.36e5, 29_500.0)),
            Self::BasiliskDefault => Some(PlasmaParameters {
                electron_density_m3: 9.5e5,
                electron_temperature_ev: 2.0,
                ion_density_m3: 9.5e5,
                ion_temperature_ev: 2.0,
                ion_mass_kg: BASILISK_PROTON_MASS_KG,
                ion_bulk_speed_m_s: 4e5,
                photoelectron_current_density_a_m2: 1e-6,
                photoelectron_temperature_ev: 2.0,
            }),
        }
    }
}

settings! {
    /// The plasma around both craft (Maxwellian, orbit-motion limited currents and photoemission; issue 13). `preset = "none"` (the default) is no plasma: the potentials are the commanded ones. Every other key overrides the preset's value.
    #[derive(Copy)]
    pub struct PlasmaSettings {
        /// The plasma: none, moderate GEO (`n = 1e6 m^-3`, `T = 2 keV`), the NASA-TP-2361 worst-case GEO single Maxwellian, or Basilisk's `spacecraftChargingDynamics` defaults.
        preset: PlasmaPreset = PlasmaPreset::None; "-", Range::choice("\"none\", \"geo_moderate\", \"geo_worst_case\" or \"basilisk_default\""), Value,
        /// Electron density `n_e`.
        electron_density_m3: Option<f64> = None; "m^-3", Range::NON_NEGATIVE, Computed("geo_moderate 1e6, geo_worst_case 1.12e6, basilisk_default 9.5e5"),
        /// Electron temperature `T_e`.
        electron_temperature_ev: Option<f64> = None; "eV", Range::POSITIVE, Computed("geo_moderate 2000, geo_worst_case 12000, basilisk_default 2"),
        /// Ion density `n_i` (singly charged ions).
        ion_density_m3: Option<f64> = None; "m^-3", Range::NON_NEGATIVE, Computed("geo_moderate 1e6, geo_worst_case 2.36e5, basilisk_default 9.5e5"),
        /// Ion temperature `T_i`.
        ion_temperature_ev: Option<f64> = None; "eV", Range::POSITIVE, Computed("geo_moderate 2000, geo_worst_case 29500, basilisk_default 2"),
        /// Ion mass `m_i`.
        ion_mass_kg: Option<f64> = None; "kg", Range::POSITIVE, Computed("geo_moderate 1.67262192369e-27 (proton), geo_worst_case 1.67262192369e-27, basilisk_default 1.6726219e-27 (Basilisk)"),
        /// Speed of the ion bulk flow; the flow past a craft is `| |v_craft| - v_bulk |` (ECI speeds), the ram ion current applies when it exceeds the ion thermal speed.
        ion_bulk_speed_m_s: Option<f64> = None; "m/s", Range::NON_NEGATIVE, Computed("geo_moderate 0, geo_worst_case 0, basilisk_default 4e5"),
        /// Saturated photoelectron current density `j_ph` of the sunlit area.
        photoelectron_current_density_a_m2: Option<f64> = None; "A/m^2", Range::NON_NEGATIVE, Computed("geo_moderate 2e-5, geo_worst_case 2e-5, basilisk_default 1e-6"),
        /// Photoelectron temperature `T_ph`.
        photoelectron_temperature_ev: Option<f64> = None; "eV", Range::POSITIVE, Computed("geo_moderate 2, geo_worst_case 2, basilisk_default 2"),
        /// The environment current the allocation plans the chaser's charge balance with: `constant` (`allocation.environment_current_a`, whatever `V_c`) or `truth` (this plasma's current on the chaser at the planned `V_c`, so the commanded potential is the one it settles at).
        plan: PlasmaPlan = PlasmaPlan::Constant; "-", Range::choice("\"constant\" or \"truth\""), Value,
        /// How the Sun lights the craft: `shadow` (the cylindrical Earth shadow along `sun_direction_eci`: in it the sunlit area and photoemission are zero), `sunlit` (always lit) or `eclipse` (always dark).
        illumination: Illumination = Illumination::Shadow; "-", Range::choice("\"shadow\", \"sunlit\" or \"eclipse\""), Value,
        /// Unit vector toward the Sun, ECI (the shadow's axis).
        sun_direction_eci: [f64; 3] = [1.0, 0.0, 0.0]; "-", Range::FINITE.described("unit norm (within 1e-9)"), Value,
    }
    tables {
        /// The chaser's charging surface and capacitance.
        chaser: CraftPlasmaSettings,
        /// The target's charging surface and capacitance.
        target: CraftPlasmaSettings,
    }
}

settings! {
    /// One craft's charging surface and capacitance (defaults: its sphere of radius `R`).
    #[derive(Copy)]
    pub struct CraftPlasmaSettings {
        /// Total surface area `A` collecting the plasma.
        area_m2: Option<f64> = None; "m^2", Range::POSITIVE, Computed("`4 pi R^2` of the craft's sphere"),
        /// Sunlit area `A_sun` in full sunlight (photoemission).
        sunlit_area_m2: Option<f64> = None; "m^2", Range::NON_NEGATIVE.described(">= 0, <= area_m2"), Computed("`pi R^2` of the craft's sphere"),
        /// Cross-section facing the ion flow `A_ram` (ram ion current).
        ram_area_m2: Option<f64> = None; "m^2", Range::NON_NEGATIVE.described(">= 0, <= area_m2"), Computed("`pi R^2` of the craft's sphere"),
        /// Capacitance `C` to the plasma far away (the charging time constant `C / |dI/dphi|`).
        capacitance_f: Option<f64> = None; "F", Range::POSITIVE, Computed("`R / k_c` of the craft's sphere"),
    }
}

/// The plasma of a run, resolved from [`PlasmaSettings`]: the Maxwellian plasma, its
/// photoemission, the ion bulk speed and the eclipse model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasmaEnvironment {
    plan: PlasmaPlan,
    plasma: MaxwellianPlasma,
    photoemission: Photoemission,
    ion_bulk_speed_m_s: f64,
    illumination: Illumination,
    sun_direction_eci: Vector3<f64>,
}

impl PlasmaSettings {
    /// The parameters after the overrides; `None` for `preset = "none"`.
    ///
    /// # Errors
    /// [`ChargingError::OverrideWithoutPreset`] naming the first key set with
    /// `preset = "none"`.
    pub fn parameters(&self) -> Result<Option<PlasmaParameters>, ChargingError> {
        let overrides = [
            ("electron_density_m3", self.electron_density_m3),
            ("electron_temperature_ev", self.electron_temperature_ev),
            ("ion_density_m3", self.ion_density_m3),
            ("ion_temperature_ev", self.ion_temperature_ev),
            ("ion_mass_kg", self.ion_mass_kg),
            ("ion_bulk_speed_m_s", self.ion_bulk_speed_m_s),
            (
                "photoelectron_current_density_a_m2",
                self.photoelectron_current_density_a_m2,
            ),
            (
                "photoelectron_temperature_ev",
                self.photoelectron_temperature_ev,
            ),
        ];
        let Some(p) = self.preset.parameters() else {
            return match overrides.iter().find(|(_, v)| v.is_some()) {
                Some((key, _)) => Err(ChargingError::OverrideWithoutPreset { key }),
                None if self.plan != PlasmaPlan::Constant => {
                    Err(ChargingError::OverrideWithoutPreset { key: "plan" })
                }
                None => Ok(None),
            };
        };
        Ok(Some(PlasmaParameters {
            electron_density_m3: self.electron_density_m3.unwrap_or(p.electron_density_m3),
            electron_temperature_ev: self
                .electron_temperature_ev
                .unwrap_or(p.electron_temperature_ev),
            ion_density_m3: self.ion_density_m3.unwrap_or(p.ion_density_m3),
            ion_temperature_ev: self.ion_temperature_ev.unwrap_or(p.ion_temperature_ev),
            ion_mass_kg: self.ion_mass_kg.unwrap_or(p.ion_mass_kg),
            ion_bulk_speed_m_s: self.ion_bulk_speed_m_s.unwrap_or(p.ion_bulk_speed_m_s),
            photoelectron_current_density_a_m2: self
                .photoelectron_current_density_a_m2
                .unwrap_or(p.photoelectron_current_density_a_m2),
            photoelectron_temperature_ev: self
                .photoelectron_temperature_ev
                .unwrap_or(p.photoelectron_temperature_ev),
        }))
    }

    /// Checks every key (each against its range, named by its key; then the Sun
    /// direction's norm and the areas of each craft table against each other) and builds
    /// the environment; `None` for `preset = "none"`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the key (`electron_density_m3`,
    /// `chaser.sunlit_area_m2`, ...), [`ChargingError::OverrideWithoutPreset`].
    pub fn resolve(&self) -> Result<Option<PlasmaEnvironment>, ChargingError> {
        self.validate()?;
        for (table, craft) in [("chaser", &self.chaser), ("target", &self.target)] {
            craft.validate().map_err(|e| in_table(table, e.into()))?;
            craft.check_areas(table)?;
        }
        let sun = crate::math::unit_direction(&Vector3::from(self.sun_direction_eci)).map_err(
            |norm| ChargingError::BadParameter {
                name: "sun_direction_eci",
                value: norm,
                unit: "-",
                range: "unit norm (within 1e-9)",
            },
        )?;
        let Some(p) = self.parameters()? else {
            return Ok(None);
        };
        let plasma = MaxwellianPlasma::try_new(
            p.electron_density_m3,
            p.electron_temperature_ev,
            p.ion_density_m3,
            p.ion_temperature_ev,
        )?
        .with_ion_mass(p.ion_mass_kg)?;
        let photoemission = Photoemission::try_new(
            p.photoelectron_current_density_a_m2,
            p.photoelectron_temperature_ev,
        )?;
        Ok(Some(PlasmaEnvironment {
            plan: self.plan,
            plasma,
            photoemission,
            ion_bulk_speed_m_s: p.ion_bulk_speed_m_s,
            illumination: self.illumination,
            sun_direction_eci: sun.into_inner(),
        }))
    }
}

/// `e` with its key named in the craft table `table` (`chaser.` or `target.`).
fn in_table(table: &str, e: ChargingError) -> ChargingError {
    match e {
        ChargingError::BadParameter {
            name,
            value,
            unit,
            range,
        } => ChargingError::BadParameter {
            name: prefixed(table, name),
            value,
            unit,
            range,
        },
        other => other,
    }
}

/// `table.key` for the keys of the two craft tables (static names for the errors).
fn prefixed(table: &str, key: &'static str) -> &'static str {
    let chaser = table == "chaser";
    match key {
        "area_m2" if chaser => "chaser.area_m2",
        "area_m2" => "target.area_m2",
        "sunlit_area_m2" if chaser => "chaser.sunlit_area_m2",
        "sunlit_area_m2" => "target.sunlit_area_m2",
        "ram_area_m2" if chaser => "chaser.ram_area_m2",
        "ram_area_m2" => "target.ram_area_m2",
        "capacitance_f" if chaser => "chaser.capacitance_f",
        "capacitance_f" => "target.capacitance_f",
        other => other,
    }
}

impl CraftPlasmaSettings {
    /// The sunlit and ram areas given are at most the total area given (the defaults are
    /// checked with the radius in [`Self::surface`]).
    fn check_areas(&self, table: &str) -> Result<(), ChargingError> {
        let Some(area) = self.area_m2 else {
            return Ok(());
        };
        for (key, value) in [
            ("sunlit_area_m2", self.sunlit_area_m2),
            ("ram_area_m2", self.ram_area_m2),
        ] {
            if let Some(v) = value {
                check_param(prefixed(table, key), v, "m^2", "<= area_m2", |x| x <= area)?;
            }
        }
        Ok(())
    }

    /// The craft's surface in full sunlight: the keys given, the rest from its sphere of
    /// radius `radius_m` (m, > 0): `A = 4 pi R^2`, `A_sun = A_ram = pi R^2`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad radius or areas (the sunlit or ram area
    /// above the total, e.g. a default `pi R^2` above a given `area_m2`).
    pub fn surface(&self, radius_m: f64) -> Result<Surface, ChargingError> {
        let r = check_param("sphere radius R", radius_m, "m", "> 0", |x| x > 0.0)?;
        let disc = core::f64::consts::PI * r * r;
        let area = check_param(
            "area_m2",
            self.area_m2.unwrap_or(4.0 * disc),
            "m^2",
            "> 0",
            |x| x > 0.0,
        )?;
        let within = |key, x: f64| {
            check_param(key, x, "m^2", ">= 0, <= area_m2", |v| {
                (0.0..=area).contains(&v)
            })
        };
        let sunlit = within("sunlit_area_m2", self.sunlit_area_m2.unwrap_or(disc))?;
        let ram = within("ram_area_m2", self.ram_area_m2.unwrap_or(disc))?;
        Surface::try_new(area, sunlit, ram)
    }

    /// The craft's capacitance, F: `capacitance_f`, or `R / k_c` of its sphere of radius
    /// `radius_m` (m, > 0).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad radius or capacitance.
    pub fn capacitance_f(&self, radius_m: f64) -> Result<f64, ChargingError> {
        let r = check_param("sphere radius R", radius_m, "m", "> 0", |x| x > 0.0)?;
        Ok(check_param(
            "capacitance_f",
            self.capacitance_f.unwrap_or(r / K_COULOMB_N_M2_C2),
            "F",
            "> 0",
            |x| x > 0.0,
        )?)
    }
}

impl PlasmaEnvironment {
    /// The environment current the allocation plans with.
    #[must_use]
    pub fn plan(&self) -> PlasmaPlan {
        self.plan
    }

    /// The plasma.
    #[must_use]
    pub fn plasma(&self) -> &MaxwellianPlasma {
        &self.plasma
    }

    /// The photoemission.
    #[must_use]
    pub fn photoemission(&self) -> &Photoemission {
        &self.photoemission
    }

    /// The ion bulk speed, m/s.
    #[must_use]
    pub fn ion_bulk_speed_m_s(&self) -> f64 {
        self.ion_bulk_speed_m_s
    }

    /// The fraction of full sunlight at ECI position `r_eci_m` (m): with
    /// [`Illumination::Shadow`] 0 in the cylindrical Earth shadow and 1 outside it
    /// ([`super::sunlit_fraction`]); always 1 when `sunlit`, always 0 in `eclipse`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a non-finite position.
    pub fn sunlit_fraction(&self, r_eci_m: &Vector3<f64>) -> Result<f64, ChargingError> {
        match self.illumination {
            Illumination::Shadow => super::sunlit_fraction(r_eci_m, &self.sun_direction_eci),
            fixed => {
                for x in r_eci_m.iter() {
                    check_param("position component (ECI)", *x, "m", "finite", |_| true)?;
                }
                Ok(if fixed == Illumination::Sunlit {
                    1.0
                } else {
                    0.0
                })
            }
        }
    }

    /// One craft in this plasma: its surface from `craft` and its sphere radius
    /// `radius_m` (m), lit by `sunlit_fraction` (in `[0, 1]`, e.g. from
    /// [`Self::sunlit_fraction`]), moving at the ECI speed `speed_m_s` (m/s, >= 0): the
    /// ion flow past it is `|speed - v_bulk|`.
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a bad radius, area, fraction or speed.
    pub fn craft(
        &self,
        craft: &CraftPlasmaSettings,
        radius_m: f64,
        speed_m_s: f64,
        sunlit_fraction: f64,
    ) -> Result<MaxwellianCraft, ChargingError> {
        let speed = check_param("craft speed", speed_m_s, "m/s", ">= 0", |x| x >= 0.0)?;
        let surface = craft.surface(radius_m)?.lit(sunlit_fraction)?;
        MaxwellianCraft::try_new(
            self.plasma,
            self.photoemission,
            surface,
            (speed - self.ion_bulk_speed_m_s).abs(),
        )
    }
}

/// Both craft of a run in the plasma: what the truth dynamics needs to find each craft's
/// potential (the root of its total current) every control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasmaPair {
    /// The plasma.
    pub environment: PlasmaEnvironment,
    /// The chaser's surface and capacitance settings.
    pub chaser: CraftPlasmaSettings,
    /// The target's surface and capacitance settings.
    pub target: CraftPlasmaSettings,
    /// Chaser sphere radius, m (the surface defaults).
    pub radius_chaser_m: f64,
    /// Target sphere radius, m.
    pub radius_target_m: f64,
    /// Bracket and tolerance of the potential roots.
    pub root: super::RootSettings,
    /// The target's charge-control guns, which hold its commanded potential where they
    /// can ([`super::hold`]); none: the target floats.
    pub target_guns: HoldingGuns,
}

impl PlasmaPair {
    /// Checks that both craft's surfaces and capacitances build with their radii (m).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] naming the key, prefixed `chaser.` or `target.`
    /// for the craft tables.
    pub fn try_new(
        environment: PlasmaEnvironment,
        chaser: CraftPlasmaSettings,
        target: CraftPlasmaSettings,
        radius_chaser_m: f64,
        radius_target_m: f64,
        root: super::RootSettings,
    ) -> Result<Self, ChargingError> {
        for (table, craft, r) in [
            ("chaser", &chaser, radius_chaser_m),
            ("target", &target, radius_target_m),
        ] {
            let named = |e| in_table(table, e);
            craft.surface(r).map_err(named)?;
            craft.capacitance_f(r).map_err(named)?;
        }
        root.validate()?;
        Ok(Self {
            environment,
            chaser,
            target,
            radius_chaser_m,
            radius_target_m,
            root,
            target_guns: HoldingGuns::default(),
        })
    }

    /// The same pair with the target's guns `target_guns`.
    #[must_use]
    pub fn with_target_guns(self, target_guns: HoldingGuns) -> Self {
        Self {
            target_guns,
            ..self
        }
    }

    /// What the target's guns do to hold the commanded `commanded_v` (V) at `target`:
    /// [`super::hold`] against the plasma's current on the target there.
    ///
    /// # Errors
    /// As [`Self::crafts`], or a non-finite potential.
    pub fn hold_target(
        &self,
        target: &CraftPlace,
        commanded_v: f64,
    ) -> Result<super::GunHold, ChargingError> {
        let env = &self.environment;
        let t = env.craft(
            &self.target,
            self.radius_target_m,
            target.speed_m_s,
            env.sunlit_fraction(&target.r_eci_m)?,
        )?;
        let environment_a = t.total_current_a(commanded_v)?;
        super::hold(&self.target_guns, commanded_v, environment_a)
    }
}

/// The potentials both craft settle at in the plasma with the currents their devices
/// drive, and the environment currents there.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SettledPotentials {
    /// Chaser potential, V.
    pub chaser_v: f64,
    /// Target potential, V.
    pub target_v: f64,
    /// Total environment current on the chaser at `chaser_v`, A (positive: raises it).
    pub chaser_environment_a: f64,
    /// Total environment current on the target at `target_v`, A.
    pub target_environment_a: f64,
}

/// Where a craft is and how it moves, for its charging: ECI position (m) and ECI speed
/// (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraftPlace {
    /// ECI position, m (the eclipse test).
    pub r_eci_m: Vector3<f64>,
    /// ECI speed, m/s (the ion flow past it).
    pub speed_m_s: f64,
}

impl PlasmaPair {
    /// The chaser and the target in the plasma at `chaser` and `target` (their sunlit
    /// fractions from the eclipse model).
    ///
    /// # Errors
    /// [`ChargingError::BadParameter`] for a non-finite position or speed.
    pub fn crafts(
        &self,
        chaser: &CraftPlace,
        target: &CraftPlace,
    ) -> Result<(MaxwellianCraft, MaxwellianCraft), ChargingError> {
        Ok((
            self.craft_at(Craft::Chaser, chaser)?,
            self.craft_at(Craft::Target, target)?,
        ))
    }

    /// The potentials the craft settle at (each the root of its total current: the
    /// environment's plus `chaser_device_a` / `target_device_a`, A, the currents its
    /// emitters and gun drive into it, positive when they raise its potential, e.g.
    /// `-(sum_j (I_j+ - I_j-) + s_g I_g)` on the chaser). Each settles in milliseconds
    /// (`C / |dI/dphi|`), so within a control period it is at the root. The environment
    /// current falls with the potential, so the root is unique.
    ///
    /// # Errors
    /// [`ChargingError::NoSignChange`] when a device current exceeds what the
    /// environment can return inside the bracket, or as [`Self::crafts`].
    pub fn settle(
        &self,
        chaser: &CraftPlace,
        target: &CraftPlace,
        chaser_device_a: f64,
        target_device_a: f64,
    ) -> Result<SettledPotentials, ChargingError> {
        self.settle_per_craft(chaser, target, chaser_device_a, target_device_a)
            .map_err(|(_, e)| e)
    }

    /// [`Self::settle`], its error with the craft it is about.
    ///
    /// # Errors
    /// As [`Self::settle`], with the craft whose current or root failed.
    pub fn settle_per_craft(
        &self,
        chaser: &CraftPlace,
        target: &CraftPlace,
        chaser_device_a: f64,
        target_device_a: f64,
    ) -> Result<SettledPotentials, (Craft, ChargingError)> {
        let c = self
            .craft_at(Craft::Chaser, chaser)
            .map_err(|e| (Craft::Chaser, e))?;
        let t = self
            .craft_at(Craft::Target, target)
            .map_err(|e| (Craft::Target, e))?;
        let settle = |craft: &MaxwellianCraft, name, device_a| {
            let device_a = check_param(name, device_a, "A", "finite", |_| true)?;
            let v = super::floating::root_v(
                |phi| Ok(craft.total_current_a(phi)? + device_a),
                &self.root,
            )?;
            Ok::<_, ChargingError>((v, craft.total_current_a(v)?))
        };
        let (chaser_v, chaser_environment_a) =
            settle(&c, "chaser device current", chaser_device_a).map_err(|e| (Craft::Chaser, e))?;
        let (target_v, target_environment_a) =
            settle(&t, "target device current", target_device_a).map_err(|e| (Craft::Target, e))?;
        Ok(SettledPotentials {
            chaser_v,
            target_v,
            chaser_environment_a,
            target_environment_a,
        })
    }

    /// One craft in the plasma at `place` (its sunlit fraction from the eclipse model).
    fn craft_at(&self, craft: Craft, place: &CraftPlace) -> Result<MaxwellianCraft, ChargingError> {
        let env = &self.environment;
        let (settings, radius_m) = match craft {
            Craft::Chaser => (&self.chaser, self.radius_chaser_m),
            Craft::Target => (&self.target, self.radius_target_m),
        };
        env.craft(
            settings,
            radius_m,
            place.speed_m_s,
            env.sunlit_fraction(&place.r_eci_m)?,
        )
    }

    /// The conditions under which a run in this plasma cannot go on whatever it commands,
    /// checked before it starts with both craft where they start (`chaser`, `target`:
    /// their sunlit fractions and speeds there) and `commands`, what the run may command.
    /// Every control step solves each craft's potential as the root of its total current
    /// inside the bracket ([`Self::settle`]); this refuses what makes that root impossible
    /// for every command (each condition is necessary for a root at every control step;
    /// the rounding `r` is the typical size of the charge balance's residual, whose sign
    /// changes from step to step, so within it a root exists only at some steps and a run
    /// fails at one of the first where it does not):
    ///
    /// 1. every current component of both craft is finite at the bracket's ends and at
    ///    0 V (the plan's first potential);
    /// 2. the chaser with the constant plan: its emitters and gun drive out the constant
    ///    `I_env` (to the charge balance's rounding `r`, of either sign), so its current
    ///    must exceed `I_env + r` at the lower end and be below `I_env - r` at the upper
    ///    one;
    /// 3. the chaser with the plan that knows the plasma: the devices drive out the
    ///    plasma's own current at the planned `V_c`, so some allowed `V_c` must have a
    ///    current below the lower end's and above the upper end's, each by more than `r`
    ///    (the current falls with the potential, so this is: `I(+V_lim) < I(lo) - r`,
    ///    `I(-V_lim) > I(hi) + r` and `I(lo) - I(hi) > 2 r`);
    /// 4. a target whose guns cannot drive the current its plasma needs at any allowed
    ///    `V_t` (no electron gun where the current is negative, no ion gun where it is
    ///    positive) floats: its own current must change sign between the ends.
    ///
    /// # Errors
    /// [`ChargingError::NonFiniteCurrent`] (condition 1),
    /// [`ChargingError::CannotFloat`] (2 to 4), or a bad position or speed.
    pub fn preflight(
        &self,
        chaser: &CraftPlace,
        target: &CraftPlace,
        commands: &PlasmaCommands,
    ) -> Result<(), ChargingError> {
        let c = self.craft_at(Craft::Chaser, chaser)?;
        let t = self.craft_at(Craft::Target, target)?;
        let (lo, hi) = (self.root.lo_v, self.root.hi_v);
        for (craft, model) in [(Craft::Chaser, &c), (Craft::Target, &t)] {
            for phi_v in [lo, 0.0, hi] {
                if !(lo..=hi).contains(&phi_v) {
                    continue;
                }
                let i = model.currents(phi_v)?;
                let total_a = i.total_a();
                let parts = [
                    (Component::Electron, i.electron_a),
                    (Component::Ion, i.ion_a),
                    (Component::Photoelectron, i.photoelectron_a),
                ];
                // The component that is not finite, else the largest one of a total
                // that overflows.
                let bad = parts.iter().find(|(_, v)| !v.is_finite()).or_else(|| {
                    (!total_a.is_finite())
                        .then(|| parts.iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())))
                        .flatten()
                });
                if let Some(&(component, value_a)) = bad {
                    return Err(ChargingError::NonFiniteCurrent {
                        craft,
                        component,
                        phi_v,
                        value_a,
                        total_a,
                    });
                }
            }
        }
        let r = commands.charge_rounding_a;
        let cannot = |craft, current_lo_a, current_hi_a, case| {
            Err(ChargingError::CannotFloat(CannotFloat {
                craft,
                lo_v: lo,
                hi_v: hi,
                current_lo_a,
                current_hi_a,
                case,
            }))
        };
        let (c_lo, c_hi) = (c.total_current_a(lo)?, c.total_current_a(hi)?);
        match self.environment.plan() {
            PlasmaPlan::Constant => {
                let i_env = commands.environment_current_a;
                if !(c_lo - i_env > r && c_hi - i_env < -r) {
                    return cannot(
                        Craft::Chaser,
                        c_lo,
                        c_hi,
                        Unbalanced::Constant {
                            environment_current_a: i_env,
                            tolerance_a: r,
                        },
                    );
                }
            }
            PlasmaPlan::Truth => {
                let v = commands.chaser_limit_v;
                let (minus, plus) = (c.total_current_a(-v)?, c.total_current_a(v)?);
                if !(plus < c_lo - r && minus > c_hi + r && c_lo - c_hi > 2.0 * r) {
                    return cannot(
                        Craft::Chaser,
                        c_lo,
                        c_hi,
                        Unbalanced::Truth {
                            limit_v: v,
                            current_at_minus_a: minus,
                            current_at_plus_a: plus,
                            tolerance_a: r,
                        },
                    );
                }
            }
        }
        let v = commands.target_limit_v;
        let (minus, plus) = (t.total_current_a(-v)?, t.total_current_a(v)?);
        // The current falls with the potential: negative somewhere in the range iff at
        // +V_t,max, positive somewhere iff at -V_t,max.
        let guns = &self.target_guns;
        let floats =
            (guns.electron.is_none() || plus >= 0.0) && (guns.ion.is_none() || minus <= 0.0);
        let (t_lo, t_hi) = (t.total_current_a(lo)?, t.total_current_a(hi)?);
        if floats && !(t_lo > 0.0 && t_hi < 0.0) {
            return cannot(Craft::Target, t_lo, t_hi, Unbalanced::Floating);
        }
        Ok(())
    }
}

/// What a run may command of the craft in a plasma ([`PlasmaPair::preflight`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasmaCommands {
    /// The largest `|V_c|` the allocation may command, V (> 0).
    pub chaser_limit_v: f64,
    /// The largest `|V_t|`, V (>= 0).
    pub target_limit_v: f64,
    /// The constant plan's environment current `I_env`, A.
    pub environment_current_a: f64,
    /// The rounding of the chaser's charge balance, A (>= 0): the typical size of the
    /// residual of the emitters' and gun's currents against their balance, which has
    /// either sign from one control step to the next (about half an ulp of the largest
    /// emitter current).
    pub charge_rounding_a: f64,
}
