"""The run's own clock samples (driver.ClockSeries), taken inside the kernel; and the kernels' sort.

The kernel writes a sample when N reaches the next point of the grid and
goes on; the reference is the other way the driver has of taking one: stop
the kernel at that N (``E_CLOCK_LEFT = 0`` makes every due sample a stop)
and read the state from Python.  The two must agree bit for bit, through
renormalisations, moves of the clock's origin, the spacing's doubling, a
collapse and every boundary and regularisation.
"""

import numpy as np
import pytest

from granular_gas import driver
from granular_gas.impl import layout
from granular_gas.params import RunParameters

CASES = {
    "walls, renormalised": dict(n=100, length=100.0, alpha=0.97, tau_end=600),
    "spacing doubled": dict(n=40, length=40.0, alpha=0.95, tau_end=3000),
    "ring, cutoff": dict(n=400, length=400.0, alpha=0.7, boundary="periodic", regularization="cutoff", delta=1e-3, tau_end=200),
    "ring, tc": dict(n=300, length=300.0, alpha=0.6, boundary="periodic", regularization="tc", t_c=1e-7, tau_end=100),
    "collapse, continued": dict(n=200, length=2.0, alpha=0.3, tau_end=200, on_collapse="continue"),
    "records and budget": dict(n=500, length=500.0, alpha=0.9, tau_end=60, record_tau=[0, 7.3, 30], max_events=9_999),
    "time limit": dict(n=250, length=250.0, alpha=0.85, t_end=150.0),
}


def _series(monkeypatch, kw, stop_at_every_sample):
    if stop_at_every_sample:
        arm = driver.ClockSeries.arm

        def arm_none(self, state):
            arm(self, state)
            state.es[layout.E_CLOCK_LEFT] = 0

        monkeypatch.setattr(driver.ClockSeries, "arm", arm_none)
    result = driver.Run(RunParameters(**kw)).execute()
    monkeypatch.undo()
    return result


@pytest.mark.parametrize("name", CASES)
def test_kernel_samples_equal_samples_at_stops(monkeypatch, name):
    kw = CASES[name]
    inside = _series(monkeypatch, kw, stop_at_every_sample=False)
    stops = _series(monkeypatch, kw, stop_at_every_sample=True)
    a, b = inside.clock, stops.clock
    assert len(a["tau"]) > 10
    for key in ("tau", "ln_T", "ln_t", "zero_time"):
        np.testing.assert_array_equal(a[key], b[key], err_msg=f"{name}: {key}")
    assert a["step_tau"] == b["step_tau"]
    # and the run itself is the same
    assert (inside.collisions, inside.final_ln_T, inside.final_t) == (stops.collisions, stops.final_ln_T, stops.final_t)


def test_cases_reach_what_they_are_for(monkeypatch):
    """The cases above exercise what the docstring says (else the comparison proves less)."""
    doubled = driver.Run(RunParameters(**CASES["spacing doubled"])).execute()
    assert doubled.clock["step_tau"] > 2 * driver.CLOCK_DTAU
    renorm = driver.Run(RunParameters(**CASES["walls, renormalised"])).execute()
    assert renorm.renormalisations > 0
    collapsed = driver.Run(RunParameters(**CASES["collapse, continued"])).execute()
    assert collapsed.collapse is not None and collapsed.zero_time_collisions > 0


def test_sorted_copy_is_np_sort():
    """The kernels' own sort (the queue's width estimate, the pair moments) against numpy's."""
    from granular_gas.impl.observe import pair_moments, sorted_copy

    rng = np.random.default_rng(5)
    for n in (0, 1, 2, 3, 7, 64, 1000):
        for a in (rng.normal(size=n), rng.integers(0, 4, n).astype(float), np.sort(rng.normal(size=n))[::-1].copy()):
            np.testing.assert_array_equal(sorted_copy(a), np.sort(a))
    # the pair moments by their definition, over every pair
    c = rng.normal(size=300)
    g = np.abs(c[:, None] - c[None, :])[np.triu_indices(300, 1)]
    np.testing.assert_allclose(pair_moments(c), (g.mean(), (g**3).mean()), rtol=1e-12)
