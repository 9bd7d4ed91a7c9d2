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
import hashlib
import json
import math
from typing import Optional

import numpy as np

BOUNDARIES = ("walls", "periodic")
INITS = ("uniform", "gaussian")
REGULARIZATIONS = ("none", "tc", "cutoff")
ON_COLLAPSE = ("stop", "continue")


class ParameterError(ValueError):
    """A run parameter is outside its allowed range (the message says which)."""


def _fail(name, allowed, value):
    raise ParameterError(f"{name} must be {allowed}; got {value!r}")


def _finite(name, value, allowed="a finite number"):
    try:
        f = float(value)
    except (TypeError, ValueError):
        _fail(name, allowed, value)
    if isinstance(value, bool) or not math.isfinite(f):
        _fail(name, allowed, value)
    return f


def _positive(name, value):
    f = _finite(name, value, "a finite number > 0")
    if not f > 0:
        _fail(name, "a finite number > 0", value)
    return f


def _integer(name, value, lo, hi=None):
    allowed = f"an integer >= {lo}" if hi is None else f"an integer in [{lo}, {hi}]"
    if isinstance(value, bool):
        _fail(name, allowed, value)
    try:
        i = int(value)
    except (TypeError, ValueError, OverflowError):
        _fail(name, allowed, value)
    if i != value or i < lo or (hi is not None and i > hi):
        _fail(name, allowed, value)
    return i


def _choice(name, value, choices):
    if value not in choices:
        _fail(name, "one of " + ", ".join(repr(c) for c in choices), value)
    return value


def _tau_grid(name, values, tau_end):
    """A strictly increasing tuple of tau >= 0 (and <= tau_end if set)."""
    if values is None:
        return ()
    arr = np.atleast_1d(np.asarray(values, dtype=object))
    out = []
    for item in arr:
        out.append(_finite(name, item, "finite tau values >= 0, strictly increasing"))
    grid = np.asarray(out, dtype=float)
    allowed = "finite tau values >= 0, strictly increasing"
    if grid.size and (grid[0] < 0 or np.any(np.diff(grid) <= 0)):
        _fail(name, allowed, values if grid.size < 8 else f"array of {grid.size} values")
    if tau_end is not None and grid.size and grid[-1] > tau_end:
        _fail(name, f"within [0, tau_end = {tau_end}]", float(grid[-1]))
    return tuple(float(t) for t in grid)


@dataclasses.dataclass(frozen=True)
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

    def __post_init__(self):
        set_ = lambda k, val: object.__setattr__(self, k, val)  # noqa: E731 (frozen dataclass)
        set_("boundary", _choice("boundary", self.boundary, BOUNDARIES))
        set_("init", _choice("init", self.init, INITS))
        set_("regularization", _choice("regularization", self.regularization, REGULARIZATIONS))
        set_("on_collapse", _choice("on_collapse", self.on_collapse, ON_COLLAPSE))
        set_("length", _positive("length", self.length))
        alpha = _finite("alpha", self.alpha, "in (0, 1]")
        if not 0 < alpha <= 1:
            _fail("alpha", "in (0, 1]", self.alpha)
        set_("alpha", alpha)
        wall_alpha = alpha if self.wall_alpha is None else _finite("wall_alpha", self.wall_alpha, "in (0, 1]")
        if not 0 < wall_alpha <= 1:
            _fail("wall_alpha", "in (0, 1]", self.wall_alpha)
        set_("wall_alpha", wall_alpha)
        set_("seed", _integer("seed", self.seed, 0, 2**63 - 1))
        set_("collapse_run", _integer("collapse_run", self.collapse_run, 2))
        set_("histogram_bins", _integer("histogram_bins", self.histogram_bins, 1, 100_000))
        set_("histogram_range", _positive("histogram_range", self.histogram_range))
        set_("final_state", bool(self.final_state))

        if (self.x0 is None) != (self.v0 is None):
            _fail("x0 and v0", "given together (an explicit initial state) or both left out", "only one of them")
        if self.x0 is not None:
            self._check_initial_state()
        else:
            if self.n is None:
                _fail("n", "an integer >= 1 (or give x0 and v0)", None)
            set_("n", _integer("n", self.n, 1, 2**31 - 2))
            v_max = _finite("v_max", self.v_max, "a finite number >= 0")
            if v_max < 0:
                _fail("v_max", "a finite number >= 0", self.v_max)
            set_("v_max", v_max)

        tau_end = None if self.tau_end is None else _finite("tau_end", self.tau_end, "a finite number >= 0")
        if tau_end is not None and tau_end < 0:
            _fail("tau_end", "a finite number >= 0", self.tau_end)
        set_("tau_end", tau_end)
        t_end = None if self.t_end is None else _finite("t_end", self.t_end, "a finite number >= 0")
        if t_end is not None and t_end < 0:
            _fail("t_end", "a finite number >= 0", self.t_end)
        set_("t_end", t_end)
        if self.max_events is not None:
            set_("max_events", _integer("max_events", self.max_events, 1))
        if self.wall_time is not None:
            set_("wall_time", _positive("wall_time", self.wall_time))
        if tau_end is None and t_end is None and self.max_events is None and self.wall_time is None:
            _fail("tau_end", "given (or t_end, max_events or wall_time: something must end the run)", None)

        for reg, name, what in (("tc", "t_c", "physical time"), ("cutoff", "delta", "velocity")):
            value = getattr(self, name)
            if self.regularization == reg:
                if value is None:
                    _fail(name, f"a finite number > 0 ({what}) with regularization={reg!r}", None)
                set_(name, _positive(name, value))
            elif value is not None:
                _fail(name, f"left out unless regularization={reg!r}", value)

        for name in ("record_tau", "snapshot_tau", "histogram_tau", "moments_tau"):
            set_(name, _tau_grid(name, getattr(self, name), tau_end))

    def _check_initial_state(self):
        try:
            x0 = np.array(self.x0, dtype=float, ndmin=1)
            v0 = np.array(self.v0, dtype=float, ndmin=1)
        except (TypeError, ValueError):
            _fail("x0 and v0", "1-d arrays of numbers", "something else")
        if x0.ndim != 1 or v0.ndim != 1 or x0.shape != v0.shape or x0.size < 1:
            _fail("x0 and v0", "1-d arrays of one equal length >= 1", f"shapes {x0.shape} and {v0.shape}")
        if self.n is not None and int(self.n) != x0.size:
            _fail("n", f"left out or equal to len(x0) = {x0.size}", self.n)
        if not np.all(np.isfinite(x0)):
            _fail("x0", "finite", "non-finite values")
        if not np.all(np.isfinite(v0)):
            _fail("v0", "finite", "non-finite values")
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
