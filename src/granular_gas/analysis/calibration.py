"""Errors against the scatter of independent replicates.

At the published points (:func:`scatter`, :func:`point_scatter`,
:func:`calibration_ratios`): the scatter of 2 gamma over replicates of a
point's own estimator (its seed count, record grid and fit window), from
which the variance model is fitted (:func:`granular_gas.analysis.errors.fit_scatter_model`),
and the ratio of each quoted se to that scatter.  For the propagation of
errors into derived numbers on synthetic ensembles (:func:`estimator_numbers`,
:func:`calibration_table`): every number the estimator reports, in long form.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .errors import fit_scatter_model, fit_variance_model, model_sd_one, with_model_errors
from .kfits import k_alpha_fit, k_growth, k_origin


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


# -- (f) at the published points: replicate scatter and the quoted se against it --------------


def scatter(values):
    """The sd of ``values`` (one estimate per independent replicate) and how well it is known; a dict.

    Keys: ``replicates`` (R, finite values), ``mean``, ``sd`` (ddof 1),
    ``kurtosis`` (the sample's m4/m2^2, 3 for a normal), ``sd_rel_se`` (the
    relative standard error of sd, sqrt((kurtosis - (R-3)/(R-1)) / (4R)):
    1/sqrt(2(R-1)) for normal values, larger for heavy tails) and
    ``ln_var_se`` = 2 sd_rel_se (the standard error of ln sd^2).
    """
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    R = int(v.size)
    if R < 3:
        return {"replicates": R, "mean": float(v.mean()) if R else math.nan, "sd": math.nan, "kurtosis": math.nan,
                "sd_rel_se": math.nan, "ln_var_se": math.nan}
    d = v - v.mean()
    m2 = float(np.mean(d * d))
    kurt = float(np.mean(d**4) / m2**2) if m2 > 0 else math.nan
    rel = math.sqrt(max(kurt - (R - 3.0) / (R - 1.0), 0.0) / (4.0 * R)) if np.isfinite(kurt) else math.nan
    return {"replicates": R, "mean": float(v.mean()), "sd": float(v.std(ddof=1)), "kurtosis": kurt,
            "sd_rel_se": rel, "ln_var_se": 2.0 * rel}


def point_scatter(replicates):
    """One row per (n, alpha) from the replicate estimates of that point; a DataFrame.

    ``replicates``: rows (n, alpha, seeds, replicate, two_gamma, se_sample),
    one per replicate (``seeds``: the seeds its estimate averaged).  Columns:
    n, alpha, seeds (the most common count), the :func:`scatter` keys of
    two_gamma, ``se_sample_mean`` (the mean of each replicate's own-seed se,
    sd/sqrt(seeds)) and ``sd_one_effective`` = sqrt(seeds) sd.
    """
    rows = []
    for (n, alpha), g in replicates.groupby(["n", "alpha"], sort=True):
        seeds = int(g["seeds"].mode().iloc[0])
        s = scatter(g["two_gamma"].values)
        rows.append({"n": int(n), "alpha": float(alpha), "seeds": seeds, **s,
                     "se_sample_mean": float(np.nanmean(g["se_sample"].values)),
                     "sd_one_effective": math.sqrt(seeds) * s["sd"]})
    return pd.DataFrame(rows)


def calibration_ratios(points, model, *, n_exponent=None, c_exponent=None):
    """The quoted se against the replicate scatter at each point; a new DataFrame.

    ``points`` from :func:`point_scatter`, ``model`` the variance model the
    quoted errors use.  Adds ``se_quoted`` = model sd_one(n, alpha)/sqrt(seeds),
    ``se_quoted_rel_uncertainty`` (the model's own, from its covariance),
    ``ratio`` = se_quoted/sd with ``ratio_se`` = ratio * sd_rel_se (the
    sampling error of the scatter only), ``z`` = (ratio - 1)/ratio_se,
    ``ratio_loo`` (the same with the model refitted without this point, by
    :func:`granular_gas.analysis.errors.fit_scatter_model` with the given
    fixed exponents: a prediction, not a fit; NaN where the rest cannot fix
    the model) and ``ratio_own_seeds`` = se_sample_mean/sd (each replicate's
    error from its own few seeds, for comparison).
    """
    out = points.reset_index(drop=True).copy()
    sd1, rel = model_sd_one(model, out["n"].values, out["alpha"].values)
    out["se_quoted"] = sd1 / np.sqrt(out["seeds"].values.astype(float))
    out["se_quoted_rel_uncertainty"] = rel
    out["ratio"] = out["se_quoted"] / out["sd"]
    out["ratio_se"] = out["ratio"] * out["sd_rel_se"]
    out["z"] = (out["ratio"] - 1.0) / out["ratio_se"]
    loo = []
    for i in range(len(out)):
        rest = out.drop(index=i)
        m = fit_scatter_model(rest, n_exponent=n_exponent, c_exponent=c_exponent) if len(rest) else None
        if m is None or m["rank_deficient"]:
            loo.append(math.nan)
            continue
        s1, _ = model_sd_one(m, out.loc[i, "n"], out.loc[i, "alpha"])
        loo.append(float(s1) / math.sqrt(out.loc[i, "seeds"]) / out.loc[i, "sd"])
    out["ratio_loo"] = loo
    out["ratio_own_seeds"] = out["se_sample_mean"] / out["sd"]
    return out
