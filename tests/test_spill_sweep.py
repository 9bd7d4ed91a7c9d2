"""The event loop's spill sweep once per bucket against the sweep at every pop.

The event loop sweeps the calendar queue's spill list (entries of full rows)
once per bucket and looks only at the bucket's own entries between sweeps;
``engine.SWEEP_AT_EVERY_POP`` restores the plain rule, a sweep at every pop.
The claim: runs are the same bit for bit, because every decision that counts
entries sees the count the plain rule gives (but the spill's capacity, see
the last test).  Both rules run here as plain
Python (``NUMBA_DISABLE_JIT=1``, in subprocesses: the flag and the row size
are frozen into compiled kernels) with rows of 3 entries instead of 15, so
that rows overflow on a few grains, and the runs are compared byte for byte
(states, outputs, the sequence of kernel stops) together with the queue's
decisions: how many years ended because the queue ran dry, how many
refills the spill's capacity forced.  Each case must really use the spill
(else it would compare nothing).
"""

import functools
import json
import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

CHILD = r"""
import hashlib, json, sys, warnings
import numpy as np
import granular_gas as gg
from granular_gas import driver
from granular_gas.impl import engine as E, layout as L, queue as Q

row, mode = int(sys.argv[1]), sys.argv[2]
cases = json.loads(sys.argv[3])
# ROW is read at run time when the kernels are not compiled: every module's name for it
for mod in (L, E, Q):
    mod.ROW = row
E.SWEEP_AT_EVERY_POP = mode == "every"
warnings.simplefilter("ignore")

stats = {}
sweep_spill, service, refill = Q.sweep_spill, Q.service, Q.refill

def counting_sweep(rec, spill, nspill, cur, year_end, inv_w):
    stats["spilled"] = max(stats["spilled"], int(nspill))  # called only with entries in the spill
    return sweep_spill(rec, spill, nspill, cur, year_end, inv_w)

def checked_service(t_now, check_period, rec, rows, spill, qs, qf):
    # what the service counts must be what a sweep gives: no spill entry of
    # a slot whose time is inf or beyond the year, and the total is the
    # rows' and the spill's entries
    ns = int(qs[Q.Q_NSPILL])
    for e in spill[:ns]:
        t = rec[e, L.T]
        if t == np.inf or Q.bucket(t, qs[Q.Q_CUR], qf[Q.QF_INV_WIDTH]) >= qs[Q.Q_YEAR_END]:
            stats["unswept"] += 1
    if qs[Q.Q_NENTRIES] != int(rows[:, 0].sum()) + ns:
        stats["miscounted"] += 1
    code = service(t_now, check_period, rec, rows, spill, qs, qf)
    # the queue's decisions: which year it is in, when a year ends
    stats["services"].update(repr((float(t_now), int(qs[Q.Q_CUR]), int(qs[Q.Q_YEAR_END]), int(code))).encode())
    if code == Q.SV_YEAR and qs[Q.Q_CUR] < qs[Q.Q_YEAR_END]:
        stats["dry_years"] += 1  # the queue ran dry before the year's end
    return code

def counting_refill(rec, rows, spill, qs, qf):
    if qs[Q.Q_NSPILL] >= spill.shape[0]:
        stats["full_refills"] += 1  # the spill's capacity forced it
    return refill(rec, rows, spill, qs, qf)

Q.sweep_spill, Q.service, Q.refill = counting_sweep, checked_service, counting_refill

TIMING = {"wall_time_s", "cpu_time_s", "collisions_per_second", "history", "code_digest", "checksum"}


def simulate(kw):
    ds = gg.simulate(**kw)
    h = hashlib.sha256()
    for k in sorted(ds.attrs):
        if k not in TIMING:
            h.update(repr((k, ds.attrs[k])).encode())
    for k in sorted(ds.variables):
        h.update(k.encode() + np.ascontiguousarray(ds[k].values).tobytes())
    return h, int(ds.attrs["collisions"])


def cut(kw, events):
    # the kernel called with budgets of 1-13 events, a clock sample due
    # within a few collisions (stopping the call when the buffer takes none),
    # and now and then a time limit just ahead of the clock
    st = driver.Run(gg.RunParameters(**kw)).state
    h = hashlib.sha256()
    for call in range(10**6):
        done = int(st.es[L.E_NCOLL] + st.es[L.E_NWALL])
        if done >= events:
            break
        st.es[L.E_CLOCK_NEXT] = st.ncoll + 1 + call % 4
        st.es[L.E_CLOCK_STEP] = 2
        st.es[L.E_CLOCK_LEFT] = call % 3
        st.es[L.E_CLOCK_TAKEN] = 0
        t = st.ef[L.E_T_NOW]
        st.ef[L.E_T_STOP] = t + max(t, 1e-3) * 1e-3 if call % 7 == 3 else np.inf
        status = st.advance(np.iinfo(np.int64).max, (1, 2, 3, 5, 8, 13)[call % 6])
        h.update(repr(status).encode() + st.clock_samples[: int(st.es[L.E_CLOCK_TAKEN])].tobytes())
        if status == L.ST_RENORM:
            if not st.renormalise():
                break
        elif status in (L.ST_NO_EVENTS, L.ST_STUCK, L.ST_NONFINITE):
            break
    for a in (st.rec, st.tcoll, st.cold[: int(st.es[L.E_NCOLD])], st.ef, st.es, st.qf,
              st.qs[[Q.Q_CUR, Q.Q_YEAR_END, Q.Q_NFINITE, Q.Q_EV_SINCE, Q.Q_BK_SINCE, Q.Q_REBUILDS]]):
        h.update(np.ascontiguousarray(a).tobytes())
    return h, done


for case in cases:
    for k in ("spilled", "unswept", "miscounted", "dry_years", "full_refills"):
        stats[k] = 0
    stats["services"] = hashlib.sha256()
    kw = dict(case["run"])
    Q.PREFETCH_ABOVE_SLOTS = 0 if case.get("pending") else 1 << 60
    if "cut" in case:
        h, events = cut(kw, case["cut"])
    else:
        h, events = simulate(kw)
    print(json.dumps(dict(stats, services=stats["services"].hexdigest()[:16], digest=h.hexdigest()[:16], events=events)), flush=True)
"""

