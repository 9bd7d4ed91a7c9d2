"""Run the engine for one parameter set and return an ``xarray.Dataset``.

The driver owns everything that is not the event loop: the initial state, the
observation schedule, renormalisation, budgets, progress and the description
of the result.  It calls the kernel :func:`impl.engine.advance` in chunks that
end at the next observation point, so the kernel itself never records.
"""

from __future__ import annotations

import math
import sys
import time
import warnings

import numpy as np

from .impl import engine as E
from .impl import layout as L
from .impl import queue as Q
from .impl.observe import pair_moments
from .params import ParameterError, RunParameters

LN2 = math.log(2.0)

# The temperature in internal units is kept in [2**-8, ~1]: renormalising is
# exact (a power of two) and O(n), so doing it often costs nothing and keeps
# the event rate in internal time, and with it the queue's bucket width, steady.
RENORM_BELOW = 2.0**-8

class RunStoppedEarly(UserWarning):
    """A run ended (a collapse, a budget) before some records it was asked for."""


STATUS_MESSAGES = {
    "tau_end": "reached tau_end",
    "t_end": "reached t_end",
    "collapsed": "stopped at an inelastic collapse (see the collapse_* attributes; to go on, regularise it (TC model or a velocity cutoff) or continue past it)",
    "no_more_collisions": "no collision will ever happen again (grains at rest or all receding)",
    "tau_unreachable": "tau cannot advance: a single grain has no neighbour to collide with",
    "event_budget": "stopped after max_events events",
    "wall_time": "stopped at the wall-clock budget wall_time",
    "non_finite": "stopped: a velocity, gap or event time is not finite (inf or nan; check v_max and the initial state)",
    "queue_stuck": "stopped: internal error, the event queue found no event although some are pending (please report)",
}

# The driver calls the kernel in chunks of events sized to take about this
# long, so that Ctrl-C (handled between calls), the wall-clock budget and
# progress reports are never held up by more than a fraction of a second.
CHUNK_SECONDS = 0.1


def simulate(progress=False, **parameters):
    """Simulate the free cooling of a 1D granular gas; return an ``xarray.Dataset``.

    Keyword arguments are those of :class:`granular_gas.params.RunParameters`:

    n, length, alpha, wall_alpha
        Grains, line length L, grain-grain and wall restitution
        (``wall_alpha`` defaults to ``alpha``); 0 < alpha <= 1.
    v_max, init, seed
        Initial velocities uniform in ``[-v_max, v_max]`` (``init='uniform'``,
        the paper) or Gaussian with the same temperature ``v_max**2/3``
        (``'gaussian'``); positions uniform on the line, sorted.  Draws come
        from ``numpy.random.default_rng(seed)``: positions first, then velocities.
    x0, v0
        An explicit initial state instead (sorted positions in [0, L]); this
        is also how a run restarts from a saved snapshot.
    boundary
        ``'walls'`` (reflecting ends, restitution ``wall_alpha``) or
        ``'periodic'`` (a ring; the run is done in the centre-of-mass frame,
        the removed mean velocity is the attribute ``com_velocity_removed``).
    tau_end, t_end, max_events, wall_time
        Stop at ``tau = 2N/n``, at physical time, after a number of events, or
        after seconds of wall clock, whichever comes first.
    regularization, t_c, delta, on_collapse, collapse_run
        ``'tc'``: a collision is elastic if either grain collided less than
        ``t_c`` (physical time) ago; ``'cutoff'``: elastic if the relative
        speed is below ``delta``.  An inelastic collapse (a grain in
        ``collapse_run`` consecutive zero-time collisions) stops the run
        (``on_collapse='stop'``) or is recorded and passed (``'continue'``).
    record_tau, snapshot_tau, histogram_tau, moments_tau
        tau grids at which to record the temperature series, full snapshots
        (x, v, gaps), velocity histograms of ``v / sqrt(T)`` with
        ``histogram_bins`` bins on ``[-histogram_range, histogram_range]``, and
        the distribution moments of the molecular-chaos test.
    final_state
        Also store the final positions and velocities (for restarts).

    Raises :class:`~granular_gas.params.ParameterError` before any work if a
    parameter is out of range.
    """
    params = parameters.pop("params", None)
    if params is None:
        try:
            params = RunParameters(**parameters)
        except TypeError as err:
            raise ParameterError(str(err)) from None
    elif parameters:
        raise ParameterError("give either params=RunParameters(...) or keyword parameters, not both")
    return Run(params, progress=progress).execute()


