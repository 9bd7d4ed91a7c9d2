"""The event-driven kernel: exact free flight, neighbour collisions, walls.

Conventions (internal units)
----------------------------
The state is kept in relative quantities, because inside a cluster the
gaps are 1e-9..1e-12 of the mean spacing and absolute positions (up to L)
or an absolute clock (up to ~10^4 mean free times) cannot resolve them.

* Slot ``s`` holds the *gap* ``h`` of its pair (or of an end grain and its
  wall) at the time of the pair's last update, which is the later of its two
  grains' last events; a gap is advanced with the pair's closing speed
  ``v_left - v_right``, so a cluster's common motion never enters it.
  Positions are a cumulative sum of the gaps, formed only for observations.
* The clock is relative to a moving origin: every stored time is measured
  from ``origin = E_ORIGIN_HI + E_ORIGIN_LO`` (a two-double sum, so that the
  physical time stays exact however often the origin moves).  The origin is
  moved to "now" when a queue year starts (that sweep visits every stored
  time anyway) once the clock has run for ``ORIGIN_YEARS`` years.
* Velocities are absolute, so inside a cluster moving as one the relative
  speeds fall to the round-off of the common speed (1e-17 of it, and below):
  pairs with equal doubles stay glued at zero gap and pass every hit on in
  zero time.  A *tight* pair (``|v_a - v_b| <= TIGHT |v_a + v_b|``) therefore
  collides in double-double: grain ``i``'s velocity is ``v + cold[r, C_VL]``
  (``r = xref[i]``) while ``v`` still equals ``cold[r, C_VHI]`` (the velocity the low part
  was set with; any other update of ``v`` lets it lapse, so the common path
  never touches it), and the closing speeds of the pair and its neighbours
  include the low parts.  Their difference is then exact to about 2**-100 of
  the speeds.

One 32-byte record per slot, ``rec[s] = (h, v, tl, t_event)``: ``h`` the gap
of slot ``s``, ``v`` and ``tl`` the velocity and the time of the last event of
grain ``s`` (in the right wall's slot ``v = 0``, ``tl = -inf``: a resting wall
that also serves as the left wall's record), ``t_event`` the next event
time of slot ``s`` (``inf``: none).  An event reads and writes the records of
the two grains and their outer neighbours, in one or two cache lines.  The
last collision time of the TC model is ``tcoll[i]`` (an empty array without
it).  The rarely used per-grain data (zero-time bookkeeping, low parts of
velocities) live in ``cold``, a sparse record: grain ``i`` owns row
``xref[i]`` once it needs one (row 0, never written, holds the defaults
every grain starts with), so a run costs 4 bytes per grain for it, not 64.
The event loop stops with ``ST_COLD_FULL`` before an event could need a row
beyond ``cold``'s capacity; the caller grows it (see ``layout.grow_cold``).  Velocities are kept near unit temperature by
renormalisation with an exact power of two, ``v_int = v * 2**K``, and the
clock with it, ``t_int = t * 2**-K`` (see :func:`renormalise`); gaps are
physical lengths.  Because scaling by a power of two is exact in IEEE
arithmetic, a renormalised run follows bit for bit the run an infinite
exponent range would give.

Slots: slot ``s`` in ``1..n-1`` is the pair ``(s-1, s)``.  With walls, slot 0
is the wall at 0 and grain 0 (gap ``x[0]``), slot ``n`` grain ``n-1`` and the
wall at ``L`` (gap ``L - x[n-1]``).  On a ring, slot 0 is the pair ``(n-1, 0)``
across the seam (gap ``x[0] + L - x[n-1]``) and there is no slot ``n``.

Round-off has defined dynamics: a pair (or a grain and its wall) that is
approaching and already in contact or overlapping collides now (``dt = 0``);
a receding pair is never scheduled; no time is ever earlier than now.  A
collision sets its gap to exactly zero.  Inelastic collision updates are
written as ``c -/+ alpha*g/2`` around the pair's mean ``c``, which rounds
monotonically (in double-double a pair that would not recede is made to
move as one), so a pair always recedes (or moves together) after its
collision and cannot re-collide by round-off.
"""

import math

import numpy as np

from . import queue as Q
from .jit import jit, jit_call
from .layout import (
    C_VHI, C_VL, C_ZFIRST, C_ZFIRST_T, C_ZG, C_ZLAST, C_ZRUN, C_ZSTART,
    CK_LN_T, CK_LN_TIME, CK_N, CK_NZERO,
    E_CLOCK_LEFT, E_CLOCK_NEXT, E_CLOCK_STEP, E_CLOCK_TAKEN, E_COLLAPSE_GRAIN, E_COLLAPSE_N, E_COLLAPSE_T, E_COLLAPSED, E_DELTA, E_K, E_LOSS, E_NCOLD, E_NCOLL, E_NCUT, E_NMERGE,
    E_NTC, E_NWALL, E_NZERO, E_NZERO_AFTER, E_ORIGIN_HI, E_ORIGIN_LO, E_R_ACC, E_R_COUNT, E_SHIFTS, E_SUMV2,
    E_T_NOW, E_T_STOP, E_TC,
    H, P_ALPHA, P_BOUNDARY, P_CHECK_PERIOD, P_COLLAPSE_RUN, P_REG, P_RENORM_BELOW, P_WALL_ALPHA,
    REC_NCOL, REG_CUTOFF, REG_TC, RING, ROW,
    ST_BUDGET, ST_CLOCK, ST_COLD_FULL, ST_COLLAPSE, ST_NO_EVENTS, ST_NONFINITE, ST_RENORM, ST_STUCK, ST_TARGET, ST_TIME,
    T, TL, V, _ST_QUEUE, _ST_REFILL,
)
from .prefetch import prefetch_row

