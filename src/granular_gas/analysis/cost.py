"""Statistical error against CPU time: which (n, seeds) buys a given error soonest.

For every n of an ensemble and every number of seeds S in a ladder, 2 gamma
(or k) is fitted from the first S seeds only, with the same window rule as
the main fit, and set against the CPU seconds those S runs took (Snakemake's
benchmark records).  The deviation from kinetic theory is reported next to the
standard error, so that a bias larger than the error is visible.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .haff import COLLAPSE_MARGIN, WINDOW_DEPTH, fit_point, k_fit


def _subset(series, s):
    sub = series.isel(seed=slice(0, s))
    mean = np.nanmean(sub["ln_T_seed"].values, axis=0)
    return sub.assign(ln_T_mean=("tau", mean))


def gamma_ladder(series_list, cpu, ladder, k_theory, depth=WINDOW_DEPTH, collapse_margin=COLLAPSE_MARGIN):
    """Rows (n, seeds, cpu_s, two_gamma, se, relative se, deviation from theory).

    ``cpu[(n, alpha, seed)]`` is the CPU time of one run.
    """
    rows = []
    for series in series_list:
        n = int(series.attrs["n"])
        alpha = float(series.attrs["alpha"])
        seeds = series["seed"].values
        full = fit_point(series, depth=depth, collapse_margin=collapse_margin)
        # the scatter of one seed, from all of them: a two-seed standard error
        # is itself too uncertain to choose by
        sd_one = full["two_gamma_se"] * math.sqrt(seeds.size)
        for s in ladder:
            if s > seeds.size or s < 2:
                continue
            r = fit_point(_subset(series, s), depth=depth, collapse_margin=collapse_margin)
            theory = k_theory * (1 - alpha * alpha)
            rows.append({
                "n": n, "alpha": alpha, "seeds": s,
                "cpu_s": float(sum(cpu[(n, alpha, int(x))] for x in seeds[:s])),
                "two_gamma": r["two_gamma"], "two_gamma_se": r["two_gamma_se"],
                "relative_se": r["two_gamma_se"] / r["two_gamma"],
                "expected_relative_se": sd_one / math.sqrt(s) / full["two_gamma"],
                "theory": theory, "relative_deviation": abs(r["two_gamma"] / theory - 1),
            })
    return pd.DataFrame(rows)


def k_ladder(series_list, cpu, k_theory, depth=WINDOW_DEPTH, collapse_margin=COLLAPSE_MARGIN):
    """Rows (n, seeds, cpu_s, k, k_se, deviation) with k from the first S seeds of every alpha."""
    by_n = {}
    for s in series_list:
        by_n.setdefault(int(s.attrs["n"]), []).append(s)
    rows = []
    for n, group in sorted(by_n.items()):
        most = min(int(s.sizes["seed"]) for s in group)
        full = pd.DataFrame([fit_point(s, depth=depth, collapse_margin=collapse_margin) for s in group])
        k_full, k_se_full, _, _ = k_fit(full["one_minus_alpha2"], full["two_gamma"], full["two_gamma_se"])
        for count in range(2, most + 1):
            fits = [fit_point(_subset(s, count), depth=depth, collapse_margin=collapse_margin) for s in group]
            f = pd.DataFrame(fits)
            k, k_se, chi2, m = k_fit(f["one_minus_alpha2"], f["two_gamma"], f["two_gamma_se"])
            cpu_s = sum(cpu[(n, float(s.attrs["alpha"]), int(x))] for s in group for x in s["seed"].values[:count])
            rows.append({"n": n, "seeds": count, "cpu_s": float(cpu_s), "k": k, "k_se": k_se, "chi2_per_dof": chi2,
                         "expected_k_se": k_se_full * math.sqrt(most / count),
                         "k_theory": k_theory, "deviation": abs(k - k_theory)})
    return pd.DataFrame(rows)


def soonest(table, error_column, targets):
    """For each target error, the cheapest row reaching it (or a note that none does)."""
    out = []
    for target in targets:
        ok = table[table[error_column] <= target]
        if len(ok):
            best = ok.sort_values("cpu_s").iloc[0]
            out.append({"target": target, "n": int(best["n"]), "seeds": int(best["seeds"]), "cpu_s": float(best["cpu_s"]), "reached": True})
        else:
            out.append({"target": target, "n": 0, "seeds": 0, "cpu_s": 0.0, "reached": False})
    return pd.DataFrame(out)
