"""Statistical error against cost: which (n, seeds) buys a given error soonest.

The cost of a run is its number of grain-grain collisions, n tau_end / 2 (the
engine's work, machine-independent; seconds on one machine follow from its
collision rate).  For every n of an ensemble and every number of seeds S in
a ladder, 2 gamma is fitted from the first S seeds with the same window rule
as the main fit; its expected error is the calibrated variance model's
sd(one seed)/sqrt(S), and its deviation from kinetic theory (the systematic
part: the distribution relaxes inside the window) is reported beside it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .errors import model_sd_one


def collisions(series):
    """{seed: grain-grain collisions} of the runs of one series (n tau/2 at each run's end)."""
    n = int(series.attrs["n"])
    return {int(s): 0.5 * n * float(t) for s, t in zip(series["seed"].values, series["stop_tau"].values)}


def gamma_ladder(series_list, fits, model, ladder, k_theory, fit_subset):
    """Rows (n, alpha, seeds, cost, two_gamma, se from the S seeds, expected se, deviation from theory).

    ``fits``: the full-ensemble point table (with model errors); ``fit_subset(series, S)``
    refits 2 gamma from the first S seeds.
    """
    rows = []
    for series in series_list:
        n, alpha = int(series.attrs["n"]), float(series.attrs["alpha"])
        cost = collisions(series)
        seeds = [int(s) for s in series["seed"].values]
        sd1, _ = model_sd_one(model, n, alpha)
        theory = k_theory * (1 - alpha * alpha)
        full = fits[(fits["n"] == n) & (fits["alpha"] == alpha)].iloc[0]
        for s in ladder:
            if s > len(seeds) or s < 2:
                continue
            r = fit_subset(series, s)
            rows.append({
                "n": n, "alpha": alpha, "seeds": s, "cost_collisions": float(sum(cost[x] for x in seeds[:s])),
                "two_gamma": r["two_gamma"], "two_gamma_se_sample": r["se_sample"],
                "expected_se": float(sd1) / np.sqrt(s), "expected_relative_se": float(sd1) / np.sqrt(s) / full["two_gamma"],
                "theory": theory, "relative_deviation": abs(r["two_gamma"] / theory - 1),
                "full_relative_deviation": abs(full["two_gamma"] / theory - 1),
            })
    return pd.DataFrame(rows)


def soonest(table, error_column, targets):
    """For each target error, the cheapest row reaching it (or a note that none does)."""
    out = []
    for target in targets:
        ok = table[table[error_column] <= target]
        if len(ok):
            best = ok.sort_values("cost_collisions").iloc[0]
            out.append({"target": target, "n": int(best["n"]), "seeds": int(best["seeds"]), "cost_collisions": float(best["cost_collisions"]), "reached": True})
        else:
            out.append({"target": target, "n": 0, "seeds": 0, "cost_collisions": 0.0, "reached": False})
    return pd.DataFrame(out)
