"""Exact results: two grains, a wall, three grains (McNamara & Young 1992)."""

import math

import numpy as np
import pytest

import granular_gas as gg
from conftest import three_grain_collisions

THRESHOLD = 7 - 4 * math.sqrt(3)  # three grains collapse iff alpha < 0.0718


def test_two_grains_collide_and_reach_the_walls():
    # x = (1, 2), v = (1, -1): contact at t = 0.5 at x = 1.5; with alpha = 0.5
    # the grains leave with -/+ alpha * 2 / 2 = -/+ 0.5
    ds = gg.simulate(x0=[1.0, 2.0], v0=[1.0, -1.0], length=10.0, alpha=0.5, t_end=2.0, final_state=True)
    assert ds.attrs["status"] == "t_end"
    assert ds.attrs["collisions"] == 1
    np.testing.assert_allclose(ds.v_final, [-0.5, 0.5], rtol=0, atol=1e-15)
    np.testing.assert_allclose(ds.x_final, [1.5 - 0.5 * 1.5, 1.5 + 0.5 * 1.5], rtol=1e-15)
    # energy: (1 + 1) -> (0.25 + 0.25), T = <v^2>
    assert math.isclose(ds.attrs["final_ln_T"], math.log(0.25), rel_tol=1e-14)


def test_two_grains_elastic_exchange_velocities_exactly():
    ds = gg.simulate(x0=[1.0, 2.0], v0=[0.3, -0.7], length=10.0, alpha=1.0, t_end=1.0, final_state=True)
    assert ds.attrs["collisions"] == 1
    assert ds.v_final.values.tolist() == [-0.7, 0.3]


def test_wall_hit_scales_the_speed_by_wall_alpha():
    # one grain at x = 2 moving left: hits the wall at t = 2, leaves at 0.5
    ds = gg.simulate(x0=[2.0], v0=[-1.0], length=10.0, alpha=0.9, wall_alpha=0.5, t_end=3.0, final_state=True)
    assert ds.attrs["wall_hits"] == 1
    assert ds.v_final.values.tolist() == [0.5]
    assert math.isclose(float(ds.x_final[0]), 0.5, rel_tol=1e-15)
    # the right wall at t = 2 + 20 = 22, then at speed 0.25
    ds = gg.simulate(x0=[2.0], v0=[-1.0], length=10.0, alpha=0.9, wall_alpha=0.5, t_end=23.0, final_state=True)
    assert ds.attrs["wall_hits"] == 2
    assert ds.v_final.values.tolist() == [-0.25]
    assert math.isclose(float(ds.x_final[0]), 10.0 - 0.25, rel_tol=1e-15)


def _three(alpha):
    # converging outer grains far from the walls; they cannot reach a wall
    # before t_end, so this is open space
    off = 100.0
    return gg.simulate(
        x0=np.array([0.0, 1.0, 2.3]) + off, v0=[1.0, 0.0, -1.0], length=2 * off + 3, alpha=alpha, t_end=50.0,
        final_state=True,
    )


@pytest.mark.parametrize("alpha, expected", [(0.5, 3), (0.1, 6), (0.08, 11), (0.0722, 45)])
def test_three_grains_finite_collision_counts(alpha, expected):
    exact, v_exact = three_grain_collisions(alpha)
    assert exact == expected  # the numbers, checked in rational arithmetic
    ds = _three(alpha)
    assert ds.attrs["status"] == "t_end"
    assert ds.attrs["collapse_detected"] == 0
    assert ds.attrs["collisions"] == exact
    if alpha >= 0.08:
        # velocities stay well resolved: compare them with the exact ones
        np.testing.assert_allclose(ds.v_final, [float(u) for u in v_exact], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("alpha", [0.07, 0.05, 0.01, 1e-3])
def test_three_grains_below_the_threshold_collapse_and_are_detected(alpha):
    assert alpha < THRESHOLD
    ds = _three(alpha)
    assert ds.attrs["status"] == "collapsed"
    assert ds.attrs["collapse_detected"] == 1
    assert ds.attrs["collapse_grains"] == 3
    assert (ds.attrs["collapse_first_grain"], ds.attrs["collapse_last_grain"]) == (0, 2)
    # the exact collision times converge: the collapse happens at a finite t
    # (the outer grains meet the middle one before t = 1.3)
    assert 1.0 <= ds.attrs["collapse_t"] < 1.3 + 1e-9
    assert ds.attrs["zero_time_collisions"] > 0


def test_collapse_can_be_passed_and_counted():
    ds = gg.simulate(
        x0=np.array([0.0, 1.0, 2.3]) + 100, v0=[1.0, 0.0, -1.0], length=203.0, alpha=0.01, t_end=50.0,
        on_collapse="continue",
    )
    # the merged cluster keeps the total momentum, exactly 0 here: it comes
    # to rest and no event is left (with round-off in the momentum it would
    # drift on until t_end)
    assert ds.attrs["status"] in ("t_end", "no_more_collisions")
    assert ds.attrs["collapse_detected"] == 1
    assert ds.attrs["collapse_grains"] == 3
    assert ds.attrs["zero_time_after_collapse"] >= 0


def test_tc_model_prevents_the_three_grain_collapse():
    # with t_c longer than the whole sequence, every collision after the first
    # is elastic (the middle grain collided less than t_c ago): no collapse
    ds = gg.simulate(
        x0=np.array([0.0, 1.0, 2.3]) + 100, v0=[1.0, 0.0, -1.0], length=203.0, alpha=0.01, t_end=50.0,
        regularization="tc", t_c=10.0,
    )
    assert ds.attrs["status"] == "t_end"
    assert ds.attrs["collapse_detected"] == 0
    assert ds.attrs["tc_elastic_collisions"] >= 1
    assert 0 < ds.attrs["regularized_fraction"] <= 1


def test_velocity_cutoff_prevents_the_three_grain_collapse():
    ds = gg.simulate(
        x0=np.array([0.0, 1.0, 2.3]) + 100, v0=[1.0, 0.0, -1.0], length=203.0, alpha=0.01, t_end=50.0,
        regularization="cutoff", delta=1e-3,
    )
    assert ds.attrs["status"] == "t_end"
    assert ds.attrs["collapse_detected"] == 0
    assert ds.attrs["cutoff_elastic_collisions"] >= 1


def test_the_exact_elastic_solution_carries_no_rounding_of_its_own():
    """x0 + v t folded at the walls, against the same sum in 60-digit decimals: equal to the last
    bit, where the float sum is off by ~eps v t (the floor the position error would otherwise have)."""
    from decimal import Decimal, getcontext

    from granular_gas.cases import exact_elastic_positions

    getcontext().prec = 60
    rng = np.random.default_rng(5)
    length, t = 1000.0, 123456.789
    x0, v0 = np.sort(rng.uniform(0, length, 50)), rng.uniform(-1, 1, 50)
    want = []
    for x, v in zip(x0, v0):
        y = (Decimal(float(x)) + Decimal(float(v)) * Decimal(t)) % Decimal(2 * length)
        y = y if y >= 0 else y + Decimal(2 * length)
        want.append(float(Decimal(2 * length) - y if y > Decimal(length) else y))
    got = exact_elastic_positions(x0, v0, length, t)
    np.testing.assert_array_equal(got, np.sort(want))
    y = np.mod(x0 + v0 * t, 2 * length)
    floats = np.sort(np.where(y > length, 2 * length - y, y))
    assert np.abs(floats - got).max() > 0  # the float sum does round: the test can tell them apart
