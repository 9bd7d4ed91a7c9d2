"""Runs at the ends of the accepted ranges end in a defined, honest state.

Found by a scan of simulate() over extreme parameters: a cutoff delta beyond
the float range in the kernel's units raised an OverflowError before the
run, one below it was lost for good (the gas cooled past it and the cutoff
never acted); the slow-collapse judgement raised a ValueError (or judged
wrongly) where the initial collision frequency n v_max / L left the float
range; final states at the top of the v_max range, or of a collapsed ring
(round-off overlaps), were refused as a restart; and on a line near the top
of the length range event times and the clock left the float range, which
ended runs as ``no_more_collisions`` while grains still moved, or with a NaN
clock under ``event_budget``.  An explicit start (a restart) was judged for a
slow collapse by v_max, which it does not use, instead of by its speeds.
"""

import math
import sys

import numpy as np
import pytest

import granular_gas as gg
from granular_gas.checks import LENGTH_MAX

FLOAT_MAX = sys.float_info.max


# -- the velocity cutoff at the ends of the float range ----------------------------
@pytest.mark.parametrize("v_max, delta, boundary", [(0.3, 1e308, "walls"), (1e-200, 1e120, "periodic")])
def test_a_cutoff_above_every_relative_speed_makes_every_collision_elastic(v_max, delta, boundary):
    # in the kernel's units (speeds about 1) delta is beyond the float range
    a = gg.simulate(n=10, v_max=v_max, alpha=0.5, boundary=boundary, regularization="cutoff", delta=delta,
                    tau_end=20, record_tau=[0, 20]).attrs
    assert a["status"] == "tau_end"
    assert a["cutoff_elastic_collisions"] == a["events"]  # walls included: |v| < delta
    ds = gg.simulate(n=10, v_max=v_max, alpha=0.5, boundary=boundary, regularization="cutoff", delta=delta,
                     tau_end=20, record_tau=[0, 20])
    # elastic collisions exchange velocities exactly: the energy is kept to the bit
    assert ds["ln_T"].values[0] == ds["ln_T"].values[-1]


def test_a_cutoff_below_the_float_range_at_the_start_acts_once_the_gas_has_cooled_to_it():
    # delta / max|v0| = 2^-1100 underflows in the kernel's units at the start;
    # two grains between elastic walls at alpha = 0.01 reach it in about 165
    # collisions, after which every collision is elastic and T stays above
    # the last inelastic one's (alpha delta)^2 / 4
    runs = []
    for v_max, delta in [(2.0**200, 2.0**-900), (2.0**300, 2.0**-800)]:
        a = gg.simulate(n=2, v_max=v_max, alpha=0.01, wall_alpha=1.0, regularization="cutoff", delta=delta,
                        max_events=2000, seed=3).attrs
        assert a["cutoff_elastic_collisions"] > 0
        assert a["final_ln_T"] > 2.0 * math.log(0.01 * delta) - math.log(4.0)
        runs.append(a)
    # the same run in units scaled by 2^100 (exact): the same events
    for key in ("collisions", "wall_hits", "cutoff_elastic_collisions"):
        assert runs[0][key] == runs[1][key], key
    assert math.isclose(runs[1]["final_ln_T"] - runs[0]["final_ln_T"], 200.0 * math.log(2.0), rel_tol=1e-12)


# -- the slow-collapse judgement where n v_max / L leaves the float range -------------
def test_the_slow_collapse_judgement_does_not_depend_on_the_units():
    # scaled by powers of two, the run is the same bit for bit; omega0 = (n/L) 2 v_max / 3
    # overflows in the second scale and underflows in the third
    base = gg.simulate(n=20, alpha=0.5, tau_end=50).attrs
    assert base["slow_collapse_detected"] == 1
    for length, v_max in [(2.0**-930, 2.0**500), (2.0**997, 2.0**-600)]:
        a = gg.simulate(n=20, alpha=0.5, tau_end=50, length=length, v_max=v_max).attrs
        assert a["events"] == base["events"]
        assert a["slow_collapse_detected"] == 1 and a["slow_collapse_tau"] == base["slow_collapse_tau"]


