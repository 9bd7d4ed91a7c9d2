"""The clock-stall criterion applied to run files (analysis side).

The criterion itself lives in the run layer (:mod:`granular_gas.collapse`),
which judges every run as it ends; its names are re-exported here for the
analysis code.  :func:`detect_in_run` applies it to a run's records (for a
file written before every run was judged, or with other parameters);
:func:`slow_onset` reads the run's own judgement where it has one.
"""

from __future__ import annotations

import numpy as np

from ..collapse import (  # noqa: F401 (re-exported)
    ONSET_LEVEL, SPAN, THRESHOLD, clock_ratio, detect_slow_collapse, initial_collision_frequency,
)


def detect_in_run(run, **kw):
    """:func:`detect_slow_collapse` on a run's records, given as a mapping with
    ``tau``, ``ln_T``, ``ln_physical_time`` (or ``physical_time``), optionally ``zero_time_collisions``,
    and ``attrs`` with ``n``, ``length``, ``v_max``, ``init`` (an
    ``xarray.Dataset`` from :func:`granular_gas.simulate` qualifies)."""

    def get(key):
        try:
            return np.asarray(run[key])
        except KeyError:
            return None

    attrs = run.attrs
    ln_t = get("ln_physical_time")
    return detect_slow_collapse(
        get("tau"), get("ln_T"), t=get("physical_time") if ln_t is None else None, ln_t=ln_t,
        n=int(attrs["n"]), length=float(attrs["length"]), v_max=float(attrs.get("v_max", 1.0)),
        init=str(attrs.get("init", "uniform")), zero_time=get("zero_time_collisions"), **kw)


def slow_onset(run):
    """(onset tau, onset t) of a run's stalled clock, or (None, None): from the
    run's attributes where simulate() judged it already, else from its record."""
    attrs = run.attrs
    if "slow_collapse_detected" in attrs:
        if int(attrs["slow_collapse_detected"]):
            return float(attrs["slow_collapse_tau"]), float(attrs["slow_collapse_t"])
        return None, None
    if "tau" not in getattr(run, "coords", {}):
        return None, None
    found = detect_in_run(run)
    return found["onset_tau"], found["onset_t"]
