"""The engine's floor: its own event sequence replayed with the queue taken away.

``record(params)`` runs ``granular_gas.simulate`` with a recording copy of
the engine's kernel and returns the slot of every event in order (slot ``s``
in ``1..n-1``: the pair ``(s-1, s)``; with walls 0 and ``n`` are the wall
events, on a ring 0 is the pair across the seam).  The copy is the engine's
own ``_events`` and ``advance`` source with one store added per event (the
slot into a trace array): the run it makes is checked against the plain
engine's, so the trace is the engine's sequence.  The copy is generated into
a temporary module named by the engine's source digest, so numba caches it
like the engine.

``replay(arrays, trace)`` then does, per event, what the engine's event loop
does outside its queue, on the engine's own arrays (the 32-byte slot records,
from the same initial state): read the event's time from its slot record,
move the two outer gaps on to it, collide (the plain-double update; the
velocity cutoff's elastic exchange), update the energy sums and counters,
test for a zero-time collision, compute the three slots' new times and
store them.  Not done: the pop (finding the event in its bucket) and the
push (the new entries' buckets and rows): the queue.  Also not done are the
engine's rare paths (double-double updates of tight pairs, zero-time
bookkeeping in the cold records, renormalisation and the clock's origin
moves), so the floor is, if anything, low where those are frequent.
Engine time = floor + queue cost.
"""

import hashlib
import inspect
import os
import re
import sys
import tempfile
import textwrap

import numpy as np
from numba import njit

from granular_gas.impl import engine as E
from granular_gas.impl import jit as J
from granular_gas.impl import layout as L

_u = E._u  # unsigned indices, as in the engine (no negative-index wraparound)
TIGHT = E.TIGHT
UNRESOLVED = E.UNRESOLVED


def _recorder_source():
    ev = textwrap.dedent(inspect.getsource(E._events.py_func))
    adv = textwrap.dedent(inspect.getsource(E.advance.py_func))
    ev = re.sub(r"^@jit\w*\n", "", ev, count=1, flags=re.M).replace("def _events(", "def _events_rec(", 1)
    ev = ev.replace("n_target, budget, t_stop):", "n_target, budget, t_stop, trace):", 1)
    hook = "        t_now = t\n        merged = False\n"
    assert ev.count(hook) == 1, "the engine's event loop changed: update bench/floor.py"
    ev = ev.replace(hook, hook + "        nrec = trace[0] + 1\n        if nrec < trace.shape[0]:\n            trace[nrec] = s\n            trace[0] = nrec\n", 1)
    adv = re.sub(r"^@jit\w*\n", "", adv, count=1, flags=re.M).replace("def advance(", "def advance_rec(", 1)
    adv = adv.replace("n_target, budget):", "n_target, budget, trace):", 1)
    call = "n_target, budget - done, t_stop)"
    assert adv.count(call) == 1, "the engine's advance changed: update bench/floor.py"
    adv = adv.replace(call, "n_target, budget - done, t_stop, trace)", 1).replace("_events(", "_events_rec(")
    head = (
        "import numba\nimport numpy as np\nfrom granular_gas.impl import engine as _E\n"
        "globals().update({k: v for k, v in vars(_E).items() if not k.startswith('__')})\n"
    )
    body = "\n\n@numba.njit(cache=True, nogil=True, fastmath=False, boundscheck=False, error_model='numpy')\n" + ev
    body += "\n\n@numba.njit(cache=True, nogil=True, fastmath=False, boundscheck=False, error_model='numpy')\n" + adv
    return head + body


_RECORDER = None


def recorder():
    """The recording copy of ``engine.advance`` (generated and imported once)."""
    global _RECORDER
    if _RECORDER is None:
        src = _recorder_source()
        tag = hashlib.sha256((J.SOURCES_DIGEST + src).encode()).hexdigest()[:16]
        folder = os.path.join(tempfile.gettempdir(), f"granular_gas_trace_{os.getuid()}")
        os.makedirs(folder, exist_ok=True)
        name = f"engine_trace_{tag}"
        path = os.path.join(folder, name + ".py")
        if not os.path.exists(path):
            with open(path + ".tmp", "w") as fh:
                fh.write(src)
            os.replace(path + ".tmp", path)
        sys.path.insert(0, folder)
        try:
            mod = __import__(name)
        finally:
            sys.path.remove(folder)
        _RECORDER = mod.advance_rec
    return _RECORDER


def record(**params):
    """Run ``simulate(**params)`` with the recording kernel: ``(dataset, slots int32)``."""
    import granular_gas as gg

    rec_advance = recorder()
    events = params.get("max_events")
    cap = int(events) + 1 if events else 1 << 26
    trace = np.zeros(cap, dtype=np.int64)
    plain = E.advance
    E.advance = lambda *a: rec_advance(*a, trace)
    try:
        ds = gg.simulate(**params)
    finally:
        E.advance = plain
    k = int(trace[0])
    if k != ds.attrs["events"]:
        raise RuntimeError(f"recorded {k} events of {ds.attrs['events']} (trace capacity {cap - 1})")
    return ds, trace[1 : k + 1].astype(np.int32)


def initial_arrays(params):
    """The engine's arrays at the start of a run of ``params`` (a RunParameters)."""
    from granular_gas.driver import RENORM_BELOW
    from granular_gas.state import KernelState

    st = KernelState(params, RENORM_BELOW)
    return st.rec, st.pf, st.pk, st.ef


