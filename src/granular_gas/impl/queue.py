"""Calendar (bucket) queue over the neighbour-pair event slots.

Every slot (a neighbour pair, or an end grain with its wall) has at most one
pending event, at time ``rec[s, T]`` (``inf`` for none); that array is the
truth and the queue only helps find its minimum.

Layout, chosen for cache lines rather than pointers:

* bucket ``b`` (absolute index ``floor(t / width)``) of the current "year"
  ``[cur, year_end)`` is the row ``rows[b & mask]``: one 64-byte line of
  int32, ``row[0]`` the count and ``row[1:]`` up to 15 slot numbers;
* entries are validated lazily: an entry is live if its slot's current time
  still falls into the row's bucket, so rescheduling never searches for the
  old entry, and rescheduling within a bucket costs nothing;
* a full row spills into one shared list; while it is non-empty the event
  loop sweeps it once per bucket (dropping the entries that cannot be due
  this year, the bucket's own moved to its front) and looks only at the
  front between sweeps (:func:`sweep_spill`);
* events beyond the year are not stored at all: when a year ends, one sweep
  over the slot times (O(slots), once per about ``slots`` events) brings in
  the next year's events.  The engine may move the clock's origin to "now"
  at that point (it then restarts the year from bucket 0, see
  :func:`restart_year`): times are relative, bucket indices small.

With a few events per bucket, a push, a pop and a reschedule are O(1) on
average and touch one or two random cache lines (Brown, Commun. ACM 31, 1220
(1988); Paul, J. Comput. Phys. 221, 615 (2007)).  The width is re-tuned from
the measured occupancy.  It is scaled exactly with the clock when velocities
are renormalised by a power of two, so bucket indices never change then.

Ties (equal times) pop in increasing slot order, so runs are deterministic.

The hot path (pop, push) is spelled out inside ``engine._events`` (numba
reference-counts arrays passed to inlined helpers); this module holds the
rare work: (re)building, re-tuning and starting a new year.  Its entry
points are compiled as real calls (``jit_call``): inlined, every call site
in ``engine.advance`` compiled a copy of its own (of ``refill`` seven, of the
width estimate's sort two), which made most of the compile time.  The arrays'
indices and their allocation are in :mod:`.layout`.
"""

import numpy as np

from .jit import jit, jit_call
from .layout import (
    QF_INV_WIDTH, QF_WIDTH, Q_BK_SINCE, Q_CUR, Q_EV_SINCE, Q_NENTRIES, Q_NFINITE, Q_NNAN, Q_NSPILL,
    Q_REBUILDS, Q_YEAR_END, ROW, SV_NONE, SV_OK, SV_YEAR, T,
)
from .observe import sorted_copy

# Re-tune the width when a bucket holds on average more than OCC_HIGH or
# fewer than OCC_LOW events; aim for OCC_TARGET.  The check period is a
# multiple of the slot count, so rebuilds (O(slots)) cost O(1) per event.
OCC_TARGET = 3.0
OCC_HIGH = 3.0 * OCC_TARGET
OCC_LOW = 0.3 * OCC_TARGET
# Prefetch the next bucket's records only where they would miss the cache.
PREFETCH_ABOVE_SLOTS = 1 << 16
MAX_RETUNE = 64.0
# estimate_width looks at about this many slots.
WIDTH_SAMPLE = 1 << 16
# The width never falls below t_now * MIN_WIDTH_REL, so that bucket indices
# stay far inside the int64 range, nor below MIN_WIDTH, so that 1/width is
# finite: in an inelastic collapse the gaps, and the event times with them,
# shrink to the bottom of the double range (a subnormal width has an infinite
# inverse, which puts every event into bucket inf: the queue finds none).
MIN_WIDTH_REL = 2.0**-50
MIN_WIDTH = 2.0**-1020
# The year's sweep goes through the slots in blocks of this many (see _push_due).
SWEEP_BLOCK = 256


@jit_call
def bucket(t, cur, inv_width):
    """Absolute bucket of time ``t`` as a float (never before ``cur``)."""
    fb = np.floor(t * inv_width)
    if fb < cur:
        # round-off: an event is never earlier than now, so it is due now
        fb = float(cur)
    return fb


@jit
def _push(s, b, rows, spill, qs):
    """Add an entry for slot ``s`` to bucket ``b`` (of this year)."""
    r = b & (rows.shape[0] - 1)
    k = rows[r, 0]
    if k < ROW - 1:
        rows[r, k + 1] = s
        rows[r, 0] = k + 1
    else:
        ns = qs[Q_NSPILL]
        spill[ns] = s
        qs[Q_NSPILL] = ns + 1
    qs[Q_NENTRIES] += 1


