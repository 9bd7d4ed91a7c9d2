"""Run the engine for one parameter set and return a :class:`~.result.RunResult`.

The driver owns everything that is not the event loop: the observation
schedule, when to renormalise, budgets and progress, and what is recorded.
It calls the kernel :func:`impl.engine.advance` in chunks that end at the
next observation point, so the kernel itself records nothing but the
run's clock samples (into a buffer emptied after each call).  The kernel's
arrays and their units are :class:`~.state.KernelState`'s; what a run
returns is plain numbers and arrays, which :mod:`.output` formats
(:func:`granular_gas.simulate` does both).  Neither xarray nor pandas is
imported here.
"""

from __future__ import annotations

import math
import sys
import threading
import time
import warnings

import numpy as np

from . import observations
from .impl import layout
from .impl.observe import sum_squares
from .params import RunParameters
from .result import STATUS_MESSAGES, RunInterrupted, RunResult, RunStoppedEarly  # noqa: F401 (re-exported)
from .state import KernelState

# The temperature in internal units is kept in [2**-8, ~1]: renormalising is
# exact (a power of two) and O(n), so doing it often costs nothing and keeps
# the event rate in internal time, and with it the queue's bucket width, steady.
RENORM_BELOW = 2.0**-8

# The driver calls the kernel in chunks of events sized to take about this
# long, so that Ctrl-C (handled between calls), the wall-clock budget and
# progress reports are never held up by more than a fraction of a second.
CHUNK_SECONDS = 0.1

# seconds between progress reports on stderr
PROGRESS_SECONDS = 2.0


# Set it to stop every run of this process at its next chunk: for programs that run
# simulations in threads, which no signal reaches (the workflow sets it on Ctrl-C).
INTERRUPT = threading.Event()


# The slow-collapse judgement (granular_gas.collapse) needs the clock
# (tau, ln T, ln t) whatever a run records, so the run samples it itself:
# every CLOCK_DTAU tau (at least CLOCK_MIN_COLLISIONS collisions apart),
# keeping every other sample and doubling the spacing each time
# CLOCK_SAMPLES are full: bounded memory, an even grid however long the run.
# The kernel takes the samples without stopping (a stop per sample cost as
# much as the events between at n = 1000).
CLOCK_DTAU = 0.25
CLOCK_MIN_COLLISIONS = 64
CLOCK_SAMPLES = 4096


# kernel status codes that end a run by themselves, and the run's status then
# (the others: go on, or the cases handled in Run.execute)
KERNEL_ENDS = {layout.ST_NO_EVENTS: "no_more_collisions", layout.ST_NONFINITE: "non_finite", layout.ST_STUCK: "queue_stuck"}


class ClockSeries:
    """The run's own samples of (tau, ln T, ln t, zero-time collisions) at
    N = 0, step, 2 step, ... collisions, and at its end."""

    def __init__(self, n):
        self.n = n
        self.step = max(collisions_at(CLOCK_DTAU, n), CLOCK_MIN_COLLISIONS)
        self.data = np.empty((CLOCK_SAMPLES + 1, 4))  # one slot more for the end
        self.count = 0
        self.last = -1  # N of the last sample
        self.next = 0  # N of the next one

    def sample(self, n_now, state):
        """A sample of the state as it is now."""
        self._add(n_now, state.ln_temperature(), state.ln_time(), int(state.es[layout.E_NZERO]))

    def _add(self, n_now, ln_T, ln_t, zero_time):
        if self.count == CLOCK_SAMPLES:
            kept = self.data[0:CLOCK_SAMPLES:2].copy()
            self.count = kept.shape[0]
            self.data[: self.count] = kept
            self.step *= 2
        self.data[self.count] = (2.0 * n_now / self.n, ln_T, ln_t, zero_time)
        self.count += 1
        self.last = n_now
        self.next = max(self.count * self.step, n_now + 1)

    def arm(self, state):
        """Let the kernel take the samples due in its next call itself, as
        many as fit before the spacing doubles (that one is taken here)."""
        es = state.es
        es[layout.E_CLOCK_NEXT] = self.next
        es[layout.E_CLOCK_STEP] = self.step
        es[layout.E_CLOCK_LEFT] = min(layout.CLOCK_BUFFER, CLOCK_SAMPLES - self.count)
        es[layout.E_CLOCK_TAKEN] = 0

    def drain(self, state):
        """The samples the kernel took (arm() leaves no doubling of the spacing among them)."""
        taken = int(state.es[layout.E_CLOCK_TAKEN])
        if taken:
            got = state.clock_samples[:taken]
            rows = self.data[self.count : self.count + taken]
            rows[:, 0] = 2.0 * got[:, layout.CK_N] / self.n
            rows[:, 1] = got[:, layout.CK_LN_T]
            rows[:, 2] = got[:, layout.CK_LN_TIME]
            rows[:, 3] = got[:, layout.CK_NZERO]
            self.count += taken
            self.last = int(got[-1, layout.CK_N])
            self.next = max(self.count * self.step, self.last + 1)
        state.es[layout.E_CLOCK_TAKEN] = 0
        state.es[layout.E_CLOCK_NEXT] = np.iinfo(np.int64).max  # disarmed: a later advance() outside the driver takes none

    def finish(self, n_now, state):
        """The end of the run, if it is not a sample already (it may lie off the grid)."""
        if n_now != self.last:
            self.data[self.count] = (2.0 * n_now / self.n, state.ln_temperature(), state.ln_time(), int(state.es[layout.E_NZERO]))
            self.count += 1
            self.last = n_now

    def series(self):
        d = self.data[: self.count]
        return {"tau": d[:, 0].copy(), "ln_T": d[:, 1].copy(), "ln_t": d[:, 2].copy(),
                "zero_time": d[:, 3].astype(np.int64), "step_tau": 2.0 * self.step / self.n}


