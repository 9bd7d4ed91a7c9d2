"""The event loop never spins: non-finite states stop, budgets hold, Ctrl-C interrupts (issue 13)."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import granular_gas as gg
import granular_gas.driver as driver
from granular_gas.impl import layout as L


def test_infinite_velocities_from_v_max_end_the_run():
    # the reproducer: v_max = 1e308 with Gaussian draws gives inf
    # velocities; the run used to spin forever.  Refusing the input is fine
    # too (params may do so); what must not happen is a loop
    try:
        ds = gg.simulate(n=1000, length=1000.0, init="gaussian", v_max=1e308, tau_end=5, max_events=1000, wall_time=5)
    except gg.ParameterError:
        return
    # stopped by its state, not by the event budget that only keeps a regression from hanging
    assert ds.attrs["status"] == "non_finite" and ds.attrs["events"] < 1000


@pytest.mark.parametrize("bad", [np.inf, -np.inf, np.nan])
def test_a_state_turning_non_finite_mid_run_stops_with_a_status(bad):
    # poison one velocity of a valid state behind the driver's back: the
    # kernel itself must notice (inf: the next collision gives nan; nan: its
    # slots can never come due) and stop, well within the event budget
    run = driver.Run(gg.RunParameters(n=200, length=200.0, alpha=0.9, tau_end=1e6, max_events=10**7, seed=1))
    run.state.rec[57, L.V] = bad
    run.state.reschedule()
    result = run.execute()
    assert result.status == "non_finite"
    assert result.events < 10**5


def test_event_budget_holds_inside_a_cluster():
    # a dense cluster (figure-6 case without regularisation, past tau ~ 51):
    # max_events stops it exactly
    ds = gg.simulate(n=1000, length=1e4, alpha=0.9, tau_end=1e6, seed=0, max_events=123_457)
    assert ds.attrs["status"] == "event_budget" and ds.attrs["events"] == 123_457


def test_wall_time_holds_with_slow_events():
    # large n: each kernel call is sized to ~0.1 s, so a 0.5 s budget ends a
    # run of hours (tau_end = 1e9) well within the bound, which is 40 times
    # the budget so that a loaded machine cannot break it
    t = time.perf_counter()
    ds = gg.simulate(n=200_000, length=2e5, alpha=0.9, tau_end=1e9, wall_time=0.5)
    assert ds.attrs["status"] == "wall_time"
    assert time.perf_counter() - t < 20


_LONG_RUN = """
import sys, granular_gas as gg
gg.warm_up()
print("ready", flush=True)
gg.simulate(n=10000, length=10000.0, alpha=0.999, tau_end=1e9)
print("finished", flush=True)
"""


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_ctrl_c_interrupts_a_long_run():
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-c", _LONG_RUN], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(1.0)  # well inside the run (it would take hours)
        proc.send_signal(signal.SIGINT)
        # the bound: the run itself would take hours; it stops within ~0.1 s (its next chunk)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode != 0
    assert "KeyboardInterrupt" in err