# The origin moves to "now" at the first year start after the clock has run
# this many years (of the current width) since the last move.  Then the
# clock never exceeds a few years, so an event's time step is resolved to
# about 2**-50 of a year (a year is about n events); moving at every year
# would buy two bits for a sweep of the cold records every year.
ORIGIN_YEARS = 4.0
# The spill list is swept once per bucket (see _events); tests that run the
# kernels uncompiled set this to sweep at every pop, the plain rule, and
# compare the runs.
SWEEP_AT_EVERY_POP = False
# Queue services in a row without an event before advance() gives up.
IDLE_SERVICES = 4
# At large n a new entry for a later bucket waits in a small buffer while
# its row (a random cache line) is prefetched; the buffer is emptied before
# the pop reads a later bucket, so it never hides an event.
PENDING = 8
# A zero-time run in which the closing speed fell below this fraction of its
# value at the run's start is a collapse (its pair merges): the double-double
# velocities would resolve smaller relative speeds still, but a finite
# cascade does not shrink them by 2**-52 without the clock advancing (the TC
# model makes a grain's collisions within t_c elastic, the velocity cutoff
# those below delta).  Measured: 2**-20 already stops an n = 2e5 gas at
# tau = 31 that neither engine finds collapsing by tau = 40 otherwise.
COLLAPSE_DECAY = 2.0**-52
# A collision is unresolved (counted as zero-time) if the clock advanced by at
# most this fraction of its value since a grain's last event: zero, or about
# one ulp (at the clock's resolution a collapse's collisions creep on by one
# ulp each).
UNRESOLVED = 2.0**-52
# An inelastic collision with |g| above this fraction of |va + vb| takes the
# plain double update (its rounding, below ulp(v), is dropped and the low
# parts are cleared); tighter pairs take the double-double one.
TIGHT = 2.0**-12
LN2 = math.log(2.0)


@jit_call
def _u(i):
    """An index as unsigned: numba then skips the negative-index wraparound
    (three instructions per array access in the event loop)."""
    return np.uint64(i)


@jit_call
def _two_sum(a, b):
    """``(s, e)`` with ``s = fl(a + b)`` and ``s + e == a + b`` exactly (Knuth)."""
    s = a + b
    bp = s - a
    return s, (a - (s - bp)) + (b - bp)


@jit_call
def _dd_add(hi, lo, x):
    """The double-double ``hi + lo`` plus the double ``x``, normalised; scalars only."""
    s, e = _two_sum(hi, x)
    return _two_sum(s, e + lo)


@jit_call
def _low(vl, vhi, v):
    """A grain's low part ``vl``, if its velocity is still ``vhi`` (else 0); scalars only."""
    return vl if vhi == v else 0.0


@jit_call
def _run_speed(g, zlast_a, tl_a, zg_a, zlast_b, tl_b, zg_b):
    """The closing speed at the start of the zero-time run that a collision
    at closing speed ``g`` continues (``g`` if it starts one); scalars only."""
    zg = g
    if zlast_a == tl_a:
        zg = max(zg, zg_a)
    if zlast_b == tl_b:
        zg = max(zg, zg_b)
    return zg


@jit_call
def _merged_speed(c_hi, c_lo, zg):
    """The common velocity of a pair merged in a collapse; scalars only.

    The mean ``c_hi + c_lo`` rounded to a grid of spacing about
    ``zg * 2**-52`` (or to a double, if that is coarser): the grains of a
    collapsing cluster then reach one and the same velocity in finitely many
    merges, as on the double grid of an engine without low parts.
    """
    big = math.ldexp(1.5, math.frexp(zg)[1])  # its ulp is the grid spacing
    c = c_hi + c_lo
    if abs(c) < 0.25 * big:
        return (c + big) - big
    return c


@jit_call
def _collide_tight(va, la, vb, lb, g, alpha):
    """New double-double velocities ``(nva, nla, nvb, nlb)`` of a tight pair.

    ``c -/+ alpha*g/2`` around the pair's mean ``c`` in double-double: the
    new relative velocity ``-alpha*g`` is resolved to about 2**-100 of the
    speeds, not to their round-off.  A pair that would not recede (below
    that resolution, or by round-off) moves as one.
    """
    c_hi, c_lo = _mean_dd(va, la, vb, lb)
    hh = 0.5 * alpha * g
    nva, nla = _dd_add(c_hi, c_lo, -hh)
    nvb, nlb = _dd_add(c_hi, c_lo, hh)
    if (nva - nvb) + (nla - nlb) >= 0.0:
        m, ml = _two_sum(c_hi, c_lo)
        return m, ml, m, ml
    return nva, nla, nvb, nlb


@jit_call
def _mean_dd(va, la, vb, lb):
    """The mean of the double-double velocities ``va + la`` and ``vb + lb``, as ``(hi, lo)``."""
    cs, ce = _two_sum(va, vb)
    return 0.5 * cs, 0.5 * (ce + (la + lb))


@jit_call
def _merged_velocity(va, la, vb, lb, zg):
    """The common velocity of a tight pair merged in a collapse (its mean on the
    grid of :func:`_merged_speed` for the run's closing speed ``zg``)."""
    c_hi, c_lo = _mean_dd(va, la, vb, lb)
    return _merged_speed(c_hi, c_lo, zg)


@jit_call
def _bounce(vi, li, elastic, wall_alpha):
    """``(v, low part, sum-of-v**2 loss)`` of a grain leaving its wall.

    The rounding of ``-wall_alpha * vi`` is not carried: the grain's speed
    relative to the wall and to its neighbour is of order ``vi``.
    """
    if elastic:
        return -vi, -li, 0.0
    nv = -wall_alpha * vi
    return nv, -wall_alpha * li, (1.0 - wall_alpha * wall_alpha) * vi * vi


@jit_call
def _flush(npend, pend_slot, pend_row, rows, spill, nspill):
    """Write the pending entries into their rows (or the spill list); ``(nspill, overflow)``."""
    overflow = False
    for j in range(npend):
        rr = pend_row[j]
        kk = rows[rr, 0]
        if kk < Q.ROW - 1:
            rows[rr, kk + 1] = pend_slot[j]
            rows[rr, 0] = kk + 1
        elif nspill < spill.shape[0]:
            spill[nspill] = pend_slot[j]
            nspill += 1
        else:
            overflow = True  # only stale or duplicate entries fill it: refill
    return nspill, overflow


