"""Slow inelastic collapses judged by a run's clock: the clock-stall criterion.

Part of the run layer: :func:`granular_gas.simulate` judges every run on
the clock series the driver samples for it (``RunResult.clock``), whatever
the run records; :mod:`granular_gas.analysis.collapse` applies the same
criterion to a run file's records.

The engine marks a collapse only when one grain takes part in
``collapse_run`` consecutive zero-time collisions or grains merge.  A
collapse that builds up over many collisions per grain is missed: the
collisions keep taking (tiny) non-zero time, ``tau`` keeps running, ln T
flattens and the physical clock all but stops.

Criterion
---------
In a homogeneous gas the collision rate per grain is
``d tau/dt = omega0 sqrt(T/T0)`` with ``omega0 = (n/L) <|v_i - v_j|>_0``
(``(n/L) 2 v_max/3`` for the uniform start, ``(n/L) 2 sigma/sqrt(pi)`` for
the Gaussian one, sigma^2 = v_max^2/3).  Over a stretch of tau the gas
therefore needs the physical time

    dt_hom = (1/omega0) * integral exp(-(ln T - ln T0)/2) d tau

(ln T linear between samples).  The *clock ratio* ``dt_hom / dt`` is 1 for
a homogeneous gas (within a few per cent at any n of the haff ensembles; it
falls slowly to ~0.8 as the distribution turns bimodal), grows to a few in
clustered but healthy gases, and jumps by orders of magnitude within one or
two tau when a collapse stalls the clock.  The ratio is formed over windows
of at least ``span`` tau (so that a window holds ``span * n / 2`` collisions
and its noise is small at any n) and computed in logarithms, so that it holds
where T or t leave the float range.

Onsets
------
A run is flagged when the ratio exceeds ``threshold`` (default 30) in some
window.  The *clock onset* (``onset_tau``, the run attribute
``slow_collapse_tau``) is the start of the stretch of consecutive windows,
ending at that first exceedance, in which the ratio stays above
``onset_level`` (default 2): the tau from which the gas took less than half
the physical time a homogeneous gas at the same temperatures would need for
the same collisions, continuously up to the stall.  It says where the clock
began to stall, not where the stall became obvious; its resolution is the
sample spacing.

It is not the engine's onset.  The engine's (``collapse_tau``, only where
the engine detects a collapse) is the first zero-time collision (a collision
the clock cannot resolve: it moves by at most one ulp) among the grains of
the collapse it detected.  A slow collapse first takes ever shorter,
still resolvable, times between collisions, so the clock onset comes
before zero-time collisions pile up, and how much before depends on the
clock's precision (see docs/collapse-onsets.md).
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pandas as pd

from .impl.observe import pair_moments

THRESHOLD = 30.0
ONSET_LEVEL = 2.0
SPAN = 1.0


def initial_collision_frequency(n, length, v_max=1.0, init="uniform"):
    """omega0 = (n/L) <|v_i - v_j|>_0 of independent initial velocities (a float).

    Uniform on [-v, v]: <|g|> = 2v/3; Gaussian with variance v^2/3:
    <|g|> = 2 sigma/sqrt(pi).
    """
    rho = float(n) / float(length)
    v = float(v_max)
    if init == "uniform":
        return rho * 2.0 * v / 3.0
    if init == "gaussian":
        return rho * 2.0 * (v / math.sqrt(3.0)) / math.sqrt(math.pi)
    raise ValueError(f"init must be 'uniform' or 'gaussian'; got {init!r}")


def _ln_initial_collision_frequency(n, length, v_max, init):
    """ln of :func:`initial_collision_frequency`, from logs: the product under- or
    overflows where L and v_max lie near the ends of the float range (-inf at v_max = 0)."""
    per_length_and_speed = initial_collision_frequency(n, 1.0, 1.0, init)  # (raises, naming init)
    if not v_max > 0:
        return -math.inf
    return math.log(per_length_and_speed) - math.log(length) + math.log(v_max)


def _ln_state_collision_frequency(n, length, v):
    """ln of (n/L) <|v_i - v_j|> over the pairs of the velocities ``v`` of a
    given start (x0, v0), in logs; -inf where no two differ."""
    v = np.asarray(v, dtype=float)
    speed = float(np.max(np.abs(v))) if v.size else 0.0
    if v.size < 2 or speed == 0.0:
        return -math.inf
    mean, _ = pair_moments(v / speed)
    if not mean > 0.0:
        return -math.inf
    return math.log(n) - math.log(length) + math.log(speed) + math.log(mean)


def _log_interval_time(dtau, a, b):
    """ln of integral over an interval of length dtau of exp(-l/2), l linear from a to b."""
    d = 0.5 * (b - a)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # (exp(-a/2) - exp(-b/2)) / d = exp(-a/2) * (1 - exp(-d)) / d = exp(-a/2) * (-expm1(-d)) / d
        small = np.abs(d) < 1e-8
        shape = np.where(small, 1.0 - 0.5 * d, -np.expm1(-d) / np.where(small, 1.0, d))
        return np.log(dtau) - 0.5 * a + np.log(shape)


def _logdiffexp(hi, lo):
    """ln(exp(hi) - exp(lo)) for hi >= lo (-inf where they are equal)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return hi + np.log(-np.expm1(np.minimum(lo - hi, 0.0)))


