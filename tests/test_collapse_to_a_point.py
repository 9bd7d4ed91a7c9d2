"""A small ring followed through its inelastic collapse to the bottom of the double range.

On a ring of 10 grains at alpha = 0.5 the engine resolves the collapse in
time (velocities and clock are renormalised, the clock's origin moves) until
the cluster's gaps, physical lengths, are subnormal: so are the event times
and the queue's bucket width, whose inverse must stay finite (an infinite
one puts every event into bucket inf, and the queue finds none).  On a ring
of 5 at alpha = 0.1 the last merge leaves every grain moving with the centre
of mass, a sum of v^2 of 0 once the mean is removed.  Both runs must end in a
defined state: the collapse detected, and with ``on_collapse="continue"``
the merged grains at rest in the centre-of-mass frame, so that no collision
happens again.
"""

import math

import numpy as np
import pytest

import granular_gas as gg
from granular_gas.impl import queue

RING = dict(boundary="periodic", on_collapse="continue", max_events=100_000)


@pytest.mark.parametrize("n, alpha, seed", [(10, 0.5, 75), (5, 0.1, 3), (5, 0.1, 21)])
def test_a_ring_collapsing_to_a_point_ends_at_rest_with_the_collapse_detected(n, alpha, seed):
    a = gg.simulate(n=n, length=float(n), alpha=alpha, seed=seed, **RING).attrs
    assert a["status"] == "no_more_collisions", (a["status"], a["status_message"])
    assert a["collapse_detected"]
    assert a["final_ln_T"] == -math.inf  # every grain at rest in the centre-of-mass frame
    # the energy ledger holds through hundreds of orders of magnitude of cooling
    assert a["energy_ledger_error"] < 1e-12


def test_no_seed_of_that_ring_ends_in_an_internal_error():
    # past the collapse a run may end at rest or go on in zero-time cascades
    # up to its budget (docs/engine.md: without regularisation the dynamics
    # past a collapse is not defined); either way it says so
    for seed in range(10):
        a = gg.simulate(n=10, length=10.0, alpha=0.5, seed=seed, **RING).attrs
        assert a["status"] in ("no_more_collisions", "event_budget"), (seed, a["status"], a["status_message"])
        assert a["collapse_detected"] and not math.isnan(a["final_ln_T"]), seed
        assert a["energy_ledger_error"] < 1e-12, seed


def test_stopping_at_that_collapse_stops_before_the_end():
    a = gg.simulate(n=10, length=10.0, alpha=0.5, seed=75, **{**RING, "on_collapse": "stop"}).attrs
    assert a["status"] == "collapsed" and a["collapse_detected"]
    assert np.isfinite(a["final_ln_T"]) and np.isfinite(a["final_ln_t"])


@pytest.mark.parametrize("width", [0.0, 5e-324, 1e-310, -1.0, math.nan])
def test_the_bucket_width_keeps_a_finite_inverse(width):
    for t_now in (0.0, 1e-320, 1e-300):
        w = queue._clamp_width(width, t_now)
        assert w >= queue.MIN_WIDTH and math.isfinite(1.0 / w)


def test_a_normal_width_is_left_as_it_is():
    for width, t_now in [(1e-3, 1.0), (1e-250, 1e-240), (3.0, 0.0)]:
        assert queue._clamp_width(width, t_now) == width
    assert queue._clamp_width(1e-30, 1.0) == queue.MIN_WIDTH_REL  # the relative floor, at t_now = 1