@jit_call
def ln_temperature(sumv2, n, k):
    """ln T in physical units from the internal sum of v**2 of ``n`` grains
    at exponent ``k`` (-inf at T = 0; nan stays nan)."""
    return -np.inf if sumv2 <= 0.0 else math.log(sumv2 / n) - 2.0 * k * LN2


@jit_call
def absolute_time(origin_hi, origin_lo, t):
    """Internal time since the start: the origin ``origin_hi + origin_lo`` plus the clock ``t``."""
    return origin_hi + (origin_lo + t)


@jit_call
def ln_time(t_abs, k):
    """ln t in physical units from the internal time since the start at exponent ``k`` (-inf at t = 0)."""
    return math.log(t_abs) + k * LN2 if t_abs > 0.0 else -np.inf


@jit_call
def gap_time(t, h, g):
    """Time at which a gap ``h`` (at time ``t``) closing at speed ``g`` is used up; scalars only.

    ``inf`` if it does not close; ``t`` itself if it closes while already
    zero or (by round-off) negative.
    """
    if g <= 0.0:
        return np.inf
    if h <= 0.0:
        return t
    return t + h / g


@jit
def _left(s, last):
    """The record of the left end of slot ``s``; its right end is record ``s``.

    Slot 0's left end is the last record: grain ``n-1`` on a ring; with walls
    the right wall's slot, whose ``v = 0`` and ``tl = -inf`` make it act as a
    resting wall for both walls (a slot's closing speed is ``v_left -
    v_right``, its gap was last updated at ``max(tl_left, tl_right)``).
    """
    return s - 1 if s > 0 else last


@jit
def _low_at(i, v, xref, cold):
    """The low part of grain ``i``'s velocity ``v`` (its ``rec`` value)."""
    r = xref[i]
    return _low(cold[r, C_VL], cold[r, C_VHI], v)


@jit
def _row(i, ncold, xref):
    """Grain ``i``'s row of ``cold``, given the next free one if it has none: ``(row, ncold)``."""
    r = xref[i]
    if r == 0:
        r = ncold
        xref[i] = r
        ncold += 1
    return r, ncold


@jit
def _set_low(i, vl, vhi, ncold, xref, cold):
    """Give grain ``i`` the low part ``vl``, valid while its velocity is ``vhi``;
    returns ``ncold``.  A zero low part needs no row of its own."""
    r = xref[i]
    if r == 0:
        if vl == 0.0:
            return ncold
        r, ncold = _row(i, ncold, xref)
    cold[r, C_VL] = vl
    cold[r, C_VHI] = vhi
    return ncold


@jit
def _closing_speed(lu, u, n, rec, xref, cold):
    """Closing speed of slot ``u`` (left record ``lu``) with the grains' low parts
    (the wall record, index ``n``, has none); for the wall events."""
    g = rec[lu, V] - rec[u, V]
    if lu < n:
        g += _low_at(lu, rec[lu, V], xref, cold)
    if u < n:
        g -= _low_at(u, rec[u, V], xref, cold)
    return g


@jit
def _low_of(i, rec, xref, cold):
    """The low part of record ``i``'s velocity (0 for the wall record; for the cold paths)."""
    if i >= xref.shape[0]:
        return 0.0
    return _low_at(i, rec[i, V], xref, cold)


@jit
def _slot_now(s, t, rec, xref, cold):
    """``(gap, closing speed)`` of slot ``s`` at time ``t`` (for the cold paths)."""
    lg = _left(s, rec.shape[0] - 1)
    g = (rec[lg, V] - rec[s, V]) + (_low_of(lg, rec, xref, cold) - _low_of(s, rec, xref, cold))
    if g == 0.0:
        return rec[s, H], g  # also on a ring of one grain (its own neighbour)
    return rec[s, H] - g * (t - max(rec[lg, TL], rec[s, TL])), g


@jit
def schedule_all(t, rec, xref, cold, pf, pk):
    """Set every slot's next event time seen from ``t`` (the queue is rebuilt after)."""
    for s in range(rec.shape[0]):
        h, g = _slot_now(s, t, rec, xref, cold)
        rec[s, T] = gap_time(t, h, g)


@jit
def gaps_at(t, rec, xref, cold, pk, out):
    """Every slot's gap at internal time ``t`` into ``out`` (shape: slots)."""
    for s in range(rec.shape[0]):
        h, g = _slot_now(s, t, rec, xref, cold)
        out[s] = h


@jit_call
def shift_origin(rec, tcoll, cold, ef, es):
    """Move the clock's origin to now: subtract ``t_now`` from every stored time; O(n).

    Returns the shift.  The gaps do not depend on the clock.  A time in
    ``[t_now/2, 2 t_now]`` (this year's events and last events) moves
    exactly; older and later ones are rounded to the new, finer grid.  The
    TC times are moved only with the TC model (``tcoll`` is empty without
    it), the zero-time records only once a zero-time event has happened.
    """
    d = ef[E_T_NOW]
    if d == 0.0:
        return 0.0
    for s in range(rec.shape[0]):
        rec[s, TL] -= d
        rec[s, T] -= d  # inf stays inf
    for i in range(tcoll.shape[0]):
        tcoll[i] -= d
    if es[E_NZERO] > 0:
        for i in range(1, es[E_NCOLD]):
            cold[i, C_ZLAST] -= d
            cold[i, C_ZFIRST_T] -= d
    ef[E_COLLAPSE_T] -= d
    ef[E_T_NOW] = 0.0
    # origin += d as an exact two-double sum (Knuth's two-sum)
    hi = ef[E_ORIGIN_HI]
    s = hi + d
    bp = s - hi
    err = (hi - (s - bp)) + (d - bp)
    lo = ef[E_ORIGIN_LO] + err
    hi2 = s + lo
    ef[E_ORIGIN_LO] = lo - (hi2 - s)
    ef[E_ORIGIN_HI] = hi2
    es[E_SHIFTS] += 1
    return d


@jit_call
def _any_nan_time(rec):
    for s in range(rec.shape[0]):
        if rec[s, T] != rec[s, T]:
            return True
    return False


