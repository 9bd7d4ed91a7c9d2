"""The steps from the plain tournament tree to bench/tree.py, each measured.

    python bench/tree_steps.py            # n = 10^3 ... 10^6, 3 interleaved rounds
    python bench/tree_steps.py --quick    # n = 10^3, 10^4 only

Every step is the previous one plus one change (same model, same event
sequence, same collision arithmetic):

* ``plain``: the earlier bench/tree.py: node times and node slots in two
  arrays, grains in three (x, v, tl), one early-exit climb per touched slot;
* ``nodes``: a node's time and slot in one 16-byte record (a climb reads
  one array, a sibling pair shares a cache line);
* ``grains``: a grain's x, v, tl in one 32-byte record (an event's four
  grains in two or three cache lines instead of three arrays' worth);
* ``joint``: the two or three slots an event touches are adjacent leaves,
  so one climb updates them all: at each level the one or two parents of
  the touched range are recomputed, with no compare-and-exit branch (the
  popped slot was the root's winner, so every level on its path changes);
* ``select``: a node's winner is picked arithmetically from the comparison
  (``l + (t[r] < t[l])``), not by a branch the predictor loses half the time;
* ``single``: once the touched range has one parent, one node per level is
  recomputed, not the same one twice;
* ``quad``: a 4-ary tree, each node's four children in one aligned 64-byte
  cache line (half the levels of a binary tree), winners selected
  arithmetically;
* ``tree`` (bench/tree.py): a slot's next time is computed and then
  selected against ``inf``, without a branch on whether the gap closes.

Each n runs in one process: the steps alternate (the order rotated every
round) on the same state for the same number of events; a step's rate is
events over its event loop (the build is not timed).
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np
from numba import njit

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import tree  # noqa: E402

INF = np.inf


# -- plain: the earlier bench/tree.py ------------------------------------------
@njit(cache=True)
def _p_slot_time(s, t, x, v, tl, n, length):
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


@njit(cache=True)
def _p_update(tt, ts, p, s, te):
    i = p + s
    tt[i] = te
    i >>= 1
    while i >= 1:
        l = 2 * i
        r = l + 1
        w = r if tt[r] < tt[l] else l
        bt = tt[w]
        bs = ts[w]
        if bt == tt[i] and bs == ts[i]:
            return
        tt[i] = bt
        ts[i] = bs
        i >>= 1


@njit(cache=True)
def _p_build(x, v, tl, length):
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
        tt[p + s] = _p_slot_time(s, 0.0, x, v, tl, n, length)
    for i in range(p - 1, 0, -1):
        l = 2 * i
        r = l + 1
        w = r if tt[r] < tt[l] else l
        tt[i] = tt[w]
        ts[i] = ts[w]
    return tt, ts, p


@njit(cache=True)
def _p_run(x, v, tl, tt, ts, p, length, alpha, max_events):
    n = x.shape[0]
    coll = 0
    t = 0.0
    halfa = 0.5 * alpha
    for k in range(max_events):
        t = tt[1]
        if t == INF:
            break
        s = ts[1]
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            x[i] = 0.0 if s == 0 else length
            tl[i] = t
            v[i] = -alpha * v[i]
            _p_update(tt, ts, p, s, INF)
            o = 1 if s == 0 else n - 1
            _p_update(tt, ts, p, o, _p_slot_time(o, t, x, v, tl, n, length))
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
            _p_update(tt, ts, p, s, INF)
            _p_update(tt, ts, p, s - 1, _p_slot_time(s - 1, t, x, v, tl, n, length))
            _p_update(tt, ts, p, s + 1, _p_slot_time(s + 1, t, x, v, tl, n, length))
    return coll, t


def plain(x0, v0, length, alpha, events):
    x = np.array(x0, dtype=np.float64)
    v = np.array(v0, dtype=np.float64)
    tl = np.zeros_like(x)
    tt, ts, p = _p_build(x, v, tl, float(length))
    t0 = time.perf_counter()
    coll, t = _p_run(x, v, tl, tt, ts, p, float(length), float(alpha), int(events))
    dt = time.perf_counter() - t0
    return dt, coll, t, v


# -- nodes: (time, slot) records --------------------------------------------------
@njit(cache=True)
def _n_update(nd, p, s, te):
    i = p + s
    nd[i, 0] = te
    i >>= 1
    while i >= 1:
        l = 2 * i
        w = l + 1 if nd[l + 1, 0] < nd[l, 0] else l
        bt = nd[w, 0]
        bs = nd[w, 1]
        if bt == nd[i, 0] and bs == nd[i, 1]:
            return
        nd[i, 0] = bt
        nd[i, 1] = bs
        i >>= 1


@njit(cache=True)
def _n_build(x, v, tl, length):
    n = x.shape[0]
    m = n + 1
    p = 1
    while p < m:
        p *= 2
    nd = np.empty((2 * p, 2))
    for k in range(p):
        nd[p + k, 0] = _p_slot_time(k, 0.0, x, v, tl, n, length) if k < m else INF
        nd[p + k, 1] = k
    for i in range(p - 1, 0, -1):
        l = 2 * i
        w = l + 1 if nd[l + 1, 0] < nd[l, 0] else l
        nd[i, 0] = nd[w, 0]
        nd[i, 1] = nd[w, 1]
    return nd, p


@njit(cache=True)
def _n_run(x, v, tl, nd, p, length, alpha, max_events):
    n = x.shape[0]
    coll = 0
    t = 0.0
    halfa = 0.5 * alpha
    for k in range(max_events):
        t = nd[1, 0]
        if t == INF:
            break
        s = int(nd[1, 1])
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            x[i] = 0.0 if s == 0 else length
            tl[i] = t
            v[i] = -alpha * v[i]
            _n_update(nd, p, s, INF)
            o = 1 if s == 0 else n - 1
            _n_update(nd, p, o, _p_slot_time(o, t, x, v, tl, n, length))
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
            _n_update(nd, p, s, INF)
            _n_update(nd, p, s - 1, _p_slot_time(s - 1, t, x, v, tl, n, length))
            _n_update(nd, p, s + 1, _p_slot_time(s + 1, t, x, v, tl, n, length))
    return coll, t


def nodes(x0, v0, length, alpha, events):
    x = np.array(x0, dtype=np.float64)
    v = np.array(v0, dtype=np.float64)
    tl = np.zeros_like(x)
    nd, p = _n_build(x, v, tl, float(length))
    t0 = time.perf_counter()
    coll, t = _n_run(x, v, tl, nd, p, float(length), float(alpha), int(events))
    dt = time.perf_counter() - t0
    return dt, coll, t, v


# -- grains: (x, v, tl) records ---------------------------------------------------
@njit(cache=True)
def _g_slot_time(s, t, gr, n, length):
    """``_p_slot_time`` on grain records (with its branches)."""
    if s == 0:
        v = gr[0, 1]
        if v >= 0.0:
            return INF
        return t + max(gr[0, 0] + v * (t - gr[0, 2]), 0.0) / -v
    if s == n:
        v = gr[n - 1, 1]
        if v <= 0.0:
            return INF
        return t + max(length - (gr[n - 1, 0] + v * (t - gr[n - 1, 2])), 0.0) / v
    a = s - 1
    va = gr[a, 1]
    vb = gr[s, 1]
    g = va - vb
    if g <= 0.0:
        return INF
    h = (gr[s, 0] + vb * (t - gr[s, 2])) - (gr[a, 0] + va * (t - gr[a, 2]))
    return t + max(h, 0.0) / g


@njit(cache=True)
def _g_run(gr, nd, p, length, alpha, max_events):
    n = gr.shape[0]
    coll = 0
    t = 0.0
    halfa = 0.5 * alpha
    for k in range(max_events):
        t = nd[1, 0]
        if t == INF:
            break
        s = int(nd[1, 1])
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            gr[i, 0] = 0.0 if s == 0 else length
            gr[i, 2] = t
            gr[i, 1] = -alpha * gr[i, 1]
            _n_update(nd, p, s, INF)
            o = 1 if s == 0 else n - 1
            _n_update(nd, p, o, _g_slot_time(o, t, gr, n, length))
        else:
            a = s - 1
            va = gr[a, 1]
            vb = gr[s, 1]
            xc = 0.5 * ((gr[a, 0] + va * (t - gr[a, 2])) + (gr[s, 0] + vb * (t - gr[s, 2])))
            gr[a, 0] = xc
            gr[s, 0] = xc
            gr[a, 2] = t
            gr[s, 2] = t
            c = 0.5 * (va + vb)
            hh = halfa * (va - vb)
            gr[a, 1] = c - hh
            gr[s, 1] = c + hh
            coll += 1
            _n_update(nd, p, s, INF)
            _n_update(nd, p, s - 1, _g_slot_time(s - 1, t, gr, n, length))
            _n_update(nd, p, s + 1, _g_slot_time(s + 1, t, gr, n, length))
    return coll, t


def grains(x0, v0, length, alpha, events):
    x = np.array(x0, dtype=np.float64)
    v = np.array(v0, dtype=np.float64)
    tl = np.zeros_like(x)
    nd, p = _n_build(x, v, tl, float(length))
    gr = tree.grain_records(x, v)
    t0 = time.perf_counter()
    coll, t = _g_run(gr, nd, p, float(length), float(alpha), int(events))
    dt = time.perf_counter() - t0
    return dt, coll, t, gr[:, 1].copy()


# -- joint, select, single: one climb for the touched slots ---------------------------
@njit(cache=True)
def _fix_joint(nd, lo, hi):
    """Leaves ``lo..hi`` (node indices, at most three apart) are set: recompute their ancestors."""
    lo >>= 1
    hi >>= 1
    while lo >= 1:
        for i in (hi, lo):  # one node or two adjacent ones (twice the same is harmless)
            l = 2 * i
            w = l + 1 if nd[l + 1, 0] < nd[l, 0] else l
            nd[i, 0] = nd[w, 0]
            nd[i, 1] = nd[w, 1]
        lo >>= 1
        hi >>= 1


@njit(cache=True)
def _fix_select(nd, lo, hi):
    lo >>= 1
    hi >>= 1
    while lo >= 1:
        for i in (hi, lo):
            l = 2 * i
            w = l + np.int64(nd[l + 1, 0] < nd[l, 0])
            nd[i, 0] = nd[w, 0]
            nd[i, 1] = nd[w, 1]
        lo >>= 1
        hi >>= 1


@njit(cache=True)
def _fix_single(nd, lo, hi):
    lo >>= 1
    hi >>= 1
    while lo != hi:
        for i in (hi, lo):
            l = 2 * i
            w = l + np.int64(nd[l + 1, 0] < nd[l, 0])
            nd[i, 0] = nd[w, 0]
            nd[i, 1] = nd[w, 1]
        lo >>= 1
        hi >>= 1
    while lo >= 1:
        l = 2 * lo
        w = l + np.int64(nd[l + 1, 0] < nd[l, 0])
        nd[lo, 0] = nd[w, 0]
        nd[lo, 1] = nd[w, 1]
        lo >>= 1


def _binary_joint(fix):
    @njit
    def run(gr, nd, p, length, alpha, max_events):
        n = gr.shape[0]
        coll = 0
        t = 0.0
        halfa = 0.5 * alpha
        for k in range(max_events):
            t = nd[1, 0]
            if t == INF:
                break
            s = np.int64(nd[1, 1])
            if s == 0 or s == n:
                i = 0 if s == 0 else n - 1
                gr[i, 0] = 0.0 if s == 0 else length
                gr[i, 2] = t
                gr[i, 1] = -alpha * gr[i, 1]
                o = 1 if s == 0 else n - 1
                nd[p + s, 0] = INF
                nd[p + o, 0] = _g_slot_time(o, t, gr, n, length)
                fix(nd, p + min(s, o), p + max(s, o))
            else:
                a = s - 1
                va = gr[a, 1]
                vb = gr[s, 1]
                xc = 0.5 * ((gr[a, 0] + va * (t - gr[a, 2])) + (gr[s, 0] + vb * (t - gr[s, 2])))
                gr[a, 0] = xc
                gr[s, 0] = xc
                gr[a, 2] = t
                gr[s, 2] = t
                c = 0.5 * (va + vb)
                hh = halfa * (va - vb)
                gr[a, 1] = c - hh
                gr[s, 1] = c + hh
                coll += 1
                nd[p + s, 0] = INF
                nd[p + s - 1, 0] = _g_slot_time(s - 1, t, gr, n, length)
                nd[p + s + 1, 0] = _g_slot_time(s + 1, t, gr, n, length)
                fix(nd, p + s - 1, p + s + 1)
        return coll, t

    def step(x0, v0, length, alpha, events):
        x = np.array(x0, dtype=np.float64)
        v = np.array(v0, dtype=np.float64)
        tl = np.zeros_like(x)
        nd, p = _n_build(x, v, tl, float(length))
        gr = tree.grain_records(x, v)
        t0 = time.perf_counter()
        coll, t = run(gr, nd, p, float(length), float(alpha), int(events))
        dt = time.perf_counter() - t0
        return dt, coll, t, gr[:, 1].copy()

    return step


# -- quad: bench/tree.py with the branching slot times ---------------------------------
@njit(cache=True)
def _q_run(gr, nd, off, levels, length, alpha, max_events):
    n = gr.shape[0]
    leaf = off[levels]
    root = off[0]
    coll = 0
    t = 0.0
    halfa = 0.5 * alpha
    for k in range(max_events):
        t = nd[root, 0]
        if t == INF:
            break
        s = np.int64(nd[root, 1])
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            gr[i, 0] = 0.0 if s == 0 else length
            gr[i, 2] = t
            gr[i, 1] = -alpha * gr[i, 1]
            o = 1 if s == 0 else n - 1
            nd[leaf + s, 0] = INF
            nd[leaf + o, 0] = _g_slot_time(o, t, gr, n, length)
            tree._fix(nd, off, levels, min(s, o), max(s, o))
        else:
            a = s - 1
            va = gr[a, 1]
            vb = gr[s, 1]
            xc = 0.5 * ((gr[a, 0] + va * (t - gr[a, 2])) + (gr[s, 0] + vb * (t - gr[s, 2])))
            gr[a, 0] = xc
            gr[s, 0] = xc
            gr[a, 2] = t
            gr[s, 2] = t
            c = 0.5 * (va + vb)
            hh = halfa * (va - vb)
            gr[a, 1] = c - hh
            gr[s, 1] = c + hh
            coll += 1
            nd[leaf + s, 0] = INF
            nd[leaf + s - 1, 0] = _g_slot_time(s - 1, t, gr, n, length)
            nd[leaf + s + 1, 0] = _g_slot_time(s + 1, t, gr, n, length)
            tree._fix(nd, off, levels, s - 1, s + 1)
    return coll, t


def quad(x0, v0, length, alpha, events):
    gr = tree.grain_records(np.asarray(x0, dtype=np.float64), np.asarray(v0, dtype=np.float64))
    off, levels = tree.layout(gr.shape[0] + 1)
    nd = tree.aligned_nodes(int(off[levels + 1]))
    tree.build(gr, float(length), nd, off, levels)
    t0 = time.perf_counter()
    coll, t = _q_run(gr, nd, off, levels, float(length), float(alpha), int(events))
    dt = time.perf_counter() - t0
    return dt, coll, t, gr[:, 1].copy()


def final(x0, v0, length, alpha, events):
    o = tree.simulate(x0, v0, length, alpha, events)
    return o["run_s"], o["collisions"], o["t"], o["v"]


STEPS = {
    "plain": plain, "nodes": nodes, "grains": grains, "joint": _binary_joint(_fix_joint), "select": _binary_joint(_fix_select),
    "single": _binary_joint(_fix_single), "quad": quad, "tree": final,
}
CASES = {10**3: (0.99, 2 * 10**5), 10**4: (0.99, 2 * 10**6), 10**5: (0.99, 2 * 10**6), 10**6: (0.9, 4 * 10**6)}


def initial(n, seed=0):
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(0.0, float(n), n)), rng.uniform(-1.0, 1.0, n)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", default=",".join(STEPS))
    ap.add_argument("--sizes", default="")
    args = ap.parse_args()
    steps = args.steps.split(",")
    sizes = [int(float(s)) for s in args.sizes.split(",")] if args.sizes else ([10**3, 10**4] if args.quick else list(CASES))
    x, v = initial(1000)
    for name in steps:
        STEPS[name](x, v, 1000.0, 0.9, 1000)  # compile or load
    print(f"load average {os.getloadavg()[0]:.1f} {os.getloadavg()[1]:.1f} on {os.cpu_count()} cores; "
          f"M events/s per step, median of {args.rounds} interleaved rounds, and its ratio to the previous step")
    for n in sizes:
        alpha, events = CASES[n]
        x, v = initial(n)
        rates = {s: [] for s in steps}
        ref = None
        for r in range(args.rounds):
            order = steps[r % len(steps):] + steps[: r % len(steps)]
            for name in order:
                dt, coll, t, vf = STEPS[name](x, v, float(n), alpha, events)
                rates[name].append(events / dt)
                if ref is None:
                    ref = (coll, t)
                elif (coll, t) != ref:
                    print(f"  n={n}: {name} ends at {coll} collisions, t = {t!r}; first step {ref}", file=sys.stderr)
        med = {s: statistics.median(rates[s]) for s in steps}
        cells = []
        for i, s in enumerate(steps):
            rel = "" if i == 0 else f" (x{med[s] / med[steps[i - 1]]:.2f})"
            cells.append(f"{s} {med[s] / 1e6:.2f}{rel}")
        print(f"n={n:.0e} alpha {alpha} {events:.0e} events: " + ", ".join(cells), flush=True)


if __name__ == "__main__":
    main()
