"""How the regularised scenes (figures 6 and 7) depend on t_c (TC model) and
delta (velocity cutoff): every variant is an ensemble of its own.

compute: the runs of every (scene, model, parameter) -> one row per variant,
the ensemble-mean ln T(tau) curves, and the cluster sizes at the end.
"""

from __future__ import annotations

import logging
import math

import pandas as pd

from ..analysis.convergence import variant_row
from ..analysis.ensemble import temperature_series
from ..output import open_run

log = logging.getLogger("granular_gas")


def load(inputs):
    """``inputs``: {"scene/model/value": run paths}."""
    variants = []
    for key, paths in inputs.items():
        scene, model, value = key.split("/")
        variants.append((scene, model, float(value), [open_run(p) for p in paths]))
    return {"variants": variants}


def compute(data, scenes):
    rows, curves, sizes = [], [], []
    for scene, model, value, runs in data["variants"]:
        spec = scenes[scene]
        row, sz = variant_row(model, value, runs, spec.get("gap_fraction", 0.1), spec.get("min_grains", 10), spec.get("kurtosis_tau", ()))
        rows.append({"scene": scene, **row})
        sizes += [{"scene": scene, "model": model, "parameter": value, "grains": g} for g in sz]
        s = temperature_series(runs)
        ok = s["count"].values > 0
        rel = s["ln_T_mean"].values - s["ln_T_mean"].values[0]
        curves += [{"scene": scene, "model": model, "parameter": value, "tau": float(t), "ln_T_rel": float(m)}
                   for t, m in zip(s["tau"].values[ok], rel[ok])]
        log.info("%s %s %g: %s", scene, model, value, row)
    return {
        "convergence": pd.DataFrame(rows),
        "curves": pd.DataFrame(curves),
        "sizes": pd.DataFrame(sizes, columns=["scene", "model", "parameter", "grains"]),
    }


def summarise(tables):
    rg = tables["convergence"]
    return {"variants": rg[["scene", "model", "parameter", "seeds", "collapsed", "final_ln_T_rel", "final_ln_T_rel_se", "regularized_fraction"]].to_dict("records")}


def render(s):
    lines = ["Regularisation convergence (`tables/regularization_convergence.csv`): final ln(T/T0) ± se, % elastic, collapsed seeds:", ""]
    variants = s["variants"]
    for scene in dict.fromkeys(r["scene"] for r in variants):
        for model in ("tc", "cutoff"):
            cells = []
            for r in sorted((r for r in variants if r["scene"] == scene and r["model"] == model), key=lambda r: r["parameter"]):
                v = f"{r['final_ln_T_rel']:.2f} ± {r['final_ln_T_rel_se']:.2f}" if math.isfinite(r["final_ln_T_rel"]) else "—"
                cells.append(f"{r['parameter']:g}: {v}, {100 * r['regularized_fraction']:.0f}%, {r['collapsed']}/{r['seeds']}")
            lines.append(f"* {scene}, {'t_c' if model == 'tc' else 'δ'}: " + "; ".join(cells))
    return "\n".join(lines)


def plot(tables, outputs, style):
    from ..plots.accuracy import regularization

    sizes = tables["sizes"]
    by_scene = {scene: g for scene, g in sizes.groupby("scene")} if len(sizes) else {}
    regularization(tables["convergence"], tables["curves"], by_scene, outputs["regularization_convergence"])
