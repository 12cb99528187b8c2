//! Physical constants (SI). MODEL.md: Earth and Coulomb constants used by default.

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
