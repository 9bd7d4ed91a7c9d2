"""The tournament-tree baseline (bench/tree.py) against the heapq reference and the engine."""

import os
import sys

import numpy as np
import pytest

import granular_gas as gg

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir, "bench"))
import reference  # noqa: E402
import tree  # noqa: E402


def start(n, length, seed):
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(0, length, n)), rng.uniform(-1, 1, n)


@pytest.mark.parametrize("n, alpha, seed", [(1, 0.8, 0), (2, 0.8, 1), (50, 0.8, 2), (400, 0.9, 3), (400, 1.0, 4)])
def test_same_event_sequence_as_heapq(n, alpha, seed):
    # short runs (a few collisions per grain): the collision rules differ in
    # round-off (heapq: lo*va + hi*vb), far too little to reorder events
    x, v = start(n, float(n), seed)
    events = 5 * n + 10
    trace = []
    coll, walls, sumv2, xs, vs = reference.heapq_python(x, v, float(n), alpha, events, state=True, trace=trace)
    out = tree.simulate(x, v, float(n), alpha, events, trace=True)
    np.testing.assert_array_equal(out["trace"], np.array(trace))
    assert (out["collisions"], out["wall_hits"]) == (coll, walls)
    np.testing.assert_allclose(out["v"], vs, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["x"], xs, rtol=0, atol=1e-9 * n)
    np.testing.assert_allclose(out["sumv2"], sumv2, rtol=1e-12)


def test_same_state_as_engine():
    x, v = start(400, 400.0, 21)
    events = 2000
    out = tree.simulate(x, v, 400.0, 0.8, events)
    ds = gg.simulate(x0=x, v0=v, length=400.0, alpha=0.8, max_events=events, final_state=True)
    assert (ds.attrs["collisions"], ds.attrs["wall_hits"]) == (out["collisions"], out["wall_hits"])
    np.testing.assert_allclose(ds.v_final.values, out["v"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(ds.x_final.values, out["x"], rtol=0, atol=1e-8)


def test_same_state_as_engine_at_large_n():
    # above 2**16 slots the engine prefetches the next bucket's records and
    # lets new entries wait in a buffer while their rows are prefetched: the
    # queue must still pop every event in order (a lost or late event would
    # change the collisions of its neighbourhood, hence velocities, and the
    # time of the last event).  Two events per grain: by five, round-off
    # (positions there, gaps here) has grown to O(1) in a few dense spots
    # through the gas's chaos, in either engine and at any n
    n = 70000
    x, v = start(n, float(n), 22)
    events = 2 * n
    out = tree.simulate(x, v, float(n), 0.8, events)
    ds = gg.simulate(x0=x, v0=v, length=float(n), alpha=0.8, max_events=events, final_state=True)
    assert (ds.attrs["collisions"], ds.attrs["wall_hits"]) == (out["collisions"], out["wall_hits"])
    assert ds.attrs["final_t"] == pytest.approx(out["t"], rel=1e-10)
    np.testing.assert_allclose(ds.v_final.values, out["v"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(ds.x_final.values, out["x"], rtol=0, atol=1e-8 * n / 400)


def test_elastic_energy_and_momentum():
    # alpha = 1: energy is conserved; far from the walls, so is momentum
    n = 400
    x, v = start(n, 400.0, 5)
    x = x + 5e5
    out = tree.simulate(x, v, 1e6, 1.0, 20 * n)
    assert out["wall_hits"] == 0 and out["collisions"] == 20 * n
    np.testing.assert_allclose(out["sumv2"], np.dot(v, v), rtol=1e-12)
    np.testing.assert_allclose(out["v"].sum(), v.sum(), rtol=0, atol=1e-12 * np.abs(v).sum())
    assert np.all(np.diff(out["x"]) >= -1e-9)


def test_inelastic_momentum_and_order():
    n = 400
    x, v = start(n, 400.0, 6)
    x = x + 5e5
    out = tree.simulate(x, v, 1e6, 0.9, 20 * n)
    assert out["wall_hits"] == 0
    np.testing.assert_allclose(out["v"].sum(), v.sum(), rtol=0, atol=1e-12 * np.abs(v).sum())
    assert out["sumv2"] < np.dot(v, v)
    assert np.all(np.diff(out["x"]) >= -1e-9)
    # walls: the grains stay ordered and inside
    w = tree.simulate(*start(n, 400.0, 7), 400.0, 0.9, 20 * n)
    assert w["wall_hits"] > 0
    assert np.all(np.diff(w["x"]) >= -1e-9) and w["x"][0] >= -1e-9 and w["x"][-1] <= 400.0 + 1e-9


def test_energy_decreases_in_chunks():
    x, v = start(1000, 1000.0, 8)
    e = [np.dot(v, v)]
    for events in (1000, 5000, 20000):
        e.append(tree.simulate(x, v, 1000.0, 0.9, events)["sumv2"])
    assert all(a > b for a, b in zip(e, e[1:]))
