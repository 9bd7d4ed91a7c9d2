"""The kernel's memory layout: every array index and code, and the arrays of a run.

The kernels (``engine.py``, ``queue.py``) take plain arrays; this module
says what each column and element of them holds, and :func:`allocate` builds
them from a run's parameters and initial state.  The kernels, the driver and
the tests import these names from here, so an index has one definition and
no user writes a bare number.  See ``engine.py`` for the meaning of the
state (gaps, the relative clock, the renormalised velocities) and
``queue.py`` for the calendar queue.  The kernels' own tuning constants
(occupancy targets, when the clock's origin moves) stay with the kernels.

numba freezes these module constants into the compiled kernels.
"""

import math
from typing import NamedTuple

import numpy as np

from .observe import sum_squares

# -- the slot/grain record ``rec`` (one 32-byte row per slot) -----------------
H = 0  # gap of the slot at the later of its grains' last events
V = 1  # velocity of the grain (internal units)
TL = 2  # internal time of the grain's last event
T = 3  # next event time of this slot (inf: none)
REC_NCOL = 4
# -- the sparse per-grain ``cold`` record: grain i's row is xref[i] (0: none yet) --
C_ZRUN = 0  # length of the current run of zero-time events
C_ZSTART = 1  # N when that run began
C_ZLAST = 2  # internal time of the grain's last zero-time event
C_ZFIRST = 3  # N at the grain's first zero-time event (-1: none yet)
C_ZFIRST_T = 4  # internal time of that event
C_ZG = 5  # closing speed (internal units) at the start of the current zero-time run
C_VL = 6  # low part of the grain's velocity: it is V + VL (a double-double) ...
C_VHI = 7  # ... while V still equals this, the V it was set with (else VL is 0)
C_NCOL = 8
# Every row starts as (and row 0 always is) the state of a grain without
# zero-time events or a low part.
COLD_DEFAULT = (0.0, 0.0, -math.inf, -1.0, 0.0, 0.0, 0.0, 0.0)
COLD_ROWS_FIRST = 256  # rows of a new run's cold record (it grows by doubling)

# boundary
WALLS = 0
RING = 1
# regularisation
REG_NONE = 0
REG_TC = 1  # Luding & McNamara (1998): elastic if either grain collided < t_c ago
REG_CUTOFF = 2  # Ben-Naim et al. (1999): elastic if |relative velocity| < delta
REGULARIZATION_CODES = {"none": REG_NONE, "tc": REG_TC, "cutoff": REG_CUTOFF}

# -- float parameters ``pf`` (fixed for a run) -----------------------------------
P_ALPHA = 0
P_WALL_ALPHA = 1
P_LENGTH = 2
P_RENORM_BELOW = 3  # renormalise when the internal temperature falls below this
P_NFLOAT = 4
# -- integer parameters ``pk`` ------------------------------------------------------
P_BOUNDARY = 0
P_REG = 1
P_COLLAPSE_RUN = 2  # consecutive zero-time events of a grain that also mean collapse
P_CHECK_PERIOD = 3  # queue occupancy check period (events + buckets)
P_NINT = 4

# -- float state ``ef`` ---------------------------------------------------------------
E_T_NOW = 0  # internal clock, relative to the origin
E_SUMV2 = 1  # sum of v_int**2, kept incrementally
E_LOSS = 2  # sum of v_int**2 lost in collisions since the last renormalisation
E_TC = 3  # t_c in internal time units
E_DELTA = 4  # delta in internal velocity units
E_R_ACC = 5  # sum over collisions of g**2 / T_int (collision-averaged <g^2>/T)
E_COLLAPSE_T = 6  # internal time of the collapse onset (relative to the origin)
E_ORIGIN_HI = 7  # the clock's origin in internal units: the rounded sum ...
E_ORIGIN_LO = 8  # ... and its rounding error (a two-double sum)
E_T_STOP = 9  # stop time (internal, relative to the origin; inf: none), kept here so that chunking cannot change it
E_NFLOAT = 10
# -- integer state ``es`` ---------------------------------------------------------------
E_NCOLL = 0  # grain-grain collisions N (tau = 2N/n)
E_NWALL = 1  # wall collisions
E_NZERO = 2  # collisions that took zero (floating-point) time: the clock advanced by <= UNRESOLVED of itself
E_NTC = 3  # collisions made elastic by the TC model
E_NCUT = 4  # collisions made elastic by the velocity cutoff
E_K = 5  # renormalisation exponent: v_int = v * 2**K
E_COLLAPSED = 6  # 1 once a collapse has been detected
E_COLLAPSE_N = 7  # N at the collapse onset
E_COLLAPSE_GRAIN = 8  # the grain whose zero-time run revealed the collapse
E_R_COUNT = 9  # collisions counted into E_R_ACC
E_NZERO_AFTER = 10  # zero-time collisions after the collapse onset
E_SHIFTS = 11  # moves of the clock's origin
E_NMERGE = 12  # inelastic collisions after which the pair's velocities are equal
E_NCOLD = 13  # rows of ``cold`` in use (row 0, the defaults, included)
E_CLOCK_NEXT = 14  # N of the kernel's next clock sample (see the clock buffer below)
E_CLOCK_STEP = 15  # collisions between clock samples
E_CLOCK_LEFT = 16  # samples the buffer may still take in this call; at 0 a due sample stops the kernel (ST_CLOCK)
E_CLOCK_TAKEN = 17  # samples in the buffer
E_NINT = 18

