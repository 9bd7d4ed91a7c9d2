"""Statistical error against cost: which (n, seeds) buys a given error of 2 gamma
(equivalently of k_alpha) soonest, and where the systematic part takes over.

compute: the series of the ladder ensembles (2 gamma at one alpha, per start)
-> error ladders against the engine's work (collisions), and the cheapest way
to each target error.  Seconds on this machine are in the runs' wall_time_s
(machine-dependent, so not quoted in the README block).
"""

from __future__ import annotations

import pandas as pd

from ..analysis.cost import gamma_ladder, soonest
from ..analysis.errors import point_fit
from ..output import open_run
from ..theory import k_theory
from .haff import point_fits
from .tables import md_table


def load(inputs):
    """Inputs: ``series_<start>`` per start of the 2 gamma ladder."""
    return {"gamma": {key.removeprefix("series_"): [open_run(p) for p in paths] for key, paths in inputs.items()}}


def _subset(series, s, depth, collapse_margin, min_points):
    return point_fit(series["tau"].values, series["ln_T_seed"].values[:s], series["collapse_tau"].values[:s],
                     depth=tuple(depth), collapse_margin=collapse_margin, min_points=min_points)


def compute(data, ladder, targets, depth, collapse_margin, min_points):
    tables, best = [], []
    for start, series in data["gamma"].items():
        fits, model = point_fits(series, depth, collapse_margin, min_points)
        t = gamma_ladder(series, fits, model, ladder, k_theory(series[0].attrs["init"]),
                         lambda s, k: _subset(s, k, depth, collapse_margin, min_points))
        t.insert(0, "start", start)
        tables.append(t)
        b = soonest(t, "expected_relative_se", targets)
        b.insert(0, "quantity", f"2γ (and k_α) relative se, {start} start")
        best.append(b)
    return {"gamma": pd.concat(tables, ignore_index=True), "soonest": pd.concat(best, ignore_index=True)}


def summarise(tables):
    g = tables["gamma"]
    floor = g.groupby("start")["full_relative_deviation"].max()
    return {"soonest": tables["soonest"].to_dict("records"), "systematic": {k: float(v) for k, v in floor.items()}}


def render(s):
    rows = [[r["quantity"], f"{r['target']:g}", f"{r['n']:,}", r["seeds"], f"{r['cost_collisions']:.3g}"] if r["reached"]
            else [r["quantity"], f"{r['target']:g}", "not reached in the ladder", "", ""] for r in s["soonest"]]
    sysp = ", ".join(f"{k} start {100 * v:.2g}%" for k, v in s["systematic"].items())
    return ("Cheapest way to a statistical error (the variance model fitted to the ladder's own seeds, cost in collisions; `tables/soonest.csv`):\n\n"
            + md_table(["quantity", ":relative se ≤", ":n", ":seeds", ":collisions"], rows)
            + f"\n\nThe deviation from the initial kinetic theory, a systematic part no number of seeds removes, reaches {sysp}.")


def headline(s):
    reached = [r for r in s["soonest"] if r["reached"]]
    if not reached:
        return []
    r = min(reached, key=lambda r: r["target"])
    return [(f"cheapest {r['quantity']} ≤ {r['target']:g}", f"n = {r['n']:,}, {r['seeds']} seeds ({r['cost_collisions']:.3g} collisions)", "tables/soonest.csv")]


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "error_vs_cost": (
        'Relative statistical error of 2 gamma at alpha = 0.9, for the uniform (left) and the Gaussian '
        "(right) start, against the engine's work: the grain-grain collisions of the S seeds a point "
        'uses, for a ladder of n (colours) and numbers of seeds S (the title lists them). Lines: the '
        "variance model's error (fitted to the ladder's own seeds); dots: the error estimated from the S seeds of each point "
        'alone. The S seeds of a point are the first S of the ladder\'s seeds at its n (nested sets), so the '
        'dots of one n are not independent of each other. Dotted: a line proportional to cost^(-1/2) '
        'through the cheapest point; dashed red, with its value: the largest over n of the relative '
        'deviation of 2 gamma, fitted to all of the ladder\'s seeds at that n, from kinetic theory '
        '(0.9 (1 - alpha^2) uniform, 1 - alpha^2 Gaussian), a systematic part that more seeds do not '
        'remove. soonest.csv names the cheapest (n, seeds) reaching each target error.'
    ),
}


def plot(tables, outputs, style):
    from ..plots.cost import error_vs_cost

    error_vs_cost(tables["gamma"], outputs["error_vs_cost"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_series

    return {f"series_{start}": ensemble_series(cfg, out, name) for start, name in cfg["error_vs_cpu"]["ensembles"].items()}


def rule_options(cfg):
    e, fit = cfg["error_vs_cpu"], cfg["haff_fit"]
    return dict(ladder=e["seeds"], targets=e["targets"], depth=fit["depth"], collapse_margin=fit["collapse_margin"],
                min_points=fit["min_points"])
