"""Every run ends, with a status a user can read."""

import numpy as np
import pytest

import granular_gas as gg
from granular_gas.driver import STATUS_MESSAGES


def test_single_grain_cannot_advance_tau():
    ds = gg.simulate(n=1, length=10.0, tau_end=5)
    assert ds.attrs["status"] == "tau_unreachable"
    assert "single grain" in ds.attrs["status_message"]


def test_single_grain_bounces_until_t_end():
    # walls at t = 5, 15, ..., 95: ten hits, the last one exactly at t_end
    ds = gg.simulate(x0=[5.0], v0=[1.0], length=10.0, wall_alpha=1.0, t_end=95.0, final_state=True)
    assert ds.attrs["status"] == "t_end" and ds.attrs["wall_hits"] == 10
    assert ds.x_final.values.tolist() == [0.0]


def test_grains_at_rest():
    ds = gg.simulate(n=10, length=10.0, v_max=0.0, tau_end=5)
    assert ds.attrs["status"] == "no_more_collisions"


def test_two_grains_on_a_ring_meet_on_both_sides():
    # receding at speed 2 on a ring of circumference 10: they meet across the
    # seam after a gap of 9, then again after 10 (elastic: velocities swap)
    ds = gg.simulate(x0=[1.0, 2.0], v0=[-1.0, 1.0], length=10.0, boundary="periodic", alpha=1.0, tau_end=3, record_tau=[0, 1, 2, 3])
    assert ds.attrs["status"] == "tau_end"
    np.testing.assert_allclose(ds.physical_time.values, [0.0, 4.5, 9.5, 14.5], rtol=1e-14)


def test_event_budget():
    ds = gg.simulate(n=100, length=100.0, tau_end=1e9, max_events=1000)
    assert ds.attrs["status"] == "event_budget" and ds.attrs["events"] == 1000


def test_wall_clock_budget():
    ds = gg.simulate(n=1000, length=1000.0, alpha=0.99, tau_end=1e9, wall_time=0.3)
    assert ds.attrs["status"] == "wall_time"
    assert ds.attrs["wall_time_s"] < 10.0  # of a run of hours; 30 times the budget, for a loaded machine


def test_t_end_stops_at_that_time():
    ds = gg.simulate(n=100, length=100.0, t_end=7.5, final_state=True)
    assert ds.attrs["status"] == "t_end" and ds.attrs["final_t"] == 7.5


ENDINGS = {
    "tau_end": dict(n=10, length=10.0, tau_end=1),
    "t_end": dict(n=10, length=10.0, t_end=1.0),
    "collapsed": dict(x0=[1.0, 2.0, 3.0], v0=[1.0, 0.0, -1.0], length=1e6, alpha=0.05, t_end=1e3),
    "no_more_collisions": dict(n=10, length=10.0, v_max=0.0, tau_end=5),
    "tau_unreachable": dict(n=1, length=10.0, tau_end=5),
    "event_budget": dict(n=100, length=100.0, tau_end=1e9, max_events=10),
    "wall_time": dict(n=1000, length=1000.0, alpha=1.0, tau_end=1e9, wall_time=1e-3),
}


@pytest.mark.parametrize("status", sorted(ENDINGS))
def test_each_way_a_run_ends_is_told_in_words(status):
    ds = gg.simulate(**ENDINGS[status])
    assert ds.attrs["status"] == status
    # the message is the status's own sentence, not the code echoed back
    assert ds.attrs["status_message"] == STATUS_MESSAGES[status] != status


def test_paper_figure6_case_stalling_without_an_engine_collapse_is_judged_by_its_clock():
    # seed 1 of the same case: with double-double velocities in tight pairs
    # the engine's own criterion (merged velocities, a closing speed shrunk
    # by 2**-52, a long zero-time run) is not met by tau = 3000 (nor by
    # 2e4, measured), while the cluster takes nearly every collision and the
    # clock stalls from tau ~ 42 (t ~ 3750): the run's clock judgement says so
    ds = gg.simulate(n=1000, length=1e4, alpha=0.9, tau_end=3000, seed=1, record_tau=np.arange(10.0, 3001.0, 10.0))
    assert ds.attrs["status"] == "tau_end" and ds.attrs["collapse_detected"] == 0
    assert ds.attrs["slow_collapse_detected"] == 1
    assert 20 < ds.attrs["slow_collapse_tau"] < 100
    t = ds.physical_time.values
    assert t[-1] - t[20] < 0.05 * t[20]  # from tau = 210 on the clock hardly moves


def test_paper_figure6_case_collapses_without_regularisation():
    # n = 1000, L = 10^4, alpha = 0.9, seed 0: a cluster of about 50 grains
    # (McNamara & Young: about 37 suffice at alpha = 0.9) forms at t ~ 2107,
    # tau ~ 51, with gaps of 1e-10..1e-13 L/n.  An engine with absolute
    # positions stopped there (ulp(x) ~ 1e-12 L/n); with the gaps as state the
    # cluster is followed while it takes ~10^6 collisions in dt < 1, until its
    # velocities merge in floating point: that is the collapse it reports
    ds = gg.simulate(n=1000, length=1e4, alpha=0.9, tau_end=20000, seed=0, record_tau=[50, 100])
    assert ds.attrs["status"] == "collapsed"
    assert ds.attrs["collapse_grains"] >= 30
    assert 2100 < ds.attrs["collapse_t"] < 2200
    # the cluster absorbs the collisions: tau runs on, the clock hardly moves
    t50, t100 = ds.physical_time.values
    assert t100 - t50 < 1e-3 * t50
