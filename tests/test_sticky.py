"""The sticky gas (ballistic aggregation): hand-computed merges, conservation, T ~ t^(-2/3)."""

import numpy as np
import pytest

from granular_gas.sticky import simulate_sticky


def test_three_grains_merge_as_computed_by_hand():
    # x = (1, 2, 4), v = (1, 0, -1) on a ring of 100 (the seam pair recedes).
    # Grains 0 and 1 meet at t = 1 at x = 2: mass 2, v = 1/2.  Grain 2 is then
    # at 3, closing at 3/2 over a gap of 1: they meet at t = 5/3, mass 3,
    # v = (2 * 1/2 - 1) / 3 = 0.  T = sum m v^2 / 3: 2/3, then 1/2, then 0
    ds = simulate_sticky(x0=[1.0, 2.0, 4.0], v0=[1.0, 0.0, -1.0], length=100.0, t_end=3.0,
                         record_t=[0.5, 0.999, 1.0, 1.5, 5 / 3 - 1e-9, 5 / 3, 2.0])
    assert ds.attrs["com_velocity_removed"] == 0.0
    assert ds.clusters.values.tolist() == [3, 3, 2, 2, 2, 1, 1]
    np.testing.assert_allclose(ds["T"].values, [2 / 3, 2 / 3, 1 / 2, 1 / 2, 1 / 2, 0, 0], rtol=1e-15, atol=1e-16)
    np.testing.assert_allclose(ds.mean_mass.values, [1, 1, 1.5, 1.5, 1.5, 3, 3])
    assert ds.attrs["merges"] == 2


def test_mass_and_momentum_are_conserved():
    ds = simulate_sticky(n=50_000, length=50_000.0, seed=3, t_end=1e3, record_t=np.logspace(-1, 3, 9))
    assert np.all(ds.mass.values == 50_000)  # sums of integers: exact
    # momentum is 0 in the centre-of-mass frame up to round-off of the merges
    assert np.max(np.abs(ds.momentum.values) / ds.abs_momentum.values) < 1e-12
    assert np.all(np.diff(ds.clusters.values) <= 0)
    np.testing.assert_allclose(ds.mean_mass.values * ds.clusters.values, 50_000)


def test_temperature_follows_ben_naim_t_to_the_minus_two_thirds():
    # Ben-Naim et al., PRL 83, 4069 (1999): T ~ t^(-2/3), mean mass ~ t^(2/3)
    # once t >> the initial collision time (here 1).  Four seeds of 2 * 10^5
    # grains, T fitted over t = 10..1000 (measured -0.671); the mass approaches
    # its exponent more slowly (0.60 over 10..1000), so over 100..1000 (0.63)
    t = np.logspace(1, 3, 9)
    ln_t, ln_m = [], []
    for seed in range(4):
        ds = simulate_sticky(n=200_000, length=200_000.0, seed=seed, t_end=1e3, record_t=t)
        ln_t.append(np.log(ds["T"].values))
        ln_m.append(np.log(ds.mean_mass.values))
    slope_t = np.polyfit(np.log(t), np.mean(ln_t, axis=0), 1)[0]
    late = t >= 100
    slope_m = np.polyfit(np.log(t[late]), np.mean(ln_m, axis=0)[late], 1)[0]
    assert abs(slope_t + 2 / 3) < 0.03
    assert abs(slope_m - 2 / 3) < 0.05


def test_only_the_ring_is_implemented():
    with pytest.raises(ValueError, match="periodic"):
        simulate_sticky(n=10, length=10.0, t_end=1.0, boundary="walls")
