"""The event-driven kernel: exact free flight, neighbour collisions, walls.

Conventions (internal units)
----------------------------
Grain ``i`` is stored lazily in the record ``rec[i] = (x, v, tl, t_event)``:
it was at ``x`` at internal time ``tl`` and flies freely with velocity ``v``;
``t_event`` is the next event time of slot ``i`` (below).  Only the grains of
an event are moved.  One 32-byte record per slot keeps an event's data in one
or two cache lines; the rarely used per-grain data (last collision time for
the TC model, zero-time bookkeeping) live in ``cold``.  Velocities are kept near unit temperature by
renormalisation with an exact power of two, ``v_int = v * 2**K``, and the
clock with it, ``t_int = t * 2**-K`` (see :func:`renormalise`); positions are
physical.  Because scaling by a power of two is exact in IEEE arithmetic, a
renormalised run follows bit for bit the run an infinite exponent range would
give.

Slots: slot ``s`` in ``1..n-1`` is the pair ``(s-1, s)``.  With walls, slot 0
is grain 0 with the wall at 0 and slot ``n`` grain ``n-1`` with the wall at
``L``.  On a ring, slot 0 is the pair ``(n-1, 0)`` across the seam (grain 0 is
seen at ``x[0] + L``) and there is no slot ``n``.

Round-off has defined dynamics: a pair (or a grain and its wall) that is
approaching and already in contact or overlapping collides now (``dt = 0``);
a receding pair is never scheduled; no time is ever earlier than now.
Inelastic collision updates are written as ``c -/+ alpha*g/2`` around the
pair's mean ``c``, which rounds monotonically, so a pair always recedes (or
moves together) after its collision and cannot re-collide by round-off.
"""

import numpy as np

from .jit import jit, jit_inline
from . import queue as Q
from .prefetch import prefetch_row

# columns of the slot/grain record ``rec``
X = 0  # position at time tl
V = 1  # velocity (internal units)
TL = 2  # internal time of the grain's last update
T = 3  # next event time of this slot (inf: none)
# columns of the per-grain ``cold`` record
C_TCOLL = 0  # internal time of the last collision (TC model)
C_ZRUN = 1  # length of the current run of zero-time events
C_ZSTART = 2  # N when that run began
C_ZLAST = 3  # internal time of the grain's last zero-time event
C_ZFIRST = 4  # N at the grain's first zero-time event (-1: none yet)
C_ZFIRST_T = 5  # internal time of that event
C_NCOL = 6

# boundary
WALLS = 0
RING = 1
# regularisation
REG_NONE = 0
REG_TC = 1  # Luding & McNamara (1998): elastic if either grain collided < t_c ago
REG_CUTOFF = 2  # Ben-Naim et al. (1999): elastic if |relative velocity| < delta

# float parameters ``pf`` (fixed for a run)
P_ALPHA = 0
P_WALL_ALPHA = 1
P_LENGTH = 2
P_RENORM_BELOW = 3  # renormalise when the internal temperature falls below this
P_NFLOAT = 4
# integer parameters ``pk``
P_BOUNDARY = 0
P_REG = 1
P_COLLAPSE_RUN = 2  # consecutive zero-time events of a grain that also mean collapse
P_CHECK_PERIOD = 3  # queue occupancy check period (events + buckets)
P_NINT = 4