@jit
def advance(rec, tcoll, xref, cold, rows, spill, qs, qf, ef, es, pf, pk, samples, n_target, budget):
    """Process events until one of the stop conditions; return a status code.

    Stops before the event that would pass ``ef[E_T_STOP]`` (internal time
    relative to the origin; moved with it and scaled by renormalisation, so
    the run does not depend on how it is cut into calls), after the collision that makes
    ``N == n_target``, after ``budget`` events, at a newly detected collapse,
    at a clock sample due when ``samples`` may take no more (see below),
    when no event is left, when the temperature needs renormalising, or at a
    non-finite state.  Every loop inside is bounded: the event loop by the
    budget, the bucket scan by the year, and the queue services (which
    guarantee an event after a rebuild) by ``IDLE_SERVICES`` in a row
    without an event.  All state lives in the arrays, so a later call resumes
    exactly where this one stopped.

    Clock samples: when N reaches ``es[E_CLOCK_NEXT]`` the state (N, ln T,
    ln t, zero-time count) goes into the next row of
    ``samples`` (``es[E_CLOCK_TAKEN]`` of them so far), ``E_CLOCK_NEXT``
    moves on by ``es[E_CLOCK_STEP]``, up to ``es[E_CLOCK_LEFT]`` samples: the
    state a stop at that N would have shown.
    """
    done = 0
    idle = 0
    t_stop = ef[E_T_STOP]
    while True:
        before = es[E_NCOLL] + es[E_NWALL]
        status = _events(rec, tcoll, xref, cold, rows, spill, qs, qf, ef, es, pf, pk, samples, n_target, budget - done, t_stop)
        if qs[Q.Q_NSPILL] > 0 and status != _ST_REFILL:
            # the event loop sweeps the spill once per bucket: the queue's
            # services count entries as a sweep at every pop would
            w, _, _ = Q.sweep_spill(rec, spill, qs[Q.Q_NSPILL], qs[Q.Q_CUR], qs[Q.Q_YEAR_END], qf[Q.QF_INV_WIDTH])
            qs[Q.Q_NENTRIES] -= qs[Q.Q_NSPILL] - w
            qs[Q.Q_NSPILL] = w
        step = es[E_NCOLL] + es[E_NWALL] - before
        done += step
        idle = 0 if step > 0 else idle + 1
        if not (ef[E_SUMV2] - ef[E_SUMV2] == 0.0):
            # a velocity is inf or nan (every one enters the sum): nan times
            # would never come due, so stop rather than run on without them
            return ST_NONFINITE
        if status != _ST_QUEUE and status != _ST_REFILL:
            return status
        if idle > IDLE_SERVICES:
            # with finite times a rebuilt queue always yields an event
            return ST_NONFINITE if _any_nan_time(rec) else ST_STUCK
        if status == _ST_REFILL:
            Q.refill(rec, rows, spill, qs, qf)
            continue
        code = Q.service(ef[E_T_NOW], pk[P_CHECK_PERIOD], rec, rows, spill, qs, qf)
        if code == Q.SV_NONE:
            return ST_NONFINITE if _any_nan_time(rec) else ST_NO_EVENTS
        if code == Q.SV_YEAR:
            if ef[E_T_NOW] >= ORIGIN_YEARS * rows.shape[0] * qf[Q.QF_WIDTH]:
                ef[E_T_STOP] -= shift_origin(rec, tcoll, cold, ef, es)
                t_stop = ef[E_T_STOP]
                Q.restart_year(ef[E_T_NOW], rec, rows, spill, qs, qf)
            else:
                Q.new_year(ef[E_T_NOW], rec, rows, spill, qs, qf)
            if qs[Q.Q_NNAN] > 0:
                return ST_NONFINITE  # the year's sweep met a nan time


