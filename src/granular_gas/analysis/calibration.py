"""Every number the Haff estimator reports, in long form, and the calibration
of their errors against the scatter of independent replicate ensembles."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .errors import fit_variance_model, with_model_errors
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