# float state ``ef``
E_T_NOW = 0  # internal clock
E_SUMV2 = 1  # sum of v_int**2, kept incrementally
E_LOSS = 2  # sum of v_int**2 lost in collisions since the last renormalisation
E_WALL_LOSS = 3  # part of E_LOSS lost at the walls
E_TC = 4  # t_c in internal time units
E_DELTA = 5  # delta in internal velocity units
E_R_ACC = 6  # sum over collisions of g**2 / T_int (collision-averaged <g^2>/T)
E_COLLAPSE_T = 7  # internal time of the collapse onset
E_NFLOAT = 8
# integer state ``es``
E_NCOLL = 0  # grain-grain collisions N (tau = 2N/n)
E_NWALL = 1  # wall collisions
E_NZERO = 2  # collisions that took zero (floating-point) time
E_NTC = 3  # collisions made elastic by the TC model
E_NCUT = 4  # collisions made elastic by the velocity cutoff
E_K = 5  # renormalisation exponent: v_int = v * 2**K
E_COLLAPSED = 6  # 1 once a collapse has been detected
E_COLLAPSE_N = 7  # N at the collapse onset
E_COLLAPSE_GRAIN = 8  # the grain whose zero-time run revealed the collapse
E_R_COUNT = 9  # collisions counted into E_R_ACC
E_NZERO_AFTER = 10  # zero-time collisions after the collapse onset
E_NINT = 11

# status codes returned by advance()
ST_TARGET = 0  # N reached n_target
ST_BUDGET = 1  # this call's event budget is spent
ST_TIME = 2  # the next event lies beyond t_stop
ST_COLLAPSE = 3  # a collapse was just detected (the state is consistent)
ST_NO_EVENTS = 4  # no event will ever happen again
ST_RENORM = 5  # the temperature fell below P_RENORM_BELOW: call renormalise()
_ST_QUEUE = 6  # internal: the queue needs a compiled call (see queue.service)
_ST_REFILL = 7  # internal: the queue's spill list is full (see queue.refill)


@jit_inline
def _u(i):
    """An index as unsigned: numba then skips the negative-index wraparound
    (three instructions per array access in the event loop)."""
    return np.uint64(i)


@jit_inline
def pair_time(t, xa, va, tla, xb, vb, tlb):
    """Time at which grain a (left) meets grain b (right), seen from ``t``; scalars only.

    ``inf`` if they do not approach; ``t`` itself if they approach while
    touching or (by round-off) overlapping.
    """
    g = va - vb
    if g <= 0.0:
        return np.inf
    h = (xb + vb * (t - tlb)) - (xa + va * (t - tla))
    if h <= 0.0:
        return t
    return t + h / g


@jit_inline
def wall_time(t, x, v, tl, wall):
    """Time at which a grain reaches the wall at position ``wall``; scalars only."""
    if wall == 0.0:
        if v >= 0.0:
            return np.inf
        d = x + v * (t - tl)
        if d <= 0.0:
            return t
        return t + d / (-v)
    if v <= 0.0:
        return np.inf
    d = wall - (x + v * (t - tl))
    if d <= 0.0:
        return t
    return t + d / v


@jit_inline
def _slot_time(s, t, n, ring, length, rec):
    """Next event time of slot ``s`` seen from ``t`` (for the cold paths)."""
    if s == 0:
        if ring:
            return pair_time(t, rec[n - 1, X], rec[n - 1, V], rec[n - 1, TL], rec[0, X] + length, rec[0, V], rec[0, TL])
        return wall_time(t, rec[0, X], rec[0, V], rec[0, TL], 0.0)
    if s == n:
        return wall_time(t, rec[n - 1, X], rec[n - 1, V], rec[n - 1, TL], length)
    return pair_time(t, rec[s - 1, X], rec[s - 1, V], rec[s - 1, TL], rec[s, X], rec[s, V], rec[s, TL])


@jit
def schedule_all(t, rec, pf, pk):
    """Set every slot's next event time seen from ``t`` (the queue is rebuilt after)."""
    ring = pk[P_BOUNDARY] == RING
    n = rec.shape[0] if ring else rec.shape[0] - 1
    for s in range(rec.shape[0]):
        rec[s, T] = _slot_time(s, t, n, ring, pf[P_LENGTH], rec)


