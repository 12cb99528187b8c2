"""SimResult: the documented columns (cdock.series_columns), to_pandas(), pickling of
results from cdock.run."""

from __future__ import annotations

import pickle

import numpy as np
import pandas as pd
import pytest

import cdock
from conftest import SCENARIOS


@pytest.fixture(scope="module")
def run() -> cdock.SimResult:
    return cdock.run(cdock.Scenario(SCENARIOS / "per_axis.toml"))


def test_series_columns_describe_the_series(run: cdock.SimResult) -> None:
    columns = cdock.series_columns()
    assert [c["key"] for c in columns] == list(run.series)
    n = run.series["t_s"].shape[0]
    for c in columns:
        a = run.series[c["key"]]
        assert a.shape == (n, *c["shape"]), c["key"]
        assert a.dtype == np.dtype(c["dtype"]), c["key"]
        assert len(c["csv"]) == (c["shape"][0] if c["shape"] else 1)
        assert c["unit"] and c["doc"]
    lyap = {c["key"]: c["csv"] for c in cdock.series_columns("lyapunov")}
    assert lyap["xi"][0] == "xi_p_m" and lyap["rho_m"] == ["rho_r_m", "rho_t_m", "rho_n_m"]
    with pytest.raises(ValueError, match="controller must be"):
        cdock.series_columns("pid")


def test_to_pandas_has_one_column_per_scalar(run: cdock.SimResult) -> None:
    df = run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == run.series["t_s"].shape[0]
    assert list(df.columns[:4]) == ["t_s", "rho_m_x", "rho_m_y", "rho_m_z"]
    assert "xi_0" in df.columns and "xi_5" in df.columns and "target_mee_5" in df.columns
    assert len(df.columns) == 38  # the columns of timeseries.csv
    assert df["saturated"].dtype == np.bool_ and df["stage"].dtype == np.int64
    assert np.array_equal(df["rho_m_y"].to_numpy(), run.series["rho_m"][:, 1])
    assert np.array_equal(df["chaser_mee_0"].to_numpy(), run.series["chaser_mee"][:, 0])
    # Generic over the series: a column added later (a voltage, a 2-vector) just appears.
    extra = cdock.SimResult(
        {
            "t_s": run.series["t_s"],
            "voltage_v": np.ones((len(df), 2)),
            "current_a": np.zeros(len(df)),
        },
        run.summary,
    )
    assert list(extra.to_pandas().columns) == ["t_s", "voltage_v_0", "voltage_v_1", "current_a"]
    bad = cdock.SimResult({"t_s": np.zeros(3), "x": np.zeros((3, 2, 2))}, {})
    with pytest.raises(ValueError, match=r"shape \(3, 2, 2\)"):
        bad.to_pandas()


def test_run_results_pickle(run: cdock.SimResult) -> None:
    copy = pickle.loads(pickle.dumps(run))
    assert copy.summary == run.summary
    assert all(np.array_equal(copy.series[k], v) for k, v in run.series.items())


def test_series_columns_of_an_allocated_run() -> None:
    ideal = cdock.series_columns()
    cols = {c["key"]: c for c in cdock.series_columns(thrusters=4)}
    assert [c["key"] for c in ideal] == list(cols)[: len(ideal)]
    assert not any(c["allocated_only"] for c in ideal)
    currents = cols["thruster_currents_a"]
    assert currents["allocated_only"] and currents["shape"] == (4, 2)
    assert currents["csv"] == [f"i_{s}_{k}_a" for k in range(1, 5) for s in ("plus", "minus")]
    assert cols["potentials_v"]["csv"] == ["chaser_potential_v", "target_potential_v"]
    assert cols["coulomb_force_rtn_n"]["unit"] == "N, chaser RTN"
    for bad in (0, 13):
        with pytest.raises(ValueError, match=r"thrusters must be in 1\.\.=12"):
            cdock.series_columns(thrusters=bad)