@jit
def _push_due(rec, rows, spill, qs, cur, inv_w, lo, hi):
    """Push every slot whose bucket lies in ``[lo, hi)``, in slot order;
    ``(nan times, finite times, whether the spill list filled first)``.

    Two passes per block of ``SWEEP_BLOCK`` slots: one without branches
    collects the slots to push (whether a slot has an event, and whether it
    falls into the range, are coin tosses that a branch predictor loses at
    every other slot; inf and nan fall into no range), one pushes them.
    """
    ns = rec.shape[0]
    nnan = 0
    nfinite = 0
    found = np.empty(SWEEP_BLOCK, dtype=np.int64)
    for start in range(0, ns, SWEEP_BLOCK):
        nf = 0
        for s in range(start, min(start + SWEEP_BLOCK, ns)):
            t = rec[s, T]
            nnan += int(t != t)
            nfinite += int(t < np.inf)  # (nan < inf is false)
            fb = bucket(t, cur, inv_w)
            found[nf] = s
            nf += int((fb >= lo) & (fb < hi))
        for j in range(nf):
            s = found[j]
            if qs[Q_NSPILL] >= spill.shape[0]:
                return nnan, nfinite, True
            _push(s, np.int64(bucket(rec[s, T], cur, inv_w)), rows, spill, qs)
    return nnan, nfinite, False


@jit_call
def sweep_spill(rec, spill, nspill, cur, year_end, inv_w):
    """Drop the spill entries whose slot's time is inf or beyond the year, and
    move those of bucket ``cur`` to the front; ``(entries kept, of them in cur,
    earliest bucket of the others)`` (inf: none).

    The event loop sweeps once per bucket, not at every pop, and only from
    the earliest bucket an entry can be due in (a slot whose time moves to
    another bucket gets a new entry there): between sweeps it looks only at
    the front.  It sweeps before every decision that counts the entries
    (whether the queue is empty, and on leaving), so that every count it
    acts on is the one a sweep at every pop would give.
    """
    w = 0
    front = 0
    later = np.inf
    for j in range(nspill):
        e = spill[j]
        t = rec[e, T]
        if t == np.inf:
            continue
        fb = bucket(t, cur, inv_w)
        if fb >= year_end:
            continue  # beyond the year: the year-end sweep finds it
        spill[w] = e
        if fb == cur:
            spill[w] = spill[front]
            spill[front] = e
            front += 1
        else:
            later = min(later, fb)
        w += 1
    return w, front, later


@jit_call
def refill(rec, rows, spill, qs, qf):
    """Empty the queue and refill this year from the slot times; O(slots + buckets)."""
    m = rows.shape[0]
    for r in range(m):
        rows[r, 0] = 0
    qs[Q_NSPILL] = 0
    qs[Q_NENTRIES] = 0
    cur = qs[Q_CUR]
    qs[Q_YEAR_END] = cur + m
    # (the spill list holds every slot: it cannot fill here)
    nnan, nfinite, _ = _push_due(rec, rows, spill, qs, cur, qf[QF_INV_WIDTH], cur, cur + m)
    qs[Q_NFINITE] = nfinite
    qs[Q_NNAN] = nnan  # never due: the engine stops on them


@jit
def _rebuild(width, t_now, rec, rows, spill, qs, qf):
    """Refill the queue with a new bucket ``width``, the year starting at ``t_now``."""
    qs[Q_EV_SINCE] = 0
    qs[Q_BK_SINCE] = 0
    qf[QF_WIDTH] = width
    qf[QF_INV_WIDTH] = 1.0 / width
    qs[Q_CUR] = np.int64(np.floor(t_now / width))
    refill(rec, rows, spill, qs, qf)


@jit
def _clamp_width(width, t_now):
    lo = max(t_now * MIN_WIDTH_REL, MIN_WIDTH)
    if not (width > lo):
        width = lo  # also for a nan width
    return width


