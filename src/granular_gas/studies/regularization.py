"""How the regularised scenes (figures 6 and 7) depend on t_c (TC model) and
delta (velocity cutoff): every variant is an ensemble of its own.

compute: the runs of every (scene, model, parameter) -> one row per variant,
the ensemble-mean ln T(tau) curves, and the cluster sizes at the end.
"""

from __future__ import annotations

import logging
import math

import pandas as pd

from ..analysis.convergence import paired_rows, variant_row
from ..analysis.ensemble import temperature_series
from ..output import open_run
from .tables import md_table

log = logging.getLogger("granular_gas")


def load(inputs, variants):
    """``variants``: [{scene, model, value, ensemble}], one record per variant;
    ``inputs["runs_<ensemble>"]``: the run paths of each variant's ensemble."""
    return {"variants": [(v["scene"], v["model"], float(v["value"]), [open_run(p) for p in inputs[f"runs_{v['ensemble']}"]])
                         for v in variants]}


def compute(data, scenes, references):
    """``references``: {scene: [model, value]}, the scene's own setting, against which every variant is paired."""
    rows, curves, sizes, paired = [], [], [], []
    # a scene's setting may have an ensemble of its own larger than its variants': its row and
    # curve are taken over the seeds every variant of the scene has, so that no difference
    # between variants is one of seeds (the paired rows below use every pair anyway)
    common = {}
    for scene, _, _, runs in data["variants"]:
        seeds = {int(r.attrs["seed"]) for r in runs}
        common[scene] = common.get(scene, seeds) & seeds
    for scene, model, value, runs in data["variants"]:
        runs = [r for r in runs if int(r.attrs["seed"]) in common[scene]]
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
    for scene, (ref_model, ref_value) in references.items():
        mine = [(m, v, runs) for sc, m, v, runs in data["variants"] if sc == scene]
        ref = [runs for m, v, runs in mine if m == ref_model and v == float(ref_value)]
        if not ref:
            continue
        spec = scenes[scene]
        p = paired_rows(ref[0], [x for x in mine if not (x[0] == ref_model and x[1] == float(ref_value))],
                        spec.get("gap_fraction", 0.1), spec.get("min_grains", 10), spec.get("kurtosis_tau", ()))
        p.insert(0, "scene", scene)
        p.insert(1, "reference", f"{ref_model} {float(ref_value):g}")
        paired.append(p)
    return {
        "paired": pd.concat(paired, ignore_index=True) if paired else pd.DataFrame(columns=["scene", "reference", "model", "parameter"]),
        "convergence": pd.DataFrame(rows),
        "curves": pd.DataFrame(curves),
        "sizes": pd.DataFrame(sizes, columns=["scene", "model", "parameter", "grains"]),
    }


def summarise(tables):
    rg, pr = tables["convergence"], tables["paired"]
    cols = [c for c in pr.columns if c in ("scene", "reference", "model", "parameter", "pairs", "pairs_left_out") or c.startswith("delta_")]
    return {"variants": rg[["scene", "model", "parameter", "seeds", "reached_tau_end", "collapsed", "final_ln_T_rel", "final_ln_T_rel_se", "regularized_fraction"]].to_dict("records"),
            "paired": pr[cols].to_dict("records")}


def _d(r, key, digits=3):
    """A paired difference ± its se, with decimals enough to show the se's first two digits (at most 6)."""
    m, e = r.get(f"delta_{key}", math.nan), r.get(f"delta_{key}_se", math.nan)
    if not isinstance(m, float) or not math.isfinite(m):
        return "—"
    if not math.isfinite(e):
        return f"{m:+.{digits}f} (one pair)"
    if e == 0 and m == 0:
        return "identical"
    if e > 0:
        digits = min(6, max(digits, 1 - math.floor(math.log10(e))))
    return f"{m:+.{digits}f} ± {e:.{digits}f}"


LABELS = {"final_ln_T_rel": "Δ ln T, equal τ", "ln_T_rel_equal_t": "Δ ln T, equal t", "cluster_fraction": "Δ cluster fraction",
          "clusters": "Δ clusters"}


def _name(r):
    return f"{'t_c' if r['model'] == 'tc' else 'δ'} = {r['parameter']:g}"