# -- the clock samples the kernel takes itself, ``samples[j]`` ------------------------
# (for the driver's ClockSeries: at small n a sample every few hundred events,
# each a return to Python, would cost as much as the events)
CK_N = 0  # collisions N at the sample
CK_LN_T = 1  # ln T, physical units (as KernelState.ln_temperature)
CK_LN_TIME = 2  # ln t, physical time (as KernelState.ln_time)
CK_NZERO = 3  # zero-time collisions so far
CK_NCOL = 4
CLOCK_BUFFER = 256  # samples per kernel call at most

# -- status codes returned by engine.advance() --------------------------------------
ST_TARGET = 0  # N reached n_target
ST_BUDGET = 1  # this call's event budget is spent
ST_TIME = 2  # the next event lies beyond t_stop (the clock is set to t_stop)
ST_COLLAPSE = 3  # a collapse was just detected (the state is consistent)
ST_NO_EVENTS = 4  # no event will ever happen again
ST_RENORM = 5  # the temperature fell below P_RENORM_BELOW: call renormalise()
ST_NONFINITE = 6  # a velocity, gap or event time is not finite: the run cannot go on
ST_STUCK = 7  # the queue found no event repeatedly although some are pending (a bug)
_ST_QUEUE = 8  # internal: the queue needs a compiled call (see queue.service)
_ST_REFILL = 9  # internal: the queue's spill list is full (see queue.refill)
ST_COLD_FULL = 10  # the cold record may be too small for the next event: grow it (grow_cold) and go on
ST_CLOCK = 11  # a clock sample is due and the buffer may take no more: take it outside and go on

# -- the calendar queue (see queue.py) ------------------------------------------------
ROW = 16  # int32 per bucket row: a count and 15 entries, one cache line
# About one row per this many slots (the power of two nearest to
# slots / SLOTS_PER_BUCKET_ROW): with about three events per bucket, a year
# (all rows once) still spans a few events per slot, and the rows stay small
# enough to share the cache with the slot records (measured in bench/).
SLOTS_PER_BUCKET_ROW = 4
# int64 state ``qs``
Q_CUR = 0  # absolute index of the current bucket
Q_YEAR_END = 1  # first absolute bucket index beyond the current year
Q_NSPILL = 2  # entries in the spill list
Q_NENTRIES = 3  # entries (live or stale) in the rows and the spill
Q_NFINITE = 4  # slots with a pending event
Q_EV_SINCE = 5  # pops since the last occupancy check
Q_BK_SINCE = 6  # buckets stepped over since the last occupancy check
Q_REBUILDS = 7  # width re-tunes and rebuilds
Q_NNAN = 8  # slots whose time was nan at the last sweep (a non-finite state)
Q_NINT = 9
# float64 state ``qf``
QF_WIDTH = 0
QF_INV_WIDTH = 1
QF_NFLOAT = 2
# results of queue.service()
SV_NONE = 0  # no event is pending at all
SV_OK = 1  # the event loop can go on
SV_YEAR = 2  # the year is over: the caller starts the next (new_year or restart_year)


def allocate_queue(n_slots):
    """Rows, spill list and state of an empty queue for ``n_slots`` slots."""
    # the nearest power of two (rather than the next): at most 1.41 times
    # the rows wanted, not 2 (at n = 10^7: 13 bytes per grain, not 27)
    m = 16
    while m * SLOTS_PER_BUCKET_ROW * math.sqrt(2.0) < n_slots:
        m *= 2
    rows = np.zeros((m, ROW), dtype=np.int32)
    spill = np.zeros(n_slots + 64, dtype=np.int32)
    qs = np.zeros(Q_NINT, dtype=np.int64)
    qf = np.zeros(QF_NFLOAT)
    return rows, spill, qs, qf


class Arrays(NamedTuple):
    """Every array the kernels of one run work on (the arguments of ``engine.advance``)."""

    rec: np.ndarray  # (slots, REC_NCOL) float64
    tcoll: np.ndarray  # (grains,) float64 with the TC model, else (0,)
    xref: np.ndarray  # (grains,) int32: each grain's row of cold (0: none)
    cold: np.ndarray  # (rows, C_NCOL) float64, sparse (see grow_cold)
    rows: np.ndarray  # (buckets, ROW) int32
    spill: np.ndarray  # (slots + 64,) int32
    qs: np.ndarray  # (Q_NINT,) int64
    qf: np.ndarray  # (QF_NFLOAT,) float64
    ef: np.ndarray  # (E_NFLOAT,) float64
    es: np.ndarray  # (E_NINT,) int64
    pf: np.ndarray  # (P_NFLOAT,) float64
    pk: np.ndarray  # (P_NINT,) int64
    clock_samples: np.ndarray  # (CLOCK_BUFFER, CK_NCOL) float64


