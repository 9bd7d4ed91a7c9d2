"""The validated, immutable parameters of one run.

Units are reduced: grain mass 1, lengths in the units of ``length``,
velocities in the units of ``v_max``.  The granular temperature is
``T = <v^2>`` (mean square velocity per grain, i.e. twice the kinetic energy
per grain), the convention in which Haff's law reads ``T = T0 exp(-2 gamma
tau)`` with ``2 gamma = 1 - alpha^2`` and the kinetic theory gives
``d ln T / d tau = -(1 - alpha^2) <|g|^3> / (4 T <|g|>)``.  Time ``tau = 2N/n``
counts grain-grain collisions per grain.

Every check happens in :meth:`RunParameters.__post_init__`, before any work:
a bad value raises :class:`ParameterError` naming the parameter and the range
it must lie in.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
import numbers
import os
import sys
from typing import Optional

import numpy as np

BOUNDARIES = ("walls", "periodic")
INITS = ("uniform", "gaussian")
REGULARIZATIONS = ("none", "tc", "cutoff")
ON_COLLAPSE = ("stop", "continue")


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


def _fail(name, allowed, value):
    raise ParameterError(f"{name} must be {allowed}; got {value!r}")


def _is_real(value):
    """A real number, not a bool or a string (numpy scalars included)."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _finite(name, value, allowed="a finite number"):
    if not _is_real(value):
        _fail(name, allowed, value)
    f = float(value)
    if not math.isfinite(f):
        _fail(name, allowed, value)
    return f


def _bounded(name, value, lo, hi, allowed, lo_open=False):
    """A finite float in [lo, hi] (or (lo, hi]); ``allowed`` says so, and why."""
    f = _finite(name, value, allowed)
    if f < lo or (lo_open and f == lo) or f > hi:
        _fail(name, allowed, value)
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
            return _parse_bytes(text), MEMORY_ENV
        except ValueError:
            raise ParameterError(f"{MEMORY_ENV} must be a number of bytes (e.g. 64G, 5e11) or 'none'; got {text!r}") from None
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


def _positive(name, value):
    f = _finite(name, value, "a finite number > 0")
    if not f > 0:
        _fail(name, "a finite number > 0", value)
    return f


def _integer(name, value, lo, hi=None):
    """An integer (or a float with an integer value) in [lo, hi]."""
    allowed = f"an integer >= {lo}" if hi is None else f"an integer in [{lo}, {hi}]"
    if not _is_real(value):
        _fail(name, allowed, value)
    if isinstance(value, numbers.Integral):
        i = int(value)
    elif math.isfinite(float(value)) and float(value).is_integer():
        i = int(float(value))
    else:
        _fail(name, allowed, value)
    if i < lo or (hi is not None and i > hi):
        _fail(name, allowed, value)
    return i


def _choice(name, value, choices):
    if not isinstance(value, str) or value not in choices:
        _fail(name, "one of " + ", ".join(repr(c) for c in choices), value)
    return value


def _flag(name, value):
    if not isinstance(value, (bool, np.bool_)):
        _fail(name, "True or False", value)
    return bool(value)


def _tau_grid(name, values, tau_end):
    """A strictly increasing tuple of at most MAX_GRID_POINTS tau >= 0 (and <= tau_end if set)."""
    allowed = f"finite tau values >= 0, strictly increasing, at most {MAX_GRID_POINTS:,} of them"
    if values is None:
        return ()
    if isinstance(values, (str, bytes)):
        _fail(name, allowed, values)
    if isinstance(values, range):
        values = list(values)
    try:
        arr = np.atleast_1d(np.asarray(values))
    except (TypeError, ValueError):
        arr = np.atleast_1d(np.asarray(values, dtype=object))
    if arr.dtype.kind == "b":
        _fail(name, allowed, values)
    if arr.ndim != 1:
        _fail(name, allowed, f"an array of shape {arr.shape}")
    if arr.size > MAX_GRID_POINTS:
        _fail(name, allowed, f"{arr.size:,} values")
    if arr.dtype.kind in "iuf":
        grid = arr.astype(float)
        if not np.all(np.isfinite(grid)):
            _fail(name, allowed, "non-finite values")
    else:
        grid = np.asarray([_finite(name, item, allowed) for item in arr], dtype=float)
    show = values if grid.size < 8 else f"array of {grid.size} values"
    if grid.size and (grid[0] < 0 or np.any(np.diff(grid) <= 0)):
        _fail(name, allowed, show)
    if tau_end is not None and grid.size and grid[-1] > tau_end:
        _fail(name, f"within [0, tau_end = {tau_end}]", float(grid[-1]))
    return tuple(grid.tolist())


