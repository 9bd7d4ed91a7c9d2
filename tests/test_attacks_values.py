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