@jit_call
def _events(rec, tcoll, xref, cold, rows, spill, qs, qf, ef, es, pf, pk, samples, n_target, budget, t_stop):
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
    loss_coef = 0.5 * (1.0 - alpha * alpha)
    renorm_below = pf[P_RENORM_BELOW] * n
    mask = rows.shape[0] - 1
    last = rec.shape[0] - 1  # the left grain of slot 0: the seam's, or the wall record
    spill_cap = spill.shape[0]
    prefetch = rec.shape[0] > Q.PREFETCH_ABOVE_SLOTS
    # flat views: an index is then a shift and an add, not a multiply by a stride
    recf = rec.reshape(rec.size)
    rowsf = rows.reshape(rows.size)

    t_now = ef[E_T_NOW]
    sumv2 = ef[E_SUMV2]
    loss = ef[E_LOSS]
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
    ncold = es[E_NCOLD]
    cold_cap = cold.shape[0]
    clock_next = es[E_CLOCK_NEXT]
    clock_step = es[E_CLOCK_STEP]
    clock_left = es[E_CLOCK_LEFT]
    clock_taken = es[E_CLOCK_TAKEN]
    k_exp = es[E_K]
    cur = qs[Q.Q_CUR]
    year_end = qs[Q.Q_YEAR_END]
    nspill = qs[Q.Q_NSPILL]
    nentries = qs[Q.Q_NENTRIES]
    nfinite = qs[Q.Q_NFINITE]
    ev_since = qs[Q.Q_EV_SINCE]
    bk_since = qs[Q.Q_BK_SINCE]
    inv_w = qf[Q.QF_INV_WIDTH]
    pend_slot = np.empty(PENDING, dtype=np.int64)
    pend_row = np.empty(PENDING, dtype=np.int64)
    npend = 0
    pend_cur = cur
    pf_cur = cur - 1  # the bucket whose successor's records were last prefetched
    overflow = False  # a flush found the spill list full
    sp_bucket = -1  # the bucket whose spill entries are at the spill's front (-1: none yet)
    nsp_cur = 0  # how many
    sp_later = -np.inf  # no other spill entry is due before this bucket (-inf: not known)
    full = False  # an event's reschedule found it full

    status = ST_BUDGET
    for _ in range(budget):
        if ncoll >= clock_next:
            if clock_left == 0:
                status = ST_CLOCK
                break
            samples[_u(clock_taken), CK_N] = ncoll
            samples[_u(clock_taken), CK_LN_T] = ln_temperature(sumv2, n, k_exp)
            samples[_u(clock_taken), CK_LN_TIME] = ln_time(absolute_time(ef[E_ORIGIN_HI], ef[E_ORIGIN_LO], t_now), k_exp)
            samples[_u(clock_taken), CK_NZERO] = nzero
            clock_taken += 1
            clock_left -= 1
            clock_next += clock_step
        if ncoll >= n_target:
            status = ST_TARGET
            break
        if sumv2 < renorm_below:
            status = ST_RENORM
            break
        if nfinite == 0 or ev_since + bk_since >= check_period:
            status = _ST_QUEUE
            break
        if ncold + 2 > cold_cap:
            status = ST_COLD_FULL  # an event gives at most two grains a row
            break

        # -- pop: the earliest live entry of the current bucket (and spill)
        s = -1
        tb = np.inf
        while True:
            if npend > 0 and cur > pend_cur:
                before = nspill
                nspill, overflow = _flush(npend, pend_slot, pend_row, rows, spill, nspill)
                npend = 0
                if nspill != before:
                    sp_later = -np.inf  # entries of unknown buckets went to the spill
                if overflow:
                    break  # an entry of this bucket or a later one is lost: refill first
            if nspill > 0 and (sp_bucket != cur or SWEEP_AT_EVERY_POP):
                if cur >= sp_later or SWEEP_AT_EVERY_POP:
                    # once per bucket, from the earliest one a spill entry can
                    # be due in: drop the entries of slots whose time is now
                    # inf or beyond the year; the bucket's own go to the
                    # front, where each of its pops looks (not at the whole list)
                    w, nsp_cur, sp_later = Q.sweep_spill(rec, spill, nspill, cur, year_end, inv_w)
                    nentries -= nspill - w
                    nspill = w
                else:
                    nsp_cur = 0  # none is due in this bucket
                sp_bucket = cur
            r = cur & mask
            k = rowsf[_u(r * ROW + 0)]
            if prefetch and cur != pf_cur:
                pf_cur = cur
                # ask now for the records the next bucket will read
                r1 = (cur + 1) & mask
                for j in range(1, rowsf[_u(r1 * ROW + 0)] + 1):
                    e = rowsf[_u(r1 * ROW + j)]
                    prefetch_row(rec, e)
                    # the event also reads its outer neighbours' records
                    prefetch_row(rec, max(e - 2, 0))
                    prefetch_row(rec, min(e + 1, last))
            w = 1
            lim = float(cur + 1)
            for j in range(1, k + 1):
                e = rowsf[_u(r * ROW + j)]
                te = recf[_u(e * REC_NCOL + T)]
                # live: the slot's time still falls into this bucket, i.e.
                # floor(te / width) <= cur (inf is never live).  Compact over
                # the stale entries and keep the earliest (time, slot) of all,
                # without branches (which entry is live, or the earliest, is
                # unpredictable): the store also where it changes nothing.  A
                # live time is below every stale one (the bucket's end lies
                # between), so the earliest is live if any entry is.
                rowsf[_u(r * ROW + w)] = e
                w += int(te * inv_w < lim)
                better = (te < tb) | ((te == tb) & (e < s))
                s ^= (s ^ e) & -int(better)
                tb = min(tb, te)
            if s >= 0 and not (tb * inv_w < lim):
                s = -1  # every entry was stale
                tb = np.inf
            rowsf[_u(r * ROW + 0)] = w - 1
            nentries -= k + 1 - w
            if nsp_cur > 0:
                # the spill's entries of this bucket (see the sweep above); one
                # whose slot has left the bucket goes (the move made a new
                # entry, unless the time is inf or beyond the year), or a
                # collapse's bursts would pile them up here
                w = 0
                for j in range(nsp_cur):
                    e = spill[_u(j)]
                    te = recf[_u(e * REC_NCOL + T)]
                    if Q.bucket(te, cur, inv_w) == cur:
                        spill[_u(w)] = e
                        w += 1
                        if te < tb or (te == tb and e < s):
                            s = e
                            tb = te
                gone = nsp_cur - w
                if gone > 0:
                    # the last entries of the rest fill the gap
                    for j in range(min(gone, nspill - nsp_cur)):
                        spill[_u(w + j)] = spill[_u(nspill - 1 - j)]
                    nspill -= gone
                    nentries -= gone
                    nsp_cur = w
            if s >= 0:
                break
            cur += 1
            bk_since += 1
            if cur >= year_end:
                break
            if nentries == nspill:  # the rows are empty: the spill decides whether the year is
                if nspill > 0:
                    w, nsp_cur, sp_later = Q.sweep_spill(rec, spill, nspill, cur, year_end, inv_w)
                    nentries -= nspill - w
                    nspill = w
                    sp_bucket = cur
                if nentries == 0:
                    break
        if overflow:
            status = _ST_REFILL
            break
        if s < 0:
            status = _ST_QUEUE
            break
        t = recf[_u(s * REC_NCOL + T)]
        if t > t_stop:
            t_now = max(t_now, t_stop)
            status = ST_TIME
            break
        ev_since += 1
        t_now = t
        merged = False

        # -- the event
        if (not ring) and (s == 0 or s == n):
            # an end grain hits its wall; its other slot is the neighbour
            # pair (or, for a single grain, the other wall)
            a = 0 if s == 0 else n - 1
            b = a
            vi = recf[_u(a * REC_NCOL + V)]
            li = _low_at(_u(a), vi, xref, cold)
            g = -vi if s == 0 else vi  # closing speed (for the zero-time record)
            tl_a = recf[_u(a * REC_NCOL + TL)]
            tl_b = tl_a
            n_upd = 2
            # the walls are the record ``last`` of zero velocity (see _left)
            u1 = 1 if s == 0 else n - 1
            u2 = u1
            lu1 = u1 - 1 if u1 > 0 else last
            # the gap on the grain's other side moves on to t with the old
            # velocity; the wall's own gap is used up
            g1 = _closing_speed(_u(lu1), _u(u1), n, rec, xref, cold)
            recf[_u(u1 * REC_NCOL + H)] -= g1 * (t - max(recf[_u(lu1 * REC_NCOL + TL)], recf[_u(u1 * REC_NCOL + TL)]))
        else:
            if s == 0:
                a = n - 1  # across the seam
                b = 0
            else:
                a = s - 1
                b = s
            va = recf[_u(a * REC_NCOL + V)]
            vb = recf[_u(b * REC_NCOL + V)]
            tl_a = recf[_u(a * REC_NCOL + TL)]
            tl_b = recf[_u(b * REC_NCOL + TL)]
            g = va - vb
            # a tight pair (inside a cluster moving as one): its closing speed
            # and its neighbours' are those of the double-double velocities;
            # va - vb is exact and the low parts resolve what the common
            # speed's round-off would hide.  Elsewhere the low parts are far
            # below the speeds that matter and are left out (and cleared)
            tight = abs(g) <= TIGHT * abs(va + vb)
            n_upd = 3
            u1 = a  # the pair (a-1, a)
            u2 = b + 1  # the pair (b, b+1); with walls u2 = n is the wall record
            if ring and u2 == n:
                u2 = 0
            lu1 = a - 1 if a > 0 else last
            # the outer gaps move on to t with the old velocities (all loads
            # first: the stores may alias them); with two grains on a ring
            # both outer slots are one and the same
            v1 = recf[_u(lu1 * REC_NCOL + V)]
            t1 = recf[_u(lu1 * REC_NCOL + TL)]
            v2 = recf[_u(u2 * REC_NCOL + V)]
            t2 = recf[_u(u2 * REC_NCOL + TL)]
            g1 = v1 - va
            g2 = vb - v2
            la = 0.0
            lb = 0.0
            l1 = 0.0
            l2 = 0.0
            if tight:
                la = _low_at(_u(a), va, xref, cold)
                lb = _low_at(_u(b), vb, xref, cold)
                l1 = _low_at(_u(lu1), v1, xref, cold) if lu1 < n else 0.0
                l2 = _low_at(_u(u2), v2, xref, cold) if u2 < n else 0.0
                g += la - lb
                g1 += l1 - la
                g2 += lb - l2
            h1 = recf[_u(u1 * REC_NCOL + H)] - g1 * (t - max(t1, tl_a))
            h2 = recf[_u(u2 * REC_NCOL + H)] - g2 * (t - max(tl_b, t2))
            recf[_u(u1 * REC_NCOL + H)] = h1
            if u2 != u1:
                recf[_u(u2 * REC_NCOL + H)] = h2
        recf[_u(s * REC_NCOL + H)] = 0.0  # the event's own gap is used up

        if n_upd == 2:
            elastic = False
            if reg == REG_TC:
                elastic = t - tcoll[_u(a)] < tc_int
                tcoll[_u(a)] = t
                if elastic:
                    ntc += 1
            elif reg == REG_CUTOFF:
                elastic = abs(vi) < delta_int
                if elastic:
                    ncut += 1
            recf[_u(a * REC_NCOL + TL)] = t
            nv, nl, dl = _bounce(vi, li, elastic, wall_alpha)
            recf[_u(a * REC_NCOL + V)] = nv
            ncold = _set_low(_u(a), nl, nv, ncold, xref, cold)
            loss += dl
            sumv2 += nv * nv - vi * vi
            nwall += 1
            # the other slot's new closing speed, for its new time
            gn1 = _closing_speed(_u(lu1), _u(u1), n, rec, xref, cold)
            gn2 = gn1
        else:
            recf[_u(a * REC_NCOL + TL)] = t
            recf[_u(b * REC_NCOL + TL)] = t
            elastic = False
            if reg == REG_TC:
                elastic = (t - tcoll[_u(a)] < tc_int) or (t - tcoll[_u(b)] < tc_int)
                tcoll[_u(a)] = t
                tcoll[_u(b)] = t
                if elastic:
                    ntc += 1
            elif reg == REG_CUTOFF:
                elastic = g < delta_int
                if elastic:
                    ncut += 1
            elastic = elastic or alpha == 1.0
            if elastic:
                # equal masses exchange velocities: exact, no round-off
                recf[_u(a * REC_NCOL + V)] = vb
                recf[_u(b * REC_NCOL + V)] = va
                if tight:  # the low parts go with them (else they lapse)
                    ncold = _set_low(_u(a), lb, vb, ncold, xref, cold)
                    ncold = _set_low(_u(b), la, va, ncold, xref, cold)
            else:
                # c -/+ alpha*g/2 around the pair's mean c: for a tight pair
                # (a cluster moving as one) in double-double; otherwise in
                # double, where c -/+ hh rounds monotonically (the pair
                # recedes) and the rounding, far below alpha*g, is dropped
                if tight:
                    nva, nla, nvb, nlb = _collide_tight(va, la, vb, lb, g, alpha)
                    # the relative speed fell below the resolution of the
                    # pair's double velocities (the low parts may still tell
                    # them apart): the sign of a collapse (a pair that is not
                    # tight recedes at far more than that)
                    merged = nva == nvb
                    if merged:
                        es[E_NMERGE] += 1
                    ncold = _set_low(_u(a), nla, nva, ncold, xref, cold)
                    ncold = _set_low(_u(b), nlb, nvb, ncold, xref, cold)
                else:
                    # the grains' low parts lapse with the new velocities
                    c = 0.5 * (va + vb)
                    hh = 0.5 * alpha * g
                    nva = c - hh
                    nvb = c + hh
                recf[_u(a * REC_NCOL + V)] = nva
                recf[_u(b * REC_NCOL + V)] = nvb
                sumv2 += (nva * nva + nvb * nvb) - (va * va + vb * vb)
                loss += loss_coef * g * g
            r_acc += g * g * n / sumv2
            r_count += 1
            ncoll += 1
            # the outer slots' new closing speeds, for their new times (with
            # two grains on a ring the outer slot is the pair itself)
            nva = recf[_u(a * REC_NCOL + V)]
            nvb = recf[_u(b * REC_NCOL + V)]
            gn1 = (nvb if lu1 == b else v1) - nva
            gn2 = nvb - (nva if u2 == a else v2)
            if tight:
                nla = _low_at(_u(a), nva, xref, cold)
                nlb = _low_at(_u(b), nvb, xref, cold)
                gn1 += (nlb if lu1 == b else l1) - nla
                gn2 += nlb - (nla if u2 == a else l2)

        stop = False
        # -- inelastic collapse (infinitely many collisions in finite time)
        # shows up in floating point as grains that collide without the clock
        # advancing while their relative speeds shrink without end.  A
        # zero-time collision is a collapse if its pair merges (its
        # velocities become equal doubles; or its run's closing speed shrank
        # by COLLAPSE_DECAY, and the pair was merged for that) or if the run
        # is ``zmax`` long.  A merge after a flight is not a collapse.  The
        # onset is where the zero-time run of the detecting grains began.
        if t - max(tl_a, tl_b) <= UNRESOLVED * t:
            # a zero-time collision: the clock advanced by at most about one
            # ulp since a grain's last event (a step of one ulp is not
            # resolved either: at the clock's resolution the collisions of a
            # collapse may creep on by one ulp each)
            nzero += 1
            if collapsed:
                nzero_after += 1
            ra, ncold = _row(_u(a), ncold, xref)
            rb, ncold = _row(_u(b), ncold, xref)
            zg = _run_speed(g, cold[_u(ra), C_ZLAST], tl_a, cold[_u(ra), C_ZG], cold[_u(rb), C_ZLAST], tl_b, cold[_u(rb), C_ZG])
            if g < COLLAPSE_DECAY * zg and not elastic:
                # the run's closing speed shrank by COLLAPSE_DECAY: the pair
                # (or the grain and its wall) merges, as the exact dynamics
                # does at the collapse time; the collision is done again so
                if not merged:
                    es[E_NMERGE] += 1
                merged = True
                if n_upd == 2:
                    recf[_u(a * REC_NCOL + V)] = 0.0
                    cold[_u(ra), C_VL] = 0.0
                    cold[_u(ra), C_VHI] = 0.0
                    loss += nv * nv
                    sumv2 -= nv * nv
                    # the other slot's closing speed with the grain at rest
                    gn1 = _closing_speed(_u(lu1), _u(u1), n, rec, xref, cold)
                    gn2 = gn1
                else:
                    m = _merged_velocity(va, la, vb, lb, zg)
                    recf[_u(a * REC_NCOL + V)] = m
                    recf[_u(b * REC_NCOL + V)] = m
                    cold[_u(ra), C_VL] = 0.0
                    cold[_u(ra), C_VHI] = m
                    cold[_u(rb), C_VL] = 0.0
                    cold[_u(rb), C_VHI] = m
                    loss += (0.5 - loss_coef) * g * g
                    sumv2 += 2.0 * m * m - (nva * nva + nvb * nvb)
                    # the outer slots' closing speeds with the merged velocity
                    gn1 = ((m if lu1 == b else v1) - m) + (0.0 if lu1 == b else l1)
                    gn2 = (m - (m if u2 == a else v2)) - (0.0 if u2 == a else l2)
            run_a = 0.0
            start = float(ncoll)
            if cold[_u(ra), C_ZLAST] == tl_a:
                run_a = cold[_u(ra), C_ZRUN]
                start = min(start, cold[_u(ra), C_ZSTART])
            run_b = 0.0
            if cold[_u(rb), C_ZLAST] == tl_b:
                run_b = cold[_u(rb), C_ZRUN]
                start = min(start, cold[_u(rb), C_ZSTART])
            z = max(run_a, run_b) + 1.0
            cold[_u(ra), C_ZRUN] = z
            cold[_u(ra), C_ZSTART] = start
            cold[_u(ra), C_ZLAST] = t
            cold[_u(ra), C_ZG] = zg
            cold[_u(rb), C_ZRUN] = z
            cold[_u(rb), C_ZSTART] = start
            cold[_u(rb), C_ZLAST] = t
            cold[_u(rb), C_ZG] = zg
            if cold[_u(ra), C_ZFIRST] < 0.0:
                cold[_u(ra), C_ZFIRST] = float(ncoll)
                cold[_u(ra), C_ZFIRST_T] = t
            if cold[_u(rb), C_ZFIRST] < 0.0:
                cold[_u(rb), C_ZFIRST] = float(ncoll)
                cold[_u(rb), C_ZFIRST_T] = t
            if (merged or z >= zmax) and not collapsed:
                collapsed = 1
                es[E_COLLAPSE_N] = np.int64(start)
                es[E_COLLAPSE_GRAIN] = a
                ef[E_COLLAPSE_T] = t
                status = ST_COLLAPSE
                stop = True  # after the reschedule
        # -- reschedule: the event's own slot has no event now (the grains
        # recede), its neighbouring slots get new times
        full = False
        # the event's own slot: its time was t (finite), and inf is in no bucket
        recf[_u(s * REC_NCOL + T)] = np.inf
        nfinite -= 1
        for k in range(1, n_upd):
            u = u1 if k == 1 else u2
            # one of the slot's grains was just updated: its gap is at t
            tn = gap_time(t, recf[_u(u * REC_NCOL + H)], gn1 if k == 1 else gn2)
            old = recf[_u(u * REC_NCOL + T)]
            if tn == old:
                continue
            recf[_u(u * REC_NCOL + T)] = tn
            nfinite += int(tn != np.inf) - int(old != np.inf)
            # (the bucket of inf is inf: beyond every year, and never an old entry's)
            fb = Q.bucket(tn, cur, inv_w)
            if fb >= year_end:
                continue  # beyond this year (or none): the year-end sweep finds it
            xo = old * inv_w
            if (xo < fb + 1.0) & ((xo >= fb) | (fb == cur)):
                # the old entry, in the same bucket, stays live (bucket(old)
                # == fb, told by comparisons instead of a rounding)
                continue
            rr = np.int64(fb) & mask
            if prefetch and fb > cur and npend < PENDING:
                prefetch_row(rows, rr)
                pend_slot[npend] = u
                pend_row[npend] = rr
                npend += 1
                pend_cur = cur
                nentries += 1
                continue
            kk = rowsf[_u(rr * ROW + 0)]
            if kk < Q.ROW - 1:
                rowsf[_u(rr * ROW + kk + 1)] = u
                rowsf[_u(rr * ROW + 0)] = kk + 1
                nentries += 1
            elif nspill < spill_cap:
                spill[_u(nspill)] = u
                if fb == cur and sp_bucket == cur:  # among the bucket's own, at the front
                    spill[_u(nspill)] = spill[_u(nsp_cur)]
                    spill[_u(nsp_cur)] = u
                    nsp_cur += 1
                else:
                    sp_later = min(sp_later, fb)
                nspill += 1
                nentries += 1
            else:
                full = True  # only stale or duplicate entries fill it: refill

        if stop:
            break
        if full:  # (a flush that lost an entry has already stopped the pop)
            status = _ST_REFILL
            break

    if npend > 0:
        nspill, lost = _flush(npend, pend_slot, pend_row, rows, spill, nspill)
        overflow = overflow or lost
    if (overflow or full) and status != _ST_REFILL:
        # an entry was lost on an exit that does not refill (a stop at a
        # collapse, the time limit): the queue stays complete whatever the status
        qs[Q.Q_NSPILL] = nspill
        qs[Q.Q_CUR] = cur
        qs[Q.Q_YEAR_END] = year_end
        Q.refill(rec, rows, spill, qs, qf)
        year_end = qs[Q.Q_YEAR_END]
        nspill = qs[Q.Q_NSPILL]
        nentries = qs[Q.Q_NENTRIES]
        nfinite = qs[Q.Q_NFINITE]
    ef[E_T_NOW] = t_now
    ef[E_SUMV2] = sumv2
    ef[E_LOSS] = loss
    ef[E_R_ACC] = r_acc
    es[E_NCOLL] = ncoll
    es[E_NWALL] = nwall
    es[E_NZERO] = nzero
    es[E_NTC] = ntc
    es[E_NCUT] = ncut
    es[E_COLLAPSED] = collapsed
    es[E_NZERO_AFTER] = nzero_after
    es[E_R_COUNT] = r_count
    es[E_NCOLD] = ncold
    es[E_CLOCK_NEXT] = clock_next
    es[E_CLOCK_LEFT] = clock_left
    es[E_CLOCK_TAKEN] = clock_taken
    qs[Q.Q_CUR] = cur
    qs[Q.Q_YEAR_END] = year_end
    qs[Q.Q_NSPILL] = nspill
    qs[Q.Q_NENTRIES] = nentries
    qs[Q.Q_NFINITE] = nfinite
    qs[Q.Q_EV_SINCE] = ev_since
    qs[Q.Q_BK_SINCE] = bk_since
    return status


