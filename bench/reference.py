"""Two plain reference engines, the baselines of bench_engine.py.

Both simulate the same model as granular_gas (walls, restitution alpha for
grain pairs and walls) and count grain-grain collisions and wall hits.

* ``paper_numpy``: the paper's literal algorithm.  At every event compute all
  collision times, take the minimum and advance every grain: O(n) per event.
* ``heapq_python``: a pure-Python event-driven engine with lazy positions
  (each grain remembers where it was at its last event) and a binary heap of
  slot events invalidated by per-slot counters: O(log n) per event.
"""

import heapq
import math

import numpy as np


def paper_numpy(x, v, length, alpha, max_events):
    """Run ``max_events`` events; return (collisions, wall hits, sum v^2)."""
    x = np.array(x, dtype=float)
    v = np.array(v, dtype=float)
    n = x.size
    coll = walls = 0
    lo = (1 - alpha) / 2
    hi = (1 + alpha) / 2
    for _ in range(max_events):
        g = v[:-1] - v[1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            dt = np.where(g > 0, np.maximum(x[1:] - x[:-1], 0.0) / g, np.inf)
        k = int(np.argmin(dt)) if n > 1 else 0
        best = dt[k] if n > 1 else np.inf
        t_left = max(x[0], 0.0) / -v[0] if v[0] < 0 else np.inf
        t_right = max(length - x[-1], 0.0) / v[-1] if v[-1] > 0 else np.inf
        step = min(best, t_left, t_right)
        if not math.isfinite(step):
            break
        x += v * step
        if step == t_left:
            x[0] = 0.0
            v[0] = -alpha * v[0]
            walls += 1
        elif step == t_right:
            x[-1] = length
            v[-1] = -alpha * v[-1]
            walls += 1
        else:
            vi, vj = v[k], v[k + 1]
            v[k] = lo * vi + hi * vj
            v[k + 1] = hi * vi + lo * vj
            coll += 1
    return coll, walls, float(np.dot(v, v))


def heapq_python(x, v, length, alpha, max_events, state=False, trace=None):
    """Run ``max_events`` events; return (collisions, wall hits, sum v^2).

    With ``state=True`` also the positions and velocities at the time of the
    last event (absolute positions, as a plain engine keeps them).  A list
    given as ``trace`` receives the slot of every event (0: the wall at 0,
    s in 1..n-1: the pair (s-1, s), n: the wall at L).
    """
    x = [float(u) for u in x]
    v = [float(u) for u in v]
    n = len(x)
    tl = [0.0] * n
    version = [0] * (n + 1)  # slot s: 0 left wall, 1..n-1 pairs, n right wall
    heap = []
    lo = (1 - alpha) / 2
    hi = (1 + alpha) / 2

    def slot_time(s, t):
        if s == 0:
            if v[0] >= 0:
                return math.inf
            return t + max(x[0] + v[0] * (t - tl[0]), 0.0) / -v[0]
        if s == n:
            if v[-1] <= 0:
                return math.inf
            return t + max(length - (x[-1] + v[-1] * (t - tl[-1])), 0.0) / v[-1]
        a, b = s - 1, s
        g = v[a] - v[b]
        if g <= 0:
            return math.inf
        h = (x[b] + v[b] * (t - tl[b])) - (x[a] + v[a] * (t - tl[a]))
        return t + max(h, 0.0) / g

    def schedule(s, t):
        version[s] += 1
        te = slot_time(s, t)
        if te < math.inf:
            heapq.heappush(heap, (te, s, version[s]))

    for s in range(n + 1):
        schedule(s, 0.0)
    coll = walls = events = 0
    t = 0.0
    while heap and events < max_events:
        t, s, ver = heapq.heappop(heap)
        if ver != version[s]:
            continue
        events += 1
        if trace is not None:
            trace.append(s)
        if s == 0 or s == n:
            i = 0 if s == 0 else n - 1
            x[i] = 0.0 if s == 0 else length
            tl[i] = t
            v[i] = -alpha * v[i]
            walls += 1
            schedule(s, t)
            schedule(1 if s == 0 else n - 1, t)
        else:
            a, b = s - 1, s
            xc = 0.5 * (x[a] + v[a] * (t - tl[a]) + x[b] + v[b] * (t - tl[b]))
            x[a] = x[b] = xc
            tl[a] = tl[b] = t
            va, vb = v[a], v[b]
            v[a] = lo * va + hi * vb
            v[b] = hi * va + lo * vb
            coll += 1
            for u in (s - 1, s, s + 1):
                schedule(u, t)
    if state:
        xs = [x[i] + v[i] * (t - tl[i]) for i in range(n)]
        return coll, walls, sum(u * u for u in v), np.array(xs), np.array(v)
    return coll, walls, sum(u * u for u in v)
