"""Values inside the accepted ranges that a run could not represent, and grids
whose points fall on one collision (issue 24, items 2, 4, 6 and 15)."""

import sys
import warnings

import numpy as np
import pytest

import granular_gas as gg
from granular_gas.params import ParameterError, RunParameters


# -- item 2: a ring of large L * n -------------------------------------------
def test_ring_positions_stay_finite_where_the_sum_of_positions_overflows():
    # the sum of n positions of order L passes 1.8e308 (the mean of the positions overflowed)
    big = gg.simulate(n=1000, length=1e306, boundary="periodic", tau_end=1, snapshot_tau=[1], final_state=True)
    small = gg.simulate(n=1000, length=1.0, boundary="periodic", tau_end=1, snapshot_tau=[1], final_state=True)
    assert big.attrs["status"] == "tau_end"
    for name in ("x", "x_final"):
        x = big[name].values
        assert np.isfinite(x).all(), name
        assert ((x >= 0) & (x < 1e306)).all(), name
    # the same dynamics in units of L (every time and gap scales with L)
    np.testing.assert_allclose(big["x_final"].values / 1e306, small["x_final"].values, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(big["x"].values / 1e306, small["x"].values, rtol=1e-9, atol=1e-9)


# -- item 4: histogram_range --------------------------------------------------
@pytest.mark.parametrize("value", [9e307, 1e308, sys.float_info.max])
def test_histogram_range_whose_edges_overflow_is_refused(value):
    with pytest.raises(ParameterError, match=r"histogram_range must be .*at most"):
        RunParameters(n=100, tau_end=1, histogram_tau=[0], histogram_range=value)


@pytest.mark.parametrize("bins", [1, 80])
def test_largest_histogram_range_counts_every_grain(bins):
    from granular_gas.checks import HISTOGRAM_RANGE_MAX

    ds = gg.simulate(n=100, tau_end=1, histogram_tau=[0, 1], histogram_range=HISTOGRAM_RANGE_MAX, histogram_bins=bins)
    counts = ds["histogram"].values
    assert np.isfinite(ds["c_edge"].values).all() and np.isfinite(ds["c"].values).all()
    assert (counts.sum(axis=-1) == 100).all()


# -- item 6: grid points that fall on one collision -----------------------------
@pytest.mark.parametrize("grid", ["record_tau", "snapshot_tau", "histogram_tau", "moments_tau"])
def test_grid_values_on_one_collision_are_refused(grid):
    # a record is taken at collision ceil(tau n / 2): 0.01, 0.02 and 0.03 are all collision 1 at n = 10
    with pytest.raises(ParameterError, match=rf"{grid} must .*2/n = 0\.2 at n = 10.*0\.01, 0\.02 and 0\.03"):
        RunParameters(n=10, tau_end=1, **{grid: [0, 0.01, 0.02, 0.03, 1]})


def test_grid_values_one_collision_apart_are_all_recorded():
    ds = gg.simulate(n=10, tau_end=1, record_tau=[0, 0.2, 0.4, 1], on_collapse="continue")
    assert ds["tau"].values.tolist() == [0, 0.2, 0.4, 1]
    assert "missing_records" not in ds.attrs  # nothing asked for was missed


def test_a_single_grain_records_tau_0_and_lists_what_it_cannot_reach():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = gg.simulate(n=1, tau_end=1, record_tau=[0, 1], snapshot_tau=[0], histogram_tau=[0], moments_tau=[0])
    assert ds.attrs["status"] == "tau_unreachable"
    assert ds["tau"].values.tolist() == [0.0]
    assert ds["snapshot_tau"].values.tolist() == [0.0] and ds["x"].shape == (1, 1)
    assert ds["histogram_tau"].values.tolist() == [0.0] and ds["moments_tau"].values.tolist() == [0.0]
    assert ds.attrs["missing_records"] == "temperature records at tau 1"


def test_a_non_finite_start_lists_its_tau_0_record_as_missing():
    from granular_gas.driver import Run

    params = RunParameters(x0=[0.2, 0.8], v0=[1.0, -1.0], tau_end=1, record_tau=[0])
    run = Run(params)
    run.state.finite_start = False  # what a start that overflows the float range gives
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = run.execute()
    assert result.status == "non_finite" and result.records is None
    assert result.missing_records == ("temperature records at tau 0",)


# -- item 15: clear messages for odd inputs -------------------------------------
def test_params_that_are_not_run_parameters_are_named():
    with pytest.raises(ParameterError, match=r"params must be a RunParameters.*dict"):
        gg.simulate(params={"n": 10, "tau_end": 1})


def test_a_timedelta_grid_is_refused_naming_the_grid():
    with pytest.raises(ParameterError, match=r"^record_tau must be"):
        RunParameters(n=10, tau_end=1, record_tau=np.array([1, 2], dtype="timedelta64[s]"))
    with pytest.raises(ParameterError, match=r"^record_tau must be"):
        RunParameters(n=10, tau_end=1, record_tau=[np.timedelta64(1, "s")])


def test_a_masked_initial_state_is_refused():
    x0 = np.ma.masked_array([0.1, 0.5, 0.9], mask=[False, True, False])
    with pytest.raises(ParameterError, match=r"x0 .*masked"):
        RunParameters(x0=x0, v0=[1.0, 0.0, -1.0], tau_end=1)
    # a mask that hides nothing is the plain array
    p = RunParameters(x0=np.ma.masked_array([0.1, 0.5, 0.9], mask=False), v0=[1.0, 0.0, -1.0], tau_end=1)
    assert p.x0.tolist() == [0.1, 0.5, 0.9]


def test_0d_arrays_are_numbers():
    p = RunParameters(n=np.array(10), tau_end=np.array(1.0), alpha=np.array(0.9))
    assert (p.n, p.tau_end, p.alpha) == (10, 1.0, 0.9) and type(p.alpha) is float
    with pytest.raises(ParameterError) as info:
        RunParameters(n=10, tau_end=1, alpha=np.array(1.5))
    assert str(info.value) == "alpha must be in (0, 1]; got 1.5"


def test_a_long_run_of_values_on_one_collision_is_shown_short():
    with pytest.raises(ParameterError) as info:
        RunParameters(n=10, tau_end=1, record_tau=np.linspace(0, 1, 1_000_000))
    assert len(str(info.value)) < 400 and "more, all at collision 1" in str(info.value)
    RunParameters(n=4_000_000, length=4e6, tau_end=1, record_tau=np.linspace(0, 1, 1_000_000))  # 1e-6 apart, 2/n = 5e-7
