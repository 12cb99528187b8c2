# Stubs of the extension module cdock._cdock (crates/cdock-py), written by hand except the
# result classes, whose lines come from their `result_class!` declarations (`cargo test -p
# cdock-py stub` fails when they differ, `CDOCK_BLESS=1` rewrites them). Checked against the
# built module by `python -m mypy.stubtest cdock._cdock` and tests/python/test_exports.py.
# Units: SI; angles in rad.
#
# The docstrings live here, and only here: crates/cdock-py/build.rs hands each to its item
# in the extension (`#[doc = py_doc!("name")]`, `"Class.name"` for a member), so `__doc__`
# and `help()` show this text, byte for byte. Keep the shape build.rs reads: the docstring
# first in the body, continuation lines indented as the body, no backslashes.

from collections.abc import Iterable
from os import PathLike
from typing import Any, ClassVar, Final, Literal, TypeAlias, final, overload

import numpy as np
import numpy.typing as npt

_F64: TypeAlias = npt.NDArray[np.float64]
_Path: TypeAlias = str | PathLike[str]

__all__ = [
    "BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C",
    "BASILISK_PROTON_MASS_KG",
    "ELEMENTARY_CHARGE_C",
    "J2_EARTH",
    "K_COULOMB_N_M2_C2",
    "MU_EARTH_M3_S2",
    "PROTON_MASS_KG",
    "R_EARTH_M",
    "Allocation",
    "Allocator",
    "ChargingCurrents",
    "ControlOutput",
    "CoulombForce",
    "DispersionReport",
    "FloatingPotential",
    "Lyapunov",
    "Ptsmc",
    "Rate",
    "Scenario",
    "SimResult",
    "Statistics",
    "SweepPlan",
    "ThrusterOutput",
    "__version__",
    "_cancel_running",
    "cartesian_from_mee",
    "chaser_from_lvlh",
    "classical_from_mee",
    "coulomb_force",
    "design_horizon",
    "dispersion_report",
    "electrospray_thrust",
    "gauss_matrix",
    "lower_bound",
    "maxwellian_currents",
    "maxwellian_floating_potential",
    "mee_from_cartesian",
    "mee_from_classical",
    "mee_rate",
    "phi",
    "relative_lvlh",
    "run",
    "run_demo",
    "series_columns",
    "settling_time",
    "spectrum_currents",
    "spectrum_floating_potential",
    "sweep",
]

__version__: Final[str]
MU_EARTH_M3_S2: Final[float]
R_EARTH_M: Final[float]
J2_EARTH: Final[float]
K_COULOMB_N_M2_C2: Final[float]
ELEMENTARY_CHARGE_C: Final[float]
PROTON_MASS_KG: Final[float]
BASILISK_PROTON_MASS_KG: Final[float]
BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C: Final[float]

# --- orbits -------------------------------------------------------------------------------

def mee_from_classical(coe: npt.ArrayLike) -> _F64:
    """Modified equinoctial elements from classical elements (paper eqs 1-6).

    Parameters
    ----------
    coe : array_like, shape (6,) or (N, 6)
        Classical elements ``a [m], e, i [rad], raan [rad], argp [rad], nu [rad]``
        with ``a > 0``, ``0 <= e < 1``, ``0 <= i < pi``.

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        MEE ``p [m], f, g, h, k, L [rad]``, ``L`` wrapped to [0, 2 pi).

    Raises
    ------
    ModelError
        Invalid elements (NaN, ``a <= 0``, ``e`` outside [0, 1), ``i`` outside
        [0, pi)); the message names the row of a batch.
    ShapeError
        ``coe`` is not of shape (6,) or (N, 6).
    """

def classical_from_mee(mee: npt.ArrayLike) -> _F64:
    """Classical elements from modified equinoctial elements.

    Parameters
    ----------
    mee : array_like, shape (6,) or (N, 6)
        MEE ``p [m], f, g, h, k, L [rad]`` with ``p > 0``, ``f^2 + g^2 < 1``.

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        ``a [m], e, i [rad], raan [rad], argp [rad], nu [rad]``, angles in [0, 2 pi).
        Where an angle is undefined: ``argp = 0`` for ``e = 0`` (``nu`` from the node),
        ``raan = 0`` for ``i = 0``.

    Raises
    ------
    ModelError
        Invalid MEE (NaN, ``p <= 0``, ``e >= 1``).
    ShapeError
        ``mee`` is not of shape (6,) or (N, 6).
    """

