"""A tuned tournament-tree event-driven engine: the baseline of bench_tree.py.

What a competent user would write instead of granular_gas's engine, for the
same model (n point grains on [0, L], reflecting walls, constant restitution
alpha for grain pairs and walls):

* one event slot per neighbour pair and per end grain with its wall (slot 0:
  the wall at 0 and grain 0; slot s in 1..n-1: the pair (s-1, s); slot n:
  grain n-1 and the wall at L), the numbering of bench/reference.py;
* lazy grains: absolute position ``x`` at the grain's last event, velocity
  ``v``, time of that event ``tl``, one 32-byte record per grain (an event's
  four grains share two or three cache lines); only the grains of an event
  move;
* a complete 4-ary tournament tree over the slots, implicit in one array of
  16-byte (time, slot) nodes, level by level, each node's four children in
  one aligned 64-byte cache line: half the levels of a binary tree, one
  cache line per level.  The two or three slots an event touches are
  adjacent leaves, so a single climb updates them: at each level it
  recomputes the one parent (rarely two) of the touched range.  It needs no
  early exit (the popped slot was the root's winner, so every node on its
  path changes) and has no data-dependent branch: a node's winner is
  selected arithmetically, and a slot's next time is computed and then
  selected (whether two grains approach is a coin toss to the branch
  predictor).  Ties go to the lower slot (the leftmost child), as in the
  engine and in ``reference.heapq_python``, so the event sequence is
  deterministic.  bench/tree_steps.py measures each of these choices
  against a plain binary tree;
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

import time

import numpy as np
from numba import njit

INF = np.inf
D = 4  # children per node: four 16-byte nodes fill one cache line
X, VEL, TL = 0, 1, 2  # columns of a grain record (the fourth pads it to 32 bytes)


@njit(cache=True, fastmath=False, error_model="numpy")
def slot_time(s, t, gr, n, length):
    """Next event time of slot ``s`` seen from time ``t`` (``inf``: none).

    The time is computed whether or not the gap closes and then selected:
    whether a pair approaches is a coin toss the branch predictor loses
    (error_model="numpy": a division by a zero speed gives inf or nan, never
    an exception, and is discarded).
    """
    if s == 0:
        v = gr[0, VEL]
        h = gr[0, X] + v * (t - gr[0, TL])
        r = t + max(h, 0.0) / -v
        return r if v < 0.0 else INF
    if s == n:
        v = gr[n - 1, VEL]
        h = length - (gr[n - 1, X] + v * (t - gr[n - 1, TL]))
        r = t + max(h, 0.0) / v
        return r if v > 0.0 else INF
    a = s - 1
    va = gr[a, VEL]
    vb = gr[s, VEL]
    g = va - vb
    h = (gr[s, X] + vb * (t - gr[s, TL])) - (gr[a, X] + va * (t - gr[a, TL]))
    r = t + max(h, 0.0) / g
    return r if g > 0.0 else INF


def grain_records(x, v):
    """Grains as 32-byte records ``(x, v, tl, unused)``, ``tl = 0``."""
    gr = np.zeros((x.shape[0], 4))
    gr[:, X] = x
    gr[:, VEL] = v
    return gr


def layout(m):
    """Level offsets of a 4-ary tree over ``m`` leaves: ``(off, levels)``.

    Level ``k`` (0: the root) holds ``4**k`` nodes from index ``off[k]``; the
    root sits at 3 so that every later level starts at a multiple of 4, and
    with the array 64-byte aligned each node's children share a cache line.
    """
    levels = 0
    while D**levels < m:
        levels += 1
    off = np.empty(levels + 2, dtype=np.int64)
    off[0] = D - 1
    for k in range(levels + 1):
        off[k + 1] = (off[k] + D**k) if k else D
    return off, levels


def aligned_nodes(count):
    """An uninitialised ``(count, 2)`` float64 array whose first row is 64-byte aligned."""
    raw = np.empty(2 * count + 8)
    skip = (-raw.ctypes.data % 64) // 8
    return raw[skip : skip + 2 * count].reshape(count, 2)


@njit(cache=True, fastmath=False)
def node4(nd, base, cbase, j):
    """Node ``base + j`` := the earliest of its children ``cbase + 4j .. + 3``.

    Without branches (the comparisons are coin tosses for the branch
    predictor): the winning child's index is formed arithmetically from the
    comparisons; ties go to the lower child, the lower slot.
    """
    c = cbase + 4 * j
    t0 = nd[c, 0]
    t1 = nd[c + 1, 0]
    t2 = nd[c + 2, 0]
    t3 = nd[c + 3, 0]
    ia = np.int64(t1 < t0)
    ib = np.int64(t3 < t2)
    ta = min(t0, t1)
    tb = min(t2, t3)
    d = np.int64(tb < ta)
    w = c + (2 + ib) * d + ia * (1 - d)
    nd[base + j, 0] = min(ta, tb)
    nd[base + j, 1] = nd[w, 1]


@njit(cache=True, fastmath=False)
def _fix(nd, off, levels, lo, hi):
    """Leaves ``lo..hi`` (adjacent, at most three) are set: recompute their ancestors."""
    for k in range(levels - 1, -1, -1):
        lo >>= 2
        hi >>= 2
        node4(nd, off[k], off[k + 1], hi)
        if lo != hi:  # the touched leaves straddle two parents (rare above the lowest levels)
            node4(nd, off[k], off[k + 1], lo)


@njit(cache=True, fastmath=False)
def build(gr, length, nd, off, levels):
    """Fill the tree ``nd`` with every slot's time at 0 (slot ``s`` is leaf ``s``)."""
    n = gr.shape[0]
    m = n + 1
    leaf = off[levels]
    for s in range(D**levels):
        nd[leaf + s, 0] = slot_time(s, 0.0, gr, n, length) if s < m else INF
        nd[leaf + s, 1] = s
    for k in range(levels - 1, -1, -1):
        for j in range(D**k):
            node4(nd, off[k], off[k + 1], j)


