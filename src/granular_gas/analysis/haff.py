"""Haff's law: the cooling rate 2 gamma from ln T(tau), and its slope k against 1 - alpha^2.

Window rule (objective, stated in advance, and not tuned to any value of k)
--------------------------------------------------------------------------
The fit uses the tau interval over which the *ensemble-mean* ln T has fallen
from its initial value by between ``depth[0]`` and ``depth[1]`` (default 0
and 1: the first e-fold of cooling).  Cooling depth, not tau, is the natural
clock here: Haff's law is ln T = ln T0 - 2 gamma tau, so a fixed depth is the
same stage of cooling for every alpha, and the homogeneous state is lost
after a roughly fixed number of e-folds.  The window also ends strictly
before the earliest inelastic collapse among the seeds, at
``collapse_margin`` times its tau.  A window with fewer than ``min_points``
records is reported as too short instead of being fitted.

Error bars
----------
Each seed's ln T(tau) is fitted by least squares over the common window; 2
gamma is the mean of the per-seed slopes and its error the standard error
over seeds (residuals inside one run are correlated in tau, so the
scatter between independent seeds is the honest measure).  k is the
weighted least-squares slope of 2 gamma against 1 - alpha^2 through the
origin (2 gamma vanishes for elastic grains), with weights 1/se^2; its error
is inflated by sqrt(chi^2/dof) when the points scatter more than their
error bars allow.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

WINDOW_DEPTH = (0.0, 1.0)
COLLAPSE_MARGIN = 0.9
MIN_POINTS = 5


def fit_window(tau, ln_t_mean, depth=WINDOW_DEPTH, earliest_collapse=None, collapse_margin=COLLAPSE_MARGIN):
    """Index range ``[i0, i1)`` of the fit window, and why it ends where it does."""
    drop = ln_t_mean[0] - ln_t_mean
    finite = np.isfinite(drop)
    inside = finite & (drop >= depth[0])
    if not inside.any():
        return 0, 0, "never cooled to the window's start"
    i0 = int(np.argmax(inside))
    beyond = np.nonzero(finite & (drop > depth[1]))[0]
    beyond = beyond[beyond > i0]
    i1 = int(beyond[0]) if beyond.size else int(np.nonzero(finite)[0][-1]) + 1
    reason = "depth" if beyond.size else "end of runs"
    if earliest_collapse is not None and np.isfinite(earliest_collapse):
        limit = collapse_margin * earliest_collapse
        j = int(np.searchsorted(tau, limit, side="left"))
        if j < i1:
            i1 = j
            reason = "collapse"
    return i0, max(i1, i0), reason


def fit_point(series, depth=WINDOW_DEPTH, collapse_margin=COLLAPSE_MARGIN, min_points=MIN_POINTS):
    """2 gamma with its standard error for one (n, alpha) series; a dict."""
    tau = series["tau"].values
    mean = series["ln_T_mean"].values
    onsets = series["collapse_tau"].values
    earliest = np.nanmin(onsets) if np.any(np.isfinite(onsets)) else None
    i0, i1, reason = fit_window(tau, mean, depth, earliest, collapse_margin)
    row = {
        "n": int(series.attrs["n"]),
        "alpha": float(series.attrs["alpha"]),
        "one_minus_alpha2": 1.0 - float(series.attrs["alpha"]) ** 2,
        "seeds": int(series.sizes["seed"]),
        "window_tau_start": float(tau[i0]) if i1 > i0 else math.nan,
        "window_tau_end": float(tau[i1 - 1]) if i1 > i0 else math.nan,
        "window_points": i1 - i0,
        "window_end_reason": reason,
        "depth_start": depth[0],
        "depth_end": depth[1],
        "collapsed_seeds": int(series["collapsed"].sum()),
        "earliest_collapse_tau": float(earliest) if earliest is not None else math.nan,
    }
    if i1 - i0 < min_points:
        row.update(two_gamma=math.nan, two_gamma_se=math.nan, status="window too short")
        return row
    per_seed = series["ln_T_seed"].values[:, i0:i1]
    t = tau[i0:i1]
    slopes = []
    for y in per_seed:
        if np.all(np.isfinite(y)):
            slopes.append(-np.polyfit(t, y, 1)[0])
    slopes = np.asarray(slopes)
    if slopes.size == 0:
        row.update(two_gamma=math.nan, two_gamma_se=math.nan, status="no complete seed in the window")
        return row
    two_gamma = float(slopes.mean())
    if slopes.size > 1:
        se = float(slopes.std(ddof=1) / math.sqrt(slopes.size))
        status = "ok"
    else:
        # one seed: the regression error, which understates the truth
        y = per_seed[0]
        coef = np.polyfit(t, y, 1)
        resid = y - np.polyval(coef, t)
        se = float(math.sqrt(np.sum(resid**2) / (t.size - 2) / np.sum((t - t.mean()) ** 2)))
        status = "one seed: regression error only"
    row.update(two_gamma=two_gamma, two_gamma_se=se, k_point=two_gamma / row["one_minus_alpha2"], status=status)
    return row


def fit_table(series_list, **kw):
    """One row per (n, alpha): see :func:`fit_point`."""
    rows = [fit_point(s, **kw) for s in series_list]
    return pd.DataFrame(rows).sort_values(["n", "alpha"]).reset_index(drop=True)


def k_fit(x, y, se):
    """Weighted slope through the origin of y = k x; (k, se_k, chi2/dof, points)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    se = np.asarray(se, float)
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(se) & (se > 0)
    x, y, se = x[ok], y[ok], se[ok]
    if x.size == 0:
        return math.nan, math.nan, math.nan, 0
    w = 1.0 / se**2
    sxx = np.sum(w * x * x)
    k = float(np.sum(w * x * y) / sxx)
    se_k = float(1.0 / math.sqrt(sxx))
    dof = x.size - 1
    chi2 = float(np.sum(w * (y - k * x) ** 2) / dof) if dof > 0 else math.nan
    if dof > 0 and chi2 > 1.0:
        se_k *= math.sqrt(chi2)
    return k, se_k, chi2, int(x.size)


def k_table(fits):
    """Slope k of 2 gamma against 1 - alpha^2 for each n, with its error."""
    rows = []
    for n, group in fits.groupby("n"):
        k, se_k, chi2, m = k_fit(group["one_minus_alpha2"], group["two_gamma"], group["two_gamma_se"])
        # diagnostic: a free intercept (theory: zero)
        ok = np.isfinite(group["two_gamma"].values)
        if ok.sum() >= 3:
            slope, intercept = np.polyfit(group["one_minus_alpha2"].values[ok], group["two_gamma"].values[ok], 1)
        else:
            slope = intercept = math.nan
        rows.append({
            "n": int(n), "k": k, "k_se": se_k, "chi2_per_dof": chi2, "alphas": m,
            "seeds_total": int(group["seeds"].sum()),
            "slope_free": float(slope), "intercept_free": float(intercept),
        })
    return pd.DataFrame(rows)