@jit
def advance(rec, cold, rows, spill, qs, qf, ef, es, pf, pk, n_target, budget, t_stop):
    """Process events until one of the stop conditions; return a status code.

    Stops before the event that would pass ``t_stop`` (internal time), after
    the collision that makes ``N == n_target``, after ``budget`` events, at a
    newly detected collapse, when no event is left, or when the temperature
    needs renormalising.  All state lives in the arrays, so a later call
    resumes exactly where this one stopped.
    """
    done = 0
    while True:
        before = es[E_NCOLL] + es[E_NWALL]
        status = _events(rec, cold, rows, spill, qs, qf, ef, es, pf, pk, n_target, budget - done, t_stop)
        done += es[E_NCOLL] + es[E_NWALL] - before
        if status == _ST_QUEUE:
            if not Q.service(ef[E_T_NOW], pk[P_CHECK_PERIOD], rec, rows, spill, qs, qf):
                return ST_NO_EVENTS
        elif status == _ST_REFILL:
            Q.refill(rec, rows, spill, qs, qf)
        else:
            return status


@jit
def _events(rec, cold, rows, spill, qs, qf, ef, es, pf, pk, n_target, budget, t_stop):
    """The event loop proper, written as one function on purpose.

    numba reference-counts arrays passed into inlined helpers, and its pruning
    of those counts is fragile (atomic increments cost more than an event), so
    the loop touches arrays only itself and its helpers take scalars.  The
    queue's hot path (pop, push) is therefore spelled out here; its rare work
    is left to :func:`queue.service` and :func:`queue.refill` by returning.
    Queue and clock state live in locals and go back to the arrays on exit.
    """
    ring = pk[P_BOUNDARY] == RING
    n = rec.shape[0] if ring else rec.shape[0] - 1
    reg = pk[P_REG]
    zmax = float(pk[P_COLLAPSE_RUN])
    check_period = pk[P_CHECK_PERIOD]
    alpha = pf[P_ALPHA]
    wall_alpha = pf[P_WALL_ALPHA]
    length = pf[P_LENGTH]
    loss_coef = 0.5 * (1.0 - alpha * alpha)
    wall_loss_coef = 1.0 - wall_alpha * wall_alpha
    renorm_below = pf[P_RENORM_BELOW] * n
    mask = rows.shape[0] - 1
    spill_cap = spill.shape[0]
    prefetch = rec.shape[0] > Q.PREFETCH_ABOVE_SLOTS

    t_now = ef[E_T_NOW]
    sumv2 = ef[E_SUMV2]
    loss = ef[E_LOSS]
    wall_loss = ef[E_WALL_LOSS]
    tc_int = ef[E_TC]
    delta_int = ef[E_DELTA]
    r_acc = ef[E_R_ACC]
    ncoll = es[E_NCOLL]
    nwall = es[E_NWALL]
    nzero = es[E_NZERO]
    ntc = es[E_NTC]
    ncut = es[E_NCUT]
    collapsed = es[E_COLLAPSED]
    nzero_after = es[E_NZERO_AFTER]
    r_count = es[E_R_COUNT]
    cur = qs[Q.Q_CUR]
    year_end = qs[Q.Q_YEAR_END]
    nspill = qs[Q.Q_NSPILL]
    nentries = qs[Q.Q_NENTRIES]
    nfinite = qs[Q.Q_NFINITE]
    ev_since = qs[Q.Q_EV_SINCE]
    bk_since = qs[Q.Q_BK_SINCE]
    inv_w = qf[Q.QF_INV_WIDTH]

    status = ST_BUDGET
    for _ in range(budget):
        if ncoll >= n_target:
            status = ST_TARGET
            break
        if sumv2 < renorm_below:
            status = ST_RENORM
            break
        if nfinite == 0 or ev_since + bk_since >= check_period:
            status = _ST_QUEUE
            break

        # -- pop: the earliest live entry of the current bucket (and spill)
        s = -1
        tb = np.inf
        while True:
            r = cur & mask
            k = rows[_u(r), 0]
            if prefetch:
                # ask now for the records the next bucket will read
                r1 = (cur + 1) & mask
                for j in range(1, rows[_u(r1), 0] + 1):
                    prefetch_row(rec, rows[_u(r1), j])
            w = 1
            lim = float(cur + 1)
            for j in range(1, k + 1):
                e = rows[_u(r), j]
                te = rec[_u(e), T]
                # live: the slot's time still falls into this bucket, i.e.
                # floor(te / width) <= cur (inf is never live)
                if te * inv_w < lim:
                    if w != j:
                        rows[_u(r), w] = e  # compact over the stale entries
                    w += 1
                    if te < tb or (te == tb and e < s):
                        s = e
                        tb = te
            rows[_u(r), 0] = w - 1
            nentries -= k + 1 - w
            if nspill > 0:
                w = 0
                for j in range(nspill):
                    e = spill[_u(j)]
                    te = rec[_u(e), T]
                    if te == np.inf:
                        continue
                    fb = Q.bucket(te, cur, inv_w)
                    if fb >= year_end:
                        continue  # beyond the year: the year-end sweep finds it
                    spill[_u(w)] = e
                    w += 1
                    if fb == cur and (te < tb or (te == tb and e < s)):
                        s = e
                        tb = te
                nentries -= nspill - w
                nspill = w
            if s >= 0:
                break
            cur += 1
            bk_since += 1
            if cur >= year_end or nentries == 0:
                break
        if s < 0:
            status = _ST_QUEUE
            break
        t = rec[_u(s), T]
        if t > t_stop:
            status = ST_TIME
            break
        ev_since += 1
        t_now = t
        merged = False

        # -- the event
        if (not ring) and (s == 0 or s == n):
            # an end grain hits its wall
            a = 0 if s == 0 else n - 1
            b = a
            vi = rec[_u(a), V]
            tl_a = rec[_u(a), TL]
            tl_b = tl_a
            elastic = False
            if reg == REG_TC:
                elastic = t - cold[_u(a), C_TCOLL] < tc_int
                cold[_u(a), C_TCOLL] = t
                if elastic:
                    ntc += 1
            elif reg == REG_CUTOFF:
                elastic = abs(vi) < delta_int
                if elastic:
                    ncut += 1
            rec[_u(a), X] = 0.0 if s == 0 else length
            rec[_u(a), TL] = t
            nv = -vi if elastic else -wall_alpha * vi
            rec[_u(a), V] = nv
            if not elastic:
                dl = wall_loss_coef * vi * vi
                loss += dl
                wall_loss += dl
            sumv2 += nv * nv - vi * vi
            nwall += 1
            n_upd = 2
            u1 = 1 if s == 0 else n - 1
            u2 = u1
        else:
            if s == 0:
                a = n - 1
                b = 0
                shift = length
            else:
                a = s - 1
                b = s
                shift = 0.0
            va = rec[_u(a), V]
            vb = rec[_u(b), V]
            tl_a = rec[_u(a), TL]
            tl_b = rec[_u(b), TL]
            g = va - vb
            xc = 0.5 * ((rec[_u(a), X] + va * (t - tl_a)) + (rec[_u(b), X] + shift + vb * (t - tl_b)))
            rec[_u(a), X] = xc
            rec[_u(b), X] = xc - shift
            rec[_u(a), TL] = t
            rec[_u(b), TL] = t
            elastic = False
            if reg == REG_TC:
                elastic = (t - cold[_u(a), C_TCOLL] < tc_int) or (t - cold[_u(b), C_TCOLL] < tc_int)
                cold[_u(a), C_TCOLL] = t
                cold[_u(b), C_TCOLL] = t
                if elastic:
                    ntc += 1
            elif reg == REG_CUTOFF:
                elastic = g < delta_int
                if elastic:
                    ncut += 1
            if elastic or alpha == 1.0:
                # equal masses exchange velocities: exact, no round-off
                rec[_u(a), V] = vb
                rec[_u(b), V] = va
            else:
                c = 0.5 * (va + vb)
                h = 0.5 * alpha * g
                nva = c - h
                nvb = c + h
                rec[_u(a), V] = nva
                rec[_u(b), V] = nvb
                # the relative speed fell below the resolution of the pair's
                # velocities: in floating point the two grains now move as one
                merged = nva == nvb
                sumv2 += (nva * nva + nvb * nvb) - (va * va + vb * vb)
                loss += loss_coef * g * g
            r_acc += g * g * n / sumv2
            r_count += 1
            ncoll += 1
            n_upd = 3
            u1 = a  # the pair (a-1, a)
            u2 = b + 1  # the pair (b, b+1)
            if ring and u2 == n:
                u2 = 0

        # -- reschedule: the event's own slot has no event now (the grains
        # recede), its neighbouring slots get new times
        full = False
        for k in range(n_upd):
            if k == 0:
                u = s
                tn = np.inf
            else:
                u = u1 if k == 1 else u2
                if u == 0:
                    if ring:
                        tn = pair_time(t, rec[_u(n - 1), X], rec[_u(n - 1), V], rec[_u(n - 1), TL], rec[0, X] + length, rec[0, V], rec[0, TL])
                    else:
                        tn = wall_time(t, rec[0, X], rec[0, V], rec[0, TL], 0.0)
                elif u == n:
                    tn = wall_time(t, rec[_u(n - 1), X], rec[_u(n - 1), V], rec[_u(n - 1), TL], length)
                else:
                    tn = pair_time(t, rec[_u(u - 1), X], rec[_u(u - 1), V], rec[_u(u - 1), TL], rec[_u(u), X], rec[_u(u), V], rec[_u(u), TL])
            old = rec[_u(u), T]
            if tn == old:
                continue
            rec[_u(u), T] = tn
            fin_old = old != np.inf
            fin_new = tn != np.inf
            if fin_new != fin_old:
                nfinite += 1 if fin_new else -1
            if not fin_new:
                continue  # an old entry, if any, is stale now
            fb = Q.bucket(tn, cur, inv_w)
            if fb >= year_end:
                continue  # beyond this year: the year-end sweep finds it
            if fin_old and Q.bucket(old, cur, inv_w) == fb:
                continue  # the old entry, in the same bucket, stays live
            rr = np.int64(fb) & mask
            kk = rows[_u(rr), 0]
            if kk < Q.ROW - 1:
                rows[_u(rr), kk + 1] = u
                rows[_u(rr), 0] = kk + 1
                nentries += 1
            elif nspill < spill_cap:
                spill[_u(nspill)] = u
                nspill += 1
                nentries += 1
            else:
                full = True  # only stale or duplicate entries fill it: refill

        # -- inelastic collapse (infinitely many collisions in finite time)
        # shows up in floating point as grains that collide without the clock
        # advancing until their velocities merge (or without end).  A merge
        # after a flight is not a collapse: only a relative speed below the
        # resolution of the velocities.  The onset is where the zero-time run
        # of the detecting grains began.
        if t <= tl_a or t <= tl_b:
            nzero += 1
            if collapsed:
                nzero_after += 1
            run_a = 0.0
            start = float(ncoll)
            if cold[_u(a), C_ZLAST] == tl_a:
                run_a = cold[_u(a), C_ZRUN]
                start = min(start, cold[_u(a), C_ZSTART])
            run_b = 0.0
            if cold[_u(b), C_ZLAST] == tl_b:
                run_b = cold[_u(b), C_ZRUN]
                start = min(start, cold[_u(b), C_ZSTART])
            z = max(run_a, run_b) + 1.0
            cold[_u(a), C_ZRUN] = z
            cold[_u(a), C_ZSTART] = start
            cold[_u(a), C_ZLAST] = t
            cold[_u(b), C_ZRUN] = z
            cold[_u(b), C_ZSTART] = start
            cold[_u(b), C_ZLAST] = t
            if cold[_u(a), C_ZFIRST] < 0.0:
                cold[_u(a), C_ZFIRST] = float(ncoll)
                cold[_u(a), C_ZFIRST_T] = t
            if cold[_u(b), C_ZFIRST] < 0.0:
                cold[_u(b), C_ZFIRST] = float(ncoll)
                cold[_u(b), C_ZFIRST_T] = t
            if (merged or z >= zmax) and not collapsed:
                collapsed = 1
                es[E_COLLAPSE_N] = np.int64(start)
                es[E_COLLAPSE_GRAIN] = a
                ef[E_COLLAPSE_T] = t
                status = ST_COLLAPSE
                break
        if full:
            status = _ST_REFILL
            break

    ef[E_T_NOW] = t_now
    ef[E_SUMV2] = sumv2
    ef[E_LOSS] = loss
    ef[E_WALL_LOSS] = wall_loss
    ef[E_R_ACC] = r_acc
    es[E_NCOLL] = ncoll
    es[E_NWALL] = nwall
    es[E_NZERO] = nzero
    es[E_NTC] = ntc
    es[E_NCUT] = ncut
    es[E_COLLAPSED] = collapsed
    es[E_NZERO_AFTER] = nzero_after
    es[E_R_COUNT] = r_count
    qs[Q.Q_CUR] = cur
    qs[Q.Q_YEAR_END] = year_end
    qs[Q.Q_NSPILL] = nspill
    qs[Q.Q_NENTRIES] = nentries
    qs[Q.Q_NFINITE] = nfinite
    qs[Q.Q_EV_SINCE] = ev_since
    qs[Q.Q_BK_SINCE] = bk_since
    return status