def cartesian_from_mee(
    mee: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64:
    """ECI position and velocity from modified equinoctial elements (paper eq 25 and the
    Betts velocity).

    Parameters
    ----------
    mee : array_like, shape (6,) or (N, 6)
        MEE ``p [m], f, g, h, k, L [rad]``.
    mu : float, optional
        Gravitational parameter, m^3/s^2 (default Earth, 3.986004418e14).

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        ``rx, ry, rz [m], vx, vy, vz [m/s]``, ECI.

    Raises
    ------
    ModelError
        Invalid MEE or ``mu``.
    ShapeError
        ``mee`` is not of shape (6,) or (N, 6).
    """

def mee_from_cartesian(
    rv: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64:
    """Modified equinoctial elements of the orbit through an ECI state.

    Parameters
    ----------
    rv : array_like, shape (6,) or (N, 6)
        ``rx, ry, rz [m], vx, vy, vz [m/s]``, ECI.
    mu : float, optional
        Gravitational parameter, m^3/s^2 (default Earth).

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        MEE ``p [m], f, g, h, k, L [rad]``, ``L`` in (-pi, pi].

    Raises
    ------
    ModelError
        NaN, ``r = 0``, rectilinear motion, an open orbit (``e >= 1``), a retrograde
        equatorial orbit (``i = 180 deg``, where MEE are singular), or a bad ``mu``.
    ShapeError
        ``rv`` is not of shape (6,) or (N, 6).
    """

def gauss_matrix(
    mee: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64:
    """Gauss matrix ``A(Delta)`` of paper eq 18 (eq 13 corrected): the rate of the MEE per
    unit non-gravitational acceleration in the spacecraft's RTN frame.

    Parameters
    ----------
    mee : array_like, shape (6,) or (N, 6)
        MEE ``p [m], f, g, h, k, L [rad]``.
    mu : float, optional
        Gravitational parameter, m^3/s^2 (default Earth).

    Returns
    -------
    numpy.ndarray, shape (6, 3) or (N, 6, 3)
        Rows ``p, f, g, h, k, L``, columns ``u_R, u_T, u_N``; units ``(m, 1, 1, 1, 1,
        rad)`` per second per (m/s^2).

    Raises
    ------
    ModelError
        Invalid MEE or ``mu``.
    ShapeError
        ``mee`` is not of shape (6,) or (N, 6).
    """

def mee_rate(
    mee: npt.ArrayLike,
    accel_rtn_mps2: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64:
    """Rate of the MEE under an RTN acceleration, ``A(Delta) u + b(Delta)`` (paper eq 17).

    Parameters
    ----------
    mee : array_like, shape (6,) or (N, 6)
        MEE ``p [m], f, g, h, k, L [rad]``.
    accel_rtn_mps2 : array_like, shape (3,) or (N, 3)
        Non-gravitational acceleration, m/s^2, in the spacecraft's own RTN frame.
    mu : float, optional
        Gravitational parameter, m^3/s^2 (default Earth).

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        ``p_dot [m/s], f_dot, g_dot, h_dot, k_dot [1/s], L_dot [rad/s]``.

    Raises
    ------
    ModelError
        Invalid MEE, acceleration or ``mu``.
    ShapeError
        Wrong shapes, or different row counts.
    """

def relative_lvlh(target_rv: npt.ArrayLike, chaser_rv: npt.ArrayLike) -> _F64:
    """The chaser's position and velocity in the target's LVLH (Hill) frame.

    LVLH axes are the target's RTN axes (radial ``r/|r|``, transverse ``n x r``,
    normal ``(r x v)/|r x v|``) with the origin at the target:
    ``rho = C_t^T (r_c - r_t)`` and ``rho_dot = C_t^T (v_c - v_t) - omega x rho``, the
    rate seen in the rotating frame.

    Parameters
    ----------
    target_rv, chaser_rv : array_like, shape (6,) or (N, 6)
        ECI states ``r [m], v [m/s]``; a single row broadcasts against a batch.

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        ``rho_R, rho_T, rho_N [m], rho_dot_R, rho_dot_T, rho_dot_N [m/s]``, target LVLH.

    Raises
    ------
    ModelError
        NaN, ``r = 0`` or a target state without an orbit plane.
    ShapeError
        Wrong shapes, or different row counts.
    """

def chaser_from_lvlh(target_rv: npt.ArrayLike, rel: npt.ArrayLike) -> _F64:
    """Inverse of :func:`relative_lvlh`: the chaser's ECI state from the target's ECI
    state and the chaser's position and velocity in the target's LVLH frame.

    Parameters
    ----------
    target_rv : array_like, shape (6,) or (N, 6)
        Target ECI state ``r [m], v [m/s]``.
    rel : array_like, shape (6,) or (N, 6)
        ``rho [m], rho_dot [m/s]``, target LVLH (rate in the rotating frame).

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        Chaser ECI state ``r [m], v [m/s]``.

    Raises
    ------
    ModelError
        NaN, ``r = 0`` or a target state without an orbit plane.
    ShapeError
        Wrong shapes, or different row counts.
    """

# --- physics ------------------------------------------------------------------------------

@final
class CoulombForce:
    """The result of :func:`coulomb_force` (read-only).

    Attributes
    ----------
    force_eci_n : numpy.ndarray, shape (3,) or (N, 3)
        Force on the chaser, N, ECI (the force on the target is its negative).
    charge_target_c, charge_chaser_c : numpy.ndarray, shape () or (N,)
        Charges ``q_t``, ``q_c`` the model implies, C.
    distance_m : numpy.ndarray, shape () or (N,)
        Centre distance ``d = |r_c - r_t|``, m.
    """
    @property
    def force_eci_n(self) -> _F64:
        """Force on the chaser, N, ECI, shape (3,) or (N, 3); the force on the target is its
        negative.
        """
    @property
    def charge_target_c(self) -> _F64:
        """Target charge ``q_t``, C, shape () or (N,)."""
    @property
    def charge_chaser_c(self) -> _F64:
        """Chaser charge ``q_c``, C, shape () or (N,)."""
    @property
    def distance_m(self) -> _F64:
        """Centre distance ``d = |r_c - r_t|``, m, shape () or (N,)."""
    def as_dict(self) -> dict[str, _F64]:
        """The fields as a dict of arrays."""

def coulomb_force(
    target_pos: npt.ArrayLike,
    chaser_pos: npt.ArrayLike,
    v_t: npt.ArrayLike,
    v_c: npt.ArrayLike,
    model: str = "point",
    *,
    radius_target_m: npt.ArrayLike | None = None,
    radius_chaser_m: npt.ArrayLike | None = None,
    debye_length_m: float | None = None,
    k_c: float = ...,
) -> CoulombForce:
    """Electrostatic force between the two spherical craft (paper eqs 26-27, eq 27
    corrected; docs/model.md section 3).

    Parameters
    ----------
    target_pos, chaser_pos : array_like, shape (3,) or (N, 3)
        Sphere centres, m, ECI.
    v_t, v_c : float or array_like, shape (N,)
        Target and chaser potentials, V, relative to the surrounding plasma.
    model : {"point", "debye", "two_sphere"}, optional
        ``"point"`` (default): isolated point charges ``q = R V / k_c``, the paper's
        model; ``"debye"``: Debye-shielded plasma, needs ``debye_length_m``;
        ``"two_sphere"``: the two-sphere elastance (mutual capacitance) model for close
        proximity, which equals Basilisk's multi-sphere method with one sphere each.
    radius_target_m, radius_chaser_m : float or array_like, shape (N,), optional
        Sphere radii, m (default 1).
    debye_length_m : float, optional
        Debye length, m, for ``model="debye"`` only (about 200 m at GEO).
    k_c : float, optional
        Coulomb constant, N m^2/C^2 (default CODATA 8.9875517923e9; Basilisk uses
        8.99e9).

    Returns
    -------
    CoulombForce
        ``force_eci_n`` (3,) or (N, 3), N, ECI, on the chaser (like signs repel);
        ``charge_target_c``, ``charge_chaser_c`` (C) and ``distance_m`` (m), shape ()
        or (N,). Arguments given per row broadcast against single values.

    Raises
    ------
    ModelError
        Intersecting spheres (``d < R_t + R_c``), non-positive radii, ``k_c`` or Debye
        length, NaN, overflow, or an unknown ``model``.
    ShapeError
        Wrong shapes, or different row counts.
    """

@final
class ThrusterOutput:
    """The result of :func:`electrospray_thrust` (read-only); every field has the broadcast
    shape of the inputs, () or (N,).

    Attributes
    ----------
    thrust_n : numpy.ndarray
        Thrust, N (zero when cut off).
    v_eff_v : numpy.ndarray
        Effective accelerating voltage ``V_eff = V_th + kappa V_c``, V (may be <= 0).
    mass_flow_kg_s : numpy.ndarray
        Propellant flow ``I / (q/m)``, kg/s (zero when cut off).
    emitted_current_a : numpy.ndarray
        Signed current leaving the craft, ``kappa I``, A (zero when cut off).
    cut_off : numpy.ndarray of bool
        ``True`` where ``V_eff <= 0``: the beam cannot escape the craft's potential.
    """
    @property
    def thrust_n(self) -> _F64:
        """Thrust, N (zero when cut off), shape () or (N,)."""
    @property
    def v_eff_v(self) -> _F64:
        """Effective accelerating voltage ``V_eff = V_th + kappa V_c``, V (may be <= 0)."""
    @property
    def mass_flow_kg_s(self) -> _F64:
        """Propellant mass flow ``I / (q/m)``, kg/s (zero when cut off)."""
    @property
    def emitted_current_a(self) -> _F64:
        """Signed current leaving the craft ``kappa I``, A (zero when cut off)."""
    @property
    def cut_off(self) -> npt.NDArray[np.bool_]:
        """``True`` where ``V_eff <= 0``: the beam cannot escape the craft's potential."""
    def as_dict(self) -> dict[str, npt.NDArray[Any]]:
        """The fields as a dict of arrays."""

def electrospray_thrust(
    current_a: npt.ArrayLike,
    v_c: npt.ArrayLike,
    polarity: npt.ArrayLike | None = None,
    *,
    # BEGIN GENERATED: actuator.thrusters
    v_th_v: float = 1500.0,
    q_over_m: float = 5e5,
    # END GENERATED: actuator.thrusters
    current_max_a: float | None = None,
) -> ThrusterOutput:
    """Thrust of one bipolar electrospray emitter (paper eqs 28-29; docs/model.md section 4).

    ``V_eff = V_th + kappa V_c`` and ``F = I sqrt(2 V_eff / (q/m))``; a positively
    charged craft speeds positive ions up and slows negative ones. Where
    ``V_eff <= 0`` the beam cannot escape: thrust, flow and emitted current are zero.

    Parameters
    ----------
    current_a : float or array_like, shape (N,)
        Emitter current ``I``, A (>= 0).
    v_c : float or array_like, shape (N,)
        Chaser potential ``V_c``, V.
    polarity : int or array_like, shape (N,), optional
        ``kappa``: +1 (default) emits positive ions, -1 negative ions.
    v_th_v : float, optional
        Extraction voltage ``V_th``, V (default 1500).
    q_over_m : float, optional
        Propellant specific charge ``q/m``, C/kg (default 5e5, ionic-liquid ions).
    current_max_a : float, optional
        Emitter current limit ``I_max``, A; currents above it are refused. Default: no
        limit.

    Returns
    -------
    ThrusterOutput
        ``thrust_n`` (N), ``v_eff_v`` (V), ``mass_flow_kg_s`` (kg/s),
        ``emitted_current_a`` (A) and ``cut_off`` (bool), each of shape () or (N,).

    Raises
    ------
    ModelError
        Negative current (or above ``current_max_a``), a polarity other than +-1,
        non-positive ``v_th_v`` or ``q_over_m``, NaN.
    ShapeError
        Wrong shapes, or different row counts.
    """

# --- charging -----------------------------------------------------------------------------

@final
class ChargingCurrents:
    """Currents of one craft at one potential, per component (read-only); every field has the
    broadcast shape of the inputs, () or (N,).

    Attributes
    ----------
    electron_a, ion_a : numpy.ndarray
        Collected plasma electrons (<= 0) and ions (>= 0), A.
    see_electron_a, see_ion_a, backscatter_a : numpy.ndarray
        Secondary electrons under electron and ion impact, backscattered electrons
        (>= 0, A; zero for a Maxwellian plasma).
    photoelectron_a : numpy.ndarray
        Photoelectrons leaving the sunlit area (>= 0), A.
    total_a : numpy.ndarray
        Sum of the components, A (positive raises the potential).
    slope_a_per_v : numpy.ndarray
        ``dI/dphi`` of the total, A/V.
    """
    @property
    def electron_a(self) -> _F64:
        """Collected plasma electrons, A."""
    @property
    def ion_a(self) -> _F64:
        """Collected plasma ions, A."""
    @property
    def see_electron_a(self) -> _F64:
        """Secondary electrons under electron impact, A."""
    @property
    def see_ion_a(self) -> _F64:
        """Secondary electrons under ion impact, A."""
    @property
    def backscatter_a(self) -> _F64:
        """Backscattered electrons, A."""
    @property
    def photoelectron_a(self) -> _F64:
        """Photoelectrons, A."""
    @property
    def total_a(self) -> _F64:
        """Total current, A."""
    @property
    def slope_a_per_v(self) -> _F64:
        """`dI/dphi` of the total, A/V."""
    def as_dict(self) -> dict[str, _F64]:
        """The fields as a dict of arrays."""

@final
class FloatingPotential:
    """A floating potential (read-only); every field has the broadcast shape of the inputs,
    () or (N,).

    Attributes
    ----------
    phi_v : numpy.ndarray
        Floating potential (zero total current), V, relative to the plasma far away.
    slope_a_per_v : numpy.ndarray
        ``dI/dphi`` of the total current there, A/V (negative: the potential is stable).
    tau_s : numpy.ndarray or None
        Charging time constant ``C / |dI/dphi|``, s; ``None`` when no capacitance was given.
    """
    @property
    def phi_v(self) -> _F64:
        """Floating potential, V."""
    @property
    def slope_a_per_v(self) -> _F64:
        """`dI/dphi` there, A/V."""
    @property
    def tau_s(self) -> _F64 | None:
        """`C / |dI/dphi|`, s, or `None`."""
    def as_dict(self) -> dict[str, _F64 | None]:
        """The fields as a dict (``tau_s`` may be ``None``)."""

def maxwellian_currents(
    phi: npt.ArrayLike,
    *,
    n_e: npt.ArrayLike,
    t_e: npt.ArrayLike,
    n_i: npt.ArrayLike,
    t_i: npt.ArrayLike,
    area_m2: npt.ArrayLike,
    sunlit_area_m2: npt.ArrayLike | None = None,
    ram_area_m2: npt.ArrayLike | None = None,
    ion_flow_speed: npt.ArrayLike | None = None,
    j_ph: npt.ArrayLike | None = None,
    t_ph: float = 2.0,
    ion_mass_kg: float = ...,
    ram_area: Literal["projected", "sunlit"] = "projected",
) -> ChargingCurrents:
    """Currents of a craft in a Maxwellian plasma, orbit-motion limited (Hammerl &
    Schaub 2024, as Basilisk's ``spacecraftChargingDynamics``).

    Electrons ``-I_e0 exp(phi/T_e)`` (phi <= 0) or ``-I_e0 (1 + phi/T_e)``; ions
    ``I_i0 (1 - phi/T_i)`` (phi <= 0) or ``I_i0 exp(-phi/T_i)``, with
    ``I_0 = A q n v / 4`` and ``v = sqrt(8 q T / (pi m))``; when the ion flow is faster
    than ``v_i``, the ram current ``q n_i v_rel A_ram`` instead; photoelectrons
    ``j_ph A_sun`` (phi <= 0) or ``j_ph A_sun exp(-phi/T_ph)``.

    Parameters
    ----------
    phi : float or array_like, shape (N,)
        Craft potential, V, relative to the plasma far away.
    n_e, n_i : float or array_like, shape (N,)
        Electron and ion densities, m^-3 (>= 0).
    t_e, t_i : float or array_like, shape (N,)
        Electron and ion temperatures, eV (> 0).
    area_m2 : float or array_like, shape (N,)
        Total surface area ``A``, m^2 (> 0).
    sunlit_area_m2 : float or array_like, shape (N,), optional
        Sunlit area ``A_sun``, m^2, in ``[0, A]`` (default 0: eclipse).
    ram_area_m2 : float or array_like, shape (N,), optional
        Cross-section facing the ion flow, m^2, in ``[0, A]`` (default ``A / 4``, a
        sphere's).
    ion_flow_speed : float or array_like, shape (N,), optional
        Speed of the ion flow relative to the craft, m/s (>= 0, default 0).
    j_ph : float or array_like, shape (N,), optional
        Photoelectron current density, A/m^2 (>= 0, default 2e-5).
    t_ph : float, optional
        Photoelectron temperature, eV (> 0, default 2).
    ion_mass_kg : float, optional
        Ion mass, kg (default the CODATA 2018 proton mass; Basilisk uses
        ``BASILISK_PROTON_MASS_KG``).
    ram_area : {"projected", "sunlit"}, optional
        Area of the ram current: ``"projected"`` (default, the physics) or ``"sunlit"``
        (Basilisk compatibility).

    Returns
    -------
    ChargingCurrents
        Components, total and ``dI/dphi``, each of shape () or (N,).

    Raises
    ------
    ModelError
        A negative density, a non-positive temperature or area, an area out of range,
        NaN, an unknown ``ram_area``.
    ShapeError
        Wrong shapes, or different row counts.
    KeyboardInterrupt
        Ctrl-C during a batch of 64 rows or more (it stops before the next row).
    """

def maxwellian_floating_potential(
    *,
    n_e: npt.ArrayLike,
    t_e: npt.ArrayLike,
    n_i: npt.ArrayLike,
    t_i: npt.ArrayLike,
    area_m2: npt.ArrayLike,
    sunlit_area_m2: npt.ArrayLike | None = None,
    ram_area_m2: npt.ArrayLike | None = None,
    ion_flow_speed: npt.ArrayLike | None = None,
    j_ph: npt.ArrayLike | None = None,
    t_ph: float = 2.0,
    ion_mass_kg: float = ...,
    ram_area: Literal["projected", "sunlit"] = "projected",
    capacitance_f: npt.ArrayLike | None = None,
    lo_v: float = ...,
    hi_v: float = 4e5,
    tol_v: float = 1e-9,
) -> FloatingPotential:
    """Floating potential (zero total current) of a craft in a Maxwellian plasma, and its
    charging time constant ``C / |dI/dphi|``; the currents as in
    :func:`maxwellian_currents`, the root by Brent's method in ``[lo_v, hi_v]``.

    Parameters
    ----------
    n_e, t_e, n_i, t_i, area_m2, sunlit_area_m2, ram_area_m2, ion_flow_speed, j_ph, t_ph, ion_mass_kg, ram_area
        As :func:`maxwellian_currents`.
    capacitance_f : float or array_like, shape (N,), optional
        Capacitance ``C``, F (> 0; a sphere of radius ``R``: ``R / k_c``). Without it
        ``tau_s`` is ``None``.
    lo_v, hi_v : float, optional
        Bracket of the root, V (default Basilisk's -4e5, 4e5).
    tol_v : float, optional
        Tolerance of the root, V (default 1e-9).

    Returns
    -------
    FloatingPotential
        ``phi_v`` (V), ``slope_a_per_v`` (A/V), ``tau_s`` (s, or ``None``), each of
        shape () or (N,).

    Raises
    ------
    ModelError
        Bad parameters as :func:`maxwellian_currents`, a bad bracket or tolerance, a
        zero slope, or no sign change of the current in the bracket (no floating
        potential there).
    CdockError
        The root finder did not converge.
    ShapeError
        Wrong shapes, or different row counts.
    KeyboardInterrupt
        Ctrl-C during a batch of 64 rows or more (it stops before the next row).
    """

def spectrum_currents(
    phi: npt.ArrayLike,
    energies_ev: npt.ArrayLike,
    electron_flux: npt.ArrayLike,
    ion_flux: npt.ArrayLike,
    *,
    area_m2: float,
    sunlit_area_m2: npt.ArrayLike | None = None,
    yield_see_electron: npt.ArrayLike | None = None,
    yield_see_ion: npt.ArrayLike | None = None,
    yield_backscatter: npt.ArrayLike | None = None,
    j_ph: float = 4e-5,
    t_ph: float = 2.0,
    t_see: float = 5.0,
    t_bs: float = 5.0,
    min_energy_ev: float = 0.1,
    trapezoids: int = 1000,
    elementary_charge_c: float = ...,
) -> ChargingCurrents:
    """Currents of a craft in a plasma given by tabulated differential flux spectra, with
    optional secondary-electron (electron- and ion-induced) and backscatter yields, as
    Basilisk's ``spacecraftChargingEquilibrium`` computes them: ``I = -+ q A INT
    Y(E) E/(E -+ phi) F(E -+ phi) dE`` by the trapezoid rule, emissions times
    ``exp(-phi/T)`` for ``phi > 0``, photoelectrons as :func:`maxwellian_currents`.

    Parameters
    ----------
    phi : float or array_like, shape (N,)
        Craft potential, V.
    energies_ev : array_like, shape (K,)
        Energy grid, eV (> 0, strictly increasing, K >= 2).
    electron_flux, ion_flux : array_like, shape (K,)
        One-sided differential number fluxes far from the craft, m^-2 s^-1 eV^-1
        (>= 0; ``pi`` times an isotropic intensity per steradian).
    area_m2 : float
        Total surface area, m^2 (> 0).
    sunlit_area_m2 : float or array_like, shape (N,), optional
        Sunlit area, m^2, in ``[0, A]`` (default 0).
    yield_see_electron, yield_see_ion, yield_backscatter : array_like, shape (K,), optional
        Yields on the grid (all three or none; none: no secondaries, no backscatter).
    j_ph : float, optional
        Photoelectron current density, A/m^2 (default Basilisk's 4e-5).
    t_ph, t_see, t_bs : float, optional
        Photo-, secondary and backscattered electron temperatures, eV (default 2, 5, 5).
    min_energy_ev : float, optional
        Lowest landing energy integrated, eV (default 0.1).
    trapezoids : int, optional
        Trapezoids per integral, 1 to 100 000 (default 1000).
    elementary_charge_c : float, optional
        Charge of the plasma currents, C (default exact;
        ``BASILISK_EQUILIBRIUM_ELEMENTARY_CHARGE_C`` reproduces Basilisk).

    Returns
    -------
    ChargingCurrents
        Components, total and ``dI/dphi``, each of shape () or (N,).

    Raises
    ------
    ModelError
        Bad tables (lengths, order, negative entries), parameters out of range, NaN.
    ShapeError
        Wrong shapes, or different row counts.
    KeyboardInterrupt
        Ctrl-C (it stops before the next row).
    """

def spectrum_floating_potential(
    energies_ev: npt.ArrayLike,
    electron_flux: npt.ArrayLike,
    ion_flux: npt.ArrayLike,
    *,
    area_m2: float,
    sunlit_area_m2: npt.ArrayLike | None = None,
    yield_see_electron: npt.ArrayLike | None = None,
    yield_see_ion: npt.ArrayLike | None = None,
    yield_backscatter: npt.ArrayLike | None = None,
    j_ph: float = 4e-5,
    t_ph: float = 2.0,
    t_see: float = 5.0,
    t_bs: float = 5.0,
    min_energy_ev: float = 0.1,
    trapezoids: int = 1000,
    elementary_charge_c: float = ...,
    capacitance_f: npt.ArrayLike | None = None,
    lo_v: float = ...,
    hi_v: float = 4e5,
    tol_v: float = 1e-9,
) -> FloatingPotential:
    """Floating potential and time constant of a craft in tabulated spectra (the currents
    of :func:`spectrum_currents`), vectorised over the sunlit area and capacitance.

    Parameters
    ----------
    energies_ev, electron_flux, ion_flux, area_m2, sunlit_area_m2, yield_see_electron, yield_see_ion, yield_backscatter, j_ph, t_ph, t_see, t_bs, min_energy_ev, trapezoids, elementary_charge_c
        As :func:`spectrum_currents`.
    capacitance_f : float or array_like, shape (N,), optional
        Capacitance, F (> 0). Without it ``tau_s`` is ``None``.
    lo_v, hi_v, tol_v : float, optional
        Bracket and tolerance of the root, V (default -4e5, 4e5, 1e-9).

    Returns
    -------
    FloatingPotential
        ``phi_v`` (V), ``slope_a_per_v`` (A/V), ``tau_s`` (s, or ``None``).

    Raises
    ------
    ModelError
        Bad tables or parameters, or no floating potential in the bracket.
    CdockError
        The root finder did not converge.
    ShapeError
        Wrong shapes, or different row counts.
    KeyboardInterrupt
        Ctrl-C (it stops before the next row).
    """

# --- control ------------------------------------------------------------------------------

def phi(x: npt.ArrayLike, m: float, q: float, *, radius: float = 0.0) -> _F64:
    """The predefined-time function ``Phi_{m,q}(x) = (1/(mq)) exp(|x|^{mq}) x / |x|^{mq}``
    (paper eqs 41-46, docs/model.md section 8), on a dimensionless vector ``x``.

    Parameters
    ----------
    x : float or array_like, shape (d,) or (N, d), 1 <= d <= 6
        Dimensionless argument(s); a batch applies ``Phi`` to each row.
    m, q : float
        Exponents, ``m >= 1``, ``0 < q <= 1/m``.
    radius : float, optional
        Inside ``|x| < radius`` ``Phi`` is the linear map matching it on the sphere
        (default 0: no regularisation; ``Phi(0) = 0`` still).

    Returns
    -------
    numpy.ndarray
        ``Phi(x)``, the shape of ``x``.

    Raises
    ------
    ControlError
        Bad exponents or radius, or ``|x|^{mq} > 700`` (``exp`` would overflow).
    ModelError
        NaN in ``x``, or a result that is not finite.
    IntegerOverflowError
        ``m`` or ``q`` an int beyond float64.
    ShapeError
        ``x`` of more than 2 dimensions or with more than 6 components.
    """

@overload
def settling_time(norm_x0: float, t_c_s: float, m: float, q: float) -> float:
    """Lemma 2's settling time of ``x_dot = -Phi_{m,q}(x)/T_c`` from ``|x0|``:
    ``T_c (1 - exp(-|x0|^{mq}))``, s, always below ``T_c``.

    Parameters
    ----------
    norm_x0 : float or array_like
        Initial norm ``|x0|`` (dimensionless, >= 0); any shape.
    t_c_s : float
        Predefined time ``T_c``, s (> 0).
    m, q : float
        Exponents, ``m >= 1``, ``0 < q <= 1/m``.

    Returns
    -------
    float or numpy.ndarray
        Settling time, s: a float for a number, else an array of the shape of
        ``norm_x0``.

    Raises
    ------
    ControlError
        Bad exponents or ``t_c_s``.
    ModelError
        A negative or NaN norm, or a result that is not finite.
    IntegerOverflowError
        ``t_c_s``, ``m`` or ``q`` an int beyond float64.
    """

@overload
def settling_time(norm_x0: npt.NDArray[Any], t_c_s: float, m: float, q: float) -> _F64: ...
@overload
def settling_time(norm_x0: npt.ArrayLike, t_c_s: float, m: float, q: float) -> float | _F64: ...

@final
class ControlOutput:
    """The result of one controller step (read-only): the command and the terms it is made
    of, ``demand = equivalent + switching + reaching`` (m/s^2, chaser RTN), the command
    ``accel_rtn_mps2`` being the demand after the actuator limit, and the tracking errors
    ``xi`` (6,) and ``sigma`` (3,).
    """
    @property
    def accel_rtn_mps2(self) -> _F64:
        """Commanded non-gravitational acceleration, m/s^2, chaser RTN, shape (3,) (after the
        actuator limit, if one is set).
        """
    @property
    def demand_rtn_mps2(self) -> _F64:
        """The unsaturated demand, m/s^2, chaser RTN, shape (3,)."""
    @property
    def saturated(self) -> bool:
        """Whether the actuator limit clipped the demand."""
    @property
    def xi(self) -> _F64:
        """Tracking error, shape (6,). PTSMC: ``(xi_p, xi_v)``, the scaled LVLH position error
        (dimensionless) and its rate (1/s). Lyapunov: the MEE error ``delta - delta_r``
        ``(m, 1, 1, 1, 1, rad)``.
        """
    @property
    def sigma(self) -> _F64:
        """PTSMC sliding variable ``sigma``, 1/s, target LVLH, shape (3,) (zeros for the
        Lyapunov law).
        """
    @property
    def equivalent_rtn_mps2(self) -> _F64:
        """Equivalent control (cancels the known dynamics, follows the reference), m/s^2,
        chaser RTN, shape (3,).
        """
    @property
    def switching_rtn_mps2(self) -> _F64:
        """Robust switching term (PTSMC: ``-gamma z/(|z| + eps_b)``), m/s^2, chaser RTN,
        shape (3,).
        """
    @property
    def reaching_rtn_mps2(self) -> _F64:
        """Convergence term (PTSMC: the ``Phi_2`` reaching law; Lyapunov: ``A^+ P^-1 xi``),
        m/s^2, chaser RTN, shape (3,).
        """
    def as_dict(self) -> dict[str, Any]:
        """The fields as a dict (arrays and a bool)."""

@final
class Ptsmc:
    """The predefined-time sliding-mode controller (paper eq 47 made well-posed, docs/model.md
    section 9), in target-LVLH form.

    ``xi_p = (rho - rho_r)/L``, ``xi_v = (rho_dot - rho_r_dot)/L``,
    ``sigma = xi_v + Phi_1(xi_p)/T1``, ``z = tau sigma``; the command makes ``z`` reach 0
    within ``T2`` and then ``xi_p`` within ``T1`` (absent saturation, for a matched
    disturbance below ``gamma``).

    Parameters
    ----------
    t1_s, t2_s : float
        Predefined times ``T1`` (sliding phase) and ``T2`` (reaching phase), s (> 0).
    length_scale_m : float
        Length scale ``L``, m (> 0): position errors are divided by it before ``Phi_1``.
    m1, q1, m2, q2 : float, optional
        Exponents of ``Phi_1`` (on ``xi_p``) and ``Phi_2`` (on ``z``): ``m >= 1``,
        ``0 < q <= 1/m``; defaults ``m1 q1 = 0.45``, ``m2 q2 = 0.8``. ``m1 q1 <= 1/2``
        keeps the control bounded at the settling instant.
    time_scale_s : float, optional
        ``tau``, s (> 0); default ``m1 q1 T1 / e``.
    gamma_mps2 : float, optional
        Switching gain, m/s^2 (>= 0, default 1e-8): the matched-disturbance bound.
    boundary_layer : float, optional
        ``eps_b`` in ``z`` (>= 0, default 0.01; 0 is a pure sign function).
    phi_radius : float, optional
        Radius of the linear ball of both ``Phi`` (dimensionless, default 1e-4).
    mu : float, optional
        Gravitational parameter of the controller's model, m^3/s^2 (default Earth).
    radius_target_m, radius_chaser_m, margin_m : float, optional
        Docking geometry, m (defaults 1, 1, 0.5): the docking point lies at
        ``R_t + R_c + margin`` along ``docking_axis_lvlh``.
    docking_axis_lvlh : array_like, shape (3,), optional
        Docking axis in target LVLH (normalised); default ``(0, -1, 0)``, V-bar behind.
    glide_start_lvlh_m : array_like, shape (3,), optional
        Start of a minimum-jerk glide of the reference, m, target LVLH (with
        ``glide_duration_s``, s); default: hold the docking point.
    glide_duration_s : float, optional
        Duration of the glide, s.
    force_max_n : float or array_like, shape (3,), optional
        Per-axis actuator authority, N, chaser RTN: demands above it are clipped and
        flagged ``saturated``. Default: no limit.

    Raises
    ------
    ControlError
        A parameter outside its range (the message names it, with unit and range).
    """
    def __new__(
        cls,
        t1_s: float,
        t2_s: float,
        length_scale_m: float,
        *,
        # BEGIN GENERATED: controller.ptsmc
        m1: float = 1.0,
        q1: float = 0.45,
        m2: float = 1.0,
        q2: float = 0.8,
        time_scale_s: float | None = None,
        gamma_mps2: float = 1e-8,
        boundary_layer: float = 0.01,
        phi_radius: float = 1e-4,
        # END GENERATED: controller.ptsmc
        # BEGIN GENERATED: orbit
        mu: float = ...,
        # END GENERATED: orbit
        # BEGIN GENERATED: geometry
        radius_target_m: float = 1.0,
        radius_chaser_m: float = 1.0,
        margin_m: float = 0.5,
        # END GENERATED: geometry
        docking_axis_lvlh: npt.ArrayLike | None = None,
        glide_start_lvlh_m: npt.ArrayLike | None = None,
        glide_duration_s: float | None = None,
        force_max_n: npt.ArrayLike | None = None,
    ) -> Ptsmc: ...
    @staticmethod
    def demo(limited: bool = True) -> Ptsmc:
        """The demo scenario's controller (docs/model.md section 12): ``T1 = T2 = 10 h``,
        ``L`` = the initial distance to the docking point (47.5 m), V-bar docking behind
        the target; with ``limited=True`` the per-axis authority of one boosted thruster
        at ``V_c = +20 kV`` (about 147 uN).
        """
    def step(
        self, t_s: float, target_mee: npt.ArrayLike, chaser_mee: npt.ArrayLike, mass_kg: float
    ) -> ControlOutput:
        """One control step from both craft's MEE.

        Parameters
        ----------
        t_s : float
            Time since the start of the run, s (the reference depends on it).
        target_mee, chaser_mee : array_like, shape (6,)
            MEE ``p [m], f, g, h, k, L [rad]`` of target and chaser.
        mass_kg : float
            Chaser mass, kg (> 0; used by the actuator limit).

        Returns
        -------
        ControlOutput

        Raises
        ------
        ModelError
            Invalid states or mass, NaN, or a command that would not be finite.
        IntegerOverflowError
            ``t_s`` or ``mass_kg`` an int beyond float64.
        ControlError
            ``exp()`` in ``Phi`` would overflow (errors far outside the declared scales).
        ShapeError
            A state not of shape (6,).
        """
    def step_cartesian(
        self, t_s: float, target_rv: npt.ArrayLike, chaser_rv: npt.ArrayLike, mass_kg: float
    ) -> ControlOutput:
        """One control step from both craft's ECI states ``r [m], v [m/s]`` (shape (6,)).

        Same as :meth:`step` without the MEE -> Cartesian conversion.
        """
    def initial_demand_mps2(self, norm_xi0: float = 1.0) -> float:
        """Predicted demand norm at the start, m/s^2, in closed form for a chaser at rest
        relative to the reference with scaled error ``|xi_p| = norm_xi0``:
        ``gamma + (L/(tau T2)) |Phi_2(z0)|``, ``|z0| = (tau/T1) |Phi_1(xi0)|`` (no drift
        compensation, no boundary layer).
        """
    def __getnewargs_ex__(self) -> tuple[tuple[float, float, float], dict[str, Any]]:
        """Pickle support (e.g. to send a controller to Dask workers): the constructor's
        arguments, rebuilt and re-validated by ``__new__``.
        """
    @property
    def guarantee_time_s(self) -> float:
        """``T1 + T2``, s: the predefined convergence time."""
    @property
    def docking_point_lvlh_m(self) -> _F64:
        """The docking point this controller steers to (its reference's), m, target LVLH, shape (3,)."""
    @property
    def force_max_n(self) -> _F64 | None:
        """Per-axis actuator authority, N, chaser RTN, shape (3,), or ``None``."""
    @property
    def params(self) -> dict[str, Any]:
        """The parameters and the reference, as a dict of the constructor's keywords."""

@final
class Lyapunov:
    """The paper's Lyapunov controller on the MEE error (eq 33, docs/model.md section 7), with
    the weighted right pseudo-inverse of ``A``: ``U = A^+ (Pi + P^-1 xi)``.

    ``V_dot = -xi^T xi`` holds only on the range of ``A``: the part of ``xi`` outside it
    (notably the ``L`` error of a near-equatorial orbit) is not actuated.

    Parameters
    ----------
    gain_inv_s : float or array_like, shape (6,)
        Diagonal of ``P^-1``, 1/s (each > 0), for ``p, f, g, h, k, L``; a number applies to
        all six (e.g. ``1/2000``).
    mu : float, optional
        Gravitational parameter, m^3/s^2 (default Earth).
    radius_target_m, radius_chaser_m, margin_m, docking_axis_lvlh, glide_start_lvlh_m,
    glide_duration_s, force_max_n
        As for :class:`Ptsmc`.

    Raises
    ------
    ControlError
        A non-positive gain or ``mu``, or a bad geometry.
    """
    def __new__(
        cls,
        gain_inv_s: npt.ArrayLike,
        *,
        # BEGIN GENERATED: orbit
        mu: float = ...,
        # END GENERATED: orbit
        # BEGIN GENERATED: geometry
        radius_target_m: float = 1.0,
        radius_chaser_m: float = 1.0,
        margin_m: float = 0.5,
        # END GENERATED: geometry
        docking_axis_lvlh: npt.ArrayLike | None = None,
        glide_start_lvlh_m: npt.ArrayLike | None = None,
        glide_duration_s: float | None = None,
        force_max_n: npt.ArrayLike | None = None,
    ) -> Lyapunov: ...
    def step(
        self, t_s: float, target_mee: npt.ArrayLike, chaser_mee: npt.ArrayLike, mass_kg: float
    ) -> ControlOutput:
        """One control step from both craft's MEE; arguments and errors as
        :meth:`Ptsmc.step`.
        """
    def __getnewargs_ex__(self) -> tuple[tuple[_F64], dict[str, Any]]:
        """Pickle support: the constructor's arguments, rebuilt and re-validated by
        ``__new__``.
        """
    @property
    def docking_point_lvlh_m(self) -> _F64:
        """The docking point this controller steers to (its reference's), m, target LVLH, shape (3,)."""
    @property
    def force_max_n(self) -> _F64 | None:
        """Per-axis actuator authority, N, chaser RTN, shape (3,), or ``None``."""
    @property
    def params(self) -> dict[str, Any]:
        """The parameters and the reference, as a dict of the constructor's keywords."""

# --- allocation ---------------------------------------------------------------------------

@final
class Allocation:
    """The result of :meth:`Allocator.allocate` (read-only). For one demand the fields are
    scalars (0-d arrays) and vectors of shape (3,); for N demands they gain a leading axis
    of N.

    Attributes
    ----------
    chaser_potential_v, target_potential_v : numpy.ndarray, shape () or (N,)
        Potentials ``V_c``, ``V_t``, V (``V_t`` is sent to the cooperative target).
    gun_current_a : numpy.ndarray, shape () or (N,)
        Chaser gun current ``I_g >= 0``, A (zero without a gun).
    thruster_currents_a : numpy.ndarray, shape (n, 2) or (N, n, 2)
        ``[I+, I-]`` of each of the n emitters, layout order, A.
    force_rtn_n, coulomb_force_rtn_n, thrust_force_rtn_n : numpy.ndarray, shape (3,) or (N, 3)
        Achieved total force, its Coulomb part and its thrust part on the chaser, N,
        chaser RTN.
    force_residual_rtn_n : numpy.ndarray, shape (3,) or (N, 3)
        Demand minus achieved force, N, chaser RTN (rounding-level when feasible).
    charge_balance_residual_a : numpy.ndarray, shape () or (N,)
        ``sum (I+ - I-) + s_g I_g - I_env``, A (rounding-level except for the simplified
        allocator, which has no charge balance).
    mass_flow_kg_s : numpy.ndarray, shape () or (N,)
        Propellant flow ``sum I / (q/m)``, kg/s.
    objective : numpy.ndarray, shape () or (N,)
        The value minimised: A^2 (sum of squares) or A (total current).
    feasible : numpy.ndarray of bool, shape () or (N,)
        Whether the demand was met.
    residual_n : numpy.ndarray, shape () or (N,)
        ``|F_demand - F_achieved|``, N, where infeasible; zero where feasible.
    """
    @property
    def chaser_potential_v(self) -> _F64:
        """Chaser potential ``V_c``, V."""
    @property
    def target_potential_v(self) -> _F64:
        """Target potential ``V_t``, V."""
    @property
    def gun_current_a(self) -> _F64:
        """Chaser gun current, A."""
    @property
    def thruster_currents_a(self) -> _F64:
        """``[I+, I-]`` per emitter, A, shape (n, 2) or (N, n, 2)."""
    @property
    def force_rtn_n(self) -> _F64:
        """Achieved force, N, chaser RTN."""
    @property
    def coulomb_force_rtn_n(self) -> _F64:
        """Coulomb part, N, chaser RTN."""
    @property
    def thrust_force_rtn_n(self) -> _F64:
        """Thrust part, N, chaser RTN."""
    @property
    def force_residual_rtn_n(self) -> _F64:
        """Demand minus achieved, N, chaser RTN."""
    @property
    def charge_balance_residual_a(self) -> _F64:
        """Charge-balance residual, A."""
    @property
    def mass_flow_kg_s(self) -> _F64:
        """Propellant flow, kg/s."""
    @property
    def objective(self) -> _F64:
        """Objective value (A^2 or A)."""
    @property
    def feasible(self) -> npt.NDArray[np.bool_]:
        """Whether the demand was met."""
    @property
    def residual_n(self) -> _F64:
        """Unmet force, N."""
    def as_dict(self) -> dict[str, npt.NDArray[Any]]:
        """The fields as a dict of arrays."""

@final
class Allocator:
    """The allocator of docs/model.md section 10: each demanded force on the chaser becomes the
    chaser and target potentials, the chaser's gun current and the currents of every
    emitter, with least current, force balance, charge balance and every limit (the same
    code the simulation runs each control step).

    Parameters
    ----------
    scenario : Scenario, optional
        A scenario with ``actuator.limit = "allocated"``: its ``[allocation]`` table,
        ``[actuator.thrusters]`` and sphere radii (``[geometry]``). Default: the hybrid
        demo (+-20 kV, 30 keV electron gun, six bipolar emitters, Debye length 200 m, the
        no_std active-set allocator).

    Raises
    ------
    ScenarioError
        The scenario does not use allocated actuation.
    ModelError
        An allocator that does not accept the configuration (e.g. the simplified one on a
        layout other than six-axis).

    Notes
    -----
    One ``Allocator`` may be shared by threads: their calls take turns (each waits, with
    the GIL released, for the one before), and every row starts cold, so each result is
    the same as from an allocator of its own.
    """
    def __new__(cls, scenario: Scenario | None = None) -> Allocator: ...
    @property
    def kind(self) -> Literal["active_set", "clarabel", "simplified"]:
        """``"active_set"``, ``"clarabel"`` or ``"simplified"``."""
    @property
    def thruster_count(self) -> int:
        """Number of emitters in the layout."""
    @property
    def thruster_directions_body(self) -> _F64:
        """Thrust direction of each emitter, shape (n, 3), chaser body frame (= chaser RTN)."""
    @property
    def chaser_voltage_limit_v(self) -> float:
        """Chaser potential limit in use, V: ``V_c,max``, or ``min V_th`` without a gun."""
    @property
    def target_voltage_max_v(self) -> float:
        """Target potential limit ``V_t,max``, V."""
    def allocate(
        self,
        force_rtn_n: npt.ArrayLike,
        target_from_chaser_rtn_m: npt.ArrayLike,
        *,
        max_potential_difference_v: npt.ArrayLike | None = None,
        environment_current_a: npt.ArrayLike | None = None,
        chaser_potential_v: npt.ArrayLike | None = None,
    ) -> Allocation:
        """Allocates one demand (arrays of shape (3,)) or N demands (shape (N, 3); scalars
        broadcast), in order, with the GIL released.

        Parameters
        ----------
        force_rtn_n : array_like, shape (3,) or (N, 3)
            Demanded force on the chaser ``m U``, N, chaser RTN.
        target_from_chaser_rtn_m : array_like, shape (3,) or (N, 3)
            Position of the target's centre relative to the chaser's, m, chaser RTN; its
            length is the centre distance (at least ``R_t + R_c``).
        max_potential_difference_v : float or array_like, shape (N,), optional
            Largest allowed ``|V_t - V_c|``, V (>= 0), e.g. inside the final distance
            before contact. Default: no limit.
        environment_current_a : float or array_like, shape (N,), optional
            Net current the chaser collects from the plasma ``I_env``, A (default 0).
        chaser_potential_v : float or array_like, shape (N,), optional
            Hold the chaser at this potential, V (within the limit) instead of searching
            for the best one.

        Returns
        -------
        Allocation

        Raises
        ------
        ModelError
            NaN, intersecting spheres, a negative potential-difference limit, a commanded
            potential outside the limit, or a charge balance no potential can meet (the
            row is named for a batch).
        ShapeError
            Wrong shapes, or batches of different lengths.
        IntegerOverflowError
            An int beyond float64 in an argument.
        KeyboardInterrupt
            Ctrl-C during a batch of 64 rows or more (it stops before the next row).
        """

# --- scenarios ----------------------------------------------------------------------------

@final
class Scenario:
    """A scenario: every physical and numerical parameter of a run, validated with the CLI's
    schema (docs/scenario.md lists every key, its unit and range).

    ``Scenario(path)`` is ``Scenario.from_file(path)``; ``Scenario.from_toml(text)`` and
    ``Scenario.from_dict(d)`` take the same content as a string or a dict. An empty
    scenario is the demo (every key defaults to it). Scenarios are immutable:
    :meth:`with_overrides` returns a modified copy. They pickle (for Dask workers) and
    compare equal when their content and name are equal.

    Parameters
    ----------
    path : str or os.PathLike
        A scenario TOML file.

    Raises
    ------
    ScenarioError
        Invalid content, with the CLI's message ``FILE:LINE:COLUMN: error: key `PATH`:
        ...`` and the attributes ``file``, ``line``, ``column``, ``key``, ``suggestion``
        (the nearest valid key for a misspelt one), ``expected`` and ``kind``.
    FileNotFoundError, OSError
        The file cannot be read.
    """

    __hash__: ClassVar[None]  # type: ignore[assignment]
    def __new__(cls, path: _Path) -> Scenario: ...
    @staticmethod
    def from_file(path: _Path) -> Scenario:
        """Reads a scenario file (the CLI's ``cdock run FILE``). Its name is the file's
        ``name`` key, else the file's stem.

        Parameters
        ----------
        path : str or os.PathLike
            The TOML file.

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            ``path:LINE:COLUMN: error: key `...`: ...`` (the CLI's message).
        FileNotFoundError, OSError
            The file cannot be read.
        """
    @staticmethod
    def from_toml(text: str, *, source: str = "<string>") -> Scenario:
        """Parses a scenario from TOML text.

        Parameters
        ----------
        text : str
            The TOML content (an empty string is the demo).
        source : str, optional
            How to name it in messages and in the run report (default ``"<string>"``).

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            ``<string>:LINE:COLUMN: error: key `...`: ...``.
        """
    @staticmethod
    def from_dict(d: dict[str, Any], *, source: str = "<dict>") -> Scenario:
        """A scenario from a dict with the file's structure (nested dicts for tables, e.g.
        ``{"controller": {"ptsmc": {"t1_s": 7200.0}}}``); lists and numpy arrays for
        arrays, ints accepted for floats.

        Parameters
        ----------
        d : dict
            The content.
        source : str, optional
            How to name it in messages (default ``"<dict>"``).

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            ``<dict>: error: key `...`: ...`` (no line and column); also for values TOML
            cannot hold (``None``, objects).
        TypeError
            ``d`` is not a dict.
        """
    def with_overrides(self, overrides: dict[str, Any]) -> Scenario:
        """A copy with parameters set by path, for parameter studies: the sweep file's paths
        (``"controller.ptsmc.t1_s"``, one array element ``"chaser.offset_lvlh_m[1]"``, or a
        whole table as a dict). A value of ``None`` removes the key, so that its default
        (or computed default, e.g. ``simulation.duration_s = T1 + T2``) applies again. The
        result is validated like a file; its source gets `` with overrides`` appended.

        Parameters
        ----------
        overrides : dict[str, object]
            Path -> value, applied in order; values in the file's units (SI, angles in
            degrees where the key says ``_deg``).

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            An unknown path (``suggestion`` holds the nearest key path), a value of the
            wrong type, or a value out of range; ``key`` names the path.
        TypeError
            ``overrides`` is not a dict or has non-string keys.
        """
    def get(self, path: str) -> Any:
        """The value at a path (``"controller.ptsmc.t1_s"``, ``"chaser.offset_lvlh_m[1]"``,
        a table as a dict); ``None`` for a key whose default is computed and not given.

        Raises
        ------
        ScenarioError
            Not a scenario key (with a suggestion).
        """
    def to_toml(self) -> str:
        """The scenario as TOML text with every key (defaults written out; keys whose default
        is computed only if given). ``Scenario.from_toml`` reads it back to an equal
        scenario.
        """
    def to_dict(self) -> dict[str, Any]:
        """The scenario as a dict (the structure of :meth:`to_toml`)."""
    @property
    def name(self) -> str:
        """Name: the ``name`` key, else the file's stem (``"scenario"`` for strings and dicts)."""
    @property
    def source(self) -> str:
        """Where it came from: the path as given, ``"<string>"`` or ``"<dict>"`` (plus
        `` with overrides``).
        """
    @property
    def controller(self) -> str:
        """``"ptsmc"`` or ``"lyapunov"``."""
    @property
    def guarantee_time_s(self) -> float | None:
        """``T1 + T2`` of the PTSMC, s (``None`` for the Lyapunov law)."""
    @property
    def duration_s(self) -> float:
        """Run length, s (``simulation.duration_s`` or its computed default)."""
    @property
    def warnings(self) -> list[str]:
        """What the CLI warns about before a run (e.g. an initial demand above the actuator
        authority, which voids the ``T1 + T2`` guarantee).
        """
    @property
    def preflight(self) -> dict[str, Any] | None:
        """The pre-flight check (PTSMC): ``initial_demand_mps2`` (m/s^2), ``authority_mps2``
        (m/s^2, ``None``: no limit) and ``exceeded``; ``None`` for the Lyapunov law.
        """
    def __reduce__(self) -> tuple[Any, tuple[str, str, str]]:
        """Pickle support: the canonical TOML text, the default name and the source."""
    @staticmethod
    def _restore(text: str, default_name: str, source: str) -> Scenario:
        """Unpickling: the inverse of ``__reduce__``."""
    def __eq__(self, value: object, /) -> bool: ...

@final
class SweepPlan:
    """The cases of a sweep file, exactly as ``cdock sweep`` makes them (the same parser,
    grid expansion and per-case seeds: case ``c`` draws from a ChaCha8 generator seeded with
    the master seed on stream ``c``, so a case depends only on its index). The sweep file
    format is in docs/cli.md.

    ``SweepPlan(path)`` is ``SweepPlan.from_file(path)``. Run the cases with
    :func:`cdock.sweep` or :func:`cdock.distributed.sweep`.

    Raises
    ------
    ScenarioError
        An invalid sweep file (``FILE:LINE:COLUMN: error: ...``) or base scenario.
    FileNotFoundError, OSError
        A file cannot be read.
    """
    def __new__(cls, path: _Path) -> SweepPlan: ...
    @staticmethod
    def from_file(path: _Path) -> SweepPlan:
        """Reads a sweep file; a relative ``sweep.base`` is read relative to it.

        Raises
        ------
        ScenarioError, FileNotFoundError, OSError
        """
    @staticmethod
    def from_toml(
        text: str, *, base_dir: _Path | None = None, source: str = "<string>"
    ) -> SweepPlan:
        """Parses a sweep file's text; a relative ``sweep.base`` is read relative to
        ``base_dir`` (default: the working directory).

        Raises
        ------
        ScenarioError, FileNotFoundError, OSError
        """
    @property
    def name(self) -> str:
        """The sweep's name (``sweep.name``, else the file's stem)."""
    @property
    def seed(self) -> int:
        """The master seed."""
    @property
    def samples(self) -> int:
        """Monte Carlo draws per grid point."""
    @property
    def base(self) -> str:
        """The base scenario: its file, ``"FILE [scenario]"`` or ``"<built-in demo>"``."""
    @property
    def parameter_columns(self) -> list[str]:
        """The parameter columns of ``cases.csv`` (array values one column per element,
        ``path[i]``).
        """
    def __len__(self) -> int: ...
    def case(self, index: int) -> Scenario:
        """The scenario of case ``index`` (negative indices count from the end).

        Raises
        ------
        ScenarioError
            The case's values make an invalid scenario (``cdock sweep`` reports the case as
            ``invalid``); ``case`` holds the index.
        IndexError
            No such case.
        IntegerOverflowError
            ``index`` beyond 64 bits.
        """
    def cases(self) -> list[Scenario]:
        """Every case's scenario, in case order.

        Raises
        ------
        ScenarioError
            The first invalid case (``case`` holds its index).
        """
    def case_values(self, index: int) -> dict[str, Any]:
        """The parameter values of case ``index``: column of :attr:`parameter_columns` ->
        value (as in ``cases.csv``).

        Raises
        ------
        IndexError
            No such case.
        IntegerOverflowError
            ``index`` beyond 64 bits.
        """

# --- runs ---------------------------------------------------------------------------------

@final
class SimResult:
    """The result of a closed-loop run (:func:`cdock.run`, :func:`cdock.sweep`,
    :func:`cdock.run_demo`). Pickles (for Dask workers).

    Attributes
    ----------
    series : dict[str, numpy.ndarray]
        One row per recorded control instant (N rows: every ``simulation.record_every``
        control steps, plus the first and last instants), SI units; the columns of
        ``timeseries.csv`` grouped by quantity (:func:`cdock.series_columns` lists them with
        their CSV names): ``t_s`` (N,) s; ``rho_m`` (N, 3) m and ``rho_dot_mps`` (N, 3)
        m/s, chaser relative to the target in target LVLH (rate in the rotating frame);
        ``dock_error_m`` (N,) m, distance to the docking point; ``u_rtn_mps2`` (N, 3)
        commanded and ``demand_rtn_mps2`` (N, 3) unsaturated acceleration, m/s^2, chaser
        RTN; ``saturated`` (N,) bool; ``mass_kg`` (N,) kg; ``stage`` (N,) int64,
        separations so far; ``sigma`` (N, 3) 1/s, target LVLH; ``xi`` (N, 6) tracking error
        (PTSMC: LVLH position error / length scale and its rate, 1/s; Lyapunov: MEE error
        ``p [m], f, g, h, k, L [rad]``); ``target_mee``, ``chaser_mee`` (N, 6) ``p [m], f,
        g, h, k, L [rad]``. Allocated runs add the actuator columns (``potentials_v``,
        ``gun_current_a``, ``thruster_currents_a``, ...), and runs in a plasma
        (``[environment.plasma]``) the plasma columns after them: ``actual_potentials_v``
        (N, 2) V, ``environment_currents_a`` (N, 2) A, ``target_gun_currents_a`` (N, 2) A
        (needed, emitted), ``gun_powers_w`` (N, 2) W (chaser, target). Runs with
        ``[uncertainty]`` add the knowledge columns last: ``nav_rho_m`` (N, 3) m and
        ``nav_rho_dot_mps`` (N, 3) m/s, the navigation solution (target LVLH);
        ``planned_force_rtn_n``, ``actual_force_rtn_n`` and ``planned_coulomb_force_rtn_n``
        (N, 3) N, chaser RTN; ``sensed_potentials_v`` and ``true_potentials_v`` (N, 2) V
        (target, chaser). Empty (``{}``) for a :func:`cdock.sweep` result without
        ``keep_series``.
    summary : dict[str, object]
        Plain Python values (``summary.json`` flattened): the core's summary, ``outcome``
        ("docked", "collision", "soft_contact", "timeout"), ``end_time_s`` (s),
        ``final_position_error_m``, ``final_velocity_error_mps``, ``min_distance_m``
        (centre distance), ``delta_v_mps`` (control delta-v), ``control_steps``,
        ``saturated_steps``, ``saturated_fraction``, ``peak_demand_mps2``,
        ``guarantee_time_s`` (``T1 + T2`` in s, or None), ``guarantee`` ("held", "missed",
        "void_saturated", "not_applicable", "undecided": a timeout before ``T1 + T2``),
        ``separations`` (list of dicts ``n, t_s, mass_after_kg, dv_rtn_mps``),
        ``propellant_kg``, ``thruster_delta_v_mps``, ``coulomb_impulse_ns``,
        ``peak_current_a``, ``max_charge_residual_a`` (zero for ideal actuation),
        ``final_mass_kg``; in a plasma only, ``max_potential_error_v`` (V),
        ``peak_gun_current_a``, ``gun_energy_j``, ``peak_target_gun_required_a``,
        ``peak_target_gun_current_a``, ``target_gun_energy_j``, ``target_gun_short_steps``;
        with ``[uncertainty]`` only, the largest knowledge errors
        ``max_navigation_position_error_m`` (m), ``max_navigation_velocity_error_mps``
        (m/s), ``max_potential_sensing_error_v`` (V), ``max_force_error_n`` (N) and
        ``draws`` (dict: what the error models drew for the run, docs/cli.md);
        and the run report:
        ``cdock_version``, ``scenario`` (``name``, ``source``, ``controller``), ``docked``,
        ``docking_time_s`` (or None), ``docking_point_lvlh_m`` (m, target LVLH),
        ``radius_target_m``, ``radius_chaser_m``, ``position_tolerance_m``, ``force_max_n``
        (per-axis limit in N, chaser RTN, or None), ``preflight`` (``initial_demand_mps2``,
        ``authority_mps2``, ``exceeded``, or None), ``actuation`` (allocated runs: the
        allocator and its limits, or None), ``warnings`` (list of str: the pre-flight
        warnings, then the finished run's; a run with ``allocation.allocator =
        "simplified"``, the eq 71 mode that keeps no charge balance, warns with its largest
        charge-balance residual in A).
    """
    def __new__(cls, series: dict[str, npt.NDArray[Any]], summary: dict[str, Any]) -> SimResult: ...
    def __getnewargs__(self) -> tuple[dict[str, npt.NDArray[Any]], dict[str, Any]]:
        """Pickle support (e.g. to return results from Dask workers)."""
    @property
    def series(self) -> dict[str, npt.NDArray[Any]]:
        """The time series, a dict of numpy arrays."""
    @property
    def summary(self) -> dict[str, Any]:
        """The summary, a dict of plain Python values."""
    def to_pandas(self) -> Any:
        """The time series as a pandas DataFrame: one column per scalar, in SI units; a
        vector column ``key`` of width 3 becomes ``key_x, key_y, key_z`` (the frame's
        axes: R, T, N for LVLH and RTN), any other width ``key_0 .. key_{k-1}``.

        Returns
        -------
        pandas.DataFrame
            N rows; dtypes float64, bool (``saturated``) and int64 (``stage``).

        Raises
        ------
        ImportError
            pandas is not installed (``pip install "cdock[pandas]"``).
        ValueError
            The result has no series (a sweep result without ``keep_series``).
        """

def run_demo(
    *, limited: bool = True, record_every: int | None = None, duration_s: float | None = None
) -> SimResult:
    """Runs the built-in demo, the paper's hybrid docking, with the GIL released.

    GEO (``a = 42164 km``, ``e = 0``, ``i = 0.05 deg``), chaser 50 m behind the target
    on V-bar at rest, docking point 2.5 m behind the target, 1 m spheres, chaser 150 kg
    with three 10 kg separations every 2.5 h, control period 1 s, J2 on both craft,
    PTSMC ``T1 = T2 = 10 h`` (docs/model.md section 12), with allocated actuation (sections
    10 and 11): every control step the allocator chooses the chaser and target
    potentials (up to +-20 kV), the 30 keV electron gun's current and the currents of six
    bipolar electrosprays, with the chaser's charge balanced, and the chaser feels the
    Coulomb force and the thrust. It docks at about 8.8 h on about 11 mg of propellant.
    The same as ``cdock.run(cdock.Scenario.from_file("scenarios/hybrid.toml"))`` and as
    ``cdock run`` without a file (the CLI's built-in scenario), with the source
    ``"<built-in demo>"``. The per-axis idealisation is ``scenarios/per_axis.toml``.

    Parameters
    ----------
    limited : bool, optional
        Allocate the command (default True); False: ideal actuators
        (``actuator.limit = "none"``: the PTSMC's command applied as it is).
    record_every : int, optional
        Record every this many control steps (>= 1; the demo's default is 60).
    duration_s : float, optional
        Run length in s (> 0; default ``T1 + T2`` = 72 000 s); a shorter run ends in a
        timeout before docking.

    Returns
    -------
    SimResult
        ``series`` (dict of arrays, N rows, with the allocation's columns when limited)
        and ``summary`` (dict of plain values).

    Raises
    ------
    ScenarioError
        ``record_every < 1`` (``key`` is ``simulation.record_every``) or a bad
        ``duration_s`` (``key`` is ``simulation.duration_s``).
    SimulationError
        The integrator or the allocator could not proceed.
    IntegerOverflowError
        ``record_every`` beyond 64 bits.
    KeyboardInterrupt
        Ctrl-C: the run stops within a control step.
    """

def run(scenario: Scenario) -> SimResult:
    """Runs a scenario with the GIL released: the same computation as ``cdock run FILE``,
    bit for bit (the same function in the Rust core), so ``series`` equals the CLI's
    ``timeseries.csv`` and ``summary`` its ``summary.json``.

    Parameters
    ----------
    scenario : Scenario
        The scenario (validated when it was made).

    Returns
    -------
    SimResult
        ``series`` (dict of (N, ...) arrays, SI) and ``summary`` (plain values).

    Raises
    ------
    SimulationError
        The simulation could not be completed (an integrator failure, an orbit driven
        open, a controller overflow): ``FILE: error: the simulation failed: ...``.
    TypeError
        ``scenario`` is not a :class:`Scenario`.
    KeyboardInterrupt
        Ctrl-C: the run stops within a control step (the simulation polls a
        cancellation flag that the waiting thread sets).
    """

@overload
def sweep(
    scenarios: Iterable[Scenario],
    workers: int | None = None,
    *,
    keep_series: bool = False,
    return_exceptions: Literal[False] = False,
) -> list[SimResult]:
    """Runs many scenarios in parallel in Rust (a local rayon pool of ``workers``
    threads) with the GIL released; results in input order. Deterministic: a case's
    result depends only on its scenario (per-case seeds are in the scenarios, e.g. from
    :class:`SweepPlan`), never on ``workers`` or on which case finishes first.

    Parameters
    ----------
    scenarios : iterable of Scenario
        The cases.
    workers : int, optional
        Threads, 1 to 1024 (never more than the cases); default one per core.
    keep_series : bool, optional
        Keep each case's time series (default False: ``series`` is ``{}`` and only the
        summaries are kept, so large sweeps stay small in memory).
    return_exceptions : bool, optional
        Put a failed case's exception in its place in the list instead of raising it
        (default False: the first failed case, in input order, is raised after every
        case ran).

    Returns
    -------
    list[SimResult]
        One per scenario, in input order.

    Raises
    ------
    SimulationError
        A case failed (``case`` holds its index; message ``case I: ...``).
    TypeError
        An item is not a :class:`Scenario`.
    ValueError
        ``workers`` outside 1 to 1024.
    IntegerOverflowError
        ``workers`` beyond 64 bits.
    KeyboardInterrupt
        Ctrl-C: the running cases stop within a control step.
    """

@overload
def sweep(
    scenarios: Iterable[Scenario],
    workers: int | None = None,
    *,
    keep_series: bool = False,
    return_exceptions: bool,
) -> list[SimResult | BaseException]: ...
def design_horizon(plan: SweepPlan | _Path, *, workers: int | None = None) -> dict[str, Any]:
    """The shortest predefined-time horizon ``T1 + T2`` (at the ratio ``T1 : T2`` of the
    sweep file's ``[design]`` table) for which the guarantee holds over the sweep's cases
    in at least the target fraction with the given confidence: the computation of
    ``cdock design SWEEP.toml`` (docs/cli.md), with the GIL released. Every horizon runs
    the same cases with the same draws, only ``controller.ptsmc.t1_s`` and ``t2_s`` set;
    the search scans the grid up to the first horizon that passes and bisects below it to
    the tolerance, reporting the bracket it is sure of.

    Parameters
    ----------
    plan : SweepPlan or str or os.PathLike
        The sweep (a :class:`SweepPlan`, or the path of its file).
    workers : int, optional
        Threads, 1 to 1024 (never more than the cases); default one per core. The result
        does not depend on it.

    Returns
    -------
    dict[str, object]
        What ``cdock design`` writes to ``design.json``: ``cases``, ``settings`` (ratio,
        target, confidence, horizon_min_s and horizon_max_s in s, scan_points,
        tolerance_s in s), ``cases_needed``, ``held_needed``, ``found``, ``horizon`` and
        ``failed_below`` (``horizon_s``, ``t1_s``, ``t2_s`` in s, ``phase``, ``held``,
        ``cases``, ``lower_bound``, ``passes``; ``None`` when absent) and
        ``evaluations`` (every horizon evaluated, in order, with its ``verdicts``).

    Raises
    ------
    ScenarioError
        The sweep cannot be designed on (``FILE:LINE:COLUMN: error: ...``): a Lyapunov
        base, a parameter varying ``t1_s`` or ``t2_s``, fewer cases than the target can
        be shown with; or an invalid sweep file.
    TypeError
        ``plan`` is neither a :class:`SweepPlan` nor a path.
    ValueError
        ``workers`` outside 1 to 1024.
    FileNotFoundError, OSError
        The file cannot be read.
    KeyboardInterrupt
        Ctrl-C: the running cases stop within a control step.
    """

def series_columns(
    controller: str = "ptsmc",
    thrusters: int | None = None,
    *,
    plasma: bool = False,
    uncertainty: bool = False,
) -> list[dict[str, Any]]:
    """The columns of :attr:`SimResult.series`, in ``timeseries.csv`` order.

    Parameters
    ----------
    controller : str, optional
        ``"ptsmc"`` (default) or ``"lyapunov"``: the CSV names of ``xi`` differ.
    thrusters : int, optional
        ``None`` (default): the columns of a run with ideal actuation. The number of
        thrusters of an allocated run (``actuator.limit = "allocated"``): its columns,
        with the actuator columns after the others.
    plasma : bool, optional
        ``True``: an allocated run in a plasma (``[environment.plasma]``), with the
        plasma columns after the actuator columns (needs ``thrusters``).
    uncertainty : bool, optional
        ``True``: a run with ``[uncertainty]``, with the knowledge columns last
        (navigation solution, planned and actual force, sensed and true potentials).

    Returns
    -------
    list[dict[str, object]]
        ``key`` (the series key), ``csv`` (the CSV column of each component),
        ``shape`` (per row: ``()``, ``(k,)``, or ``(thrusters, 2)`` for the currents),
        ``dtype`` (``"float64"``, ``"bool"``, ``"int64"``), ``unit`` (unit and frame),
        ``doc``, ``allocated_only`` (whether only allocated runs have it),
        ``plasma_only`` (whether only runs in a plasma have it) and
        ``uncertainty_only`` (whether only runs with ``[uncertainty]`` have it).

    Raises
    ------
    ValueError
        An unknown controller name, ``thrusters`` outside 1..=12, or ``plasma``
        without ``thrusters``.
    """

def _cancel_running() -> None:
    """Stops every ``run``, ``sweep``, ``run_demo`` and big ``Allocator.allocate`` call
    running in this process, on any thread: each raises ``KeyboardInterrupt`` within
    about 50 ms plus a control step. Used by :func:`cdock.distributed.sweep` after
    Ctrl-C for the runs of its in-process workers; not part of the public API.
    """

# --- dispersion report --------------------------------------------------------------------

@final
class Rate:
    """A rate over the cases with its one-sided lower confidence bounds at 90 % and 95 %
    (exact binomial, Clopper-Pearson; with no failure in ``n`` cases the bound is
    ``(1 - C)**(1/n)``). Dimensionless.

    Attributes
    ----------
    successes : int
        Cases that succeeded.
    cases : int
        All cases.
    rate : float
        ``successes / cases`` (0 without cases).
    lower_90, lower_95 : float
        The lower bounds at 90 % and 95 % confidence, in [0, 1].
    """

    __hash__: ClassVar[None]  # type: ignore[assignment]
    @property
    def successes(self) -> int: ...
    @property
    def cases(self) -> int: ...
    @property
    def rate(self) -> float: ...
    @property
    def lower_90(self) -> float: ...
    @property
    def lower_95(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Statistics:
    """The statistics of one figure of merit over the cases it is taken over, in its unit.

    Attributes
    ----------
    name : str
        The metric (``"docking_time_s"``, ...: the ``cases.csv`` column).
    unit : str
        Its unit (``"1"``: dimensionless).
    over : str
        ``"docked"`` or ``"completed"`` (every case that ran to its end).
    count : int
        Values in the sample (its finite values).
    mean, std : float
        Mean and sample standard deviation (``ddof = 1``; 0 for one value).
    mean_plus_3sigma : float
        ``mean + 3 std``.
    p0_135, p99_865 : float
        The 0.135 and 99.865 percentiles (``numpy.percentile``'s default, linear
        interpolation between closest ranks).
    min, max : float
        Smallest and largest value.
    """

    __hash__: ClassVar[None]  # type: ignore[assignment]
    @property
    def name(self) -> str: ...
    @property
    def unit(self) -> str: ...
    @property
    def over(self) -> str: ...
    @property
    def count(self) -> int: ...
    @property
    def mean(self) -> float: ...
    @property
    def std(self) -> float: ...
    @property
    def mean_plus_3sigma(self) -> float: ...
    @property
    def p0_135(self) -> float: ...
    @property
    def p99_865(self) -> float: ...
    @property
    def min(self) -> float: ...
    @property
    def max(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class DispersionReport:
    """The dispersion report of a sweep's results (:func:`dispersion_report`): the docking
    and guarantee-held rates with their lower confidence bounds over every case (a failed
    or invalid case counts as neither docked nor held), and the statistics of each figure
    of merit. The same report as ``stats.json["report"]`` of ``cdock sweep``.

    Attributes
    ----------
    cases, completed, invalid, failed, cancelled : int
        All cases; those that ran to their end; those given as a ``ScenarioError``; as
        another exception; not run.
    docked, guarantee_held : Rate
        Docked cases and cases whose predefined-time guarantee held, of all.
    metrics : dict[str, Statistics]
        By name, in report order: ``docking_time_s`` (s), ``propellant_kg`` (kg) and
        ``delta_v_mps`` (m/s) over the docked cases; ``final_position_error_m`` (m),
        ``min_distance_m`` (m, closest approach), ``peak_current_a`` (A) and
        ``saturated_fraction`` over the completed ones. A metric no case has is absent.
    """
    @property
    def cases(self) -> int: ...
    @property
    def completed(self) -> int: ...
    @property
    def invalid(self) -> int: ...
    @property
    def failed(self) -> int: ...
    @property
    def cancelled(self) -> int: ...
    @property
    def docked(self) -> Rate: ...
    @property
    def guarantee_held(self) -> Rate: ...
    @property
    def metrics(self) -> dict[str, Statistics]: ...
    def to_dict(self) -> dict[str, Any]:
        """The report as plain values: the ``report`` object of ``stats.json``, key for key."""

def dispersion_report(results: Iterable[SimResult | BaseException]) -> DispersionReport:
    """The dispersion report of a sweep's results, computed by the code behind
    ``stats.json["report"]`` of ``cdock sweep``: the docking and guarantee-held rates
    with their one-sided lower confidence bounds at 90 % and 95 %, and the mean,
    standard deviation, mean + 3 sigma, 0.135 and 99.865 percentiles, minimum and
    maximum of each figure of merit.

    Parameters
    ----------
    results : iterable of SimResult or BaseException
        One per case, e.g. ``cdock.sweep(plan.cases(), return_exceptions=True)``: a
        :class:`SimResult` is a case that ran (its ``summary`` is read); an exception
        in a case's place counts as an invalid case (a :class:`ScenarioError`) or a
        failed one (any other), neither docked nor held.

    Returns
    -------
    DispersionReport

    Raises
    ------
    TypeError
        An item is neither a :class:`SimResult` nor an exception (the message names
        its index).
    ValueError
        A result's summary lacks a field of the core's summary or has a wrong value
        (the message names the index and the key).
    """

def lower_bound(successes: int, trials: int, confidence: float) -> float:
    """The one-sided lower confidence bound on a success probability from ``successes``
    in ``trials`` independent cases (exact binomial, Clopper-Pearson): the
    ``1 - confidence`` quantile of ``Beta(successes, trials - successes + 1)``; with no
    failure ``(1 - confidence)**(1/trials)``, so 852 of 852 give 0.9973 at 90 %.

    Parameters
    ----------
    successes : int
        Cases that succeeded, 0 to ``trials``.
    trials : int
        All cases, >= 0.
    confidence : float
        In (0, 1), e.g. 0.9.

    Returns
    -------
    float
        The bound, dimensionless, in [0, 1] (0 when nothing succeeded).

    Raises
    ------
    ValueError
        ``confidence`` outside (0, 1) (or NaN), a negative count, or
        ``successes > trials``; the message names the value and the allowed range.
    TypeError
        A count that is not an int, a confidence that is not a number.
    IntegerOverflowError
        A count beyond 64 bits.
    """
