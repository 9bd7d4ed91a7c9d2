"""The shape of the homogeneous state's velocity distribution at equal cooling
depths for several alpha: kurtosis and bimodality.

compute: the histograms of every run -> per (alpha, tau) the shape numbers,
and the pooled distributions the figure draws.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.distributions import grain_kurtosis
from ..analysis.physics import distribution_shape
from ..output import open_run

# the cooling depth ln(T0/T) at which the summary and the figure compare alphas
DEPTH = 1.5


def load(inputs, groups):
    return {"points": [[open_run(p) for p in paths] for paths in groups]}


def compute(data):
    tables, dists = [], []
    for runs in data["points"]:
        t = distribution_shape(runs)
        k = grain_kurtosis(runs)
        if len(k):  # the grains' own moments where recorded (histograms are clipped at their range)
            t = t.drop(columns="kurtosis").merge(k[["tau", "kurtosis", "kurtosis_se"]], on="tau", how="left")
        tables.append(t)
        alpha = float(runs[0].attrs["alpha"])
        edges = runs[0]["c_edge"].values
        for tau in t["tau"].values:
            h = sum(r["histogram"].sel(histogram_tau=tau).values.astype(float) for r in runs if tau in r["histogram_tau"].values)
            dists.append(pd.DataFrame({"alpha": alpha, "tau": float(tau), "c": runs[0]["c"].values,
                                       "density": h / (h.sum() * np.diff(edges)), "grains": int(h.sum())}))
    return {"shape": pd.concat(tables, ignore_index=True), "distributions": pd.concat(dists, ignore_index=True)}


def nearest_depth(shape, alpha, depth=DEPTH):
    s = shape[shape["alpha"] == alpha]
    return s.iloc[int(np.argmin(np.abs(s["depth"].values - depth)))]


def summarise(tables):
    sh = tables["shape"]
    rows = []
    for a in sorted(sh["alpha"].unique()):
        r = nearest_depth(sh, a)
        rows.append({"alpha": float(a), "depth": float(r["depth"]), "centre_over_peak": float(r["centre_over_peak"]), "kurtosis": float(r["kurtosis"])})
    return {"depth": DEPTH, "alphas": rows}


def render(s):
    parts = [f"α = {r['alpha']:g}: P(0)/max P = {r['centre_over_peak']:.2f}, kurtosis {r['kurtosis']:.2f}" for r in s["alphas"]]
    return f"Bimodality at a cooling depth of about {s['depth']:g}: " + "; ".join(parts) + " (below 1: two peaks)."


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "velocity_shape": (
        'The distribution of c = v/sqrt(T) at equal cooling stages for several alpha: its kurtosis '
        '(uniform 1.8, Gaussian 3), a bimodality ratio P(0)/max P (below 1 when two symmetric peaks '
        'form), and the distributions at a cooling depth of about 1.5 e-folds. The alphas are offset '
        'slightly in depth (the axis label gives by how much), as all start from the same state. A '
        "histogram's P(0)/max P is below 1 from counting noise alone (the largest of many noisy bins lies"
        ' above their mean): the grey band is the central 95% of the values that histograms of one flat '
        "top (the uniform start's shape, no second peak) with as many grains give: values in or near it, "
        'as those at depth 0 (the uniform start itself), are not evidence of two peaks.'
    ),
}


def headline(s):
    cells = ", ".join(f"α = {r['alpha']:g}: {r['centre_over_peak']:.2f}" for r in s["alphas"])
    return [(f"P(0)/max P at cooling depth ~{s['depth']:g} (below 1: two peaks)", cells, "tables/velocity_shape.csv")]


def plot(tables, outputs, style):
    from ..plots.physics import velocity_shape

    velocity_shape(tables["shape"], tables["distributions"], DEPTH, outputs["velocity_shape"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs

    return {"runs": ensemble_runs(cfg, out, cfg["beyond"]["shape"])}


def rule_load(cfg, out):
    from ..plan import series_groups

    return dict(groups=series_groups(cfg, out, cfg["beyond"]["shape"])[1])
