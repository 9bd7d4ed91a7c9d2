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

Everything here takes numpy arrays, pandas DataFrames and plain values and
returns the same; no file I/O.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .haff import COLLAPSE_MARGIN, MIN_POINTS, WINDOW_DEPTH, fit_window, k_fit

Z95 = 1.959963984540054


# -- special functions (no scipy) --------------------------------------------


def _digamma(x):
    x = float(x)
    out = 0.0
    while x < 10.0:
        out -= 1.0 / x
        x += 1.0
    f = 1.0 / (x * x)
    return out + math.log(x) - 0.5 / x - f * (1 / 12 - f * (1 / 120 - f * (1 / 252 - f * (1 / 240 - f / 132))))


def _trigamma(x):
    x = float(x)
    out = 0.0
    while x < 10.0:
        out += 1.0 / (x * x)
        x += 1.0
    f = 1.0 / (x * x)
    return out + 1.0 / x + 0.5 * f + (1.0 / x) * f * (1 / 6 - f * (1 / 30 - f * (1 / 42 - f / 30)))


def log_variance_bias(dof):
    """E[ln s^2] - ln sigma^2 for a normal sample variance with ``dof`` degrees of freedom."""
    return _digamma(0.5 * dof) - math.log(0.5 * dof)


def log_variance_var(dof):
    """var[ln s^2] for a normal sample variance with ``dof`` degrees of freedom."""
    return _trigamma(0.5 * dof)


# -- weighted least squares ----------------------------------------------------


def wls(X, y, se):
    """Weighted least squares with known errors; a dict.

    ``beta``, ``cov`` (from the errors alone, not rescaled), ``chi2``, ``dof``,
    ``chi2_per_dof`` (nan without dof), ``residuals`` (y - X beta) and
    ``pulls`` (residuals / se).
    """
    X = np.asarray(X, float)
    y = np.asarray(y, float)
    se = np.asarray(se, float)
    w = 1.0 / se**2
    A = X.T @ (w[:, None] * X)
    cov = np.linalg.pinv(A)
    beta = cov @ (X.T @ (w * y))
    resid = y - X @ beta
    chi2 = float(np.sum(w * resid**2))
    dof = int(X.shape[0] - np.linalg.matrix_rank(A))
    return {"beta": beta, "cov": cov, "chi2": chi2, "dof": dof,
            "chi2_per_dof": chi2 / dof if dof > 0 else math.nan, "residuals": resid, "pulls": resid / se}


def chi2_quantile95(dof):
    """The 95 % point of chi^2 with ``dof`` degrees of freedom (exact for 1 and 2,
    Wilson-Hilferty beyond: within 0.5 % for dof >= 3)."""
    if dof == 1:
        return 3.841458820694124
    if dof == 2:
        return 5.991464547107979
    h = 2.0 / (9.0 * dof)
    return dof * (1.0 - h + 1.6448536269514722 * math.sqrt(h)) ** 3


def _scaled(se, chi2_per_dof, dof):
    """se inflated by sqrt(chi2/dof) only where the fit is rejected at the 5 % level.

    With calibrated errors a chi^2 within its 95 % range is noise and
    inflating by it (Birge ratio) over-reports, most at small dof (by ~20 %
    for dof = 1, measured); a rejected fit means the model is wrong at this
    precision, and the scatter is then the honest error.
    """
    if dof > 0 and np.isfinite(chi2_per_dof) and chi2_per_dof * dof > chi2_quantile95(dof):
        return se * math.sqrt(chi2_per_dof)
    return se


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
    lc = np.log(t["one_minus_alpha2"].values.astype(float))
    ln_n = np.log(t["n"].values.astype(float))
    y = np.log(t["sd_one"].values ** 2) - np.array([log_variance_bias(d) for d in dof])
    se = np.sqrt([log_variance_var(d) for d in dof])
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
    fit = wls(np.column_stack(cols), y - fixed, se)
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
    model.update(cov=cov.tolist(), chi2_per_dof=fit["chi2_per_dof"], dof=fit["dof"], points=int(len(t)),
                 seed_dof=int(dof.sum()),
                 description="var of one seed's slope = exp(ln_A) (1 - alpha^2)^c_exponent n^-n_exponent")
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


