"""Resolution inside clusters: gaps as state and a clock with a moving origin (issue 11)."""

import math
import os
import sys

import numpy as np
import pytest

import granular_gas as gg
import granular_gas.driver as driver
import granular_gas.simulation as simulation
from granular_gas.impl import layout as L
from conftest import three_grain_collisions

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir, "bench"))
import reference  # noqa: E402


def _run(**kw):
    """A finished Run (for its kernel state's counters) and its Dataset."""
    run = driver.Run(gg.RunParameters(**kw))
    return run, simulation.dataset(run.execute())


def test_event_by_event_against_a_plain_engine_with_absolute_positions():
    # where absolute positions resolve everything (n = 60 on L = 60, 1.5
    # collisions per grain), the gap engine makes the same events and reaches
    # the same state after every one of them, to round-off
    rng = np.random.default_rng(8)
    n, length = 60, 60.0
    x = np.sort(rng.uniform(0, length, n))
    v = rng.uniform(-1, 1, n)
    for events in range(1, 61):
        coll, walls, _, xr, vr = reference.heapq_python(x, v, length, 0.8, events, state=True)
        ds = gg.simulate(x0=x, v0=v, length=length, alpha=0.8, max_events=events, final_state=True)
        assert (ds.attrs["collisions"], ds.attrs["wall_hits"]) == (coll, walls), events
        np.testing.assert_allclose(ds.v_final.values, vr, rtol=0, atol=1e-14)
        np.testing.assert_allclose(ds.x_final.values, xr, rtol=0, atol=1e-12)


def _ghosts(x0, v0, length, t):
    """Exact elastic walls-and-grains state at time t: free ghosts, sorted.

    With alpha = 1 equal masses exchange velocities, so the grains' positions
    are those of non-interacting particles reflected by the walls.
    """
    y = np.mod(x0 + v0 * t, 2 * length)
    back = y > length
    y = np.where(back, 2 * length - y, y)
    u = np.where(back, -v0, v0)
    order = np.argsort(y)
    return y[order], u[order]


def test_long_elastic_run_follows_the_ghost_particles():
    # 100 grains, about 2 * 10^5 collisions each; every position stays within
    # 1e-9 L of the exact one (the error grows like the number of events
    # times the round-off of a gap's update, far from this bound)
    rng = np.random.default_rng(3)
    n, length, t_end = 100, 100.0, 4e5
    x0 = np.sort(rng.uniform(0, length, n))
    v0 = rng.uniform(-1, 1, n)
    ds = gg.simulate(x0=x0, v0=v0, length=length, alpha=1.0, t_end=t_end, final_state=True)
    assert ds.attrs["status"] == "t_end" and ds.attrs["collisions"] > 1e7
    assert ds.attrs["zero_time_collisions"] == 0
    y, u = _ghosts(x0, v0, length, t_end)
    np.testing.assert_allclose(ds.x_final.values, y, rtol=0, atol=1e-9 * length)
    # velocities are the very same numbers, carried from grain to grain
    gap = np.diff(y)
    clear = np.concatenate(([True], gap > 1e-6)) & np.concatenate((gap > 1e-6, [True]))
    assert clear.sum() > 0.9 * n
    np.testing.assert_array_equal(ds.v_final.values[clear], u[clear])


def test_near_the_three_grain_threshold_no_false_collapse():
    # alpha = 0.0719, just above 7 - 4 sqrt(3): 89 collisions in exact
    # arithmetic, the relative velocities shrink to 1e-17 and the gaps with
    # them.  An engine with absolute positions called it a collapse after 60
    # collisions (35-44 of them in zero time, whatever the offset); with gaps
    # as state no collision takes zero time and the final velocities are the
    # exact ones to the resolution of the velocities themselves
    exact, v_exact = three_grain_collisions(0.0719)
    assert exact == 89
    for off in (1.0, 1e4, 1e6):
        ds = gg.simulate(
            x0=np.array([0.0, 1.0, 2.3]) + off, v0=[1.0, 0.0, -1.0], length=2 * off + 3, alpha=0.0719, t_end=50.0,
            final_state=True,
        )
        assert ds.attrs["status"] == "t_end" and ds.attrs["collapse_detected"] == 0
        assert ds.attrs["zero_time_collisions"] == 0
        np.testing.assert_allclose(ds.v_final.values, [float(u) for u in v_exact], rtol=0, atol=1e-16)


@pytest.mark.parametrize("seed", [1, 2])
def test_figure6_tc_case_has_almost_no_zero_time_collisions(seed):
    # the paper's figure-6 case with the TC model, t_c = 1e-8, to tau = 2000:
    # an engine with absolute positions and clock had 13.8% (seed 1) and
    # 19.9% (seed 2) zero-time collisions; with gaps and a moving origin
    # 0.002% and 0%, with double-double velocities in clusters 0 and 0
    # (measured by bench/resolution.py).  The bound is the target
    snaps = np.arange(250.0, 2001.0, 250.0)
    run, ds = _run(n=1000, length=1e4, alpha=0.9, tau_end=2000, seed=seed, regularization="tc", t_c=1e-8, snapshot_tau=snaps)
    assert ds.attrs["status"] == "tau_end"
    assert ds.attrs["zero_time_collisions"] < 1e-3 * ds.attrs["events"]
    assert ds.attrs["tc_elastic_collisions"] > 0
    # the clusters' gaps lie far below ulp(L) = 2e-12: they are resolved
    # (over all snapshots: a given one may fall between clusters)
    g = ds.gap.values
    assert g[g > 0].min() < 1e-16 * 1e4
    assert run.state.es[L.E_SHIFTS] > 10  # the clock's origin moved