@njit(cache=True, fastmath=False)
def run(gr, nd, off, levels, length, alpha, max_events, trace, record):
    """Process up to ``max_events`` events; return ``(collisions, wall hits, t)``.

    With ``record`` the slot of event ``k`` goes into ``trace[k]``.
    """
    n = gr.shape[0]
    leaf = off[levels]
    root = off[0]
    coll = 0
    walls = 0
    t = 0.0
    halfa = 0.5 * alpha
    for k in range(max_events):
        t = nd[root, 0]
        if t == INF:
            break
        s = np.int64(nd[root, 1])
        if record:
            trace[k] = s
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            gr[i, X] = 0.0 if s == 0 else length
            gr[i, TL] = t
            gr[i, VEL] = -alpha * gr[i, VEL]
            walls += 1
            o = 1 if s == 0 else n - 1  # the grain's other slot (for n = 1: the other wall)
            nd[leaf + s, 0] = INF  # the grain leaves its wall
            nd[leaf + o, 0] = slot_time(o, t, gr, n, length)
            _fix(nd, off, levels, min(s, o), max(s, o))
        else:
            a = s - 1
            va = gr[a, VEL]
            vb = gr[s, VEL]
            xc = 0.5 * ((gr[a, X] + va * (t - gr[a, TL])) + (gr[s, X] + vb * (t - gr[s, TL])))
            gr[a, X] = xc
            gr[s, X] = xc
            gr[a, TL] = t
            gr[s, TL] = t
            c = 0.5 * (va + vb)
            hh = halfa * (va - vb)
            gr[a, VEL] = c - hh
            gr[s, VEL] = c + hh
            coll += 1
            nd[leaf + s, 0] = INF  # the pair recedes
            nd[leaf + s - 1, 0] = slot_time(s - 1, t, gr, n, length)
            nd[leaf + s + 1, 0] = slot_time(s + 1, t, gr, n, length)
            _fix(nd, off, levels, s - 1, s + 1)
    return coll, walls, t


def simulate(x0, v0, length, alpha, max_events, trace=False):
    """Run ``max_events`` events from sorted positions ``x0`` and velocities ``v0``.

    Returns a dict: collisions, wall_hits, events, t (time of the last
    event), x and v (positions and velocities at t), sumv2, setup_s and
    run_s (wall-clock seconds of building the tree and of the event loop),
    and with ``trace=True`` the slot of every event.
    """
    t0 = time.perf_counter()
    gr = grain_records(np.asarray(x0, dtype=np.float64), np.asarray(v0, dtype=np.float64))
    off, levels = layout(gr.shape[0] + 1)
    nd = aligned_nodes(int(off[levels + 1]))
    build(gr, float(length), nd, off, levels)
    tr = np.full(max_events if trace else 1, -1, dtype=np.int64)
    t1 = time.perf_counter()
    coll, walls, t = run(gr, nd, off, levels, float(length), float(alpha), int(max_events), tr, bool(trace))
    t2 = time.perf_counter()
    v = gr[:, VEL].copy()
    xs = gr[:, X] + v * (t - gr[:, TL])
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