def _records(tau, ln_T, t, ln_t, zero_time):
    """The arrays of :func:`clock_ratio`, ``ln_t`` from ``t`` if not given, up to the first missing record."""
    tau = np.asarray(tau, float)
    ln_T = np.asarray(ln_T, float)
    if ln_t is None:
        if t is None:
            raise ValueError("clock_ratio needs t or ln_t")
        with np.errstate(divide="ignore"):
            ln_t = np.log(np.asarray(t, float))
    ln_t = np.asarray(ln_t, float)
    keep = np.isfinite(tau) & np.isfinite(ln_T) & ~np.isnan(ln_t)
    # the run's records end at the first missing one
    stop = int(np.argmin(keep)) if not keep.all() else keep.size
    z = None if zero_time is None else np.asarray(zero_time, float)[:stop]
    return tau[:stop], ln_T[:stop], ln_t[:stop], z


def _one_window(tau, span):
    """Whether the records ``tau`` hold one window of ``span`` (the first one's end is the last sample or before)."""
    return tau.size >= 2 and tau[-1] >= tau[0] + span * (1 - 1e-12)


def clock_ratio(tau, ln_T, t=None, ln_t=None, *, omega0, span=SPAN, zero_time=None):
    """The clock ratio dt_hom/dt over windows of at least ``span`` tau; a DataFrame.

    ``tau``, ``ln_T`` and one of ``t`` (physical time) or ``ln_t`` (its log,
    preferred where given: exact at any magnitude) are the records of one run;
    ``omega0`` its initial collision frequency (see
    :func:`initial_collision_frequency`).  Records past the run's end (non
    finite ln T) are dropped.  One row per window start ``i``: ``tau_start``,
    ``tau_end``, ``t_start``, ``ln_ratio`` (ln of dt_hom/dt; +inf where the
    clock did not move at all), ``ratio``, and, with ``zero_time`` (cumulative
    zero-time collisions at the records), ``zero_time_per_grain`` in the window.
    """
    with np.errstate(divide="ignore"):
        ln_omega0 = float(np.log(omega0))
    return pd.DataFrame(_windows(*_records(tau, ln_T, t, ln_t, zero_time), ln_omega0, span), columns=COLUMNS)


COLUMNS = ["tau_start", "tau_end", "t_start", "ln_ratio", "ratio", "zero_time_per_grain"]


def _windows(tau, ln_T, ln_t, z, ln_omega0, span):
    """:func:`clock_ratio`'s columns as a dict of arrays, from :func:`_records`' arrays
    and ln omega0 (no pandas: every run is judged, and a small call's table would cost more than the run)."""
    if not _one_window(tau, span) or not math.isfinite(ln_omega0):
        return {c: np.empty(0) for c in COLUMNS}
    l = ln_T - ln_T[0]
    seg = _log_interval_time(np.diff(tau), l[:-1], l[1:]) - ln_omega0
    # cumulative ln of dt_hom from record 0 (log-sum-exp, stable)
    cum = np.concatenate([[-np.inf], np.logaddexp.accumulate(seg)])
    ends = np.searchsorted(tau, tau + span * (1 - 1e-12), side="left")
    # windows start at every sample whose window ends inside the series
    count = int(np.argmax(ends >= tau.size)) if (ends >= tau.size).any() else tau.size - 1
    count = min(count, tau.size - 1)
    i = np.arange(count)
    j = np.maximum(ends[:count], i + 1)
    ln_hom = _logdiffexp(cum[j], cum[i])
    ln_dt = _logdiffexp(ln_t[j], ln_t[i])
    with np.errstate(invalid="ignore"):
        ln_r = np.where(np.isfinite(ln_dt), ln_hom - ln_dt, math.inf)
    return {
        "tau_start": tau[i], "tau_end": tau[j],
        "t_start": np.array([math.exp(x) if x < 709 else math.inf for x in ln_t[i]]),
        "ln_ratio": ln_r,
        "ratio": np.array([math.exp(min(x, 709.0)) for x in ln_r]),
        "zero_time_per_grain": np.full(count, math.nan) if z is None else z[j] - z[i],
    }


