"""A plain tournament-tree event-driven engine: the baseline of bench_tree.py.

What a competent user would write instead of granular_gas's engine, for the
same model (n point grains on [0, L], reflecting walls, constant restitution
alpha for grain pairs and walls):

* one event slot per neighbour pair and per end grain with its wall (slot 0:
  the wall at 0 and grain 0; slot s in 1..n-1: the pair (s-1, s); slot n:
  grain n-1 and the wall at L), the numbering of bench/reference.py;
* lazy grains: absolute position ``x`` at the grain's last event, velocity
  ``v``, time of that event ``tl``; only the grains of an event move;
* a complete binary tournament tree over the slots in two flat arrays (the
  winning time and slot of every node, leaves at ``P + s``), updated with
  early-exit climbs: a climb stops at the first node whose winner does not
  change.  Ties go to the lower slot (the left child), as in the engine and in
  ``reference.heapq_python``, so the event sequence is deterministic;
* the engine's collision rule: ``v_a' = c - alpha g/2``, ``v_b' = c + alpha
  g/2`` around the pair's mean ``c`` with ``g = v_a - v_b`` (rounds
  monotonically: a pair never re-approaches by round-off), walls reflect with
  ``v' = -alpha v``.  An approaching pair whose gap is zero or (by round-off)
  negative collides now; no time earlier than now is ever scheduled.

No regularisation and no renormalisation: absolute positions and an absolute
clock in physical units.  For the benchmark cases (alpha >= 0.9, tau <= 400)
the temperature stays within a few e-folds of its start (``simulate`` returns
it), far from underflow.
"""

import numpy as np
from numba import njit

INF = np.inf


@njit(cache=True, fastmath=False)
def _slot_time(s, t, x, v, tl, n, length):
    """Next event time of slot ``s`` seen from time ``t`` (``inf``: none)."""
    if s == 0:
        if v[0] >= 0.0:
            return INF
        h = x[0] + v[0] * (t - tl[0])
        return t + max(h, 0.0) / -v[0]
    if s == n:
        if v[n - 1] <= 0.0:
            return INF
        h = length - (x[n - 1] + v[n - 1] * (t - tl[n - 1]))
        return t + max(h, 0.0) / v[n - 1]
    a = s - 1
    g = v[a] - v[s]
    if g <= 0.0:
        return INF
    h = (x[s] + v[s] * (t - tl[s])) - (x[a] + v[a] * (t - tl[a]))
    return t + max(h, 0.0) / g


@njit(cache=True, fastmath=False)
def _update(tt, ts, p, s, te):
    """Set leaf ``s`` to time ``te`` and climb while the winners change."""
    i = p + s
    tt[i] = te
    i >>= 1
    while i >= 1:
        l = 2 * i
        r = l + 1
        if tt[r] < tt[l]:
            w = r
        else:
            w = l  # ties: the left child holds the lower slots
        bt = tt[w]
        bs = ts[w]
        if bt == tt[i] and bs == ts[i]:
            return  # this node's winner is unchanged: so are all above it
        tt[i] = bt
        ts[i] = bs
        i >>= 1


@njit(cache=True, fastmath=False)
def build(x, v, tl, length):
    """The tournament tree of all slots at time 0: ``(tt, ts, P)``."""
    n = x.shape[0]
    m = n + 1
    p = 1
    while p < m:
        p *= 2
    tt = np.full(2 * p, INF)
    ts = np.empty(2 * p, dtype=np.int32)
    for k in range(p):
        ts[p + k] = k
    for s in range(m):
        tt[p + s] = _slot_time(s, 0.0, x, v, tl, n, length)
    for i in range(p - 1, 0, -1):
        l = 2 * i
        r = l + 1
        w = r if tt[r] < tt[l] else l
        tt[i] = tt[w]
        ts[i] = ts[w]
    return tt, ts, p


@njit(cache=True, fastmath=False)
def run(x, v, tl, tt, ts, p, length, alpha, max_events, trace, record):
    """Process up to ``max_events`` events; return ``(collisions, wall hits, t)``.

    With ``record`` the slot of event ``k`` goes into ``trace[k]``.
    """
    n = x.shape[0]
    coll = 0
    walls = 0
    t = 0.0
    halfa = 0.5 * alpha
    for k in range(max_events):
        t = tt[1]
        if t == INF:
            break
        s = ts[1]
        if record:
            trace[k] = s
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            x[i] = 0.0 if s == 0 else length
            tl[i] = t
            v[i] = -alpha * v[i]
            walls += 1
            _update(tt, ts, p, s, INF)  # the grain leaves its wall
            o = 1 if s == 0 else n - 1  # its other slot (for n = 1: the other wall)
            _update(tt, ts, p, o, _slot_time(o, t, x, v, tl, n, length))
        else:
            a = s - 1
            va = v[a]
            vb = v[s]
            xc = 0.5 * ((x[a] + va * (t - tl[a])) + (x[s] + vb * (t - tl[s])))
            x[a] = xc
            x[s] = xc
            tl[a] = t
            tl[s] = t
            c = 0.5 * (va + vb)
            hh = halfa * (va - vb)
            v[a] = c - hh
            v[s] = c + hh
            coll += 1
            _update(tt, ts, p, s, INF)  # the pair recedes
            _update(tt, ts, p, s - 1, _slot_time(s - 1, t, x, v, tl, n, length))
            _update(tt, ts, p, s + 1, _slot_time(s + 1, t, x, v, tl, n, length))
    return coll, walls, t


def simulate(x0, v0, length, alpha, max_events, trace=False):
    """Run ``max_events`` events from sorted positions ``x0`` and velocities ``v0``.

    Returns a dict: collisions, wall_hits, events, t (time of the last
    event), x and v (positions and velocities at t), sumv2, setup_s and
    run_s (wall-clock seconds of building the tree and of the event loop),
    and with ``trace=True`` the slot of every event.
    """
    import time

    t0 = time.perf_counter()
    x = np.array(x0, dtype=np.float64)
    v = np.array(v0, dtype=np.float64)
    tl = np.zeros_like(x)
    tt, ts, p = build(x, v, tl, float(length))
    tr = np.full(max_events if trace else 1, -1, dtype=np.int32)
    t1 = time.perf_counter()
    coll, walls, t = run(x, v, tl, tt, ts, p, float(length), float(alpha), int(max_events), tr, bool(trace))
    t2 = time.perf_counter()
    xs = x + v * (t - tl)
    out = {
        "collisions": int(coll), "wall_hits": int(walls), "events": int(coll + walls), "t": float(t),
        "x": xs, "v": v, "sumv2": float(np.dot(v, v)), "setup_s": t1 - t0, "run_s": t2 - t1,
    }
    if trace:
        out["trace"] = tr[: coll + walls].copy()
    return out


def warm_up():
    """Compile (or load from numba's cache) the kernels."""
    rng = np.random.default_rng(0)
    simulate(np.sort(rng.uniform(0, 8.0, 8)), rng.uniform(-1, 1, 8), 8.0, 0.9, 20)
