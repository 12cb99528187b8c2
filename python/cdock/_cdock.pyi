# Stubs of the extension module cdock._cdock (crates/cdock-py), written by hand except the
# result classes, whose lines come from their `result_class!` declarations (`cargo test -p
# cdock-py stub` fails when they differ, `CDOCK_BLESS=1` rewrites them). Checked against the
# built module by `python -m mypy.stubtest cdock._cdock` and tests/python/test_exports.py.
# Units: SI; angles in rad. Docstrings live in the Rust sources.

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

def mee_from_classical(coe: npt.ArrayLike) -> _F64: ...
def classical_from_mee(mee: npt.ArrayLike) -> _F64: ...
def cartesian_from_mee(
    mee: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64: ...
def mee_from_cartesian(
    rv: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64: ...
def gauss_matrix(
    mee: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64: ...
def mee_rate(
    mee: npt.ArrayLike,
    accel_rtn_mps2: npt.ArrayLike,
    *,
    # BEGIN GENERATED: orbit
    mu: float = ...,
    # END GENERATED: orbit
) -> _F64: ...
def relative_lvlh(target_rv: npt.ArrayLike, chaser_rv: npt.ArrayLike) -> _F64: ...
def chaser_from_lvlh(target_rv: npt.ArrayLike, rel: npt.ArrayLike) -> _F64: ...

# --- physics ------------------------------------------------------------------------------

@final
class CoulombForce:
    @property
    def force_eci_n(self) -> _F64: ...
    @property
    def charge_target_c(self) -> _F64: ...
    @property
    def charge_chaser_c(self) -> _F64: ...
    @property
    def distance_m(self) -> _F64: ...
    def as_dict(self) -> dict[str, _F64]: ...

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
) -> CoulombForce: ...

@final
class ThrusterOutput:
    @property
    def thrust_n(self) -> _F64: ...
    @property
    def v_eff_v(self) -> _F64: ...
    @property
    def mass_flow_kg_s(self) -> _F64: ...
    @property
    def emitted_current_a(self) -> _F64: ...
    @property
    def cut_off(self) -> npt.NDArray[np.bool_]: ...
    def as_dict(self) -> dict[str, npt.NDArray[Any]]: ...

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
) -> ThrusterOutput: ...

# --- charging -----------------------------------------------------------------------------

@final
class ChargingCurrents:
    @property
    def electron_a(self) -> _F64: ...
    @property
    def ion_a(self) -> _F64: ...
    @property
    def see_electron_a(self) -> _F64: ...
    @property
    def see_ion_a(self) -> _F64: ...
    @property
    def backscatter_a(self) -> _F64: ...
    @property
    def photoelectron_a(self) -> _F64: ...
    @property
    def total_a(self) -> _F64: ...
    @property
    def slope_a_per_v(self) -> _F64: ...
    def as_dict(self) -> dict[str, _F64]: ...

@final
class FloatingPotential:
    @property
    def phi_v(self) -> _F64: ...
    @property
    def slope_a_per_v(self) -> _F64: ...
    @property
    def tau_s(self) -> _F64 | None: ...
    def as_dict(self) -> dict[str, _F64 | None]: ...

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
) -> ChargingCurrents: ...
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
) -> FloatingPotential: ...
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
) -> ChargingCurrents: ...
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
) -> FloatingPotential: ...

# --- control ------------------------------------------------------------------------------

def phi(x: npt.ArrayLike, m: float, q: float, *, radius: float = 0.0) -> _F64: ...
@overload
def settling_time(norm_x0: float, t_c_s: float, m: float, q: float) -> float: ...
@overload
def settling_time(norm_x0: npt.NDArray[Any], t_c_s: float, m: float, q: float) -> _F64: ...
@overload
def settling_time(norm_x0: npt.ArrayLike, t_c_s: float, m: float, q: float) -> float | _F64: ...

@final
class ControlOutput:
    @property
    def accel_rtn_mps2(self) -> _F64: ...
    @property
    def demand_rtn_mps2(self) -> _F64: ...
    @property
    def saturated(self) -> bool: ...
    @property
    def xi(self) -> _F64: ...
    @property
    def sigma(self) -> _F64: ...
    @property
    def equivalent_rtn_mps2(self) -> _F64: ...
    @property
    def switching_rtn_mps2(self) -> _F64: ...
    @property
    def reaching_rtn_mps2(self) -> _F64: ...
    def as_dict(self) -> dict[str, Any]: ...

@final
class Ptsmc:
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
    def demo(limited: bool = True) -> Ptsmc: ...
    def step(
        self, t_s: float, target_mee: npt.ArrayLike, chaser_mee: npt.ArrayLike, mass_kg: float
    ) -> ControlOutput: ...
    def step_cartesian(
        self, t_s: float, target_rv: npt.ArrayLike, chaser_rv: npt.ArrayLike, mass_kg: float
    ) -> ControlOutput: ...
    def initial_demand_mps2(self, norm_xi0: float = 1.0) -> float: ...
    def __getnewargs_ex__(self) -> tuple[tuple[float, float, float], dict[str, Any]]: ...
    @property
    def guarantee_time_s(self) -> float: ...
    @property
    def docking_point_lvlh_m(self) -> _F64: ...
    @property
    def force_max_n(self) -> _F64 | None: ...
    @property
    def params(self) -> dict[str, Any]: ...