@njit(cache=True, nogil=True, fastmath=False, boundscheck=False, error_model="numpy")
def _replay(rec, pf, pk, ef, trace):
    """The engine's per-event work for the events ``trace``, without a queue.

    Returns ``(collisions, wall hits, zero-time collisions, cutoff-elastic
    collisions, tight-pair collisions, out-of-order events, sum v^2, loss,
    sum of g^2 n / sum v^2)``; an out-of-order event is one whose slot holds no
    time at or after the previous event's here (the engine's rare paths,
    left out, can make the replay's times differ from the engine's by
    round-off); it is replayed at the previous event's time.
    """
    ring = pk[L.P_BOUNDARY] == L.RING
    n = rec.shape[0] if ring else rec.shape[0] - 1
    last = rec.shape[0] - 1
    reg = pk[L.P_REG]
    alpha = pf[L.P_ALPHA]
    wall_alpha = pf[L.P_WALL_ALPHA]
    loss_coef = 0.5 * (1.0 - alpha * alpha)
    delta = ef[L.E_DELTA]
    sumv2 = ef[L.E_SUMV2]
    loss = 0.0
    r_acc = 0.0
    ncoll = 0
    nwall = 0
    nzero = 0
    ncut = 0
    bad = 0
    ntight = 0
    t_now = ef[L.E_T_NOW]
    for k in range(trace.shape[0]):
        s = np.int64(trace[_u(k)])
        t = rec[_u(s), L.T]
        if not (t >= t_now and t < np.inf):
            t = t_now
            bad += 1
        t_now = t
        if (not ring) and (s == 0 or s == n):
            a = 0 if s == 0 else n - 1
            vi = rec[_u(a), L.V]
            tl_a = rec[_u(a), L.TL]
            tl_b = tl_a
            g = -vi if s == 0 else vi
            u1 = 1 if s == 0 else n - 1
            u2 = u1
            lu1 = u1 - 1 if u1 > 0 else last
            g1 = rec[_u(lu1), L.V] - rec[_u(u1), L.V]
            rec[_u(u1), L.H] -= g1 * (t - max(rec[_u(lu1), L.TL], rec[_u(u1), L.TL]))
            rec[_u(s), L.H] = 0.0
            rec[_u(a), L.TL] = t
            elastic = reg == L.REG_CUTOFF and abs(vi) < delta
            nv = -vi if elastic else -wall_alpha * vi
            rec[_u(a), L.V] = nv
            sumv2 += nv * nv - vi * vi
            nwall += 1
            gn1 = rec[_u(lu1), L.V] - rec[_u(u1), L.V]
            gn2 = gn1
            n_upd = 2
        else:
            if s == 0:
                a = n - 1
                b = 0
            else:
                a = s - 1
                b = s
            va = rec[_u(a), L.V]
            vb = rec[_u(b), L.V]
            tl_a = rec[_u(a), L.TL]
            tl_b = rec[_u(b), L.TL]
            g = va - vb
            tight = abs(g) <= TIGHT * abs(va + vb)
            u1 = a
            u2 = b + 1
            if ring and u2 == n:
                u2 = 0
            lu1 = a - 1 if a > 0 else last
            v1 = rec[_u(lu1), L.V]
            t1 = rec[_u(lu1), L.TL]
            v2 = rec[_u(u2), L.V]
            t2 = rec[_u(u2), L.TL]
            g1 = v1 - va
            g2 = vb - v2
            ntight += tight  # the engine's double-double path: counted, not replayed
            h1 = rec[_u(u1), L.H] - g1 * (t - max(t1, tl_a))
            h2 = rec[_u(u2), L.H] - g2 * (t - max(tl_b, t2))
            rec[_u(u1), L.H] = h1
            if u2 != u1:
                rec[_u(u2), L.H] = h2
            rec[_u(s), L.H] = 0.0
            rec[_u(a), L.TL] = t
            rec[_u(b), L.TL] = t
            elastic = False
            if reg == L.REG_CUTOFF:
                elastic = g < delta
                if elastic:
                    ncut += 1
            elastic = elastic or alpha == 1.0
            if elastic:
                rec[_u(a), L.V] = vb
                rec[_u(b), L.V] = va
                nva = vb
                nvb = va
            else:
                c = 0.5 * (va + vb)
                hh = 0.5 * alpha * g
                nva = c - hh
                nvb = c + hh
                rec[_u(a), L.V] = nva
                rec[_u(b), L.V] = nvb
                sumv2 += (nva * nva + nvb * nvb) - (va * va + vb * vb)
                loss += loss_coef * g * g
            r_acc += g * g * n / sumv2
            ncoll += 1
            gn1 = (nvb if lu1 == b else v1) - nva
            gn2 = nvb - (nva if u2 == a else v2)
            n_upd = 3
        if t - max(tl_a, tl_b) <= UNRESOLVED * t:
            nzero += 1
        for j in range(n_upd):
            if j == 0:
                u = s
                tn = np.inf
            else:
                u = u1 if j == 1 else u2
                tn = E.gap_time(t, rec[_u(u), L.H], gn1 if j == 1 else gn2)
            if tn != rec[_u(u), L.T]:
                rec[_u(u), L.T] = tn
    return ncoll, nwall, nzero, ncut, ntight, bad, sumv2, loss, r_acc


def replay(arrays, trace):
    """Replay ``trace`` on copies of ``arrays`` (from :func:`initial_arrays`): ``(seconds, counts)``."""
    import time

    rec, pf, pk, ef = arrays
    rec = rec.copy()
    t0 = time.perf_counter()
    out = _replay(rec, pf, pk, ef, trace)
    return time.perf_counter() - t0, out


def warm_up():
    from granular_gas.params import RunParameters

    p = RunParameters(n=8, length=8.0, alpha=0.9, max_events=50)
    _, tr = record(n=8, length=8.0, alpha=0.9, max_events=50)
    replay(initial_arrays(p), tr)