@pytest.mark.parametrize("t_c", [1e-10, 1e-8])
def test_resolution_scene_cluster_moving_as_one_has_no_zero_time_collisions(t_c):
    # the resolution scene's figure-6 TC case at its stream's seed index 1
    # (the workflow's seed): a cluster of ~60 grains moving as one at
    # v ~ 0.042 cools until its relative speeds are 1..1000 ulps of v.  With
    # double velocities, equal doubles glue pairs at zero gap (inelastic
    # merges, and copies in elastic exchanges) that pass every hit on in zero
    # time (0.1-0.15% of the events); tight pairs collide in double-double.
    # The bound is the scene's target (0.1% zero-time) with a factor of ten
    # to spare: double velocities fail it, a rare unresolved collision of a
    # changed trajectory passes
    from granular_gas.workflow import stream_seed

    seed = stream_seed("resolution", 1000, 0.9, 1)
    ds = gg.simulate(n=1000, length=1e4, alpha=0.9, boundary="walls", init="uniform", seed=seed, tau_end=2000,
                     regularization="tc", t_c=t_c)
    assert ds.attrs["status"] == "tau_end" and ds.attrs["collapse_detected"] == 0
    assert ds.attrs["zero_time_collisions"] < 1e-4 * ds.attrs["events"]


def test_long_tc_run_reaches_t_end_without_collapse():
    # t_c = 1e-4 from t = 0 to 2e4 (seed 1): with absolute positions the run
    # stopped "collapsed" at t ~ 17900; resolved, it reaches t_end
    ds = gg.simulate(n=1000, length=1e4, alpha=0.9, t_end=2e4, seed=1, regularization="tc", t_c=1e-4)
    assert ds.attrs["status"] == "t_end" and ds.attrs["final_t"] == 2e4
    assert ds.attrs["collapse_detected"] == 0
    assert ds.attrs["zero_time_collisions"] < 1e-3 * ds.attrs["events"]


def test_renormalisation_is_bit_transparent_with_origin_moves(monkeypatch):
    # 20 grains (too few to collapse) to tau = 1000 with the TC model: T falls
    # by e^-160, with dozens of renormalisations and moves of the origin;
    # scaling by powers of two (the origin included) changes no bit
    kw = dict(n=20, length=20.0, alpha=0.9, tau_end=1000, regularization="tc", t_c=1e-8, seed=5,
              record_tau=np.arange(0, 1001.0, 50), snapshot_tau=[500, 1000])
    run, with_renorm = _run(**kw)
    assert with_renorm.attrs["renormalisations"] >= 20 and run.state.es[L.E_SHIFTS] >= 20
    monkeypatch.setattr(driver, "RENORM_BELOW", -np.inf)
    run0, without = _run(**kw)
    assert without.attrs["renormalisations"] == 0
    assert run0.state.es[L.E_SHIFTS] == run.state.es[L.E_SHIFTS]
    assert with_renorm.attrs["collisions"] == without.attrs["collisions"]
    for name in ("x", "v", "gap", "physical_time"):
        np.testing.assert_array_equal(with_renorm[name].values, without[name].values)


def test_physical_time_is_exact_across_origin_moves():
    # a single grain bouncing between elastic walls: hits at t = 5 + 10 k
    # (the right wall for even k), all of them exact in floating point,
    # whatever the origin: 10^5 hits and many origin moves later
    run, ds = _run(x0=[5.0], v0=[1.0], length=10.0, wall_alpha=1.0, t_end=1e6 + 5.0, final_state=True, record_tau=[0])
    assert ds.attrs["wall_hits"] == 100_001
    assert run.state.es[L.E_SHIFTS] > 100
    assert ds.attrs["final_t"] == 1e6 + 5.0
    assert float(ds.x_final[0]) == 10.0
    # the clock itself, not the reported t_end: origin plus relative time
    assert run.state.physical_time(run.state.ef[L.E_T_NOW]) == 1e6 + 5.0


def test_gaps_are_the_state_and_sum_to_the_length():
    # walls: the n + 1 gaps (two at the walls) add up to L to round-off
    run, ds = _run(n=500, length=500.0, alpha=0.8, tau_end=200, seed=4, snapshot_tau=[200], regularization="tc", t_c=1e-6)
    h = run.state.gaps()
    assert h.shape == (501,)
    assert abs(h.sum() - 500.0) < 1e-9
    np.testing.assert_array_equal(ds.gap.values[0], h[1:500])