# -- (b) the alpha-dependence of k_alpha -------------------------------------------------


def k_alpha_fit(table, se_column="k_alpha_se", degree=1, by_n=True):
    """Fit k_alpha = a + b (1 - alpha^2) (+ ... up to ``degree``) weighted by ``se_column``.

    Returns ``(summary, residuals)``: summary one row per n (or one row with
    n = 0 for all points together if ``by_n`` is False) with a (k at alpha ->
    1), a_se, b, b_se, cov_ab, k_at (a list: the fitted k at each alpha of
    the group), chi2_per_dof, dof, points; residuals one row per point with
    n, alpha, k_alpha, fitted, residual, pull.
    """
    t = table[np.isfinite(table["k_alpha"]) & np.isfinite(table[se_column]) & (table[se_column] > 0)]
    groups = t.groupby("n") if by_n else [(0, t)]
    rows, res = [], []
    for n, g in groups:
        c = g["one_minus_alpha2"].values
        X = np.column_stack([c**d for d in range(degree + 1)])
        if len(g) < degree + 1:
            continue
        f = wls(X, g["k_alpha"].values, g[se_column].values)
        row = {"n": int(n), "degree": degree, "points": int(len(g)), "dof": f["dof"], "chi2_per_dof": f["chi2_per_dof"],
               "a": float(f["beta"][0]), "a_se": float(math.sqrt(f["cov"][0, 0])),
               "b": float(f["beta"][1]) if degree >= 1 else math.nan,
               "b_se": float(math.sqrt(f["cov"][1, 1])) if degree >= 1 else math.nan,
               "cov_ab": float(f["cov"][0, 1]) if degree >= 1 else math.nan}
        row["a_se_scaled"] = _scaled(row["a_se"], row["chi2_per_dof"], row["dof"])
        row["b_se_scaled"] = _scaled(row["b_se"], row["chi2_per_dof"], row["dof"])
        rows.append(row)
        for (_, p), fitted, r, pull in zip(g.iterrows(), X @ f["beta"], f["residuals"], f["pulls"]):
            res.append({"n": int(p["n"]), "alpha": float(p["alpha"]), "k_alpha": float(p["k_alpha"]),
                        "se": float(p[se_column]), "fitted": float(fitted), "residual": float(r), "pull": float(pull)})
    return pd.DataFrame(rows), pd.DataFrame(res)


# -- (c) does k grow with n? ------------------------------------------------------------


