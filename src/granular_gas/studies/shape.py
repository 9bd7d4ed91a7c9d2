"""The shape of the homogeneous state's velocity distribution at equal cooling
depths for several alpha: kurtosis and bimodality.

compute: the histograms of every run -> per (alpha, tau) the shape numbers,
and the pooled distributions the figure draws.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.distributions import flat_top_noise, grain_kurtosis
from ..analysis.physics import distribution_shape
from ..output import open_run
from .tables import md_table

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
    # the values one flat top's histograms give from counting noise alone (the figure's grey band)
    band = flat_top_noise(tables["distributions"]) if "distributions" in tables else None
    rows = []
    for a in sorted(sh["alpha"].unique()):
        r = nearest_depth(sh, a)
        ratio = float(r["centre_over_peak"])
        rows.append({"alpha": float(a), "depth": float(r["depth"]), "centre_over_peak": ratio, "kurtosis": float(r["kurtosis"]),
                     "below_noise": bool(band is not None and ratio < band[0])})
    return {"depth": DEPTH, "alphas": rows, "noise_band": list(band) if band is not None else None}


def _verdict(r, band):
    if band is None:
        return ""
    if r["below_noise"]:
        return " (below the noise band: two peaks)"
    return " (inside the noise band: no evidence of two peaks)" if r["centre_over_peak"] <= band[1] else " (above the noise band)"


def _band(s):
    b = s.get("noise_band")
    return f"noise band of one flat top {b[0]:.2f}–{b[1]:.2f}" if b else "no noise band"


def render(s):
    band = s.get("noise_band")
    rows = [[f"{r['alpha']:g}", f"{r['centre_over_peak']:.2f}", _verdict(r, band).strip(" ()") or "—", f"{r['kurtosis']:.2f}"] for r in s["alphas"]]
    return (f"Bimodality at a cooling depth of about {s['depth']:g} ({_band(s)}; a histogram's P(0)/max P is below 1 from "
            "counting noise alone, so only a value below the band shows two peaks):\n\n"
            + md_table(["α", ":P(0)/max P", "against the noise band", ":kurtosis"], rows))


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "velocity_shape": (
        'The distribution of c = v/sqrt(T) at equal cooling stages for several alpha: its kurtosis '
        '(uniform 1.8, Gaussian 3), a bimodality ratio P(0)/max P (below 1 when two symmetric peaks '
        f'form), and the distributions at a cooling depth of about {DEPTH:g} e-folds. The alphas are offset '
        'slightly in depth (the axis label gives by how much), as all start from the same state. Every '
        'run lasts the same number of Haff times ({ensembles[shape][haff_times]}); the depth it reaches in '
        'them differs with alpha, so the series end at different depths (and at the last stage its runs '
        'recorded: a run stopped before its end records fewer). A '
        "histogram's P(0)/max P is below 1 from counting noise alone (the largest of many noisy bins lies"
        ' above their mean): the grey band is the central 95% of the values that histograms of one flat '
        "top (the uniform start's shape, no second peak) with as many grains give: only a value below "
        'the band is evidence of two peaks; values in it, as those at depth 0 (the uniform start '
        'itself), are not. A kurtosis below the uniform 1.8 (alpha near 1) means a distribution flatter '
        'than one flat top, its weight moved out to two shoulders: two peaks, as its P(0)/max P below the '
        'band says too.'
    ),
}


def headline(s):
    band = s.get("noise_band")
    cells = ", ".join(f"α = {r['alpha']:g}: {r['centre_over_peak']:.2f}{'*' if r.get('below_noise') else ''}" for r in s["alphas"])
    if band:
        cells += " (*: below the noise band)"
    return [(f"P(0)/max P at cooling depth ~{s['depth']:g} ({_band(s)}; below it: two peaks)", cells, "tables/velocity_shape.csv")]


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
