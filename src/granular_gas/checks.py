"""Checks of single parameter values, and the limits they enforce.

The float range bounds what a run can represent (lengths, speeds, times,
collision counts); the memory model bounds n on this machine.  Every check
raises :class:`ParameterError` naming the parameter and the range it must
lie in, and why.  :class:`granular_gas.params.RunParameters` combines them.
"""

from __future__ import annotations

import functools
import math
import numbers
import os
import sys

import numpy as np

# -- the float range and what it allows -----------------------------------------
FLOAT_MAX = sys.float_info.max  # 1.8e308
FLOAT_MIN = sys.float_info.min  # 2.2e-308, the smallest normal float
# the engine's inputs are all kept a factor of 4 inside the float range, so
# that sums, differences and a ring's unwrapped positions cannot overflow
LENGTH_MAX = FLOAT_MAX / 4
# every draw of v in [-v_max, v_max] keeps full precision (v_max * 2^-53 normal)
V_MAX_MIN = FLOAT_MIN * 2.0**53
# the same for the mean gap L/n: gaps and collision times (in the engine's
# units, where speeds are about 1) 2^53 times shorter are still normal floats
# (at L/n = 2^-1022 the engine spins on subnormal times)
GAP_MIN = FLOAT_MIN * 2.0**53
# the histogram's bin edges span 2 r: kept a factor of 2 inside the float range
HISTOGRAM_RANGE_MAX = FLOAT_MAX / 4
# a Gaussian start is bounded by 10 standard deviations (P < 2e-23 per grain)
GAUSS_SIGMAS = 10.0
# tau = 2N/n is computed in floats: the collision count N stays exact below 2^53
COLLISIONS_MAX = 2.0**53
MAX_GRID_POINTS = 1_000_000
N_MAX = 2**31 - 2

# memory of one run (bench/bench_engine.py and /usr/bin/time: about 120 B per
# grain at n = 10^6, and 1.5 GB at n = 10^6 with 21 snapshots)
MEMORY_BASE = 200e6  # interpreter, numba, xarray
MEMORY_PER_GRAIN = 128.0
MEMORY_PER_GRAIN_SNAPSHOT = 56.0  # x, v, gap, and the copies made to describe and write them
MEMORY_ENV = "GRANULAR_GAS_MEMORY_LIMIT"


class ParameterError(ValueError):
    """A run parameter is outside its allowed range (the message says which)."""


def fail(name, allowed, value):
    raise ParameterError(f"{name} must be {allowed}; got {_scalar(value)!r}")


def _scalar(value):
    """A 0-d array as its number (``np.array(0.9)`` is 0.9); anything else as it is."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return value.item()
    return value


def is_real(value):
    """A real number, not a bool, a string or a time (numpy scalars and 0-d arrays included)."""
    value = _scalar(value)
    return (isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_, np.timedelta64, np.datetime64)))


def finite(name, value, allowed="a finite number"):
    value = _scalar(value)
    if not is_real(value):
        fail(name, allowed, value)
    f = float(value)
    if not math.isfinite(f):
        fail(name, allowed, value)
    return f


def bounded(name, value, lo, hi, allowed, lo_open=False):
    """A finite float in [lo, hi] (or (lo, hi]); ``allowed`` says so, and why."""
    f = finite(name, value, allowed)
    if f < lo or (lo_open and f == lo) or f > hi:
        fail(name, allowed, value)
    return f


def _parse_bytes(text):
    units = {"": 1, "k": 1e3, "m": 1e6, "g": 1e9, "t": 1e12}
    t = text.strip().lower().removesuffix("b")
    unit = t[-1:] if t[-1:] in units and t[-1:] else ""
    return float(t[: len(t) - len(unit)]) * units[unit]


def memory_limit():
    """Bytes a run may use: ``$GRANULAR_GAS_MEMORY_LIMIT`` (``64G``, ``5e11``;
    ``none`` for no limit) or else this machine's memory (its cgroup's limit if
    lower).  Returns ``(bytes or None, where the number comes from)``."""
    text = os.environ.get(MEMORY_ENV, "").strip()
    if text:
        if text.lower() in ("none", "off", "0", "inf", "unlimited"):
            return None, MEMORY_ENV
        try:
            limit = _parse_bytes(text)
            if not limit > 0:
                raise ValueError(text)
            return limit, MEMORY_ENV
        except ValueError:
            raise ParameterError(f"{MEMORY_ENV} must be a number of bytes (e.g. 64G, 5e11) or 'none'; got {text!r}") from None
    return _machine_memory()


@functools.lru_cache(maxsize=None)
def _machine_memory():
    """This machine's memory (its cgroup's limit if lower): read once per
    process, as it does not change under a run and reading it is a tenth of
    a small run's cost."""
    try:
        total = float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None, "unknown"
    where = "this machine's memory"
    for cgroup in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            with open(cgroup) as fh:
                value = fh.read().strip()
        except OSError:
            continue
        if value.isdigit() and 0 < float(value) < total:
            total, where = float(value), "this container's memory limit"
        break
    return total, where