def k_growth(table, se_column="k_alpha_se"):
    """Slope of k_alpha against log10 n: per alpha, and pooled (one slope, an intercept per alpha).

    Returns ``(per_alpha, pooled)``: per_alpha one row per alpha with at least
    two n (slope, slope_se from the errors, chi2_per_dof, slope_se_scaled =
    se * sqrt(chi2/dof) if the straight line is rejected at 5 % else se, ci95_low/high = slope -+ 1.96 slope_se_scaled,
    n_min, n_max, points); pooled a dict with the same keys for the common slope.
    """
    t = table[np.isfinite(table["k_alpha"]) & np.isfinite(table[se_column]) & (table[se_column] > 0)]
    rows = []

    def summary(f, idx, extra):
        s = float(f["beta"][idx])
        se = float(math.sqrt(f["cov"][idx, idx]))
        scaled = _scaled(se, f["chi2_per_dof"], f["dof"])
        return {**extra, "slope": s, "slope_se": se, "chi2_per_dof": f["chi2_per_dof"], "dof": f["dof"],
                "slope_se_scaled": scaled, "ci95_low": s - Z95 * scaled, "ci95_high": s + Z95 * scaled}

    for alpha, g in t.groupby("alpha"):
        if g["n"].nunique() < 2:
            continue
        x = np.log10(g["n"].values.astype(float))
        f = wls(np.column_stack([np.ones_like(x), x]), g["k_alpha"].values, g[se_column].values)
        rows.append(summary(f, 1, {"alpha": float(alpha), "points": int(len(g)),
                                   "n_min": int(g["n"].min()), "n_max": int(g["n"].max()),
                                   "k_at_n_min": float(f["beta"][0] + f["beta"][1] * x.min())}))
    per_alpha = pd.DataFrame(rows)
    pooled = {}
    keep = t[t.groupby("alpha")["n"].transform("nunique") >= 2]
    if len(keep) >= 3:
        alphas = np.sort(keep["alpha"].unique())
        X = np.column_stack([(keep["alpha"].values == a).astype(float) for a in alphas]
                            + [np.log10(keep["n"].values.astype(float))])
        f = wls(X, keep["k_alpha"].values, keep[se_column].values)
        pooled = summary(f, len(alphas), {"alpha": "pooled", "points": int(len(keep)),
                                          "n_min": int(keep["n"].min()), "n_max": int(keep["n"].max())})
    return per_alpha, pooled


# -- (d) the old single k, for comparison ----------------------------------------------------


def k_origin(table, se_column="se_sample"):
    """The old summary: slope k of 2 gamma against 1 - alpha^2 through the origin, per n.

    With ``se_column='se_sample'`` this is exactly ``haff.k_table``'s k (weights
    1/se^2 from each point's own seeds, error inflated by sqrt(chi2/dof)):
    kept as a labelled comparison, not as a result.  With
    ``se_column='two_gamma_se'`` (the variance model) the weights are honest,
    but the model k_alpha = const is still wrong at this precision (see
    chi2_per_dof); its error is inflated by sqrt(chi2/dof) only where the
    fit is rejected at 5 %.  Rows: n, label, k, k_se, chi2_per_dof, points.
    """
    label = {"se_sample": "old: through the origin, weights from each point's own seeds"}.get(
        se_column, f"through the origin, weights 1/{se_column}^2")
    rows = []
    for n, g in table.groupby("n"):
        if se_column == "se_sample":
            k, k_se, chi2, m = k_fit(g["one_minus_alpha2"], g["two_gamma"], g[se_column])
        else:
            ok = np.isfinite(g["two_gamma"].values) & np.isfinite(g[se_column].values) & (g[se_column].values > 0)
            m = int(ok.sum())
            if m == 0:
                continue
            f = wls(g["one_minus_alpha2"].values[ok, None], g["two_gamma"].values[ok], g[se_column].values[ok])
            k, chi2 = float(f["beta"][0]), f["chi2_per_dof"]
            k_se = _scaled(float(math.sqrt(f["cov"][0, 0])), chi2, f["dof"])
        rows.append({"n": int(n), "label": label, "weights": se_column, "k": k, "k_se": k_se,
                     "chi2_per_dof": chi2, "points": m})
    return pd.DataFrame(rows)


# -- every reported number of one ensemble, in long form (for calibration) -------------------