ROW = 4  # a count and 3 entries: rows overflow on a few grains


def _case(pending=False, cut=None, **run):
    c = {"run": dict(final_state=True, **run)}
    if pending:
        c["pending"] = True  # new entries of later buckets wait in the pending buffer (the large-n path)
    if cut is not None:
        c["cut"] = cut
    return c


CASES = [
    # collapses continued on a few grains: zero-time bursts in one bucket
    _case(n=8, length=1.0, alpha=0.3, boundary="periodic", regularization="cutoff", delta=1e-3, on_collapse="continue", max_events=2500, seed=5),
    _case(n=6, length=0.6, alpha=0.1, boundary="periodic", regularization="cutoff", delta=1e-3, on_collapse="continue", collapse_run=1000, max_events=2000, seed=396282931),
    # the queue runs dry before the year ends (a handful of pending events)
    _case(n=5, length=0.5, alpha=0.6, boundary="periodic", on_collapse="continue", max_events=1500, seed=8, pending=True),
    _case(n=4, length=0.4, alpha=0.5, wall_alpha=0.9, on_collapse="continue", max_events=1500, seed=3),
    # elastic, many records (the run cut at every few collisions)
    _case(n=20, length=2.0, alpha=1.0, max_events=2000, seed=4, record_tau=list(range(0, 200))),
    # the kernel cut anywhere: budgets, clock stops, time limits
    _case(n=12, length=1.2, alpha=0.5, on_collapse="continue", seed=9, max_events=10**9, cut=2000),
    _case(n=30, length=30.0, alpha=0.8, boundary="periodic", regularization="cutoff", delta=1e-2, seed=10, max_events=10**9, cut=1500, pending=True),
]

# Stale entries fill the spill between two sweeps: a refill the plain rule
# does not make (the year then ends elsewhere, and the clock's origin moves at
# another event)
CAPACITY = [
    _case(n=16, length=16.0, alpha=0.3, on_collapse="continue", collapse_run=2, regularization="cutoff", delta=0.1, max_events=2000, seed=229612105),
]


@functools.lru_cache(maxsize=None)
def _runs():
    """Every case under both rules, ``(lazy, every)``: two subprocesses, side by side."""
    cases = CASES + CAPACITY
    env = dict(os.environ, NUMBA_DISABLE_JIT="1", PYTHONPATH=str(SRC))
    procs = {mode: subprocess.Popen([sys.executable, "-c", CHILD, str(ROW), mode, json.dumps(cases)], env=env,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for mode in ("lazy", "every")}
    out = {}
    for mode, p in procs.items():
        stdout, stderr = p.communicate(timeout=600)
        assert p.returncode == 0, stderr
        out[mode] = [json.loads(line) for line in stdout.splitlines()]
        assert len(out[mode]) == len(cases), stdout
    return out["lazy"], out["every"]


KEYS = ("digest", "events", "services", "dry_years", "full_refills")


def _compare(cases, offset):
    lazy, every = _runs()
    for i, case in enumerate(cases):
        a, b = lazy[offset + i], every[offset + i]
        assert a["spilled"] > 0 and b["spilled"] > 0, (case, a, b)  # the spill was used
        assert a["events"] >= 1000, (case, a)
        # every count a queue service acts on is the one a sweep gives
        assert a["unswept"] == 0 and a["miscounted"] == 0, (case, a)
        assert [a[k] for k in KEYS] == [b[k] for k in KEYS], (case, a, b)
    return lazy[offset: offset + len(cases)]


def test_the_sweep_once_per_bucket_runs_as_the_sweep_at_every_pop():
    lazy = _compare(CASES, 0)
    # the path that sweeps before deciding that the year is empty
    assert any(a["dry_years"] > 0 for a in lazy)


def test_stale_entries_do_not_fill_the_spill():
    # the one decision whose count the sweep once per bucket does not make
    # equal by construction is the refill when the spill (n + 64 entries)
    # is full: the two rules keep different stale entries between sweeps.
    # Here they had filled it, and the runs parted, until each pop dropped
    # the front's entries whose slot has left the bucket
    _compare(CAPACITY, len(CASES))