@pytest.mark.parametrize("scale", [1.0, 2.0**-100, 2.0**100])
def test_an_explicit_start_is_judged_by_its_own_speeds(scale):
    # the drawn start of that run given as x0, v0 (scaled by a power of two: the
    # same run): v_max, unused then, said 1 and the judgement missed the collapse
    # at the slow scale and put its onset at tau 0 at the fast one
    base = gg.simulate(n=20, alpha=0.5, tau_end=50).attrs
    rng = np.random.default_rng(0)  # the draws of seed 0 (simulate's docstring): positions, then velocities
    x = np.sort(rng.uniform(0.0, 1.0, 20))
    v = rng.uniform(-1.0, 1.0, 20)
    a = gg.simulate(x0=x, v0=v * scale, alpha=0.5, tau_end=50).attrs
    assert a["events"] == base["events"]
    assert a["slow_collapse_detected"] == 1 and a["slow_collapse_tau"] == base["slow_collapse_tau"]


def test_a_start_without_relative_motion_is_not_judged():
    a = gg.simulate(x0=[0.2, 0.4, 0.6], v0=[0.7, 0.7, 0.7], alpha=0.5, max_events=2000).attrs
    assert a["slow_collapse_detected"] == 0
    assert a["slow_collapse_criterion"].startswith("not judged: the start has no relative motion")


# -- every final state restarts -------------------------------------------------------------
@pytest.mark.parametrize("n, boundary", [(1, "walls"), (50, "walls"), (3, "periodic"), (50, "periodic")])
@pytest.mark.parametrize("stop", [dict(t_end=0.0), dict(alpha=1.0, max_events=30)])
def test_a_final_state_at_the_top_of_the_speed_range_restarts(n, boundary, stop):
    v_max = math.sqrt(FLOAT_MAX / (4.0 * n))  # the largest v_max accepted
    ds = gg.simulate(n=n, boundary=boundary, v_max=v_max, final_state=True, seed=2, **stop)
    again = gg.simulate(x0=ds["x_final"].values, v0=ds["v_final"].values, boundary=boundary, max_events=50)
    assert again.attrs["status"] == "event_budget"


def test_too_much_energy_in_an_explicit_start_is_refused_naming_the_bound():
    with pytest.raises(gg.ParameterError, match=r"v0 must be such that the sum of v0\^2 is at most 1.8e308 / 4"):
        gg.RunParameters(x0=[0.2, 0.5], v0=[1e154, 1e154], max_events=5)
    with pytest.raises(gg.ParameterError, match=r"sum of \(v0 - mean\(v0\)\)\^2 is at most"):
        gg.RunParameters(x0=[0.2, 0.5], v0=[1e154, -1e154], boundary="periodic", max_events=5)
    # a ring moving as one has no energy in its own frame, but its mean must stay finite
    gg.RunParameters(x0=[0.2, 0.5], v0=[1e200, 1e200], boundary="periodic", max_events=5)
    with pytest.raises(gg.ParameterError, match=r"v0 must be at most 2.25e\+307 in magnitude on a ring"):
        gg.RunParameters(x0=[0.2, 0.5], v0=[1e308, 1e308], boundary="periodic", max_events=5)


def test_a_collapsed_ring_restarts_from_its_final_state():
    # the cluster's grains overlap by round-off (1e-16 of L) in its final state
    ds = gg.simulate(n=10, length=10.0, alpha=0.1, boundary="periodic", on_collapse="continue", t_end=100.0,
                     max_events=200_000, final_state=True)
    x = ds["x_final"].values
    assert ds.attrs["collapse_detected"] and np.all(np.diff(x) >= 0)
    again = gg.simulate(x0=x, v0=ds["v_final"].values, length=10.0, boundary="periodic", max_events=50)
    assert again.attrs["status"] in ("event_budget", "no_more_collisions", "collapsed")