RECORDS = ("tau", "ln_T", "t", "ln_t", "wall_hits", "zero_time", "tc_elastic", "cutoff_elastic", "R")
COUNTERS = ("wall_hits", "zero_time", "tc_elastic", "cutoff_elastic")  # recorded as int64


def collisions_at(tau, n):
    """The collision count N at which a record at ``tau`` is taken: ceil(tau n / 2)."""
    return int(math.ceil(tau * n / 2.0 - 1e-9))


def missing_records(params, collisions, observed=None):
    """What was asked for but not recorded because the run stopped after this
    many collisions (or, given ``observed``, the collision counts at which it
    observed: a run that never started observes nothing): ['snapshots at tau 40', ...]."""
    p = params
    out = []
    for what, grid in (("temperature records", p.record_tau), ("snapshots", p.snapshot_tau),
                       ("histograms", p.histogram_tau), ("moments", p.moments_tau)):
        lost = [t for t in grid if collisions_at(t, p.n) > collisions or (observed is not None and collisions_at(t, p.n) not in observed)]
        if lost:
            shown = ", ".join(f"{t:g}" for t in lost[:5]) + (f" and {len(lost) - 5} more" if len(lost) > 5 else "")
            out.append(f"{what} at tau {shown}")
    return out


def report(line):
    """Print ``line`` on stderr; False if stderr fails (a full disk, a closed
    pipe): progress is a courtesy, never a reason to lose the run."""
    try:
        print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):  # ValueError: stderr closed
        return False
    return True


