"""Kernel of the sticky gas (ballistic aggregation) on a ring.

Clusters are points of mass ``m`` that fly freely; neighbours that meet
merge into one cluster with the summed mass and momentum (perfectly
inelastic).  Every event removes a cluster, so a run has at most ``n - 1``
events: O(n log n) with a binary heap, cheap by construction.

State per cluster id ``i`` (initially grain ``i``; a merged cluster keeps
its left member's id): ``m``, ``v``, ``tl`` (time of its last merge), the
ring links ``nxt``/``prv`` and ``h``, the gap to ``nxt[i]`` at the later of
the two clusters' last merges (relative, as in the main engine, so that the
common motion of neighbours never enters it).  A heap entry ``(time, i,
version)`` stands for the pair ``(i, nxt[i])``; it is stale once ``i`` died
or its version moved on.
"""

import numpy as np

from .jit import jit

# float state ``sf``
S_T = 0  # clock
S_NFLOAT = 1
# integer state ``si``
S_CLUSTERS = 0
S_MERGES = 1
S_HEAP = 2  # entries in the heap
S_NINT = 3

ST_TIME = 0  # the next merge lies beyond t_stop (the clock is set to t_stop)
ST_ONE = 1  # a single cluster is left (or none can ever meet)


@jit
def _push(ht, hk, hv, size, t, k, ver):
    """Add an entry to the binary min-heap of times; return the new size."""
    j = size
    while j > 0:
        p = (j - 1) // 2
        if ht[p] <= t:
            break
        ht[j] = ht[p]
        hk[j] = hk[p]
        hv[j] = hv[p]
        j = p
    ht[j] = t
    hk[j] = k
    hv[j] = ver
    return size + 1


@jit
def _pop(ht, hk, hv, size):
    """Remove the root of the heap; return the new size."""
    size -= 1
    t = ht[size]
    k = hk[size]
    ver = hv[size]
    j = 0
    while True:
        c = 2 * j + 1
        if c >= size:
            break
        if c + 1 < size and ht[c + 1] < ht[c]:
            c += 1
        if ht[c] >= t:
            break
        ht[j] = ht[c]
        hk[j] = hk[c]
        hv[j] = hv[c]
        j = c
    if size > 0:
        ht[j] = t
        hk[j] = k
        hv[j] = ver
    return size


@jit
def _pair_time(i, t, m, v, tl, h, nxt):
    """When cluster ``i`` meets ``nxt[i]``, seen from ``t`` (one of them was updated at ``t``)."""
    j = nxt[i]
    if j == i:
        return np.inf
    g = v[i] - v[j]
    if g <= 0.0:
        return np.inf
    hh = h[i] - g * (t - max(tl[i], tl[j]))
    if hh <= 0.0:
        return t
    return t + hh / g


@jit
def schedule_all(m, v, tl, h, nxt, ver, ht, hk, hv, sf, si):
    """Fill the heap with every pair's meeting time (at the start)."""
    size = 0
    t = sf[S_T]
    for i in range(m.shape[0]):
        if m[i] > 0.0:
            te = _pair_time(i, t, m, v, tl, h, nxt)
            if te < np.inf:
                size = _push(ht, hk, hv, size, te, i, ver[i])
    si[S_HEAP] = size


@jit
def advance(m, v, tl, h, nxt, prv, ver, ht, hk, hv, sf, si, t_stop):
    """Merge clusters until the next merge lies beyond ``t_stop``; return a status.

    Bounded: every pass of the loop removes a heap entry, and at most three
    are added per merge, so it ends after at most ``3 n`` passes.
    """
    size = si[S_HEAP]
    status = ST_ONE
    while size > 0:
        t = ht[0]
        i = hk[0]
        if m[i] == 0.0 or hv[0] != ver[i]:
            size = _pop(ht, hk, hv, size)  # stale: i merged into its left or changed
            continue
        if t > t_stop:
            status = ST_TIME
            break
        size = _pop(ht, hk, hv, size)
        j = nxt[i]
        k = nxt[j]
        p = prv[i]
        # the gaps on both sides move on to t with the old velocities
        if p != j:
            h[p] -= (v[p] - v[i]) * (t - max(tl[p], tl[i]))
        hk_new = h[j] - (v[j] - v[k]) * (t - max(tl[j], tl[k])) if k != i else 0.0
        mi = m[i]
        mj = m[j]
        mt = mi + mj
        v[i] = (mi * v[i] + mj * v[j]) / mt
        m[i] = mt
        m[j] = 0.0
        tl[i] = t
        nxt[i] = k
        prv[k] = i
        h[i] = hk_new
        ver[i] += 1
        si[S_CLUSTERS] -= 1
        si[S_MERGES] += 1
        sf[S_T] = t
        if si[S_CLUSTERS] <= 1:
            nxt[i] = i
            prv[i] = i
            size = 0
            break
        ver[p] += 1
        te = _pair_time(p, t, m, v, tl, h, nxt)
        if te < np.inf:
            size = _push(ht, hk, hv, size, te, p, ver[p])
        if p != i:
            te = _pair_time(i, t, m, v, tl, h, nxt)
            if te < np.inf:
                size = _push(ht, hk, hv, size, te, i, ver[i])
    si[S_HEAP] = size
    if status == ST_TIME:
        sf[S_T] = max(sf[S_T], t_stop)
    return status


@jit
def moments(m, v):
    """``(total mass, total momentum, sum m v^2, sum m |v|)`` over the live clusters."""
    mass = 0.0
    mom = 0.0
    e = 0.0
    a = 0.0
    for i in range(m.shape[0]):
        if m[i] > 0.0:
            mass += m[i]
            mom += m[i] * v[i]
            e += m[i] * v[i] * v[i]
            a += m[i] * abs(v[i])
    return mass, mom, e, a