def initial_state(params):
    """Positions and velocities at t = 0 (physical units), and the removed mean velocity."""
    if params.x0 is not None:
        x = np.array(params.x0, dtype=float)
        v = np.array(params.v0, dtype=float)
    else:
        rng = np.random.default_rng(params.seed)
        x = np.sort(rng.uniform(0.0, params.length, params.n))
        if params.init == "uniform":
            v = rng.uniform(-params.v_max, params.v_max, params.n)
        else:
            v = rng.normal(0.0, params.v_max / math.sqrt(3.0), params.n)
    com = 0.0
    if params.boundary == "periodic":
        com = float(np.mean(v))
        v = v - com
    return x, v, com


class Run:
    """The mutable state of one simulation and its recorded observables."""

    def __init__(self, params: RunParameters, progress=False):
        self.p = params
        self.progress = progress
        self.n = params.n
        self.ring = params.boundary == "periodic"
        x, v, self.com_removed = initial_state(params)
        (self.rec, self.cold, self.rows, self.spill, self.qs, self.qf,
         self.ef, self.es, self.pf, self.pk) = L.allocate(params, x, v, RENORM_BELOW)
        self.n_slots = self.rec.shape[0]
        self.k0 = int(self.es[L.E_K])
        sumv2 = float(self.ef[L.E_SUMV2])
        # on a ring positions are anchored at the centre of mass, fixed in its frame
        if self.ring:
            self.x_cm = float(np.mean(x))
        self.finite_start = bool(np.all(np.isfinite(x)) and np.all(np.isfinite(v)))
        self.sumv2_0 = sumv2  # initial sum v_int^2, at exponent k0
        self.epoch_start = sumv2
        self.lost_fraction = 0.0  # energy lost so far, in units of the initial energy
        self.ledger_epoch_max = 0.0
        self.energy_drift_max = 0.0
        self.momentum_drift_max = 0.0
        self.renormalisations = 0

        self._reschedule()
        self.records = {key: [] for key in ("tau", "ln_T", "t", "ln_t", "wall_hits", "zero_time", "tc_elastic", "cutoff_elastic", "R")}
        self.snapshots = []
        self.histograms = []
        self.moments = []
        self.collapse = None
        self.status = None
        self.t_final = None  # the exact physical end time, once t_end is reached
        self.events = 0
        self.run_seconds = 0.0

    # -- helpers ---------------------------------------------------------
    @property
    def k(self):
        return int(self.es[L.E_K])

    @property
    def v(self):
        """Internal velocities (a view)."""
        return self.rec[: self.n, L.V]

    @property
    def ncoll(self):
        return int(self.es[L.E_NCOLL])

    def tau(self):
        return 2.0 * self.ncoll / self.n

    def ln_temperature(self, sumv2=None):
        s = self.ef[L.E_SUMV2] if sumv2 is None else sumv2
        if s <= 0:
            return -np.inf
        return math.log(s / self.n) - 2.0 * self.k * LN2

    def _absolute(self, t_int=None):
        """Internal time since the start: origin plus the relative clock ``t_int``."""
        t = self.ef[L.E_T_NOW] if t_int is None else t_int
        return self.ef[L.E_ORIGIN_HI] + (self.ef[L.E_ORIGIN_LO] + t)

    def physical_time(self, t_int=None):
        """Physical time (inf beyond the float range: see ln_time); ``t_int`` relative to the origin."""
        if t_int is None and self.t_final is not None:
            return self.t_final
        try:
            return math.ldexp(self._absolute(t_int), self.k)
        except OverflowError:
            return math.inf

    def ln_time(self, t_int=None):
        """Natural log of the physical time, exact at any magnitude (-inf at t = 0)."""
        if t_int is None and self.t_final is not None:
            return math.log(self.t_final) if self.t_final > 0 else -math.inf
        t = self._absolute(t_int)
        return math.log(t) + self.k * LN2 if t > 0 else -math.inf

    def _reschedule(self):
        t = self.ef[L.E_T_NOW]
        E.schedule_all(t, self.rec, self.pf, self.pk)
        Q.rebuild(t, self.rec, self.rows, self.spill, self.qs, self.qf)

    def _advance(self, n_target, budget):
        return E.advance(
            self.rec, self.cold, self.rows, self.spill, self.qs, self.qf, self.ef, self.es, self.pf, self.pk,
            n_target, budget,
        )

    def _close_epoch(self):
        """Check the energy ledger of the epoch since the last renormalisation."""
        if not self.finite_start or self.status == "non_finite":
            return self.ef[L.E_SUMV2]
        exact = float(np.dot(self.v, self.v))
        inc = self.ef[L.E_SUMV2]
        loss = self.ef[L.E_LOSS]
        if self.epoch_start > 0:
            err = abs(self.epoch_start - exact - loss) / self.epoch_start
            self.ledger_epoch_max = max(self.ledger_epoch_max, err)
        if exact > 0:
            self.energy_drift_max = max(self.energy_drift_max, abs(inc - exact) / exact)
        scale = -2 * (self.k - self.k0)
        self.lost_fraction += math.ldexp(loss / self.sumv2_0, scale) if self.sumv2_0 > 0 else 0.0
        self.ef[L.E_SUMV2] = exact
        self.ef[L.E_LOSS] = 0.0
        return exact

    def _momentum_drift(self):
        total = float(np.sum(np.abs(self.v)))
        drift = abs(float(np.sum(self.v))) / total if total > 0 else 0.0
        self.momentum_drift_max = max(self.momentum_drift_max, drift)

    def _renormalise(self):
        exact = self._close_epoch()
        if exact <= 0.0:
            self.status = "no_more_collisions"  # every grain is at rest
            return
        if self.ring:
            # momentum is conserved, so its round-off drift would be scaled up
            # by every renormalisation while the thermal speeds are not: remove it
            self._momentum_drift()
            E.shift_velocities(float(np.mean(self.v)), self.ef[L.E_T_NOW], self.rec, self.pk)
            exact = float(np.dot(self.v, self.v))
            self.ef[L.E_SUMV2] = exact
        k = int(round(-0.5 * math.log2(exact / self.n)))
        E.renormalise(k, self.rec, self.cold, self.qf, self.ef, self.es)
        if self.ring:
            self._reschedule()
        self.epoch_start = self.ef[L.E_SUMV2]
        self.renormalisations += 1

    # -- observations ----------------------------------------------------
    def _observe(self, n_now, wanted):
        tau = 2.0 * n_now / self.n
        if "record" in wanted:
            r = self.records
            r["tau"].append(tau)
            r["ln_T"].append(self.ln_temperature())
            r["t"].append(self.physical_time())
            r["ln_t"].append(self.ln_time())
            r["wall_hits"].append(int(self.es[L.E_NWALL]))
            r["zero_time"].append(int(self.es[L.E_NZERO]))
            r["tc_elastic"].append(int(self.es[L.E_NTC]))
            r["cutoff_elastic"].append(int(self.es[L.E_NCUT]))
            count = int(self.es[L.E_R_COUNT])
            r["R"].append(self.ef[L.E_R_ACC] / (4.0 * count) if count else 0.0)
            self.ef[L.E_R_ACC] = 0.0
            self.es[L.E_R_COUNT] = 0
        if "snapshot" in wanted:
            self.snapshots.append((tau, *self._snapshot()))
        if "histogram" in wanted or "moments" in wanted:
            c = self._scaled_velocities()
            if "histogram" in wanted:
                edges = self._histogram_edges()
                counts, _ = np.histogram(c, bins=edges)
                below = int(np.sum(c < edges[0]))
                above = int(np.sum(c > edges[-1]))
                self.histograms.append((tau, self.ln_temperature(), counts, below, above))
            if "moments" in wanted:
                g1, g3 = pair_moments(c)
                self.moments.append((tau, float(np.mean(c**2)), float(np.mean(c**4)), g1, g3))

    def _histogram_edges(self):
        r = self.p.histogram_range
        return np.linspace(-r, r, self.p.histogram_bins + 1)

    def _scaled_velocities(self):
        """v / sqrt(T) with the exact current temperature."""
        t_int = float(np.dot(self.v, self.v)) / self.n
        if t_int <= 0:
            return np.zeros(self.n)
        return self.v / math.sqrt(t_int)

    def _gaps(self):
        """Every slot's gap at the current time (slot 0: the left wall or the seam), >= 0.

        Round-off can leave a gap a few ulps below zero; clipping restores
        the order the dynamics guarantees.
        """
        out = np.empty(self.n_slots)
        E.gaps_at(self.ef[L.E_T_NOW], self.rec, self.pk, out)
        return np.maximum(out, 0.0)

    def _unwrapped_positions(self, gaps=None):
        """Positions of the grains in index order at the current time (on a ring, not folded).

        A cumulative sum of the gaps: from the wall at 0 (clipped to ``L``:
        the gaps' sum can differ from ``L`` by round-off), or on a ring about
        the centre of mass.
        """
        h = self._gaps() if gaps is None else gaps
        if self.ring:
            y = np.concatenate(([0.0], np.cumsum(h[1 : self.n])))
            return y - np.mean(y) + self.x_cm
        return np.minimum(np.cumsum(h[: self.n]), self.p.length)

    def _positions(self):
        """Positions in index order; on a ring folded into [0, L)."""
        x = self._unwrapped_positions()
        return np.mod(x, self.p.length) if self.ring else x

    def _snapshot(self):
        h = self._gaps()
        xu = self._unwrapped_positions(h)
        gap = h[1 : self.n]  # the state itself, not a difference of positions
        if self.ring:
            gap = np.append(gap, h[0])  # across the seam
        x = np.mod(xu, self.p.length) if self.ring else xu
        return x, np.ldexp(self.v, -self.k), gap

    def _collapse_cluster(self, grain):
        """The contiguous grains around ``grain`` that sit at one point."""
        h = self._gaps()
        xu = self._unwrapped_positions(h)
        tol = 1e-12 * self.p.length / self.n
        lo = grain
        while lo > 0 and h[lo] <= tol:  # slot lo: the pair (lo - 1, lo)
            lo -= 1
        hi = grain
        while hi < self.n - 1 and h[hi + 1] <= tol:
            hi += 1
        return lo, hi, float(xu[grain])

    # -- the run ---------------------------------------------------------
    def _schedule(self):
        """Sorted observation points: N -> set of what to record there."""
        p = self.p
        plan = {}

        def to_n(tau):
            return int(math.ceil(tau * self.n / 2.0 - 1e-9))

        for kind, grid in (("record", p.record_tau), ("snapshot", p.snapshot_tau), ("histogram", p.histogram_tau), ("moments", p.moments_tau)):
            for tau in grid:
                plan.setdefault(to_n(tau), set()).add(kind)
        n_end = to_n(p.tau_end) if p.tau_end is not None else np.iinfo(np.int64).max
        return plan, n_end

    def execute(self):
        p = self.p
        plan, n_end = self._schedule()
        points = sorted(plan)
        next_point = 0
        start = time.perf_counter()
        last_report = start
        chunk = 1 << 16
        max_events = p.max_events if p.max_events is not None else np.iinfo(np.int64).max

        if p.tau_end is not None and p.t_end is None and self.n == 1 and p.tau_end > 0:
            self.status = "tau_unreachable"
        if not self.finite_start:
            self.status = "non_finite"
        while self.status is None:
            n_now = self.ncoll
            while next_point < len(points) and points[next_point] <= n_now:
                if points[next_point] == n_now:
                    self._observe(n_now, plan[points[next_point]])
                next_point += 1
            if n_now >= n_end:
                self.status = "tau_end"
                break
            if self.events >= max_events:
                self.status = "event_budget"
                break
            target = min(points[next_point] if next_point < len(points) else n_end, n_end)
            budget = int(min(chunk, max_events - self.events))
            before = int(self.es[L.E_NCOLL] + self.es[L.E_NWALL])
            c0 = time.perf_counter()
            status = self._advance(target, budget)
            elapsed = time.perf_counter() - c0
            self.events += int(self.es[L.E_NCOLL] + self.es[L.E_NWALL]) - before
            if status == L.ST_BUDGET:
                if elapsed < 0.5 * CHUNK_SECONDS:
                    chunk = min(chunk * 2, 1 << 26)
                elif elapsed > 2.0 * CHUNK_SECONDS:
                    chunk = max(chunk // 2, 1 << 10)
            if status == L.ST_RENORM:
                self._renormalise()
            elif status == L.ST_TIME:
                # the kernel set the clock to t_stop: report t_end itself, not its round trip
                self.t_final = p.t_end
                self.status = "t_end"
            elif status == L.ST_COLLAPSE:
                self._record_collapse()
                if p.on_collapse == "stop":
                    self.status = "collapsed"
            elif status == L.ST_NO_EVENTS:
                self.status = "no_more_collisions"
            elif status == L.ST_NONFINITE:
                self.status = "non_finite"
            elif status == L.ST_STUCK:
                self.status = "queue_stuck"
            now = time.perf_counter()
            if p.wall_time is not None and now - start >= p.wall_time and self.status is None:
                self.status = "wall_time"
            if self.progress and now - last_report > 2.0:
                last_report = now
                rate = self.events / max(now - start, 1e-9)
                print(f"granular-gas: tau={self.tau():.4g} ln T={self.ln_temperature():.6g} collisions/s={rate:.3g}", file=sys.stderr, flush=True)
        self.run_seconds = time.perf_counter() - start
        self._close_epoch()
        if self.ring:
            self._momentum_drift()
        return self._dataset()

    def _record_collapse(self):
        """The collapse's grains and its onset: the first zero-time collision
        among them (the merge or the long zero-time run that revealed it
        comes later, as the relative velocities decay to round-off)."""
        grain = int(self.es[L.E_COLLAPSE_GRAIN])
        lo, hi, where = self._collapse_cluster(grain)
        first = self.cold[lo : hi + 1, L.C_ZFIRST]
        seen = first >= 0
        if seen.any():
            k = int(np.argmin(np.where(seen, first, np.inf)))
            onset_n = int(first[k])
            onset_t = self.cold[lo + k, L.C_ZFIRST_T]
        else:
            onset_n = int(self.es[L.E_COLLAPSE_N])
            onset_t = self.ef[L.E_COLLAPSE_T]
        self.collapse = {
            "tau": 2.0 * onset_n / self.n,
            "t": self.physical_time(onset_t),
            "ln_t": self.ln_time(onset_t),
            "detected_tau": 2.0 * self.ncoll / self.n,
            "detected_t": self.physical_time(self.ef[L.E_COLLAPSE_T]),
            "first_grain": lo,
            "last_grain": hi,
            "grains": hi - lo + 1,
            "position": where,
        }

    # -- the result ------------------------------------------------------
    def _dataset(self):
        from .analysis.collapse import detect_in_run
        from .output import describe

        ds = describe(self)
        # a collapse in progress that the engine passes as healthy: the physical
        # clock stalls while tau runs (analysis.collapse); judged on the record
        if "tau" in ds.coords and ds.sizes["tau"] >= 2:
            slow = detect_in_run(ds)
            ds.attrs["slow_collapse_detected"] = int(slow["detected"])
            ds.attrs["slow_collapse_criterion"] = slow["criterion"]
            if slow["detected"]:
                ds.attrs["slow_collapse_tau"] = slow["onset_tau"]
                ds.attrs["slow_collapse_t"] = slow["onset_t"]
        missing = self.missing_records(ds)
        ds.attrs["missing_records"] = "; ".join(missing) if missing else "none"
        if missing:
            warnings.warn(RunStoppedEarly(f"the run stopped ({ds.attrs['status']}) at tau = {ds.attrs['final_tau']:.6g} before "
                                          + "; ".join(missing)), stacklevel=4)
        return ds

    def missing_records(self, ds=None):
        """What was asked for but not recorded because the run stopped first: ['snapshots at tau 40', ...]."""
        p = self.p
        out = []
        for what, grid in (("temperature records", p.record_tau), ("snapshots", p.snapshot_tau),
                           ("histograms", p.histogram_tau), ("moments", p.moments_tau)):
            # a record at tau is taken when N reaches ceil(tau n / 2) (see _schedule)
            lost = [t for t in grid if int(math.ceil(t * self.n / 2.0 - 1e-9)) > self.ncoll]
            if lost:
                shown = ", ".join(f"{t:g}" for t in lost[:5]) + (f" and {len(lost) - 5} more" if len(lost) > 5 else "")
                out.append(f"{what} at tau {shown}")
        return out