@dataclasses.dataclass(frozen=True, kw_only=True)
class RunParameters:
    """All inputs of one simulation (see :func:`granular_gas.simulate`)."""

    n: Optional[int] = None
    length: float = 1.0
    alpha: float = 0.9
    wall_alpha: Optional[float] = None
    v_max: float = 1.0
    init: str = "uniform"
    boundary: str = "walls"
    seed: int = 0
    tau_end: Optional[float] = None
    t_end: Optional[float] = None
    max_events: Optional[int] = None
    wall_time: Optional[float] = None
    regularization: str = "none"
    t_c: Optional[float] = None
    delta: Optional[float] = None
    on_collapse: str = "stop"
    collapse_run: int = 1000
    record_tau: tuple = ()
    snapshot_tau: tuple = ()
    histogram_tau: tuple = ()
    histogram_bins: int = 80
    histogram_range: float = 4.0
    moments_tau: tuple = ()
    final_state: bool = False
    x0: Optional[np.ndarray] = dataclasses.field(default=None, compare=False, repr=False)
    v0: Optional[np.ndarray] = dataclasses.field(default=None, compare=False, repr=False)

    def __new__(cls, *args, **kwargs):
        # before the generated __init__, so that a misspelled keyword is named
        # with a suggestion instead of a TypeError about __init__
        if args:
            raise ParameterError("RunParameters takes keyword arguments only (n=..., length=..., ...)")
        names = [f.name for f in dataclasses.fields(cls)]
        for key in kwargs:
            if key not in names:
                close = difflib.get_close_matches(key, names, n=1)
                hint = f"did you mean {close[0]!r}? " if close else ""
                raise ParameterError(f"{key} is not a parameter of a run ({hint}the parameters are: {', '.join(names)})")
        return super().__new__(cls)

    def __post_init__(self):
        set_ = lambda k, val: object.__setattr__(self, k, val)  # noqa: E731 (frozen dataclass)
        set_("boundary", _choice("boundary", self.boundary, BOUNDARIES))
        set_("init", _choice("init", self.init, INITS))
        set_("regularization", _choice("regularization", self.regularization, REGULARIZATIONS))
        set_("on_collapse", _choice("on_collapse", self.on_collapse, ON_COLLAPSE))
        alpha = _finite("alpha", self.alpha, "in (0, 1]")
        if not 0 < alpha <= 1:
            _fail("alpha", "in (0, 1]", self.alpha)
        set_("alpha", alpha)
        wall_alpha = alpha if self.wall_alpha is None else _finite("wall_alpha", self.wall_alpha, "in (0, 1]")
        if not 0 < wall_alpha <= 1:
            _fail("wall_alpha", "in (0, 1]", self.wall_alpha)
        set_("wall_alpha", wall_alpha)
        set_("seed", _integer("seed", self.seed, 0, 2**63 - 1))
        set_("collapse_run", _integer("collapse_run", self.collapse_run, 2, 2**31))
        set_("histogram_bins", _integer("histogram_bins", self.histogram_bins, 1, 100_000))
        set_("histogram_range", _positive("histogram_range", self.histogram_range))
        set_("final_state", _flag("final_state", self.final_state))

        if (self.x0 is None) != (self.v0 is None):
            _fail("x0 and v0", "given together (an explicit initial state) or both left out", "only one of them")
        if self.x0 is None:
            if self.n is None:
                _fail("n", "an integer >= 1 (or give x0 and v0)", None)
            set_("n", _integer("n", self.n, 1, N_MAX))
        self._check_length()
        if self.x0 is not None:
            self._check_initial_state()
            speed = float(np.max(np.abs(self.v0))) if self.n else 0.0
        else:
            # the sum of v^2 over n grains must stay below the float range
            factor = 1.0 if self.init == "uniform" else GAUSS_SIGMAS / math.sqrt(3.0)
            hi = math.sqrt(FLOAT_MAX / (4.0 * self.n)) / factor
            gauss = "" if self.init == "uniform" else f" / {factor:.3g}, for {GAUSS_SIGMAS:g} standard deviations of a Gaussian start"
            allowed = (
                f"a finite number >= 0 and at most {hi:.3g} at n = {self.n} (sqrt(1.8e308 / (4 n)){gauss}: the sum of v^2 "
                f"over the grains stays in the float range), and 0 or at least {V_MAX_MIN:.2g} (draws at full precision)"
            )
            v_max = _bounded("v_max", self.v_max, 0.0, hi, allowed)
            if 0 < v_max < V_MAX_MIN:
                _fail("v_max", allowed, self.v_max)
            set_("v_max", v_max)
            speed = v_max * factor
        # the clock runs in units of 1/max|v| (up to a factor 2): physical
        # times times that scale must stay in the float range
        time_max = FLOAT_MAX / (2.0 * speed) / 4.0 if speed > 0 else FLOAT_MAX / 4.0
        time_why = f"times the initial speed {speed:.3g}, it must stay inside the float range" if speed > 0 else "inside the float range"

        tau_max = 2.0 * COLLISIONS_MAX / self.n
        tau_allowed = (
            f"a finite number >= 0 and at most {tau_max:.3g} at n = {self.n} (tau_end * n / 2 collisions below "
            f"2^53 = {COLLISIONS_MAX:.2g}, the largest count a float holds exactly: 28 years at 10^7 collisions/s)"
        )
        tau_end = None if self.tau_end is None else _bounded("tau_end", self.tau_end, 0.0, tau_max, tau_allowed)
        set_("tau_end", tau_end)
        t_end = None if self.t_end is None else _bounded("t_end", self.t_end, 0.0, time_max, f"a finite number >= 0 and at most {time_max:.3g} ({time_why})")
        set_("t_end", t_end)
        if self.max_events is not None:
            max_events = _integer("max_events", self.max_events, 1)
            if max_events > 2**62:
                _fail("max_events", "an integer >= 1 and at most 2^62 (the engine counts events in int64)", self.max_events)
            set_("max_events", max_events)
        if self.wall_time is not None:
            set_("wall_time", _positive("wall_time", self.wall_time))
        if tau_end is None and t_end is None and self.max_events is None and self.wall_time is None:
            _fail("tau_end", "given (or t_end, max_events or wall_time: something must end the run)", None)

        for reg, name, what in (("tc", "t_c", "physical time"), ("cutoff", "delta", "velocity")):
            value = getattr(self, name)
            if self.regularization == reg:
                if value is None:
                    _fail(name, f"a finite number > 0 ({what}) with regularization={reg!r}", None)
                if name == "t_c":
                    set_(name, _bounded(name, value, 0.0, time_max, f"a finite number > 0 and at most {time_max:.3g} (physical time; {time_why})", lo_open=True))
                else:
                    set_(name, _positive(name, value))
            elif value is not None:
                _fail(name, f"left out unless regularization={reg!r}", value)

        for name in ("record_tau", "snapshot_tau", "histogram_tau", "moments_tau"):
            set_(name, _tau_grid(name, getattr(self, name), tau_end))
        self._check_memory()

    def _check_length(self):
        n = self.n if self.x0 is None else np.size(self.x0)
        lo = GAP_MIN * max(int(n), 1)
        allowed = (
            f"a finite number > 0, from n * 2^-969 = {lo:.4g} (a gap or a collision time 2^53 times shorter than "
            f"the mean gap L/n is still a normal float) to 1.8e308 / 4 = {LENGTH_MAX:.3g} (positions and gaps stay finite)"
        )
        object.__setattr__(self, "length", _bounded("length", self.length, lo, LENGTH_MAX, allowed))

    def _check_memory(self):
        limit, where = memory_limit()
        if limit is None:
            return
        k = len(self.snapshot_tau)
        need = estimated_memory(self.n, k)
        if need <= limit:
            return
        per = MEMORY_PER_GRAIN + MEMORY_PER_GRAIN_SNAPSHOT * k
        n_max = max(0, int((limit - MEMORY_BASE) / per))
        with_snaps = f" with {k} snapshots" if k else ""
        raise ParameterError(
            f"n must be at most {n_max:,}{with_snaps} on this machine; got {self.n:,}, which needs about {need / 1e9:.3g} GB "
            f"({MEMORY_PER_GRAIN:g} B per grain + {MEMORY_PER_GRAIN_SNAPSHOT:g} B per grain and snapshot) and {where} is "
            f"{limit / 1e9:.3g} GB (set {MEMORY_ENV}=500G, say, to allow more, e.g. where jobs run on bigger nodes)"
        )

    def _check_initial_state(self):
        arrays = []
        for name in ("x0", "v0"):
            try:
                raw = np.asarray(getattr(self, name))
            except (TypeError, ValueError):
                _fail("x0 and v0", "1-d arrays of numbers", f"{name} not an array")
            numeric = raw.dtype.kind in "iuf" or (raw.dtype.kind == "O" and all(_is_real(x) for x in raw.ravel()))
            if not numeric:
                _fail("x0 and v0", "1-d arrays of numbers", f"{name} of {raw.dtype} values")
            arrays.append(np.array(raw, dtype=float, ndmin=1))
        x0, v0 = arrays
        if x0.ndim != 1 or v0.ndim != 1 or x0.shape != v0.shape or x0.size < 1:
            _fail("x0 and v0", "1-d arrays of one equal length >= 1", f"shapes {x0.shape} and {v0.shape}")
        if x0.size > N_MAX:
            _fail("x0 and v0", f"at most {N_MAX} grains long", f"{x0.size} grains")
        if self.n is not None and _integer("n", self.n, 1, N_MAX) != x0.size:
            _fail("n", f"left out or equal to len(x0) = {x0.size}", self.n)
        if not np.all(np.isfinite(x0)):
            _fail("x0", "finite", "non-finite values")
        if not np.all(np.isfinite(v0)):
            _fail("v0", "finite", "non-finite values")
        v_hi = math.sqrt(FLOAT_MAX / (4.0 * x0.size)) / 2.0
        if np.max(np.abs(v0)) > v_hi:
            _fail(
                "v0", f"at most {v_hi:.3g} in magnitude (sqrt(1.8e308 / (4 n)) / 2 at n = {x0.size}: "
                "the sum of v^2, also after a ring removes the mean velocity, stays in the float range)",
                f"max |v0| = {float(np.max(np.abs(v0))):.3g}",
            )
        hi = "L]" if self.boundary == "walls" else "L)"
        if np.any(x0 < 0) or np.any(x0 > self.length) or (self.boundary == "periodic" and np.any(x0 >= self.length)):
            _fail("x0", f"inside [0, {hi} with L = length = {self.length}", "values outside")
        if np.any(np.diff(x0) < 0):
            _fail("x0", "sorted in increasing order (grains keep their order)", "an unsorted array")
        x0.setflags(write=False)
        v0.setflags(write=False)
        object.__setattr__(self, "x0", x0)
        object.__setattr__(self, "v0", v0)
        object.__setattr__(self, "n", int(x0.size))

    # -- description -----------------------------------------------------
    def as_dict(self):
        """The resolved parameters as plain JSON-able values (arrays by hash)."""
        out = {}
        for f in dataclasses.fields(self):
            val = getattr(self, f.name)
            if f.name in ("x0", "v0"):
                val = None if val is None else "sha256:" + hashlib.sha256(np.ascontiguousarray(val).tobytes()).hexdigest()
            elif isinstance(val, tuple):
                val = list(val)
            out[f.name] = val
        return out

    def digest(self):
        """A short hash of every resolved parameter (and the initial arrays)."""
        text = json.dumps(self.as_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]
