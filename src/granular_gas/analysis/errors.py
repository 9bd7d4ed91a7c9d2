"""Honest error bars for 2 gamma, k and the velocity moments.

What was wrong
--------------
The old k (``haff.k_fit``) weights each (n, alpha) point by 1/se^2 with se
the standard error over 3 seeds.  A variance from 2 degrees of freedom is
itself uncertain by a factor of several (its 95 % range is 0.025-3.7 times
the truth), so the weights follow the noise: the point that happens to have a
small se dominates the fit and the reported error of k is too small.

The error model used here
-------------------------
2 gamma of a point is the mean over its S seeds of the per-seed least-squares
slopes of ln T(tau) over the fit window (the estimator of ``haff.fit_point``,
same window rule).  The variance of *one seed's* slope is smooth in n and
alpha; measured with 24 seeds at n = 300-3000 and alpha = 0.6-0.98 it is
``var_1 = A (1 - alpha^2)^p n^-q`` with p ~ 3 and q ~ 1 (ln T does a random
walk whose step variance per tau is ~ (1 - alpha^2)^2/n, and the first-e-fold
window lasts ~ 1/(1 - alpha^2) tau).  The model is fitted once per ensemble,
by least squares on ln s_1^2 of every point (s_1 the sample sd over seeds),
with the exact bias and variance of the log of a sample variance with
S - 1 degrees of freedom (digamma and trigamma of (S - 1)/2; normal slopes).
All points share three parameters, so the pooled error has the precision of
all the seeds of the ensemble instead of 2 degrees of freedom.  The error of
a point is then ``sqrt(var_1(n, alpha) / S)``, independent of the noise of
that point's own seeds, and ``chi2_per_dof`` of the log-variance fit says
whether the model fits (about 1 if it does).

Where the errors are quoted, the model is the calibration scene's
(:func:`fit_scatter_model`): the same form fitted to the scatter of 2 gamma
over independent replicates of the published points, each replicate the
point's own estimator, so that the quoted se is what the estimate's scatter
is (window choice and non-normal slopes included), not what the ensemble's
few seeds per point suggest.

Everything here takes numpy arrays, pandas DataFrames and plain values and
returns the same; no file I/O.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .haff import COLLAPSE_MARGIN, MIN_POINTS, WINDOW_DEPTH, fit_window
from .stats import log_variance_bias, log_variance_var, wls


# -- (a) per point: the per-seed slopes ------------------------------------------


def point_fit(tau, ln_T_seed, collapse_tau=None, *, depth=WINDOW_DEPTH, collapse_margin=COLLAPSE_MARGIN,
              min_points=MIN_POINTS):
    """2 gamma of one (n, alpha) point from its per-seed series; a dict.

    ``tau`` (K,), ``ln_T_seed`` (S, K; NaN past a run's end), ``collapse_tau``
    (S,) onsets (NaN: none; give the earlier of the engine's collapse_tau and
    :func:`collapse.detect_slow_collapse`'s onset).  The window rule is
    ``haff.fit_window`` on the mean over seeds.  Keys: ``slopes`` (per seed
    with a complete window), ``two_gamma`` (their mean), ``se_sample`` (sd/sqrt
    S), ``sd_one`` (sd of one seed), ``seeds``, ``window_tau_start``,
    ``window_tau_end``, ``window_length``, ``window_points``,
    ``window_end_reason``, ``status``.
    """
    tau = np.asarray(tau, float)
    y = np.atleast_2d(np.asarray(ln_T_seed, float))
    with np.errstate(all="ignore"):
        count = np.sum(np.isfinite(y), axis=0)
        mean = np.where(count > 0, np.nansum(np.where(np.isfinite(y), y, 0.0), axis=0) / np.maximum(count, 1), np.nan)
    earliest = None
    if collapse_tau is not None:
        c = np.asarray(collapse_tau, float)
        if np.any(np.isfinite(c)):
            earliest = float(np.nanmin(c))
    i0, i1, reason = fit_window(tau, mean, depth, earliest, collapse_margin)
    out = {"window_tau_start": float(tau[i0]) if i1 > i0 else math.nan,
           "window_tau_end": float(tau[i1 - 1]) if i1 > i0 else math.nan,
           "window_points": int(i1 - i0), "window_end_reason": reason,
           "earliest_collapse_tau": math.nan if earliest is None else earliest}
    out["window_length"] = out["window_tau_end"] - out["window_tau_start"]
    slopes = np.array([])
    if i1 - i0 >= min_points:
        t = tau[i0:i1]
        tc = t - t.mean()
        sxx = float(np.sum(tc * tc))
        rows = y[:, i0:i1]
        ok = np.all(np.isfinite(rows), axis=1)
        slopes = -(rows[ok] @ tc) / sxx
    s = slopes.size
    out.update(slopes=slopes, seeds=int(s), two_gamma=float(slopes.mean()) if s else math.nan,
               sd_one=float(slopes.std(ddof=1)) if s > 1 else math.nan)
    out["se_sample"] = out["sd_one"] / math.sqrt(s) if s > 1 else math.nan
    if i1 - i0 < min_points:
        out["status"] = "window too short"
    elif s == 0:
        out["status"] = "no complete seed in the window"
    elif s == 1:
        out["status"] = "one seed"
    else:
        out["status"] = "ok"
    return out


def point_table(points, **kw):
    """One row per (n, alpha) point; ``points`` are dicts with ``n``, ``alpha``,
    ``tau``, ``ln_T_seed`` and optionally ``collapse_tau`` (see :func:`point_fit`).

    Columns: n, alpha, one_minus_alpha2, seeds, two_gamma, se_sample, sd_one,
    the window columns and status (the per-seed slopes are dropped).
    """
    rows = []
    for p in points:
        r = point_fit(p["tau"], p["ln_T_seed"], p.get("collapse_tau"), **kw)
        r.pop("slopes")
        alpha = float(p["alpha"])
        rows.append({"n": int(p["n"]), "alpha": alpha, "one_minus_alpha2": 1.0 - alpha * alpha, **r})
    return pd.DataFrame(rows).sort_values(["n", "alpha"]).reset_index(drop=True)


# -- (a) the pooled variance model --------------------------------------------------


def fit_variance_model(table, n_exponent=None, c_exponent=None):
    """Fit var_1 = A (1 - alpha^2)^p n^-q to the per-point sample variances; a dict.

    ``table`` needs columns n, one_minus_alpha2, seeds, sd_one (as from
    :func:`point_table`); points with fewer than 2 seeds are skipped.  Fix
    ``n_exponent`` (q) or ``c_exponent`` (p) to a number to leave it out of
    the fit (needed when the ensemble has a single n or a single alpha).
    Keys: ``ln_A``, ``c_exponent``, ``n_exponent``, their ``*_se``, ``cov``
    (3x3 over (ln A, p, q), zero rows for fixed ones), ``chi2_per_dof`` of the
    log-variance fit (~1 if the model and normality hold), ``dof``,
    ``points``, ``seed_dof`` (the total degrees of freedom pooled).
    """
    t = table[np.isfinite(table["sd_one"]) & (table["seeds"] >= 2) & (table["sd_one"] > 0)]
    if len(t) == 0:
        raise ValueError("fit_variance_model needs points with at least 2 seeds")
    dof = t["seeds"].values - 1.0
    y = np.log(t["sd_one"].values ** 2) - np.array([log_variance_bias(d) for d in dof])
    se = np.sqrt([log_variance_var(d) for d in dof])
    model = _fit_log_variance(y, se, t["one_minus_alpha2"].values, t["n"].values, n_exponent, c_exponent)
    model.update(points=int(len(t)), seed_dof=int(dof.sum()), source="the ensemble's own seeds",
                 description="var of one seed's slope = exp(ln_A) (1 - alpha^2)^c_exponent n^-n_exponent")
    return model


def fit_scatter_model(points, n_exponent=None, c_exponent=None):
    """The variance model from the scatter of replicate estimates; a dict as :func:`fit_variance_model`'s.

    ``points``: one row per (n, alpha) with columns n, alpha, seeds (S, the
    seeds one estimate averages), replicates (R), ``sd`` (the sd of the
    estimate over the R replicates) and ``ln_var_se`` (the standard error of
    ln sd^2, e.g. from :func:`granular_gas.analysis.calibration.scatter`).
    The variance of one seed's slope that the scatter implies is S sd^2
    (the estimate is the mean of S seeds' slopes over a window chosen by
    those seeds, so this *effective* single-seed variance includes the
    window's own noise); the model var_1 = A (1 - alpha^2)^p n^-q is fitted
    to ln(S sd^2), less the small bias of the log of a sample variance with
    R - 1 degrees of freedom, weighted by ``ln_var_se``.
    """
    t = points[np.isfinite(points["sd"]) & (points["sd"] > 0) & np.isfinite(points["ln_var_se"])]
    if len(t) == 0:
        raise ValueError("fit_scatter_model needs points with a finite replicate scatter")
    alpha = t["alpha"].values.astype(float)
    dof = t["replicates"].values - 1.0
    y = np.log(t["seeds"].values * t["sd"].values ** 2) - np.array([log_variance_bias(d) for d in dof])
    model = _fit_log_variance(y, t["ln_var_se"].values.astype(float), 1.0 - alpha * alpha, t["n"].values,
                              n_exponent, c_exponent)
    model.update(points=int(len(t)), seed_dof=int(dof.sum()), source="replicate scatter at the calibration points",
                 description="effective var of one seed's slope = exp(ln_A) (1 - alpha^2)^c_exponent n^-n_exponent")
    return model


def _fit_log_variance(y, se, one_minus_alpha2, n, n_exponent, c_exponent):
    """Weighted least squares of ln var = ln_A + p ln(1 - alpha^2) - q ln n; p or q fixed where given."""
    lc = np.log(np.asarray(one_minus_alpha2, float))
    ln_n = np.log(np.asarray(n, float))
    cols, fixed = [np.ones_like(y)], np.zeros_like(y)
    names = ["ln_A"]
    if c_exponent is None:
        cols.append(lc)
        names.append("c_exponent")
    else:
        fixed += float(c_exponent) * lc
    if n_exponent is None:
        cols.append(-ln_n)
        names.append("n_exponent")
    else:
        fixed -= float(n_exponent) * ln_n
    X = np.column_stack(cols)
    fit = wls(X, y - fixed, se)
    full = {"ln_A": 0, "c_exponent": 1, "n_exponent": 2}
    cov = np.zeros((3, 3))
    values = {"ln_A": math.nan, "c_exponent": c_exponent, "n_exponent": n_exponent}
    for a, name in enumerate(names):
        values[name] = float(fit["beta"][a])
        for b, other in enumerate(names):
            cov[full[name], full[other]] = fit["cov"][a, b]
    model = {k: float(v) for k, v in values.items()}
    for name in full:
        model[name + "_se"] = float(math.sqrt(cov[full[name], full[name]]))
    model.update(cov=cov.tolist(), chi2_per_dof=fit["chi2_per_dof"], dof=fit["dof"],
                 rank_deficient=bool(np.linalg.matrix_rank(X) < X.shape[1]))
    return model


COV_NAMES = ("ln_A", "c_exponent", "n_exponent")


def model_row(model):
    """A variance model as one flat table row (its covariance as cov_<a>__<b> columns)."""
    row = {k: v for k, v in model.items() if k != "cov"}
    cov = np.asarray(model["cov"], float)
    for i, a in enumerate(COV_NAMES):
        for j, b in enumerate(COV_NAMES):
            row[f"cov_{a}__{b}"] = float(cov[i, j])
    return row


def model_from_row(row):
    """The inverse of :func:`model_row` (``row``: a mapping or a one-row DataFrame)."""
    if isinstance(row, pd.DataFrame):
        if len(row) != 1:
            raise ValueError(f"a variance model is one table row; got {len(row)}")
        row = row.iloc[0]
    model = {k: row[k] for k in row.keys() if not str(k).startswith("cov_")}
    for k in ("ln_A", "c_exponent", "n_exponent"):
        model[k] = float(model[k])
    model["cov"] = [[float(row[f"cov_{a}__{b}"]) for b in COV_NAMES] for a in COV_NAMES]
    return model


def model_sd_one(model, n, alpha):
    """sd of one seed's 2 gamma predicted by the variance model, and the relative
    uncertainty of that prediction (from the model's covariance); two arrays."""
    n = np.asarray(n, float)
    alpha = np.asarray(alpha, float)
    lc = np.log(1.0 - alpha * alpha)
    ln_var = model["ln_A"] + model["c_exponent"] * lc - model["n_exponent"] * np.log(n)
    cov = np.asarray(model["cov"])
    g = np.stack([np.ones_like(lc), lc, -np.log(n)], axis=-1)
    var_ln = np.einsum("...i,ij,...j->...", g, cov, g)
    return np.exp(0.5 * ln_var), 0.5 * np.sqrt(var_ln)


def with_model_errors(table, model):
    """The point table with model errors and k_alpha; a new DataFrame.

    Adds ``two_gamma_se`` (the model: sd_one(n, alpha)/sqrt(seeds)),
    ``two_gamma_se_rel_uncertainty``, ``k_alpha`` = 2 gamma/(1 - alpha^2),
    ``k_alpha_se`` (model) and ``k_alpha_se_sample`` (from the point's own seeds).
    """
    out = table.copy()
    sd1, rel = model_sd_one(model, out["n"].values, out["alpha"].values)
    seeds = np.maximum(out["seeds"].values.astype(float), 1.0)
    out["two_gamma_se"] = sd1 / np.sqrt(seeds)
    out["two_gamma_se_rel_uncertainty"] = rel
    c = out["one_minus_alpha2"].values
    out["k_alpha"] = out["two_gamma"].values / c
    out["k_alpha_se"] = out["two_gamma_se"].values / c
    out["k_alpha_se_sample"] = out["se_sample"].values / c
    return out