def estimated_memory(n, snapshots=0):
    """Bytes one run of n grains with this many snapshots needs (measured model)."""
    return MEMORY_BASE + n * (MEMORY_PER_GRAIN + MEMORY_PER_GRAIN_SNAPSHOT * snapshots)


# a histogram's counts are held as a list of arrays, stacked, and described: 3 copies of 8 B
MEMORY_PER_HISTOGRAM_BIN = 24.0


def check_memory(n, snapshots, histogram_bins=0, histograms=0):
    """Raise :class:`ParameterError` if a run of n grains with this many snapshots
    (and histograms of this many bins) needs more memory than this machine (or
    ``$GRANULAR_GAS_MEMORY_LIMIT``) allows."""
    limit, where = memory_limit()
    if limit is None:
        return
    k = snapshots
    counts = MEMORY_PER_HISTOGRAM_BIN * (histogram_bins + 2) * histograms
    need = estimated_memory(n, k) + counts
    if need <= limit:
        return
    if counts > estimated_memory(n, k):
        raise ParameterError(
            f"histogram_bins times the number of histogram_tau values must be at most "
            f"{max(0, int((limit - estimated_memory(n, k)) / MEMORY_PER_HISTOGRAM_BIN)):,} on this machine; got "
            f"{histogram_bins:,} x {histograms:,}, which needs about {counts / 1e9:.3g} GB ({MEMORY_PER_HISTOGRAM_BIN:g} B "
            f"per bin and histogram) and {where} is {limit / 1e9:.3g} GB (set {MEMORY_ENV} to allow more)"
        )
    per = MEMORY_PER_GRAIN + MEMORY_PER_GRAIN_SNAPSHOT * k
    n_max = max(0, int((limit - MEMORY_BASE) / per))
    with_snaps = f" with {k} snapshots" if k else ""
    raise ParameterError(
        f"n must be at most {n_max:,}{with_snaps} on this machine; got {n:,}, which needs about {need / 1e9:.3g} GB "
        f"({MEMORY_PER_GRAIN:g} B per grain + {MEMORY_PER_GRAIN_SNAPSHOT:g} B per grain and snapshot) and {where} is "
        f"{limit / 1e9:.3g} GB (set {MEMORY_ENV}=500G, say, to allow more, e.g. where jobs run on bigger nodes)"
    )


def positive(name, value):
    f = finite(name, value, "a finite number > 0")
    if not f > 0:
        fail(name, "a finite number > 0", value)
    return f


def integer(name, value, lo, hi=None):
    """An integer (or a float with an integer value) in [lo, hi]."""
    allowed = f"an integer >= {lo}" if hi is None else f"an integer in [{lo}, {hi}]"
    value = _scalar(value)
    if not is_real(value):
        fail(name, allowed, value)
    if isinstance(value, numbers.Integral):
        i = int(value)
    elif math.isfinite(float(value)) and float(value).is_integer():
        i = int(float(value))
    else:
        fail(name, allowed, value)
    if i < lo or (hi is not None and i > hi):
        fail(name, allowed, value)
    return i


def choice(name, value, choices):
    if not isinstance(value, str) or value not in choices:
        fail(name, "one of " + ", ".join(repr(c) for c in choices), value)
    return value


def flag(name, value):
    if not isinstance(value, (bool, np.bool_)):
        fail(name, "True or False", value)
    return bool(value)


def tau_grid(name, values, tau_end):
    """A strictly increasing tuple of at most MAX_GRID_POINTS tau >= 0 (and <= tau_end if set)."""
    allowed = f"finite tau values >= 0, strictly increasing, at most {MAX_GRID_POINTS:,} of them"
    if values is None or (isinstance(values, (tuple, list, range)) and len(values) == 0):
        return ()  # the common case, without numpy's conversions
    if isinstance(values, (str, bytes)):
        fail(name, allowed, values)
    if isinstance(values, range):
        values = list(values)
    try:
        arr = np.atleast_1d(np.asarray(values))
    except (TypeError, ValueError):
        arr = np.atleast_1d(np.asarray(values, dtype=object))
    if arr.dtype.kind in "bmM":  # booleans, times and dates are no tau values
        fail(name, allowed, values)
    if arr.ndim != 1:
        fail(name, allowed, f"an array of shape {arr.shape}")
    if arr.size > MAX_GRID_POINTS:
        fail(name, allowed, f"{arr.size:,} values")
    if arr.dtype.kind in "iuf":
        grid = arr.astype(float)
        if not np.all(np.isfinite(grid)):
            fail(name, allowed, "non-finite values")
    else:
        grid = np.asarray([finite(name, item, allowed) for item in arr], dtype=float)
    show = values if grid.size < 8 else f"array of {grid.size} values"
    if grid.size and (grid[0] < 0 or np.any(np.diff(grid) <= 0)):
        fail(name, allowed, show)
    if tau_end is not None and grid.size and grid[-1] > tau_end:
        fail(name, f"within [0, tau_end = {tau_end}]", float(grid[-1]))
    return tuple(grid.tolist())