@jit
def shift_velocities(u, t, rec, xref, cold, pk):
    """Subtract ``u`` from every velocity, keeping every gap at time ``t``.

    Closing speeds do not change in exact arithmetic; their round-off
    change is taken out of the gaps, which stay anchored at their last
    update, so the last-event times (and with them the zero-time
    bookkeeping) stay as they are.  A velocity with a low part is shifted
    in double-double (the low part stays valid); one without keeps none.
    """
    ring = pk[P_BOUNDARY] == RING
    n = rec.shape[0] if ring else rec.shape[0] - 1
    last = rec.shape[0] - 1
    for s in range(rec.shape[0]):
        lg = _left(s, last)
        vl = rec[lg, V]
        vr = rec[s, V]
        ll = _low_of(lg, rec, xref, cold)
        lr = _low_of(s, rec, xref, cold)
        vl2, ll2 = (_dd_add(vl, ll, -u) if ll != 0.0 else (vl - u, 0.0)) if lg < n else (vl, ll)  # the wall record does not move
        vr2, lr2 = (_dd_add(vr, lr, -u) if lr != 0.0 else (vr - u, 0.0)) if s < n else (vr, lr)
        dg = ((vl2 - vr2) + (ll2 - lr2)) - ((vl - vr) + (ll - lr))
        if dg != 0.0:
            rec[s, H] += dg * (t - max(rec[lg, TL], rec[s, TL]))
    for i in range(n):
        li = _low_of(i, rec, xref, cold)
        if li != 0.0:  # the grain owns a row
            nv, nl = _dd_add(rec[i, V], li, -u)
            rec[i, V] = nv
            cold[xref[i], C_VL] = nl
            cold[xref[i], C_VHI] = nv
        else:
            rec[i, V] = rec[i, V] - u