class Run:
    """One simulation: its kernel state (``state``), schedule and recorded observables."""

    def __init__(self, params: RunParameters, progress=False):
        self.p = params
        self.progress = progress
        self.n = params.n
        self.state = KernelState(params, RENORM_BELOW)
        self.records = {key: [] for key in RECORDS}
        self.snapshots = []
        self.histograms = []
        self.moments = []
        self.histogram_edges = observations.histogram_edges(params.histogram_range, params.histogram_bins)
        self.collapse = None
        self.clock = ClockSeries(self.n)
        self.status = None
        self.observed = set()  # collision counts at which the run observed
        self.events = 0
        self.run_seconds = 0.0
        self.cpu_seconds = 0.0

    # -- observations ----------------------------------------------------
    def _observe(self, n_now, wanted):
        st = self.state
        tau = 2.0 * n_now / self.n
        self.observed.add(n_now)
        if "record" in wanted:
            r = self.records
            r["tau"].append(tau)
            r["ln_T"].append(st.ln_temperature())
            r["t"].append(st.physical_time())
            r["ln_t"].append(st.ln_time())
            r["wall_hits"].append(int(st.es[layout.E_NWALL]))
            r["zero_time"].append(int(st.es[layout.E_NZERO]))
            r["tc_elastic"].append(int(st.es[layout.E_NTC]))
            r["cutoff_elastic"].append(int(st.es[layout.E_NCUT]))
            count = int(st.es[layout.E_R_COUNT])
            r["R"].append(st.ef[layout.E_R_ACC] / (4.0 * count) if count else 0.0)
            st.ef[layout.E_R_ACC] = 0.0
            st.es[layout.E_R_COUNT] = 0
        if "snapshot" in wanted:
            h = st.gaps()
            x, gap = observations.snapshot(h, st.unwrapped_positions(h), self.n, self.p.length, st.ring)
            self.snapshots.append((tau, x, np.ldexp(st.v, -st.k), gap))
        if "histogram" in wanted or "moments" in wanted:
            c = observations.scaled_velocities(st.v)
            if "histogram" in wanted:
                self.histograms.append((tau, st.ln_temperature(), *observations.histogram(c, self.histogram_edges)))
            if "moments" in wanted:
                self.moments.append((tau, *observations.moments(c)))

    def _record_collapse(self):
        """The collapse's grains and its onset: the first zero-time collision
        among them (the merge or the long zero-time run that revealed it
        comes later, as the relative velocities decay to round-off)."""
        st = self.state
        grain = int(st.es[layout.E_COLLAPSE_GRAIN])
        h = st.gaps()
        lo, hi, where = observations.collapse_cluster(h, st.unwrapped_positions(h), grain, self.n, self.p.length)
        rows = st.xref[lo : hi + 1]  # row 0 (no zero-time event yet) says -1
        first = st.cold[rows, layout.C_ZFIRST]
        seen = first >= 0
        if seen.any():
            k = int(np.argmin(np.where(seen, first, np.inf)))
            onset_n = int(first[k])
            onset_t = st.cold[rows[k], layout.C_ZFIRST_T]
        else:
            onset_n = int(st.es[layout.E_COLLAPSE_N])
            onset_t = st.ef[layout.E_COLLAPSE_T]
        self.collapse = {
            "tau": 2.0 * onset_n / self.n,
            "t": st.physical_time(onset_t),
            "ln_t": st.ln_time(onset_t),
            "detected_tau": 2.0 * st.ncoll / self.n,
            "detected_t": st.physical_time(st.ef[layout.E_COLLAPSE_T]),
            "first_grain": lo,
            "last_grain": hi,
            "grains": hi - lo + 1,
            "position": where,
        }

    # -- the run ---------------------------------------------------------
    def _schedule(self):
        """Sorted observation points: N -> set of what to record there."""
        p = self.p
        plan = {}
        for kind, grid in (("record", p.record_tau), ("snapshot", p.snapshot_tau), ("histogram", p.histogram_tau), ("moments", p.moments_tau)):
            for tau in grid:
                plan.setdefault(collisions_at(tau, self.n), set()).add(kind)
        n_end = collisions_at(p.tau_end, self.n) if p.tau_end is not None else np.iinfo(np.int64).max
        return plan, n_end

    def execute(self):
        """Run to the end; return the :class:`~.result.RunResult`
        (and warn :class:`RunStoppedEarly` if records are missing)."""
        p = self.p
        st = self.state
        plan, n_end = self._schedule()
        points = sorted(plan)
        next_point = 0
        start = time.perf_counter()
        cpu_start = time.thread_time()  # this thread's CPU: right also when runs share a process
        last_report = start
        chunk = 1 << 16
        max_events = p.max_events if p.max_events is not None else np.iinfo(np.int64).max

        if p.tau_end is not None and p.t_end is None and self.n == 1 and p.tau_end > 0:
            self.status = "tau_unreachable"
            if points and points[0] == 0:  # the start itself is observable
                self._observe(0, plan[0])
                next_point = 1
        if not st.finite_start:
            self.status = "non_finite"
        while self.status is None:
            n_now = st.ncoll
            while next_point < len(points) and points[next_point] <= n_now:
                if points[next_point] == n_now:
                    if st.ef[layout.E_SUMV2] < RENORM_BELOW * self.n:
                        # the kernel stops at an observation point before the renormalisation the
                        # same collision asks for; its running sum of v^2 then carries the round-off
                        # of a collision that took nearly all the energy (1e-4 of T at alpha 1e-6)
                        st.renormalise()
                    self._observe(n_now, plan[points[next_point]])
                next_point += 1
            if n_now >= self.clock.next:
                self.clock.sample(n_now, st)
            if n_now >= n_end:
                self.status = "tau_end"
                break
            if self.events >= max_events:
                self.status = "event_budget"
                break
            target = min(points[next_point] if next_point < len(points) else n_end, n_end)
            budget = int(min(chunk, max_events - self.events))
            before = int(st.es[layout.E_NCOLL] + st.es[layout.E_NWALL])
            self.clock.arm(st)
            c0 = time.perf_counter()
            status = st.advance(target, budget)
            elapsed = time.perf_counter() - c0
            self.clock.drain(st)
            self.events += int(st.es[layout.E_NCOLL] + st.es[layout.E_NWALL]) - before
            if status == layout.ST_BUDGET:
                if elapsed < 0.5 * CHUNK_SECONDS:
                    chunk = min(chunk * 2, 1 << 26)
                elif elapsed > 2.0 * CHUNK_SECONDS:
                    chunk = max(chunk // 2, 1 << 10)
            if status == layout.ST_RENORM:
                if not st.renormalise():
                    self.status = "no_more_collisions"  # every grain is at rest
            elif status == layout.ST_TIME:
                # the kernel set the clock to t_stop: report t_end itself, not its round trip
                st.t_final = p.t_end
                self.status = "t_end"
            elif status == layout.ST_COLLAPSE:
                self._record_collapse()
                if p.on_collapse == "stop":
                    self.status = "collapsed"
            elif status == layout.ST_NO_EVENTS and st.approaching():
                # a collision is due but its time is beyond the float range
                self.status = "non_finite"
            else:
                self.status = KERNEL_ENDS.get(status)
            if self.status is None and not st.clock_finite():
                self.status = "non_finite"  # the clock left the float range: physical time is lost
            if INTERRUPT.is_set():
                raise RunInterrupted(f"interrupted at tau = {st.tau():.6g} (granular_gas.driver.INTERRUPT is set)")
            now = time.perf_counter()
            if p.wall_time is not None and now - start >= p.wall_time and self.status is None:
                self.status = "wall_time"
            if self.progress and now - last_report > PROGRESS_SECONDS:
                last_report = now
                rate = self.events / max(now - start, 1e-9)
                self.progress = report(f"granular-gas: tau={st.tau():.4g} ln T={st.ln_temperature():.6g} collisions/s={rate:.3g}")
        self.run_seconds = time.perf_counter() - start
        self.cpu_seconds = time.thread_time() - cpu_start
        # a run stopped as non_finite may still have finite velocities (its event times or clock left the float range)
        st.close_epoch(finite=self.status != "non_finite" or bool(np.all(np.isfinite(st.v))))
        self.clock.finish(st.ncoll, st)
        if st.ring:
            st.momentum_drift()
        result = self._result()
        if result.missing_records:
            warnings.warn(RunStoppedEarly(f"the run stopped ({result.status}) at tau = {result.final_tau:.6g} before "
                                          + "; ".join(result.missing_records)), stacklevel=3)
        return result

    # -- the result ------------------------------------------------------
    def _result(self):
        p = self.p
        st = self.state
        ncoll = st.ncoll
        nwall = int(st.es[layout.E_NWALL])
        exact = sum_squares(st.v)
        x_final = v_final = None
        if p.final_state:
            x = observations.fold(st.unwrapped_positions(st.gaps()), p.length, st.ring)
            x_final, v_final = observations.restart_state(x, np.ldexp(st.v, -st.k), st.ring)
        collapse = None
        if self.collapse is not None:
            after = int(st.es[layout.E_NZERO_AFTER])
            collapse = dict(self.collapse, zero_time_after=after,
                            zero_time_fraction_after=after / max(1, ncoll + nwall - int(st.es[layout.E_COLLAPSE_N])))
        histograms = _stacked(self.histograms, ("tau", "ln_T", "counts", "below", "above"))
        if histograms is not None:
            for key in ("counts", "below", "above"):
                histograms[key] = histograms[key].astype(np.int64)
            histograms["edges"] = self.histogram_edges
        moments = _stacked(self.moments, ("tau", "c2", "c4", "g1", "g3"))
        if moments is not None:
            moments["chaos_rate"] = observations.chaos_rate(moments["g1"], moments["g3"])
        records = None
        if self.records["tau"]:
            records = {key: np.asarray(values, dtype=np.int64 if key in COUNTERS else float) for key, values in self.records.items()}
        return RunResult(
            params=p,
            status=self.status,
            status_message=STATUS_MESSAGES.get(self.status, self.status),
            records=records,
            snapshots=_stacked(self.snapshots, ("tau", "x", "v", "gap")),
            histograms=histograms,
            moments=moments,
            x_final=x_final,
            v_final=v_final,
            collapse=collapse,
            clock=self.clock.series(),
            missing_records=tuple(missing_records(p, ncoll, self.observed)),
            collisions=ncoll,
            wall_hits=nwall,
            zero_time_collisions=int(st.es[layout.E_NZERO]),
            tc_elastic_collisions=int(st.es[layout.E_NTC]),
            cutoff_elastic_collisions=int(st.es[layout.E_NCUT]),
            renormalisations=st.renormalisations,
            queue_rebuilds=int(st.qs[layout.Q_REBUILDS]),
            final_ln_T=st.ln_temperature(exact),
            final_t=st.physical_time(),
            final_ln_t=st.ln_time(),
            energy_ledger_error=st.ledger_error(exact),
            energy_ledger_epoch_error_max=st.ledger_epoch_max,
            energy_sum_drift_max=st.energy_drift_max,
            momentum_drift_max=st.momentum_drift_max if st.ring else None,
            com_velocity_removed=st.com_removed,
            wall_time_s=self.run_seconds,
            cpu_time_s=self.cpu_seconds,
        )


def _stacked(rows, names):
    """A list of equal tuples as a mapping of stacked arrays (None if the list is empty)."""
    if not rows:
        return None
    return {name: np.stack([np.asarray(row[i]) for row in rows]) for i, name in enumerate(names)}
