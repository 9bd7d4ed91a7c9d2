"""Why k < 1: k(n) for every start (uniform, Gaussian) x boundary (walls, ring)
and every cooling-depth fit window.

compute: the series of each ensemble -> k per (ensemble, window, n).
"""

from __future__ import annotations

import logging

import pandas as pd

from ..analysis.physics import k_by_window
from ..output import open_run

log = logging.getLogger("granular_gas")


def load(inputs):
    return {"ensembles": {name: [open_run(p) for p in paths] for name, paths in inputs.items()}}


def compute(data, windows, collapse_margin, min_points):
    tables = []
    for name, series in data["ensembles"].items():
        t = k_by_window(series, windows, collapse_margin, min_points)
        t.insert(0, "ensemble", name)
        t.insert(1, "init", series[0].attrs["init"])
        t.insert(2, "boundary", series[0].attrs["boundary"])
        tables.append(t)
    table = pd.concat(tables, ignore_index=True)
    for _, r in table.iterrows():
        log.info("%s %s n=%d: k=%.4f +- %.4f", r["ensemble"], r["window"], r["n"], r["k"], r["k_se"])
    return {"k": table}


def summarise(tables):
    g = tables["k"].groupby(["window", "init", "boundary"]).agg(k=("k", "mean"), k_min=("k", "min"), k_max=("k", "max")).reset_index()
    return {"rows": g.to_dict("records")}


def render(s):
    rows = s["rows"]
    windows = list(dict.fromkeys(r["window"] for r in rows))
    groups = list(dict.fromkeys((r["init"], r["boundary"]) for r in rows))
    lines = ["Why k < 1 (mean k over n, by fit window; `tables/k_windows.csv`):", "",
             "| start, boundary | " + " | ".join(f"window '{w}'" for w in windows) + " |", "|---|" + "---:|" * len(windows)]
    for init, boundary in groups:
        cells = [f"{init}, {boundary}"]
        for w in windows:
            r = [x for x in rows if x["window"] == w and x["init"] == init and x["boundary"] == boundary]
            cells.append(f"{r[0]['k']:.3f} ({r[0]['k_min']:.3f}–{r[0]['k_max']:.3f})" if r else "")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "k_windows": (
        'k against n for the uniform and the Gaussian start, with walls and on a ring, for three fit '
        'windows set in advance as ranges of the cooling depth ln(T0/T) of the ensemble mean (each also '
        "ending before any seed's collapse). The four series are offset sideways in n (the axis label "
        'gives by how much), each panel has its own k range. Kinetic theory under molecular chaos gives k'
        ' = 0.9 at the start for the uniform distribution (dotted) and k = 1 for a Gaussian one (dashed).'
    ),
}


def headline(s):
    by = {(r["window"], r["init"], r["boundary"]): r for r in s["rows"]}
    windows = list(dict.fromkeys(r["window"] for r in s["rows"]))
    cells = [f"{w} window: " + " / ".join(f"{by[(w, init, 'walls')]['k']:.3f}" for init in ("uniform", "gaussian") if (w, init, "walls") in by)
             for w in windows]
    return [("mean k by fit window, uniform / Gaussian start (walls)", "; ".join(cells), "tables/k_windows.csv")]


def plot(tables, outputs, style):
    from ..plots.physics import k_windows

    k_windows(tables["k"], outputs["k_windows"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_series

    return {name: ensemble_series(cfg, out, name) for name in cfg["beyond"]["k_windows"]["ensembles"]}


def rule_options(cfg):
    fit = cfg["haff_fit"]
    return dict(windows=cfg["beyond"]["k_windows"]["windows"], collapse_margin=fit["collapse_margin"], min_points=fit["min_points"])
