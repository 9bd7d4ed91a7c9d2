"""The kernel's clock samples at the edges: runs that end exactly on a
sample (or one collision before or after it), and runs cut into kernel calls
anywhere, with a clock buffer that fills at once.

A run must not depend on where its kernel calls end: the driver sizes them
by wall-clock time, so the cuts differ from run to run.  The references are
the two other ways of taking the same samples: the driver's own cuts, and a
stop of the kernel at every sample (``E_CLOCK_LEFT = 0``), which is how the
samples were taken before the kernel took them itself.
"""

import numpy as np
import pytest

from granular_gas import driver
from granular_gas import state as kernel_state
from granular_gas.impl import layout
from granular_gas.params import RunParameters

STEP = driver.CLOCK_MIN_COLLISIONS  # the clock spacing in collisions of every run here (n <= 512)


def _run(monkeypatch, kw, *, stop_at_every_sample=False, cuts=None, on_grow=None):
    """RunResult of ``kw``; ``cuts`` a generator of kernel budgets (with a clock
    buffer of 0-3 samples per call), ``on_grow(run)`` called where the cold record grows."""
    with monkeypatch.context() as m:
        if stop_at_every_sample or cuts is not None:
            arm = driver.ClockSeries.arm

            def arm_small(self, state):
                arm(self, state)
                left = 0 if stop_at_every_sample else int(cuts.integers(0, 4))
                state.es[layout.E_CLOCK_LEFT] = min(int(state.es[layout.E_CLOCK_LEFT]), left)

            m.setattr(driver.ClockSeries, "arm", arm_small)
        if cuts is not None:
            advance = kernel_state.KernelState.advance

            def advance_cut(self, n_target, budget):
                return advance(self, n_target, int(min(budget, cuts.integers(1, 300))))

            m.setattr(kernel_state.KernelState, "advance", advance_cut)
        run = driver.Run(RunParameters(**kw))
        if on_grow is not None:
            grow = layout.grow_cold

            def grow_seen(cold, n):
                on_grow(run)
                return grow(cold, n)

            m.setattr(layout, "grow_cold", grow_seen)
        return run.execute()


def _assert_same(a, b, what):
    for key in ("tau", "ln_T", "ln_t", "zero_time"):
        assert a.clock[key].tobytes() == b.clock[key].tobytes(), f"{what}: clock {key}"
    assert a.clock["step_tau"] == b.clock["step_tau"], what
    for key in ("status", "collisions", "wall_hits", "zero_time_collisions", "renormalisations", "final_ln_T", "final_t"):
        assert getattr(a, key) == getattr(b, key), f"{what}: {key}"
    assert a.x_final.tobytes() == b.x_final.tobytes() and a.v_final.tobytes() == b.v_final.tobytes(), what
    assert (a.collapse is None) == (b.collapse is None), what
    if a.collapse is not None:
        assert a.collapse == b.collapse, what


RING = dict(n=100, length=100.0, alpha=0.9, boundary="periodic", final_state=True)  # events = collisions
ON_GRID = {
    # max_events on a ring is a collision count: the run's last collision is sample 10, or next to it
    **{f"max_events {m}": dict(RING, tau_end=50, max_events=m) for m in (10 * STEP - 1, 10 * STEP, 10 * STEP + 1)},
    # tau_end at sample 10 (N = ceil(tau n / 2)), and a record there too
    "tau_end on a sample": dict(RING, tau_end=20.0 * STEP / 100, record_tau=[0.0, 2.0 * STEP / 100, 20.0 * STEP / 100]),
    # a collapse detected by the collision that makes N a sample (seed found by search), stopped or passed
    "collapse on a sample": dict(n=200, length=2.0, alpha=0.3, tau_end=200, seed=29, final_state=True),
    "collapse on a sample, continued": dict(n=200, length=2.0, alpha=0.3, tau_end=200, seed=29, final_state=True,
                                            on_collapse="continue"),
}


@pytest.mark.parametrize("name", ON_GRID)
def test_runs_ending_on_a_sample(monkeypatch, name):
    kw = ON_GRID[name]
    inside = _run(monkeypatch, kw)
    stops = _run(monkeypatch, kw, stop_at_every_sample=True)
    _assert_same(inside, stops, name)


def test_the_grid_cases_end_where_they_are_meant_to(monkeypatch):
    """Else the comparison above proves less than it says."""
    for m in (-1, 0, 1):
        r = _run(monkeypatch, ON_GRID[f"max_events {10 * STEP + m}"])
        assert r.status == "event_budget" and r.collisions == 10 * STEP + m
    r = _run(monkeypatch, ON_GRID["tau_end on a sample"])
    assert r.status == "tau_end" and r.collisions == 10 * STEP
    r = _run(monkeypatch, ON_GRID["collapse on a sample"])
    assert r.status == "collapsed" and r.collisions % STEP == 0
    assert driver.ClockSeries(200).step == STEP and driver.ClockSeries(100).step == STEP


CUT = {
    "walls, renormalised": dict(n=100, length=100.0, alpha=0.97, tau_end=300, final_state=True),
    # the cold record grows while the clock buffer holds samples (see the next test)
    "ring, tc, clustered": dict(n=500, length=5.0, alpha=0.5, boundary="periodic", regularization="tc", t_c=1e-6,
                                tau_end=200, final_state=True),
    "collapse, continued": dict(n=200, length=2.0, alpha=0.3, tau_end=60, seed=29, on_collapse="continue",
                                final_state=True),
    "time limit": dict(n=250, length=250.0, alpha=0.85, t_end=60.0, final_state=True),
}


@pytest.mark.parametrize("name", CUT)
def test_a_run_cut_anywhere_is_the_same_run(monkeypatch, name):
    kw = CUT[name]
    plain = _run(monkeypatch, kw)
    cut = _run(monkeypatch, kw, cuts=np.random.default_rng(sum(map(ord, name))))
    _assert_same(plain, cut, name)


def test_samples_pass_a_growth_of_the_cold_record(monkeypatch):
    """The kernel stops (ST_COLD_FULL) inside one call of KernelState.advance
    with samples in the buffer; they stay and the next ones follow them."""
    taken = []
    result = _run(monkeypatch, CUT["ring, tc, clustered"],
                  on_grow=lambda run: taken.append(int(run.state.es[layout.E_CLOCK_TAKEN])))
    assert any(k > 0 for k in taken), taken
    c = result.clock
    k = c["tau"][:-1] / c["step_tau"]
    assert k.size > 10 and np.allclose(k, np.arange(k.size), rtol=0, atol=1e-9)  # every sample on the grid, none lost or doubled
