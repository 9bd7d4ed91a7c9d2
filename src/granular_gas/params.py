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
it must lie in (the checks of single values and the limits, float range and
memory, are in :mod:`.checks`).
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
from typing import Optional

import numpy as np

from .checks import (
    COLLISIONS_MAX, FLOAT_MAX, GAP_MIN, GAUSS_SIGMAS, HISTOGRAM_RANGE_MAX, LENGTH_MAX, N_MAX, V_MAX_MIN, ParameterError,
    bounded, check_memory, choice, fail, finite, flag, integer, is_real, positive, tau_grid,
)

BOUNDARIES = ("walls", "periodic")
INITS = ("uniform", "gaussian")
REGULARIZATIONS = ("none", "tc", "cutoff")
ON_COLLAPSE = ("stop", "continue")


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
        set_("boundary", choice("boundary", self.boundary, BOUNDARIES))
        set_("init", choice("init", self.init, INITS))
        set_("regularization", choice("regularization", self.regularization, REGULARIZATIONS))
        set_("on_collapse", choice("on_collapse", self.on_collapse, ON_COLLAPSE))
        alpha = finite("alpha", self.alpha, "in (0, 1]")
        if not 0 < alpha <= 1:
            fail("alpha", "in (0, 1]", self.alpha)
        set_("alpha", alpha)
        wall_alpha = alpha if self.wall_alpha is None else finite("wall_alpha", self.wall_alpha, "in (0, 1]")
        if not 0 < wall_alpha <= 1:
            fail("wall_alpha", "in (0, 1]", self.wall_alpha)
        set_("wall_alpha", wall_alpha)
        set_("seed", integer("seed", self.seed, 0, 2**63 - 1))
        set_("collapse_run", integer("collapse_run", self.collapse_run, 2, 2**31))
        set_("histogram_bins", integer("histogram_bins", self.histogram_bins, 1, 100_000))
        set_("histogram_range", bounded(
            "histogram_range", self.histogram_range, 0.0, HISTOGRAM_RANGE_MAX,
            f"a finite number > 0 and at most 1.8e308 / 4 = {HISTOGRAM_RANGE_MAX:.3g} (the bin edges span 2 r and "
            "stay in the float range; |v/sqrt(T)| never exceeds sqrt(n))", lo_open=True))
        set_("final_state", flag("final_state", self.final_state))

        if (self.x0 is None) != (self.v0 is None):
            fail("x0 and v0", "given together (an explicit initial state) or both left out", "only one of them")
        if self.x0 is None:
            if self.n is None:
                fail("n", "an integer >= 1 (or give x0 and v0)", None)
            set_("n", integer("n", self.n, 1, N_MAX))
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
            v_max = bounded("v_max", self.v_max, 0.0, hi, allowed)
            if 0 < v_max < V_MAX_MIN:
                fail("v_max", allowed, self.v_max)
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
        tau_end = None if self.tau_end is None else bounded("tau_end", self.tau_end, 0.0, tau_max, tau_allowed)
        set_("tau_end", tau_end)
        t_end = None if self.t_end is None else bounded("t_end", self.t_end, 0.0, time_max, f"a finite number >= 0 and at most {time_max:.3g} ({time_why})")
        set_("t_end", t_end)
        if self.max_events is not None:
            max_events = integer("max_events", self.max_events, 1)
            if max_events > 2**62:
                fail("max_events", "an integer >= 1 and at most 2^62 (the engine counts events in int64)", self.max_events)
            set_("max_events", max_events)
        if self.wall_time is not None:
            set_("wall_time", positive("wall_time", self.wall_time))
        if tau_end is None and t_end is None and self.max_events is None and self.wall_time is None:
            fail("tau_end", "given (or t_end, max_events or wall_time: something must end the run)", None)

        for reg, name, what in (("tc", "t_c", "physical time"), ("cutoff", "delta", "velocity")):
            value = getattr(self, name)
            if self.regularization == reg:
                if value is None:
                    fail(name, f"a finite number > 0 ({what}) with regularization={reg!r}", None)
                if name == "t_c":
                    set_(name, bounded(name, value, 0.0, time_max, f"a finite number > 0 and at most {time_max:.3g} (physical time; {time_why})", lo_open=True))
                else:
                    set_(name, positive(name, value))
            elif value is not None:
                fail(name, f"left out unless regularization={reg!r}", value)

        for name in ("record_tau", "snapshot_tau", "histogram_tau", "moments_tau"):
            set_(name, tau_grid(name, getattr(self, name), tau_end))
            self._check_distinct_collisions(name)
        check_memory(self.n, len(self.snapshot_tau), self.histogram_bins, len(self.histogram_tau))

    def _check_distinct_collisions(self, name):
        """Each value of a grid is observed at collision ceil(tau n / 2) (as the
        driver's ``collisions_at``): values sharing one would give one record."""
        grid = np.asarray(getattr(self, name), dtype=float)
        if grid.size < 2:
            return
        counts = np.ceil(grid * self.n / 2.0 - 1e-9)
        same = np.flatnonzero(counts[1:] == counts[:-1])
        if same.size:
            i = int(same[0])
            j = i + 1
            while j + 1 < grid.size and counts[j + 1] == counts[i]:
                j += 1
            values = [f"{t:g}" for t in grid[i : min(j + 1, i + 5)]]
            more = j + 1 - i - len(values)
            shown = ", ".join(values[:-1]) + " and " + values[-1] if not more else ", ".join(values) + f" and {more:,} more"
            fail(name, f"values on distinct collisions ceil(tau n / 2) (one record per collision: about 2/n = {2.0 / self.n:.3g} "
                 f"at n = {self.n} apart)", f"{shown}, all at collision {int(counts[i])}")

    def _check_length(self):
        n = self.n if self.x0 is None else np.size(self.x0)
        lo = GAP_MIN * max(int(n), 1)
        allowed = (
            f"a finite number > 0, from n * 2^-969 = {lo:.4g} (a gap or a collision time 2^53 times shorter than "
            f"the mean gap L/n is still a normal float) to 1.8e308 / 4 = {LENGTH_MAX:.3g} (positions and gaps stay finite)"
        )
        object.__setattr__(self, "length", bounded("length", self.length, lo, LENGTH_MAX, allowed))

    def _check_initial_state(self):
        arrays = []
        for name in ("x0", "v0"):
            given = getattr(self, name)
            if np.ma.is_masked(given):  # np.asarray would drop the mask and use the hidden values
                fail(name, "an array without masked values (fill them, or give the unmasked grains only)",
                     f"{int(np.ma.count_masked(given))} masked values")
            try:
                raw = np.asarray(np.ma.getdata(given) if np.ma.isMaskedArray(given) else given)
            except (TypeError, ValueError):
                fail("x0 and v0", "1-d arrays of numbers", f"{name} not an array")
            numeric = raw.dtype.kind in "iuf" or (raw.dtype.kind == "O" and all(is_real(x) for x in raw.ravel()))
            if not numeric:
                fail("x0 and v0", "1-d arrays of numbers", f"{name} of {raw.dtype} values")
            arrays.append(np.array(raw, dtype=float, ndmin=1))
        x0, v0 = arrays
        if x0.ndim != 1 or v0.ndim != 1 or x0.shape != v0.shape or x0.size < 1:
            fail("x0 and v0", "1-d arrays of one equal length >= 1", f"shapes {x0.shape} and {v0.shape}")
        if x0.size > N_MAX:
            fail("x0 and v0", f"at most {N_MAX} grains long", f"{x0.size} grains")
        if self.n is not None and integer("n", self.n, 1, N_MAX) != x0.size:
            fail("n", f"left out or equal to len(x0) = {x0.size}", self.n)
        if not np.all(np.isfinite(x0)):
            fail("x0", "finite", "non-finite values")
        if not np.all(np.isfinite(v0)):
            fail("v0", "finite", "non-finite values")
        self._check_speeds(v0)
        hi = "L]" if self.boundary == "walls" else "L)"
        if np.any(x0 < 0) or np.any(x0 > self.length) or (self.boundary == "periodic" and np.any(x0 >= self.length)):
            fail("x0", f"inside [0, {hi} with L = length = {self.length}", "values outside")
        if np.any(np.diff(x0) < 0):
            fail("x0", "sorted in increasing order (grains keep their order)", "an unsorted array")
        x0.setflags(write=False)
        v0.setflags(write=False)
        object.__setattr__(self, "x0", x0)
        object.__setattr__(self, "v0", v0)
        object.__setattr__(self, "n", int(x0.size))

    def _check_speeds(self, v0):
        """The sum of v0^2 (on a ring of v0 - mean(v0), the velocities the run
        works with) at most 1.8e308 / 4, the bound of a drawn start: a run only
        lowers it, so that every final state (``final_state``) restarts."""
        n = v0.size
        ring = self.boundary == "periodic"
        speed = float(np.max(np.abs(v0)))
        if ring and speed > FLOAT_MAX / (4.0 * n):
            fail("v0", f"at most {FLOAT_MAX / (4.0 * n):.3g} in magnitude on a ring (1.8e308 / (4 n) at n = {n}: the "
                 "mean velocity, which the ring removes, stays in the float range)", f"max |v0| = {speed:.3g}")
        if speed == 0.0:
            return
        u = v0 / speed
        if ring:
            u = u - np.mean(u)
        total = float(np.sum(u * u))  # in units of speed^2, which may overflow
        limit = math.sqrt(FLOAT_MAX / 4.0) / speed
        if total > limit * limit:
            what = "the sum of (v0 - mean(v0))^2" if ring else "the sum of v0^2"
            fail("v0", f"such that {what} is at most 1.8e308 / 4 = {FLOAT_MAX / 4.0:.3g} (twice the kinetic energy "
                 "stays a factor 4 inside the float range, as a drawn start's)", f"{what} = {total:.3g} x {speed:.3g}^2")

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
        return parameters_digest(self.as_dict())


def parameters_digest(resolved):
    """The short hash :meth:`RunParameters.digest` gives, of a dict of resolved
    parameters as :meth:`RunParameters.as_dict` returns them."""
    text = json.dumps(resolved, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]