# -- a line near the top of the length range ----------------------------------------------
@pytest.mark.parametrize("n, boundary", [(1, "walls"), (2, "walls"), (2, "periodic"), (10, "walls")])
def test_moving_grains_whose_next_event_is_beyond_the_float_range_are_not_at_rest(n, boundary):
    # event times of order L / (closing speed) overflow: the kernel finds no event
    a = gg.simulate(n=n, length=LENGTH_MAX, boundary=boundary, max_events=1000).attrs
    assert math.isfinite(a["final_ln_T"])  # the grains move
    assert a["status"] in ("non_finite", "event_budget"), a["status"]
    # a clock beyond the float range is unknown, not t = 0 or infinite
    assert math.isfinite(a["final_ln_t"]) or (a["status"] == "non_finite" and math.isnan(a["final_ln_t"]))
    # the velocities are finite: the energy ledger is closed on them
    assert a["energy_ledger_error"] < 1e-12


def test_a_clock_that_overflows_to_inf_is_not_read_as_an_infinite_time():
    # ten grains near the top of the length range: the clock's origin passes 1.8e308
    a = gg.simulate(n=10, length=LENGTH_MAX, alpha=0.5, wall_alpha=1.0, seed=1, regularization="cutoff", delta=0.1,
                    max_events=200_000).attrs
    assert a["status"] == "non_finite" and math.isnan(a["final_ln_t"]) and math.isnan(a["final_t"])


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_a_clock_that_leaves_the_float_range_ends_the_run_as_non_finite(boundary):
    # an elastic gas at L = 1e306: the clock, in units of L over unit speeds, passes 1.8e308
    a = gg.simulate(n=20, length=1e306, alpha=1.0, boundary=boundary, max_events=200_000).attrs
    assert a["status"] in ("non_finite", "event_budget")
    if a["status"] == "non_finite":
        # the time is unknown, not t = 0
        assert not a["final_ln_t"] == -math.inf
    else:
        assert math.isfinite(a["final_ln_t"])


# -- the energy ledger of a run that ends at rest ------------------------------------------
def test_closing_an_epoch_twice_books_nothing_the_second_time():
    from granular_gas.driver import Run

    run = Run(gg.RunParameters(n=10, alpha=0.5, max_events=1000))
    run.execute()  # its end closes the last epoch
    state = run.state
    worst, lost = state.ledger_epoch_max, state.lost_fraction
    state.close_epoch()
    assert state.ledger_epoch_max == worst and state.lost_fraction == lost


def test_a_ring_that_comes_to_rest_does_not_report_its_last_epoch_as_unbooked():
    # the renormalisation that finds every grain at rest closes the epoch, and the
    # run's end closed it again against its stale start: an epoch error of exactly 1
    a = gg.simulate(n=5, length=5.0, alpha=0.1, seed=3, boundary="periodic", on_collapse="continue",
                    max_events=100_000).attrs
    assert a["status"] == "no_more_collisions" and a["final_ln_T"] == -math.inf
    assert a["energy_ledger_epoch_error_max"] < 0.5


def test_a_record_at_a_collision_that_takes_nearly_all_the_energy_is_exact():
    # two grains meeting at alpha = 1e-6 keep 1e-12 of their energy; the running
    # sum of v^2 then carries the round-off of the 2 it had (2e-5 of what is left),
    # and the record at that collision was taken before the renormalisation that
    # recomputes it
    ds = gg.simulate(x0=[0.25, 0.5], v0=[1.0, -1.0], alpha=1e-6, wall_alpha=1.0, max_events=100,
                     record_tau=[0, 1, 2], snapshot_tau=[0, 1, 2])
    for j, tau in enumerate(ds["snapshot_tau"].values):
        v = ds["v"].values[j]
        exact = math.log(float(np.mean(v * v)))
        assert abs(float(ds["ln_T"].sel(tau=tau)) - exact) < 1e-12, tau


def test_ring_positions_fold_into_the_open_interval():
    # the pair collapses across the seam: a position just below 0 folded to
    # L - 1e-16 L rounded to L itself, outside [0, L), and the final state did
    # not restart
    length = 1e-280
    ds = gg.simulate(x0=[5e-281, 5e-281], v0=[1.0, 1e-300], length=length, boundary="periodic", alpha=1e-6,
                     regularization="cutoff", delta=0.001, max_events=20_000, final_state=True, snapshot_tau=[0, 10])
    for x in (ds["x_final"].values, ds["x"].values):
        assert np.all((x >= 0.0) & (x < length))
    gg.simulate(x0=ds["x_final"].values, v0=ds["v_final"].values, length=length, boundary="periodic", max_events=10)
