"""The result of one run: plain numbers and arrays, in physical units.

:class:`granular_gas.driver.Run` returns a :class:`RunResult`;
:func:`granular_gas.output.describe` formats it as a self-describing
``xarray.Dataset`` (and :func:`granular_gas.simulate` does both).  Nothing
here refers to the kernel's arrays.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Mapping, Optional

import numpy as np

class RunStoppedEarly(UserWarning):
    """A run ended (a collapse, a budget) before some records it was asked for."""


class RunInterrupted(RuntimeError):
    """The run was stopped through ``driver.INTERRUPT`` before its end; it has no result."""


# what each status of a run means (the attribute status_message)
STATUS_MESSAGES = {
    "tau_end": "reached tau_end",
    "t_end": "reached t_end",
    "collapsed": "stopped at an inelastic collapse (see the collapse_* attributes; to go on, regularise it (TC model or a velocity cutoff) or continue past it)",
    "no_more_collisions": "no collision will ever happen again (grains at rest or all receding)",
    "tau_unreachable": "tau cannot advance: a single grain has no neighbour to collide with",
    "event_budget": "stopped after max_events events",
    "wall_time": "stopped at the wall-clock budget wall_time",
    "non_finite": "stopped: a velocity, gap, event time or the clock is not finite (inf or nan; check v_max and the initial state, and a length near the float range, over which the times of slow pairs leave it)",
    "queue_stuck": "stopped: internal error, the event queue found no event although some are pending (please report)",
}


@dataclasses.dataclass(frozen=True)
class RunResult:
    """What one run recorded and how it ended.

    The four records are mappings of equal-length arrays, or None where
    none was asked for or reached:

    records
        at each ``record_tau``: ``tau``, ``ln_T``, ``t``, ``ln_t``, the
        counters so far ``wall_hits``, ``zero_time``, ``tc_elastic``,
        ``cutoff_elastic``, and ``R`` (the collision average of g^2/(4T)
        since the previous record).
    snapshots
        ``tau``; ``x``, ``v`` (snapshot, grain) and ``gap`` (snapshot, pair).
    histograms
        ``tau``, ``ln_T``, ``counts`` (histogram, bin) of v/sqrt(T) on the
        bins ``edges``, and the grains ``below`` and ``above`` them.
    moments
        ``tau``, ``c2``, ``c4``, ``g1``, ``g3`` (see
        :func:`granular_gas.observations.moments`) and ``chaos_rate``.

    ``collapse`` (None if none was detected) holds the last detected
    collapse: its onset ``tau``, ``t``, ``ln_t``, where it was detected
    (``detected_tau``, ``detected_t``), its grains (``first_grain``,
    ``last_grain``, ``grains``), ``position``, and the zero-time collisions
    after its onset (``zero_time_after``, ``zero_time_fraction_after``).
    """

    params: Any  # the RunParameters
    status: str
    status_message: str
    records: Optional[Mapping[str, np.ndarray]]
    snapshots: Optional[Mapping[str, np.ndarray]]
    histograms: Optional[Mapping[str, np.ndarray]]
    moments: Optional[Mapping[str, np.ndarray]]
    x_final: Optional[np.ndarray]  # with final_state: a valid x0, v0 for a restart
    v_final: Optional[np.ndarray]
    collapse: Optional[Mapping[str, Any]]
    # the run's own clock samples for the slow-collapse judgement, whatever it
    # records (see driver.ClockSeries): tau, ln_T, ln_t, zero_time, step_tau
    clock: Mapping[str, Any]
    missing_records: tuple  # what was asked for but not reached: ("snapshots at tau 40", ...)
    # counters over the whole run
    collisions: int
    wall_hits: int
    zero_time_collisions: int
    tc_elastic_collisions: int
    cutoff_elastic_collisions: int
    renormalisations: int
    queue_rebuilds: int
    # the final state
    final_ln_T: float
    final_t: float
    final_ln_t: float
    # checks: the energy ledger (lost + left = initial, relative), its worst
    # epoch, the worst drift of the incremental sum of v^2, and on a ring the
    # worst relative drift of the momentum (None with walls)
    energy_ledger_error: float
    energy_ledger_epoch_error_max: float
    energy_sum_drift_max: float
    momentum_drift_max: Optional[float]
    com_velocity_removed: float  # the mean velocity removed from a ring's start
    wall_time_s: float  # wall-clock seconds of the event loop
    cpu_time_s: float  # CPU seconds of the event loop (of the thread that ran it)

    @property
    def events(self):
        return self.collisions + self.wall_hits

    @property
    def final_tau(self):
        return 2.0 * self.collisions / self.params.n

    @property
    def collisions_per_second(self):
        return self.events / self.wall_time_s if self.wall_time_s > 0 else 0.0

    @property
    def regularized_fraction(self):
        """Events made elastic by the TC model or the cutoff, per event."""
        return (self.tc_elastic_collisions + self.cutoff_elastic_collisions) / self.events if self.events else 0.0
