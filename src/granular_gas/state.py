"""The kernel's state of one run and what it means in physical units.

:class:`KernelState` holds the arrays the kernels work on (laid out and
allocated by :mod:`.impl.layout`) and converts the engine's internal units
back: velocities are ``v * 2**K``, the clock ``t * 2**-K`` relative to a
moving origin (see ``impl/engine.py``).  It keeps the energy ledger across
the renormalisations that change ``K``.  The driver decides when to advance,
renormalise and observe.
"""

from __future__ import annotations

import math

import numpy as np

from . import observations
from .impl import engine
from .impl import layout
from .impl import queue
from .impl.observe import sum_squares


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


class KernelState:
    """The arrays of one run, its clock and temperature in physical units, its energy ledger."""

    def __init__(self, params, renorm_below):
        self.p = params
        self.n = params.n
        self.ring = params.boundary == "periodic"
        x, v, self.com_removed = initial_state(params)
        # on a ring positions are anchored at the centre of mass, fixed in its frame
        self.x_cm = observations.mean(x) if self.ring else None
        self.finite_start = bool(np.all(np.isfinite(x)) and np.all(np.isfinite(v)))
        rec, k0 = layout.slot_records(params, x, v)
        del x, v  # before the other arrays: the peak memory is the run's own
        (self.rec, self.tcoll, self.xref, self.cold, self.rows, self.spill, self.qs, self.qf,
         self.ef, self.es, self.pf, self.pk, self.clock_samples) = layout.allocate(params, rec, k0, renorm_below)
        self.k0 = int(self.es[layout.E_K])
        sumv2 = float(self.ef[layout.E_SUMV2])
        self.sumv2_0 = sumv2  # initial sum v_int^2, at exponent k0
        self.epoch_start = sumv2
        self.lost_fraction = 0.0  # energy lost so far, in units of the initial energy
        self.ledger_epoch_max = 0.0
        self.energy_drift_max = 0.0
        self.momentum_drift_max = 0.0
        self.renormalisations = 0
        self.t_final = None  # the exact physical end time, once t_end is reached
        self.reschedule()

    @property
    def k(self):
        return int(self.es[layout.E_K])

    @property
    def v(self):
        """Internal velocities (a view)."""
        return self.rec[: self.n, layout.V]

    @property
    def ncoll(self):
        return int(self.es[layout.E_NCOLL])

    def tau(self):
        return 2.0 * self.ncoll / self.n

    def ln_temperature(self, sumv2=None):
        return engine.ln_temperature(self.ef[layout.E_SUMV2] if sumv2 is None else sumv2, self.n, self.k)

    def _absolute(self, t_int=None):
        """Internal time since the start: origin plus the relative clock ``t_int``."""
        t = self.ef[layout.E_T_NOW] if t_int is None else t_int
        return engine.absolute_time(self.ef[layout.E_ORIGIN_HI], self.ef[layout.E_ORIGIN_LO], t)

    def physical_time(self, t_int=None):
        """Physical time (inf beyond the float range: see ln_time); ``t_int`` relative to the origin."""
        if t_int is None and self.t_final is not None:
            return self.t_final
        t = self._absolute(t_int)
        if not math.isfinite(t):
            return math.nan  # the internal clock overflowed (a non_finite run): unknown, as ln_time says
        try:
            return math.ldexp(t, self.k)
        except OverflowError:
            return math.inf

    def ln_time(self, t_int=None):
        """Natural log of the physical time, exact at any magnitude (-inf at t = 0)."""
        if t_int is None and self.t_final is not None:
            return math.log(self.t_final) if self.t_final > 0 else -math.inf
        t = self._absolute(t_int)
        if not math.isfinite(t):
            return math.nan  # a clock that left the float range (a non_finite run): unknown, neither 0 nor inf
        return engine.ln_time(t, self.k)

    def clock_finite(self):
        """Whether the clock (its origin and now) is a finite time: it leaves the
        float range where physical time times the internal speed scale does."""
        return math.isfinite(self._absolute()) and math.isfinite(self.ef[layout.E_T_NOW])

    def approaching(self):
        """Whether some pair (or an end grain and its wall) is closing: a
        collision is due, though the kernel may have found no finite time for it
        (a gap near the float range over a slow closing speed)."""
        t = self.ef[layout.E_T_NOW]
        return any(engine._slot_now(s, t, self.rec, self.xref, self.cold)[1] > 0.0 for s in range(self.rec.shape[0]))

    def reschedule(self):
        """Schedule every slot's next event from now and rebuild the queue."""
        t = self.ef[layout.E_T_NOW]
        engine.schedule_all(t, self.rec, self.xref, self.cold, self.pf, self.pk)
        queue.rebuild(t, self.rec, self.rows, self.spill, self.qs, self.qf)

    def advance(self, n_target, budget):
        """Run the kernel (see :func:`impl.engine.advance`); return its status code.

        The sparse cold record is grown here whenever the kernel asks for it.
        """
        while True:
            before = int(self.es[layout.E_NCOLL] + self.es[layout.E_NWALL])
            status = engine.advance(
                self.rec, self.tcoll, self.xref, self.cold, self.rows, self.spill, self.qs, self.qf, self.ef, self.es,
                self.pf, self.pk, self.clock_samples, n_target, budget,
            )
            if status != layout.ST_COLD_FULL:
                return status
            self.cold = layout.grow_cold(self.cold, self.n)
            budget -= int(self.es[layout.E_NCOLL] + self.es[layout.E_NWALL]) - before
            if budget <= 0:
                return layout.ST_BUDGET

    def close_epoch(self, finite=True):
        """Check the energy ledger of the epoch since the last renormalisation
        (not for a state that is or started non-finite); return the exact sum of v^2."""
        if not self.finite_start or not finite:
            return self.ef[layout.E_SUMV2]
        exact = sum_squares(self.v)
        inc = self.ef[layout.E_SUMV2]
        loss = self.ef[layout.E_LOSS]
        if self.epoch_start > 0:
            err = abs(self.epoch_start - exact - loss) / self.epoch_start
            self.ledger_epoch_max = max(self.ledger_epoch_max, err)
        if exact > 0:
            self.energy_drift_max = max(self.energy_drift_max, abs(inc - exact) / exact)
        scale = -2 * (self.k - self.k0)
        self.lost_fraction += math.ldexp(loss / self.sumv2_0, scale) if self.sumv2_0 > 0 else 0.0
        self.ef[layout.E_SUMV2] = exact
        self.ef[layout.E_LOSS] = 0.0
        self.epoch_start = exact  # a next epoch starts here (also if no renormalisation follows: at rest)
        return exact

    def momentum_drift(self):
        """Keep the worst relative drift of the total momentum (a ring's check)."""
        total = float(np.sum(np.abs(self.v)))
        drift = abs(float(np.sum(self.v))) / total if total > 0 else 0.0
        self.momentum_drift_max = max(self.momentum_drift_max, drift)

    def renormalise(self):
        """Bring the internal temperature back to about 1 by a power of two (exact);
        False if that is impossible because every grain is at rest (on a ring:
        moves with the centre of mass)."""
        exact = self.close_epoch()
        if exact <= 0.0:
            return False
        if self.ring:
            # momentum is conserved, so its round-off drift would be scaled up
            # by every renormalisation while the thermal speeds are not: remove it
            self.momentum_drift()
            engine.shift_velocities(float(np.mean(self.v)), self.ef[layout.E_T_NOW], self.rec, self.xref, self.cold, self.pk)
            exact = sum_squares(self.v)
            self.ef[layout.E_SUMV2] = exact
            if exact <= 0.0:
                # every grain moves with the centre of mass: none collides again;
                # the removed drift is no loss of the epoch the run's end closes
                self.epoch_start = exact
                return False
        q = exact / self.n
        # (for a subnormal sum, exact / n may round to 0)
        k = int(round(-0.5 * (math.log2(q) if q > 0.0 else math.log2(exact) - math.log2(self.n))))
        engine.renormalise(k, self.rec, self.tcoll, self.cold, self.qf, self.ef, self.es)
        # from the physical values (the kernel's scaling is exact but for an under- or overflow)
        self.ef[layout.E_TC], self.ef[layout.E_DELTA] = layout.regularisation_scales(self.p, self.k)
        if self.ring:
            self.reschedule()
        self.epoch_start = self.ef[layout.E_SUMV2]
        self.renormalisations += 1
        return True

    def ledger_error(self, exact):
        """|1 - (energy now + energy lost) / initial energy| over the whole run; ``exact``: sum v_int^2 now."""
        if not self.sumv2_0 > 0:
            return 0.0
        final_fraction = math.ldexp(exact / self.sumv2_0, -2 * (self.k - self.k0))
        return abs(1.0 - final_fraction - self.lost_fraction)

    # -- positions -------------------------------------------------------
    def gaps(self):
        """Every slot's gap now (see :func:`observations.gaps`)."""
        return observations.gaps(self.ef[layout.E_T_NOW], self.rec, self.xref, self.cold, self.pk)

    def unwrapped_positions(self, h):
        """Positions in index order from the gaps ``h`` (see :func:`observations.unwrapped_positions`)."""
        return observations.unwrapped_positions(h, self.n, self.p.length, self.ring, self.x_cm)
