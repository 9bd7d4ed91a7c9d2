"""What k_alpha = 2 gamma/(1 - alpha^2) does: its fit in 1 - alpha^2 per n, its
growth with log10 n per alpha and pooled, and the paper's single k through the
origin (kept as a labelled comparison)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .haff import k_fit
from .stats import Z95, chi2_quantile95, scaled_se, wls


# -- (b) the alpha-dependence of k_alpha -------------------------------------------------


def k_alpha_fit(table, se_column="k_alpha_se", degree=1, by_n=True):
    """Fit k_alpha = a + b (1 - alpha^2) (+ ... up to ``degree``) weighted by ``se_column``.

    Returns ``(summary, residuals)``: summary one row per n (or one row with
    n = 0 for all points together if ``by_n`` is False) with a (k at alpha ->
    1), a_se, b, b_se, cov_ab, k_at (a list: the fitted k at each alpha of
    the group), chi2_per_dof, dof, points; residuals one row per point with
    n, alpha, k_alpha, fitted, residual, pull.
    """
    t = _usable(table, se_column)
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
        row["a_se_scaled"] = scaled_se(row["a_se"], row["chi2_per_dof"], row["dof"])
        row["b_se_scaled"] = scaled_se(row["b_se"], row["chi2_per_dof"], row["dof"])
        rows.append(row)
        for (_, p), fitted, r, pull in zip(g.iterrows(), X @ f["beta"], f["residuals"], f["pulls"]):
            res.append({"n": int(p["n"]), "alpha": float(p["alpha"]), "k_alpha": float(p["k_alpha"]),
                        "se": float(p[se_column]), "fitted": float(fitted), "residual": float(r), "pull": float(pull)})
    return pd.DataFrame(rows), pd.DataFrame(res)


# -- (c) does k grow with n? ------------------------------------------------------------


def _usable(table, se_column):
    """The points with a finite k_alpha and a positive, finite error."""
    return table[np.isfinite(table["k_alpha"]) & np.isfinite(table[se_column]) & (table[se_column] > 0)]


def _lines_in_n(t, x_of_n, min_n, se_column):
    """Weighted straight lines of k_alpha against x(n): per alpha with at least ``min_n`` distinct n,
    then pooled over those alphas (an intercept per alpha, one common slope, the last coefficient).
    Yields ``(extent, the wls fit, x)``, ``extent`` the row's alpha (or "pooled"), points, n_min
    and n_max; the pooled fit needs three points."""
    def extent(alpha, g):
        return {"alpha": alpha, "points": int(len(g)), "n_min": int(g["n"].min()), "n_max": int(g["n"].max())}

    for alpha, g in t.groupby("alpha"):
        if g["n"].nunique() < min_n:
            continue
        x = x_of_n(g["n"].values.astype(float))
        yield extent(float(alpha), g), wls(np.column_stack([np.ones_like(x), x]), g["k_alpha"].values, g[se_column].values), x
    keep = t[t.groupby("alpha")["n"].transform("nunique") >= min_n]
    if len(keep) >= 3:
        alphas = np.sort(keep["alpha"].unique())
        x = x_of_n(keep["n"].values.astype(float))
        X = np.column_stack([(keep["alpha"].values == a).astype(float) for a in alphas] + [x])
        yield extent("pooled", keep), wls(X, keep["k_alpha"].values, keep[se_column].values), x


def _slope(f):
    """The slope (the fit's last coefficient), its error, and that error inflated by
    sqrt(chi2/dof) where the line is rejected at 5 %."""
    idx = len(f["beta"]) - 1
    se = float(math.sqrt(f["cov"][idx, idx]))
    return float(f["beta"][idx]), se, scaled_se(se, f["chi2_per_dof"], f["dof"])


def k_growth(table, se_column="k_alpha_se"):
    """Slope of k_alpha against log10 n: per alpha, and pooled (one slope, an intercept per alpha).

    Returns ``(per_alpha, pooled)``: per_alpha one row per alpha with at least
    two n (slope, slope_se from the errors, chi2_per_dof, slope_se_scaled =
    se * sqrt(chi2/dof) if the straight line is rejected at 5 % else se, ci95_low/high = slope -+ 1.96 slope_se_scaled,
    n_min, n_max, points); pooled a dict with the same keys for the common slope.
    """
    rows, pooled = [], {}
    for extent, f, x in _lines_in_n(_usable(table, se_column), np.log10, 2, se_column):
        s, se, scaled = _slope(f)
        head = extent if extent["alpha"] == "pooled" else {**extent, "k_at_n_min": float(f["beta"][0] + f["beta"][1] * x.min())}
        row = {**head, "slope": s, "slope_se": se, "chi2_per_dof": f["chi2_per_dof"], "dof": f["dof"],
               "slope_se_scaled": scaled, "ci95_low": s - Z95 * scaled, "ci95_high": s + Z95 * scaled}
        if extent["alpha"] == "pooled":
            pooled = row
        else:
            rows.append(row)
    return pd.DataFrame(rows), pooled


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
            k_se = scaled_se(float(math.sqrt(f["cov"][0, 0])), chi2, f["dof"])
        rows.append({"n": int(n), "label": label, "weights": se_column, "k": k, "k_se": k_se,
                     "chi2_per_dof": chi2, "points": m})
    return pd.DataFrame(rows)


# -- (e) a small-n effect: k_inf + c/n, and each n against the largest ---------------------

# the 1/n term is quoted as the excess of k at this n over k at n -> infinity
N_REF = 1000


def k_small_n(table, se_column="k_alpha_se", n_ref=N_REF):
    """k_alpha(n) = k_inf + d (n_ref/n) per alpha and pooled (one d, a k_inf per alpha).

    ``d`` = k(n_ref) - k_inf is the size of a finite-n excess falling as 1/n,
    the form a step at the smallest n takes (a straight line in log10 n,
    :func:`k_growth`, is weighted towards the many large n and blind to it).
    Returns ``(per_alpha, pooled)``: rows with alpha, points, n_min, n_max,
    k_inf, k_inf_se, d, d_se (from the errors), chi2_per_dof, dof,
    ``rejected`` (the model rejected at 5 %), d_se_scaled (inflated by
    sqrt(chi2/dof) only then), z = d/d_se_scaled; per alpha with at least
    three n (a dof), pooled over those.
    """
    rows, pooled = [], {}
    for extent, f, _ in _lines_in_n(_usable(table, se_column), lambda n: n_ref / n, 3, se_column):
        d, se, scaled = _slope(f)
        pooled_row = extent["alpha"] == "pooled"
        k_inf = (math.nan, math.nan) if pooled_row else (float(f["beta"][0]), float(math.sqrt(f["cov"][0, 0])))
        rejected = bool(f["dof"] > 0 and f["chi2_per_dof"] * f["dof"] > chi2_quantile95(f["dof"]))
        row = {**extent, "k_inf": k_inf[0], "k_inf_se": k_inf[1], "n_ref": int(n_ref), "d": d, "d_se": se,
               "chi2_per_dof": f["chi2_per_dof"], "dof": f["dof"], "rejected": rejected, "d_se_scaled": scaled,
               "z": d / scaled if scaled > 0 else math.nan}
        if pooled_row:
            pooled = row
        else:
            rows.append(row)
    return pd.DataFrame(rows), pooled


def k_vs_largest(table, se_column="k_alpha_se"):
    """Each n against the largest n of its alpha: k(n) - k(n_max) with its error; a DataFrame.

    The points are independent runs, so the difference's error is
    sqrt(se(n)^2 + se(n_max)^2).  Rows per (alpha, n < n_max): diff, diff_se,
    z; then per n (alpha = 'pooled') the weighted mean over alpha of the
    differences at that n, with its error and chi2_per_dof of their
    agreement (independent: each alpha has its own runs).
    """
    t = _usable(table, se_column)
    rows = []
    for alpha, g in t.groupby("alpha"):
        g = g.sort_values("n")
        if len(g) < 2:
            continue
        ref = g.iloc[-1]
        for _, p in g.iloc[:-1].iterrows():
            se = math.sqrt(p[se_column] ** 2 + ref[se_column] ** 2)
            diff = float(p["k_alpha"] - ref["k_alpha"])
            rows.append({"alpha": float(alpha), "n": int(p["n"]), "n_max": int(ref["n"]), "diff": diff, "diff_se": se,
                         "z": diff / se, "chi2_per_dof": math.nan, "alphas": 1})
    out = pd.DataFrame(rows)
    if out.empty:
        return pd.DataFrame(columns=["alpha", "n", "n_max", "diff", "diff_se", "z", "chi2_per_dof", "alphas"])
    pooled = []
    for n, g in out.groupby("n"):
        w = 1.0 / g["diff_se"].values ** 2
        m = float(np.sum(w * g["diff"].values) / np.sum(w))
        se = float(1.0 / math.sqrt(np.sum(w)))
        dof = len(g) - 1
        chi2 = float(np.sum(w * (g["diff"].values - m) ** 2) / dof) if dof > 0 else math.nan
        pooled.append({"alpha": "pooled", "n": int(n), "n_max": int(g["n_max"].max()), "diff": m, "diff_se": se,
                       "z": m / se, "chi2_per_dof": chi2, "alphas": int(len(g))})
    return pd.concat([out, pd.DataFrame(pooled)], ignore_index=True)
