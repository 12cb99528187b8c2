//! Physical constants (SI). docs/model.md: Earth and Coulomb constants used by default.

/// Earth's gravitational parameter, m^3/s^2 (EGM-96/WGS-84 value).
pub const MU_EARTH_M3_S2: f64 = 3.986_004_418e14;
/// Earth's equatorial radius, m (WGS-84).
pub const R_EARTH_M: f64 = 6_378_137.0;
/// Earth's second zonal harmonic J2, dimensionless.
pub const J2_EARTH: f64 = 1.082_626_68e-3;
/// Coulomb constant k_c = 1/(4 pi eps0), N m^2/C^2 (CODATA).
pub const K_COULOMB_N_M2_C2: f64 = 8.987_551_792_3e9;
/// Solar radiation pressure at 1 AU, N/m^2: 4.56e-6 = 1367 W/m^2 / c, the classic solar
/// constant (the measured 1361 W/m^2 would give 4.54e-6).
pub const SRP_1AU_N_M2: f64 = 4.56e-6;
/// Standard gravity g0, m/s^2 (for specific impulse conversions).
pub const G0_M_S2: f64 = 9.806_65;
/// Earth's rotation rate about the ECI z axis, rad/s (IERS nominal, Vallado 4th ed.).
pub const OMEGA_EARTH_RAD_S: f64 = 7.292_115e-5;
/// Elementary charge e, C (exact in the SI since 2019; CODATA 2018). Also the size of one
/// electronvolt in joules, and the factor between a temperature in eV and `k_B T` in J.
pub const ELEMENTARY_CHARGE_C: f64 = 1.602_176_634e-19;
/// One electronvolt, J (= [`ELEMENTARY_CHARGE_C`] numerically; exact, SI 2019).
pub const ELECTRONVOLT_J: f64 = ELEMENTARY_CHARGE_C;
/// Electron mass m_e, kg (CODATA 2018).
pub const ELECTRON_MASS_KG: f64 = 9.109_383_701_5e-31;
/// Proton mass m_p, kg (CODATA 2018).
pub const PROTON_MASS_KG: f64 = 1.672_621_923_69e-27;
/// Boltzmann constant k_B, J/K (exact in the SI since 2019; CODATA 2018). A temperature of
/// 1 eV is `ELECTRONVOLT_J / BOLTZMANN_J_K` = 11604.5 K.
pub const BOLTZMANN_J_K: f64 = 1.380_649e-23;