@jit
def estimate_width(t_now, rec):
    """A width that puts about one of the earliest pending events in each bucket.

    From every ``stride``-th slot, at most ``WIDTH_SAMPLE`` of them (all
    below that), or from every ``stride``-th pending event if that sample
    holds too few: no copy of every time, which at n = 10^7 would double the
    run's memory for a moment.  The re-tuning corrects the estimate anyway.
    """
    ns = rec.shape[0]
    stride = max(1, ns // WIDTH_SAMPLE)
    ahead = np.empty((ns + stride - 1) // stride)
    m = 0
    for s in range(0, ns, stride):
        t = rec[s, T]
        if np.isfinite(t):
            ahead[m] = t - t_now
            m += 1
    if m < 64 and stride > 1:
        # few pending events, so few in the sample (maybe none): take every
        # stride-th of the pending ones instead, found by counting them first
        nfin = 0
        for s in range(ns):
            if np.isfinite(rec[s, T]):
                nfin += 1
        stride = max(1, nfin // WIDTH_SAMPLE)
        ahead = np.empty(max(1, (nfin + stride - 1) // stride))
        m = 0
        j = 0
        for s in range(ns):
            t = rec[s, T]
            if np.isfinite(t):
                if j % stride == 0:
                    ahead[m] = t - t_now
                    m += 1
                j += 1
    if m == 0:
        return _clamp_width(1.0, t_now)
    ahead = sorted_copy(ahead[:m])
    k = max(1, m // 8)
    # the k-th earliest of the sample is about the (k * stride)-th of all
    w = OCC_TARGET * ahead[k - 1] / (k * stride)
    if not (w > 0.0):
        # the earliest events are all due now (for example overlapping grains)
        w = ahead[-1] / (m * stride)
    return _clamp_width(w, t_now)


@jit_call
def rebuild(t_now, rec, rows, spill, qs, qf):
    """(Re)build the queue with a width estimated from the pending events."""
    qs[Q_REBUILDS] += 1
    _rebuild(estimate_width(t_now, rec), t_now, rec, rows, spill, qs, qf)


@jit_call
def restart_year(t_now, rec, rows, spill, qs, qf):
    """Start a year at the bucket of ``t_now`` after every stored time has moved.

    The engine calls it after moving the clock's origin: all bucket indices
    change, so the year is refilled from the slot times; O(slots + buckets).
    """
    qs[Q_CUR] = np.int64(np.floor(t_now * qf[QF_INV_WIDTH]))
    refill(rec, rows, spill, qs, qf)
    if qs[Q_NENTRIES] == 0 and qs[Q_NFINITE] > 0:
        rebuild(t_now, rec, rows, spill, qs, qf)


@jit_call
def new_year(t_now, rec, rows, spill, qs, qf):
    """Start the next year: sweep the slot times for its events."""
    m = rows.shape[0]
    old_end = qs[Q_YEAR_END]
    cur = qs[Q_CUR]
    new_end = cur + m
    qs[Q_YEAR_END] = new_end
    nnan, _, full = _push_due(rec, rows, spill, qs, cur, qf[QF_INV_WIDTH], old_end, new_end)
    if full:
        refill(rec, rows, spill, qs, qf)
        return
    qs[Q_NNAN] = nnan
    if qs[Q_NENTRIES] == 0 and qs[Q_NFINITE] > 0:
        # every pending event lies beyond the new year as well: rather than
        # stepping over (possibly very many) empty years, re-tune the width
        rebuild(t_now, rec, rows, spill, qs, qf)


@jit
def _retune(t_now, rec, rows, spill, qs, qf):
    """Re-tune the width from the occupancy measured since the last check."""
    ev = qs[Q_EV_SINCE]
    bk = qs[Q_BK_SINCE]
    qs[Q_EV_SINCE] = 0
    qs[Q_BK_SINCE] = 0
    occ = ev / max(bk, 1)
    if OCC_LOW <= occ <= OCC_HIGH:
        return
    factor = OCC_TARGET / occ if occ > 0.0 else MAX_RETUNE
    factor = min(max(factor, 1.0 / MAX_RETUNE), MAX_RETUNE)
    width = _clamp_width(qf[QF_WIDTH] * factor, t_now)
    if width == qf[QF_WIDTH]:
        # events at one instant (inelastic collapse) share a bucket whatever
        # the width: nothing to gain
        return
    qs[Q_REBUILDS] += 1
    _rebuild(width, t_now, rec, rows, spill, qs, qf)


@jit_call
def service(t_now, check_period, rec, rows, spill, qs, qf):
    """The rare queue work the event loop leaves: re-tune, or tell that a year is over.

    Returns ``SV_NONE`` if no event is pending at all, ``SV_YEAR`` if the
    caller must start the next year, else ``SV_OK``.
    """
    if qs[Q_EV_SINCE] + qs[Q_BK_SINCE] >= check_period:
        _retune(t_now, rec, rows, spill, qs, qf)
        return SV_OK if qs[Q_NFINITE] > 0 else SV_NONE
    if qs[Q_NFINITE] == 0:
        return SV_NONE
    if qs[Q_CUR] >= qs[Q_YEAR_END] or qs[Q_NENTRIES] == 0:
        return SV_YEAR
    return SV_OK