@jit
def renormalise(k, rec, tcoll, cold, qf, ef, es):
    """Scale velocities by ``2**k`` and the clock by ``2**-k``; exact, O(n).

    Every stored time (and the origin) and the bucket width are scaled with
    it, so bucket indices and all comparisons are unchanged.  Gaps are
    lengths: unchanged.  The caller sets t_c and delta again from their
    physical values (``layout.regularisation_scales``: scaled, they could
    under- or overflow on the way).
    """
    up = 2.0**k
    down = 2.0**-k
    for i in range(rec.shape[0]):
        rec[i, V] *= up
        rec[i, TL] *= down
        rec[i, T] *= down
    for i in range(tcoll.shape[0]):
        tcoll[i] *= down
    for i in range(1, es[E_NCOLD]):  # row 0 holds the defaults
        cold[i, C_ZLAST] *= down
        cold[i, C_ZFIRST_T] *= down
        cold[i, C_ZG] *= up
        cold[i, C_VL] *= up  # exact: the low parts stay tied to their V
        cold[i, C_VHI] *= up
    ef[E_T_NOW] *= down
    ef[E_ORIGIN_HI] *= down
    ef[E_ORIGIN_LO] *= down
    ef[E_SUMV2] *= up * up
    ef[E_LOSS] *= up * up
    ef[E_COLLAPSE_T] *= down
    ef[E_T_STOP] *= down
    qf[Q.QF_WIDTH] *= down
    qf[Q.QF_INV_WIDTH] *= up
    es[E_K] += k
