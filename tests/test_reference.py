"""The engine against two independent plain implementations (bench/reference.py)."""

import os
import sys

import numpy as np
import pytest

import granular_gas as gg

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir, "bench"))
import reference  # noqa: E402


@pytest.mark.parametrize("impl", ["paper_numpy", "heapq_python"])
def test_same_events_same_state(impl):
    # 0.5 collisions per grain: far too short for chaos to amplify the
    # round-off differences of the three velocity formulas beyond 1e-10
    rng = np.random.default_rng(21)
    n = 400
    x = np.sort(rng.uniform(0, 400.0, n))
    v = rng.uniform(-1, 1, n)
    events = 200 if impl == "paper_numpy" else 2000
    coll, walls, sumv2 = getattr(reference, impl)(x, v, 400.0, 0.8, events)
    ds = gg.simulate(x0=x, v0=v, length=400.0, alpha=0.8, max_events=events, final_state=True)
    assert (ds.attrs["collisions"], ds.attrs["wall_hits"]) == (coll, walls)
    np.testing.assert_allclose(np.sum(ds.v_final.values ** 2), sumv2, rtol=1e-10)