def render(s):
    lines = ["Regularisation, paired (`tables/regularization_paired.csv`): every variant starts from the same states as the "
             "scene's own setting; differences seed by seed, mean ± paired se (seeds that collapsed in either run left out)."]
    for scene in dict.fromkeys(r["scene"] for r in s["paired"]):
        rows = sorted((r for r in s["paired"] if r["scene"] == scene), key=lambda r: (r["model"], r["parameter"]))
        keys = list(dict.fromkeys(k[len("delta_"):] for r in rows for k in r if k.startswith("delta_") and not k.endswith("_se")))
        keys = [k for k in keys if any(_d(r, k) != "—" for r in rows)]  # what this scene measures
        head = [LABELS.get(k, "Δ " + k.replace("kurtosis_tau", "kurtosis, τ = ")) for k in keys]
        ref = rows[0]["reference"]
        lines += ["", f"{scene} scene, against {ref}:", "",
                  md_table(["variant", ":pairs", *(":" + h for h in head)], [[_name(r), r["pairs"], *(_d(r, k) for k in keys)] for r in rows])]
    lines += ["", "Unpaired (`tables/regularization_convergence.csv`, every variant of a scene over the same seeds): final ln(T/T0), "
              "mean ± se over the seeds that reached τ_end; "
              "the percentage of collisions made elastic; collapsed seeds.", ""]
    table = []
    for r in sorted(s["variants"], key=lambda r: (r["scene"], r["model"], r["parameter"])):
        if not math.isfinite(r["final_ln_T_rel"]):
            v = "—"
        elif math.isfinite(r["final_ln_T_rel_se"]):
            v = f"{r['final_ln_T_rel']:.2f} ± {r['final_ln_T_rel_se']:.2f} ({r['reached_tau_end']} seeds)"
        else:
            v = f"{r['final_ln_T_rel']:.2f} (one seed)"
        table.append([r["scene"], _name(r), v, f"{100 * r['regularized_fraction']:.0f}%", f"{r['collapsed']}/{r['seeds']}"])
    lines.append(md_table(["scene", "variant", ":final ln(T/T0)", ":elastic", ":collapsed"], table))
    return "\n".join(lines)


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "regularization_convergence": (
        'The figure-6 (cluster, top row) and figure-7 (velocity, bottom row) scenes rerun for several t_c'
        ' (TC model, solid) and delta (velocity cutoff, dashed), every variant over the same seeds (the '
        "scene's own setting, whose ensemble may be larger, over the seeds its variants have). Left: "
        'ln(T/T0) against tau, mean over seeds, each later line thinner so that curves that coincide show '
        'as nested stripes. Middle, top: the fraction of clusters at least a given size at the end '
        '(colours and widths as in the ln T panel); middle, bottom: the kurtosis of the velocity '
        'distribution against t_c or delta, mean ± standard error over seeds, one panel per tau '
        "(dotted: the Gaussian's 3, where it is near the points). Where ln T (left) has gone flat before "
        "the last of these tau, the seeds' clocks have stalled (tau counts collisions inside clusters "
        'while the gas hardly cools) and the kurtosis there is that of the stalled state. Right: the final ln(T/T0) with its standard error over seeds against t_c or '
        "delta, and (faint, in each model's colour, right axis) the percentage of collisions made "
        'elastic. A red cross at the foot of a right panel marks a variant some of whose seeds stopped '
        'before the end (the legend says how many): its point is the mean of the seeds left. The paired '
        'differences, seed by seed against the scene\'s own setting, are in regularization_paired.csv.'
    ),
}


def plot(tables, outputs, style):
    from ..plots.accuracy import regularization

    sizes = tables["sizes"]
    by_scene = {scene: g for scene, g in sizes.groupby("scene")} if len(sizes) else {}
    regularization(tables["convergence"], tables["curves"], by_scene, outputs["regularization_convergence"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs, regularization_variants

    return {f"runs_{name}": ensemble_runs(cfg, out, name) for _, _, _, name in regularization_variants(cfg)}


def rule_load(cfg, out):
    from ..plan import regularization_variants

    return dict(variants=[dict(scene=scene, model=model, value=value, ensemble=name)
                          for scene, model, value, name in regularization_variants(cfg)])


def rule_options(cfg):
    from ..plan import regularization_references

    return dict(scenes=cfg["regularization_study"]["scenes"], references=regularization_references(cfg))