def slot_records(params, x, v):
    """The slot records ``rec`` of a run of ``params`` (a ``RunParameters``) from
    the initial state ``x``, ``v`` (sorted positions, velocities, physical
    units), and the exponent ``K`` of its internal units.

    Velocities are scaled by the power of two ``2**K`` that brings max|v| into
    [0.5, 1); no event is scheduled yet (every ``T`` is inf).  Built before
    the other arrays (:func:`allocate`), so that the caller can let ``x`` and
    ``v`` go first: at n = 10^7 they are 16 of a run's bytes per grain.
    """
    n = x.shape[0]
    ring = params.boundary == "periodic"
    vmax = float(np.max(np.abs(v))) if n else 0.0
    k0 = -math.frexp(vmax)[1] if vmax > 0 else 0
    n_slots = n if ring else n + 1
    rec = np.zeros((n_slots, REC_NCOL))
    # the state is the gaps (see engine.py); written in place, no temporaries
    if ring:
        np.subtract(x[1:], x[:-1], out=rec[1:n, H])
        rec[0, H] = x[0] + params.length - x[-1]
    elif n:
        rec[0, H] = x[0]
        np.subtract(x[1:], x[:-1], out=rec[1:n, H])
        rec[n, H] = params.length - x[-1]
        rec[n, TL] = -np.inf  # the wall record (see engine.py)
    np.ldexp(v, k0, out=rec[:n, V])
    rec[:, T] = np.inf
    return rec, k0


def allocate(params, rec, k0, renorm_below):
    """Every kernel array of a run of ``params`` around its slot records
    ``rec`` (from :func:`slot_records`, exponent ``k0``): the clock and
    ``t_c``, ``t_end``, ``delta`` in internal units, the queue empty.
    """
    ring = params.boundary == "periodic"
    n_slots = rec.shape[0]
    n = n_slots if ring else n_slots - 1
    tcoll = np.full(n if params.regularization == "tc" else 0, -np.inf)
    xref = np.zeros(n, dtype=np.int32)
    cold = grow_cold(np.empty((0, C_NCOL)), n)
    rows, spill, qs, qf = allocate_queue(n_slots)

    pf = np.zeros(P_NFLOAT)
    pf[P_ALPHA] = params.alpha
    pf[P_WALL_ALPHA] = params.wall_alpha
    pf[P_LENGTH] = params.length
    pf[P_RENORM_BELOW] = renorm_below
    pk = np.zeros(P_NINT, dtype=np.int64)
    pk[P_BOUNDARY] = RING if ring else WALLS
    pk[P_REG] = REGULARIZATION_CODES[params.regularization]
    pk[P_COLLAPSE_RUN] = params.collapse_run
    pk[P_CHECK_PERIOD] = max(4096, 2 * n_slots)

    ef = np.zeros(E_NFLOAT)
    es = np.zeros(E_NINT, dtype=np.int64)
    es[E_K] = k0
    es[E_NCOLD] = 1  # row 0: the defaults
    es[E_CLOCK_NEXT] = np.iinfo(np.int64).max  # no clock samples unless the caller asks for them
    with np.errstate(over="ignore", invalid="ignore"):  # a non-finite start ends the run at once
        ef[E_SUMV2] = sum_squares(rec[:n, V])
    ef[E_TC], ef[E_DELTA] = regularisation_scales(params, k0)
    # the stop time lives in the kernel's state (origin 0 now), moved and scaled with the clock
    ef[E_T_STOP] = math.ldexp(params.t_end, -k0) if params.t_end is not None else np.inf
    clock_samples = np.zeros((CLOCK_BUFFER, CK_NCOL))
    return Arrays(rec, tcoll, xref, cold, rows, spill, qs, qf, ef, es, pf, pk, clock_samples)


def regularisation_scales(params, k):
    """``(t_c, delta)`` of ``params`` in the internal units of exponent ``k`` (0 where unused).

    A delta beyond the float range in these units is inf (every collision is
    below it), as a t_c would be; one below it is 0 until the gas has cooled
    to it: the caller sets both again from the physical values at every
    renormalisation, so neither is lost to an underflow on the way.
    """
    return _ldexp(params.t_c, -k) if params.t_c else 0.0, _ldexp(params.delta, k) if params.delta else 0.0


def _ldexp(x, k):
    try:
        return math.ldexp(x, k)
    except OverflowError:
        return math.inf


def grow_cold(cold, n):
    """``cold`` with more rows (about twice, at most ``n + 3``: every grain's
    and the defaults', and the two the event loop keeps free), the new ones
    at their defaults; the first call, with no rows, gives ``COLD_ROWS_FIRST``."""
    rows = min(max(2 * cold.shape[0], COLD_ROWS_FIRST), n + 3)
    out = np.empty((rows, C_NCOL))
    out[: cold.shape[0]] = cold
    out[cold.shape[0]:] = COLD_DEFAULT
    return out
