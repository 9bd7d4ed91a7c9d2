"""Estimators of the late-time regime: power laws in physical time fitted over
a window set in advance, cluster masses from a gap rule, and the statistics
over seeds (plain and paired).

Time is measured in initial collision times, ``s = t omega0`` with
``omega0 = (n/L) <|v_i - v_j|>`` at t = 0 (:func:`.physics.initial_collision_frequency`).
"""

from __future__ import annotations

import math

import numpy as np

from .physics import initial_collision_frequency


def fit_window(s_end, decades):
    """The fit window of a run that ended at ``s_end``: its last ``decades`` decades of t."""
    return float(s_end) * 10.0 ** -float(decades), float(s_end)


def power_law(s, y, lo, hi):
    """Least-squares slope of ``y`` (a log) against ln s over ``lo <= s <= hi``
    and the number of points used (nan if fewer than 3)."""
    s = np.asarray(s, float)
    y = np.asarray(y, float)
    m = (s >= lo * (1 - 1e-12)) & (s <= hi * (1 + 1e-12)) & (s > 0) & np.isfinite(y)
    if m.sum() < 3:
        return math.nan, int(m.sum())
    return float(np.polyfit(np.log(s[m]), y[m], 1)[0]), int(m.sum())


def mean_se(values):
    """Mean, standard error over seeds (nan for one seed) and count, ignoring nan."""
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    if v.size == 0:
        return math.nan, math.nan, 0
    se = float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else math.nan
    return float(v.mean()), se, int(v.size)


def paired(a, b):
    """Mean and standard error of ``a[seed] - b[seed]`` over the seeds both have."""
    common = sorted(set(a) & set(b))
    return mean_se([a[k] - b[k] for k in common])


def run_curve(run):
    """(s, ln T/T0, tau) of an engine run, with its final state appended when the
    run went on past its last record (a run ending at t_end)."""
    omega0 = initial_collision_frequency(run.attrs)
    t = np.asarray(run["physical_time"].values, float)
    ln_t = np.asarray(run["ln_T"].values, float)
    tau = np.asarray(run["tau"].values, float)
    ln_t0 = ln_t[0]
    final_t = float(run.attrs.get("final_t", math.nan))
    if math.isfinite(final_t) and final_t > t[-1]:
        t = np.append(t, final_t)
        ln_t = np.append(ln_t, float(run.attrs["final_ln_T"]))
        tau = np.append(tau, float(run.attrs.get("final_tau", math.nan)))
    return t * omega0, ln_t - ln_t0, tau


def cluster_count(gap, mean_gap, gap_fraction):
    """Clusters on a ring: every gap above ``gap_fraction * mean_gap`` separates two
    (every grain belongs to one; at least one cluster)."""
    return max(1, int(np.count_nonzero(np.asarray(gap) > gap_fraction * mean_gap)))


def cluster_masses(gap, mean_gap, gap_fraction):
    """Number of clusters, mean mass n/clusters and mass-weighted mean mass sum m^2 / n of a ring's gaps."""
    gap = np.asarray(gap, float)
    n = gap.size
    cut = np.flatnonzero(gap > gap_fraction * mean_gap)
    if cut.size <= 1:
        return 1, float(n), float(n)
    sizes = np.diff(np.append(cut, cut[0] + n))  # grains from one cut to the next, around the ring
    return int(cut.size), float(n / cut.size), float(np.sum(sizes.astype(float) ** 2) / n)


def correlation_mass(v):
    """Grains moving together: twice the smallest lag k in grain index (linearly
    interpolated) at which the velocity autocorrelation around the ring,
    C(k) = <dv_i dv_(i+k)> / <dv^2> with dv = v - <v>, falls below 1/2.

    It needs no threshold on gaps or velocities (a cluster of the inelastic gas
    with a velocity cutoff is no tight object: its grains spread at speeds of
    order delta); for clusters of equal mass m moving independently it is m/2.
    """
    v = np.asarray(v, float)
    dv = v - v.mean()
    if dv.size < 2 or not np.any(dv):
        return math.nan
    f = np.fft.rfft(dv)
    c = np.fft.irfft(f * np.conj(f), n=dv.size)
    c = c / c[0]
    below = np.flatnonzero(c[: dv.size // 2 + 1] < 0.5)
    if below.size == 0:
        return math.nan
    k = int(below[0])
    return 2.0 * float(k - 1 + (c[k - 1] - 0.5) / (c[k - 1] - c[k]))


def ring_gaps(x, length):
    """Gaps of sorted positions on a ring, the last across the seam."""
    x = np.asarray(x, float)
    return np.append(np.diff(x), x[0] + length - x[-1])


def on_grid(s, y, grid):
    """``y`` interpolated linearly in ln s onto ``grid`` (nan outside the run's range)."""
    s = np.asarray(s, float)
    m = s > 0
    out = np.interp(np.log(grid), np.log(s[m]), np.asarray(y, float)[m], left=np.nan, right=np.nan)
    return out


def local_slope(s, y, centres, half_decades):
    """The local exponent -d y / d ln s at each of ``centres``: the least-squares
    slope of ``y`` against ln s over ``centre * 10^(-h) <= s <= centre * 10^h``
    (h = ``half_decades``), negated (so that T ~ t^-beta gives beta); NaN where
    fewer than 3 points of ``s`` lie in a window (a window is cut at the data's ends)."""
    s = np.asarray(s, float)
    y = np.asarray(y, float)
    ok = (s > 0) & np.isfinite(y)
    ls, y = np.log(s[ok]), y[ok]
    out = np.full(len(centres), np.nan)
    h = float(half_decades) * math.log(10.0)
    for k, c in enumerate(np.log(np.asarray(centres, float))):
        if c - h < ls[0] - 1e-12 or c + h > ls[-1] + 1e-12:
            continue  # a window running off the record would be one-sided
        m = (ls >= c - h - 1e-12) & (ls <= c + h + 1e-12)
        if m.sum() >= 3:
            out[k] = -float(np.polyfit(ls[m], y[m], 1)[0])
    return out


def band(rows):
    """Mean, standard error over seeds and count at each point of ``rows`` (seeds x points; NaN ignored)."""
    a = np.asarray(rows, float)
    count = np.sum(np.isfinite(a), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.nanmean(np.where(count > 0, a, 0.0), axis=0) if a.size else np.array([])
        sd = np.array([np.nanstd(a[:, k], ddof=1) if count[k] > 1 else np.nan for k in range(a.shape[1])])
        se = sd / np.sqrt(np.maximum(count, 1))
    mean = np.where(count > 0, mean, np.nan)
    return mean, se, count
