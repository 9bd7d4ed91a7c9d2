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