def estimator_numbers(table, model=None, n_exponent=None, c_exponent=None):
    """Every number the estimator reports for one ensemble, with its error; a long DataFrame.

    ``table`` from :func:`point_table`.  The variance model is fitted here
    unless given.  Columns: quantity (a readable name), kind (two_gamma,
    k_alpha, a, b, k_origin_old, k_origin_model, slope_log10n, pooled_slope),
    n, alpha, value, se.  Feed the rows of R independent replicate ensembles
    to :func:`calibration_table`.
    """
    if model is None:
        model = fit_variance_model(table, n_exponent=n_exponent, c_exponent=c_exponent)
    t = with_model_errors(table, model)
    rows = []

    def add(kind, n, alpha, value, se, quantity):
        rows.append({"quantity": quantity, "kind": kind, "n": n, "alpha": alpha, "value": float(value), "se": float(se)})

    for _, p in t.iterrows():
        add("two_gamma", int(p["n"]), float(p["alpha"]), p["two_gamma"], p["two_gamma_se"], f"2gamma n={int(p['n'])} alpha={p['alpha']:g}")
        add("two_gamma_sample", int(p["n"]), float(p["alpha"]), p["two_gamma"], p["se_sample"], f"2gamma (own-seed se) n={int(p['n'])} alpha={p['alpha']:g}")
        add("k_alpha", int(p["n"]), float(p["alpha"]), p["k_alpha"], p["k_alpha_se"], f"k_alpha n={int(p['n'])} alpha={p['alpha']:g}")
    summary, _ = k_alpha_fit(t)
    for _, r in summary.iterrows():
        add("a", int(r["n"]), math.nan, r["a"], r["a_se_scaled"], f"a (k at alpha->1) n={int(r['n'])}")
        add("b", int(r["n"]), math.nan, r["b"], r["b_se_scaled"], f"b (dk/d(1-alpha^2)) n={int(r['n'])}")
    for se_column, kind in (("se_sample", "k_origin_old"), ("two_gamma_se", "k_origin_model")):
        for _, r in k_origin(t, se_column).iterrows():
            add(kind, int(r["n"]), math.nan, r["k"], r["k_se"], f"{kind} n={int(r['n'])}")
    per_alpha, pooled = k_growth(t)
    for _, r in per_alpha.iterrows():
        add("slope_log10n", math.nan, float(r["alpha"]), r["slope"], r["slope_se_scaled"], f"dk/dlog10n alpha={r['alpha']:g}")
    if pooled:
        add("pooled_slope", math.nan, math.nan, pooled["slope"], pooled["slope_se_scaled"], "dk/dlog10n pooled")
    return pd.DataFrame(rows)


# -- (e) calibration against replicate scatter ------------------------------------------------


def calibration_table(numbers):
    """Reported errors against the scatter of independent replicates; a DataFrame.

    ``numbers``: long rows (replicate, quantity, kind, value, se), e.g. the
    concatenated :func:`estimator_numbers` of R >= 10 independent replicate
    ensembles.  One row per quantity: R, mean value, ``sd`` (over
    replicates), ``se_mean`` (mean reported se), ``se_rms``, ``ratio`` =
    se_mean/sd and ``ratio_se`` (its sampling error: relative
    sqrt(1/(2(R-1)) + cv(se)^2/R), cv(se) the spread of the reported se over
    replicates), ``z`` = (ratio - 1)/ratio_se.  Then one row per kind
    (quantity = 'all <kind>'): the geometric mean of the ratios of that kind,
    with the error of that mean (from the per-quantity ratio_se; the
    quantities are independent only if their points are).
    """
    rows = []
    for (quantity, kind), g in numbers.groupby(["quantity", "kind"], sort=False):
        v = g["value"].values.astype(float)
        se = g["se"].values.astype(float)
        ok = np.isfinite(v) & np.isfinite(se)
        v, se = v[ok], se[ok]
        R = v.size
        if R < 3:
            continue
        sd = float(v.std(ddof=1))
        se_mean = float(se.mean())
        cv = float(se.std(ddof=1) / se_mean) if se_mean > 0 else math.nan
        ratio = se_mean / sd if sd > 0 else math.nan
        rel = math.sqrt(1.0 / (2.0 * (R - 1)) + cv**2 / R)
        rows.append({"quantity": quantity, "kind": kind, "R": int(R), "mean": float(v.mean()), "sd": sd,
                     "se_mean": se_mean, "se_rms": float(math.sqrt(np.mean(se**2))), "se_cv": cv,
                     "ratio": ratio, "ratio_se": ratio * rel, "z": (ratio - 1.0) / (ratio * rel)})
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    summary = []
    for kind, g in out.groupby("kind", sort=False):
        lr = np.log(g["ratio"].values)
        w = 1.0 / (g["ratio_se"].values / g["ratio"].values) ** 2
        m = float(np.sum(w * lr) / np.sum(w))
        e = float(1.0 / math.sqrt(np.sum(w)))
        r = math.exp(m)
        summary.append({"quantity": f"all {kind}", "kind": kind, "R": int(g["R"].min()), "mean": math.nan,
                        "sd": math.nan, "se_mean": math.nan, "se_rms": math.nan, "se_cv": math.nan,
                        "ratio": r, "ratio_se": r * e, "z": (r - 1.0) / (r * e), "quantities": int(len(g))})
    return pd.concat([out, pd.DataFrame(summary)], ignore_index=True)