@final
class Lyapunov:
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
    ) -> ControlOutput: ...
    def __getnewargs_ex__(self) -> tuple[tuple[_F64], dict[str, Any]]: ...
    @property
    def docking_point_lvlh_m(self) -> _F64: ...
    @property
    def force_max_n(self) -> _F64 | None: ...
    @property
    def params(self) -> dict[str, Any]: ...

# --- allocation ---------------------------------------------------------------------------

@final
class Allocation:
    @property
    def chaser_potential_v(self) -> _F64: ...
    @property
    def target_potential_v(self) -> _F64: ...
    @property
    def gun_current_a(self) -> _F64: ...
    @property
    def thruster_currents_a(self) -> _F64: ...
    @property
    def force_rtn_n(self) -> _F64: ...
    @property
    def coulomb_force_rtn_n(self) -> _F64: ...
    @property
    def thrust_force_rtn_n(self) -> _F64: ...
    @property
    def force_residual_rtn_n(self) -> _F64: ...
    @property
    def charge_balance_residual_a(self) -> _F64: ...
    @property
    def mass_flow_kg_s(self) -> _F64: ...
    @property
    def objective(self) -> _F64: ...
    @property
    def feasible(self) -> npt.NDArray[np.bool_]: ...
    @property
    def residual_n(self) -> _F64: ...
    def as_dict(self) -> dict[str, npt.NDArray[Any]]: ...

@final
class Allocator:
    def __new__(cls, scenario: Scenario | None = None) -> Allocator: ...
    @property
    def kind(self) -> Literal["active_set", "clarabel", "simplified"]: ...
    @property
    def thruster_count(self) -> int: ...
    @property
    def thruster_directions_body(self) -> _F64: ...
    @property
    def chaser_voltage_limit_v(self) -> float: ...
    @property
    def target_voltage_max_v(self) -> float: ...
    def allocate(
        self,
        force_rtn_n: npt.ArrayLike,
        target_from_chaser_rtn_m: npt.ArrayLike,
        *,
        max_potential_difference_v: npt.ArrayLike | None = None,
        environment_current_a: npt.ArrayLike | None = None,
        chaser_potential_v: npt.ArrayLike | None = None,
    ) -> Allocation: ...

# --- scenarios ----------------------------------------------------------------------------

@final
class Scenario:
    __hash__: ClassVar[None]  # type: ignore[assignment]
    def __new__(cls, path: _Path) -> Scenario: ...
    @staticmethod
    def from_file(path: _Path) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, *, source: str = "<string>") -> Scenario: ...
    @staticmethod
    def from_dict(d: dict[str, Any], *, source: str = "<dict>") -> Scenario: ...
    def with_overrides(self, overrides: dict[str, Any]) -> Scenario: ...
    def get(self, path: str) -> Any: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def controller(self) -> str: ...
    @property
    def guarantee_time_s(self) -> float | None: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def preflight(self) -> dict[str, Any] | None: ...
    def __reduce__(self) -> tuple[Any, tuple[str, str, str]]: ...
    @staticmethod
    def _restore(text: str, default_name: str, source: str) -> Scenario: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class SweepPlan:
    def __new__(cls, path: _Path) -> SweepPlan: ...
    @staticmethod
    def from_file(path: _Path) -> SweepPlan: ...
    @staticmethod
    def from_toml(
        text: str, *, base_dir: _Path | None = None, source: str = "<string>"
    ) -> SweepPlan: ...
    @property
    def name(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def samples(self) -> int: ...
    @property
    def base(self) -> str: ...
    @property
    def parameter_columns(self) -> list[str]: ...
    def __len__(self) -> int: ...
    def case(self, index: int) -> Scenario: ...
    def cases(self) -> list[Scenario]: ...
    def case_values(self, index: int) -> dict[str, Any]: ...

# --- runs ---------------------------------------------------------------------------------

@final
class SimResult:
    def __new__(cls, series: dict[str, npt.NDArray[Any]], summary: dict[str, Any]) -> SimResult: ...
    def __getnewargs__(self) -> tuple[dict[str, npt.NDArray[Any]], dict[str, Any]]: ...
    @property
    def series(self) -> dict[str, npt.NDArray[Any]]: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    def to_pandas(self) -> Any: ...

def run_demo(
    *, limited: bool = True, record_every: int | None = None, duration_s: float | None = None
) -> SimResult: ...
def run(scenario: Scenario) -> SimResult: ...
@overload
def sweep(
    scenarios: Iterable[Scenario],
    workers: int | None = None,
    *,
    keep_series: bool = False,
    return_exceptions: Literal[False] = False,
) -> list[SimResult]: ...
@overload
def sweep(
    scenarios: Iterable[Scenario],
    workers: int | None = None,
    *,
    keep_series: bool = False,
    return_exceptions: bool,
) -> list[SimResult | BaseException]: ...
def design_horizon(plan: SweepPlan | _Path, *, workers: int | None = None) -> dict[str, Any]: ...
def series_columns(
    controller: str = "ptsmc",
    thrusters: int | None = None,
    *,
    plasma: bool = False,
    uncertainty: bool = False,
) -> list[dict[str, Any]]: ...
def _cancel_running() -> None: ...

# --- dispersion report --------------------------------------------------------------------

@final
class Rate:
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
    def to_dict(self) -> dict[str, Any]: ...

def dispersion_report(results: Iterable[SimResult | BaseException]) -> DispersionReport: ...
def lower_bound(successes: int, trials: int, confidence: float) -> float: ...