@jit
def positions_at(t, rec, n, length, ring, out):
    """Positions of the ``n`` grains at internal time ``t``, ordered.

    Round-off can leave neighbours overlapping by a few ulps; the running
    maximum restores the order the dynamics guarantees (and, with walls,
    clips to ``[0, L]``).  On a ring positions are unwrapped; callers fold
    them into ``[0, L)``.
    """
    prev = -np.inf
    for i in range(n):
        xi = rec[i, X] + rec[i, V] * (t - rec[i, TL])
        if xi < prev:
            xi = prev
        if not ring:
            if xi < 0.0:
                xi = 0.0
            elif xi > length:
                xi = length
        out[i] = xi
        prev = xi


@jit
def sync_positions(t, rec, n):
    """Move every grain to internal time ``t`` (so that ``tl == t``)."""
    for i in range(n):
        rec[i, X] = rec[i, X] + rec[i, V] * (t - rec[i, TL])
        rec[i, TL] = t


@jit
def shift_velocities(u, t, rec, n):
    """Subtract ``u`` from every velocity, keeping each position at time ``t``.

    ``x`` is re-anchored instead of moving the grains, so the last-event
    times (and with them the zero-time bookkeeping) stay as they are.
    """
    for i in range(n):
        rec[i, X] = rec[i, X] + u * (t - rec[i, TL])
        rec[i, V] = rec[i, V] - u


@jit
def renormalise(k, rec, cold, qf, ef, es):
    """Scale velocities by ``2**k`` and the clock by ``2**-k``; exact, O(n).

    Every stored time, the bucket width and the regularisation parameters
    are scaled with it, so bucket indices and all comparisons are unchanged.
    """
    up = 2.0**k
    down = 2.0**-k
    for i in range(rec.shape[0]):
        rec[i, V] *= up
        rec[i, TL] *= down
        rec[i, T] *= down
    for i in range(cold.shape[0]):
        cold[i, C_TCOLL] *= down
        cold[i, C_ZLAST] *= down
        cold[i, C_ZFIRST_T] *= down
    ef[E_T_NOW] *= down
    ef[E_TC] *= down
    ef[E_DELTA] *= up
    ef[E_SUMV2] *= up * up
    ef[E_LOSS] *= up * up
    ef[E_WALL_LOSS] *= up * up
    ef[E_COLLAPSE_T] *= down
    qf[0] *= down  # QF_WIDTH
    qf[1] *= up  # QF_INV_WIDTH
    es[E_K] += k