# -- (f) velocity moments with errors from per-seed moments ----------------------------------


def seed_moments(velocities, orders=(2, 4, 6)):
    """Per-seed moments <c^k> of c = v/sqrt(<v^2>) (each seed scaled by its own
    temperature, so <c^2> = 1); an array (seeds, len(orders)).

    ``velocities``: a list of 1-D arrays (one per seed; lengths may differ).
    """
    out = []
    for v in velocities:
        v = np.asarray(v, float)
        c = v / math.sqrt(np.mean(v * v))
        out.append([np.mean(c**k) for k in orders])
    return np.asarray(out)


def moment_summary(m2, m4, m6=None):
    """Moments and kurtosis over seeds with standard errors; a dict.

    ``m2``, ``m4`` (and optionally ``m6``): per-seed moments <c^2>, <c^4>
    (<c^6>), arrays (S,) or (S, K) for K times.  The kurtosis is the ratio of
    the seed means, <c^4>/<c^2>^2, with its delta-method error from the
    per-seed covariance of (m2, m4); ``kurtosis_seed_mean`` (the mean of the
    per-seed ratios) and its se are given as a cross-check.  Keys: seeds, m2,
    m2_se, m4, m4_se, (m6, m6_se), kurtosis, kurtosis_se,
    kurtosis_seed_mean, kurtosis_seed_mean_se (arrays of shape (K,) or floats).
    """
    m2 = np.asarray(m2, float)
    m4 = np.asarray(m4, float)
    S = m2.shape[0]
    if S < 2:
        raise ValueError("moment_summary needs at least two seeds for an error")
    a, b = m2.mean(axis=0), m4.mean(axis=0)
    va, vb = m2.var(axis=0, ddof=1), m4.var(axis=0, ddof=1)
    cab = ((m2 - a) * (m4 - b)).sum(axis=0) / (S - 1)
    K = b / a**2
    # K = b/a^2: dK/db = 1/a^2, dK/da = -2 b/a^3
    varK = (vb / a**4 + 4 * b * b * va / a**6 - 4 * b * cab / a**5) / S
    ks = m4 / m2**2
    out = {"seeds": int(S), "m2": a, "m2_se": np.sqrt(va / S), "m4": b, "m4_se": np.sqrt(vb / S),
           "kurtosis": K, "kurtosis_se": np.sqrt(np.maximum(varK, 0.0)),
           "kurtosis_seed_mean": ks.mean(axis=0), "kurtosis_seed_mean_se": ks.std(axis=0, ddof=1) / math.sqrt(S)}
    if m6 is not None:
        m6 = np.asarray(m6, float)
        out["m6"] = m6.mean(axis=0)
        out["m6_se"] = m6.std(axis=0, ddof=1) / math.sqrt(S)
    if np.ndim(K) == 0:
        out = {k: (float(v) if isinstance(v, np.ndarray) or isinstance(v, np.floating) else v) for k, v in out.items()}
    return out