def detect_slow_collapse(tau, ln_T, t=None, ln_t=None, *, n, length, v_max=1.0, init="uniform", omega0=None,
                         zero_time=None, threshold=THRESHOLD, onset_level=ONSET_LEVEL, span=SPAN, ln_omega0=None):
    """Whether the physical clock stalled while tau ran; a dict.

    Keys: ``detected`` (bool), ``judged`` (False where the series is
    shorter than one window: then ``criterion`` says so), ``onset_tau``,
    ``onset_t`` (the clock onset: start of the stretch of windows with clock
    ratio above ``onset_level`` that first reaches ``threshold``, see the
    module's docstring; None if not detected), ``detected_tau`` (start of the first
    window above ``threshold``), ``max_ratio`` and ``max_ratio_tau`` (over the
    whole run), ``zero_time_after_onset`` (zero-time collisions from the onset
    to the end, if ``zero_time`` is given), ``criterion`` (a readable
    summary) and the parameters used.  ``ln_omega0``, its log, may be given
    instead of ``omega0`` (where it leaves the float range).
    """
    if ln_omega0 is not None:
        omega0 = math.exp(ln_omega0) if ln_omega0 < 709.0 else math.inf
    elif omega0 is None:
        omega0 = initial_collision_frequency(n, length, v_max, init)
        # where the product left the normal float range, its log from the logs
        normal = sys.float_info.min <= omega0 <= sys.float_info.max
        ln_omega0 = math.log(omega0) if normal else _ln_initial_collision_frequency(n, length, v_max, init)
    else:
        with np.errstate(divide="ignore"):
            ln_omega0 = float(np.log(omega0))
    table = _windows(*_records(tau, ln_T, t, ln_t, zero_time), ln_omega0, span)
    result = {
        "detected": False, "judged": False, "onset_tau": None, "onset_t": None, "detected_tau": None,
        "max_ratio": math.nan, "max_ratio_tau": math.nan, "zero_time_after_onset": None,
        "threshold": float(threshold), "onset_level": float(onset_level), "span": float(span), "omega0": float(omega0),
        "criterion": f"clock ratio dt_hom/dt over {span:g} tau > {threshold:g} (onset: ratio > {onset_level:g})",
    }
    if not math.isfinite(ln_omega0):
        result["criterion"] = (f"not judged: the start has no relative motion, so no homogeneous gas to compare the "
                               f"clock with ({result['criterion']})")
        return result
    if table["ln_ratio"].size == 0:
        covered = 0.0
        taus = np.asarray(tau, float)
        taus = taus[np.isfinite(taus)]
        if taus.size:
            covered = float(taus.max() - taus.min())
        result["criterion"] = (f"not judged: the clock series covers {covered:g} tau, less than one window of "
                               f"{span:g} tau of the criterion ({result['criterion']})")
        return result
    result["judged"] = True
    ln_r = table["ln_ratio"]
    k = int(np.argmax(ln_r))
    result["max_ratio"] = float(math.exp(min(ln_r[k], 709.0)))
    result["max_ratio_tau"] = float(table["tau_start"][k])
    above = np.nonzero(ln_r > math.log(threshold))[0]
    if above.size == 0:
        return result
    first = int(above[0])
    start = first
    low = math.log(onset_level)
    while start > 0 and ln_r[start - 1] > low:
        start -= 1
    result.update(detected=True, onset_tau=float(table["tau_start"][start]),
                  onset_t=float(table["t_start"][start]), detected_tau=float(table["tau_start"][first]))
    if zero_time is not None:
        z = np.asarray(zero_time, float)
        tau_arr = np.asarray(tau, float)
        i = int(np.searchsorted(tau_arr, result["onset_tau"]))
        finite = np.nonzero(np.isfinite(z))[0]
        result["zero_time_after_onset"] = int(z[finite[-1]] - z[i]) if finite.size else None
    return result


def judge(clock, params):
    """The slow-collapse attributes of a run from its clock series; a dict.

    ``clock`` is :attr:`granular_gas.result.RunResult.clock` (``tau``,
    ``ln_T``, ``ln_t``, ``zero_time`` and the sample spacing ``step_tau``),
    ``params`` the run's :class:`~granular_gas.params.RunParameters`.  The
    keys are present on every run: ``slow_collapse_detected`` (0/1) and
    ``slow_collapse_criterion`` (which says whether the run was too short to
    judge), and where detected ``slow_collapse_tau``/``slow_collapse_t``
    (the clock onset).
    """
    # an explicit start (a restart) is judged by its own speeds, not by v_max (unused then)
    ln_omega0 = None if params.x0 is None else _ln_state_collision_frequency(params.n, params.length, params.v0)
    found = detect_slow_collapse(clock["tau"], clock["ln_T"], ln_t=clock["ln_t"], n=params.n, length=params.length,
                                 v_max=params.v_max, init=params.init, zero_time=clock["zero_time"], ln_omega0=ln_omega0)
    attrs = {
        "slow_collapse_detected": int(found["detected"]),
        "slow_collapse_criterion": f"{found['criterion']}; on the run's clock sampled every {clock['step_tau']:g} tau",
    }
    if found["detected"]:
        attrs["slow_collapse_tau"] = found["onset_tau"]
        attrs["slow_collapse_t"] = found["onset_t"]
    return attrs
