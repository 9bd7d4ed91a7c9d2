"""Figure 6: a cluster snapshot (gaps and velocities), and the clusters of every seed.

compute: the final snapshot of every run of the cluster ensemble -> a table of
clusters (rule in :mod:`granular_gas.analysis.clusters`), the figure seed's
snapshot, and one row per run describing it (regularisation, collapse, time).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.clusters import find_clusters
from ..output import open_run
from .runs import past_collapse_note, regularization_note, run_row


def load(inputs):
    return {"runs": [open_run(p) for p in inputs["runs"]]}


def compute(data, gap_fraction, min_grains, seed):
    tables, runs, snapshot = [], [], None
    for r in data["runs"]:
        snap = r.isel(snapshot_tau=-1)
        n = int(r.attrs["n"])
        t = find_clusters(snap["x"].values, snap["v"].values, snap["gap"].values, float(r.attrs["length"]) / n, gap_fraction, min_grains)
        t.insert(0, "seed", int(r.attrs["seed"]))
        t.insert(1, "tau", float(snap["snapshot_tau"]))
        t["n"] = n
        t["regularized_fraction"] = float(r.attrs["regularized_fraction"])
        tables.append(t)
        runs.append(run_row(r))
        if int(r.attrs["seed"]) == int(seed):
            gap = np.full(n, np.nan)
            gap[: snap["gap"].size] = snap["gap"].values
            snapshot = pd.DataFrame({"seed": int(seed), "tau": float(snap["snapshot_tau"]), "grain": np.arange(n), "x": snap["x"].values, "v": snap["v"].values, "gap_right": gap[:n]})
    if snapshot is None:
        raise ValueError(f"seed {seed} is not among the cluster ensemble's runs")
    return {"clusters": pd.concat(tables, ignore_index=True), "snapshot": snapshot, "runs": pd.DataFrame(runs)}


def summarise(tables):
    cl, runs = tables["clusters"], tables["runs"]
    seeds = int(len(runs))
    past = np.exp(runs["snapshot_ln_t"] - runs["collapse_ln_t"])
    return {
        "seeds": seeds,
        "clusters_per_seed": float(len(cl) / seeds) if seeds else 0.0,
        "grains_in_clusters_fraction": float(cl["grains"].sum() / runs["n"].sum()) if seeds else 0.0,
        "regularized_fraction": float(runs["regularized_fraction"].mean()) if seeds else 0.0,
        "t_over_t_collapse": [float(x) for x in past[np.isfinite(past)]],
    }


def render(s):
    text = (
        f"Figure 6: {s['clusters_per_seed']:.1f} clusters per run holding {100 * s['grains_in_clusters_fraction']:.0f}% of the grains "
        f"({s['seeds']} runs; TC model made {100 * s['regularized_fraction']:.1f}% of collisions elastic)"
    )
    if s["t_over_t_collapse"]:
        r = s["t_over_t_collapse"]
        text += f"; the snapshot's physical time is {min(r):.2f}–{max(r):.2f} times that of the collapse the TC model passed"
    return text + "."


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "fig6": (
        "Figure 6 of the paper: one run of ensemble "
        "``{figures[clusters][ensemble]}`` at its final tau. "
        "Top: the gap between every pair of neighbours in units of the mean gap L/n "
        "(log scale; every gap at its value, kept with relative precision; touching pairs, gap 0, on a marker row below the smallest); bottom: every grain's velocity over sqrt(T).  Shaded and outlined, neighbours in alternating colours: clusters, "
        "i.e. at least {figures[clusters][min_grains]} "
        "consecutive grains whose gaps are below "
        "{figures[clusters][gap_fraction]} L/n.  The paper's "
        "case collapses, so this scene runs with the TC model; the "
        "figure title states its t_c and the fraction of collisions it made elastic."
    ),
}
# the README gallery's row of each figure: (this work, what the paper showed)
GALLERY = {
    "fig6": (
        "n = 1000, L = 10⁴, α = 0.9, τ = 2000: gaps and velocities, clusters shaded and outlined, neighbours in alternating colours (TC model, stated on the figure); every gap at its value, touching pairs on a marker row below",
        "Fig. 6: two clusters and a third forming",
    ),
}


def headline(s):
    return [("figure 6: clusters per run (grains in clusters)", f"{s['clusters_per_seed']:.1f} ({100 * s['grains_in_clusters_fraction']:.0f}%), {s['seeds']} runs",
             "tables/clusters.csv")]


def plot(tables, outputs, style):
    from ..plots.figures import clusters

    snap = tables["snapshot"]
    seed = int(snap["seed"].iloc[0])
    run = tables["runs"][tables["runs"]["seed"] == seed].iloc[0]
    shown = tables["clusters"][tables["clusters"]["seed"] == seed]
    note = regularization_note(run["regularization"], run["t_c"], run["delta"], run["regularized_fraction"])
    note += past_collapse_note(tables["runs"][tables["runs"]["seed"] == seed])
    clusters(snap, shown, run, outputs["fig6"], note, style=style)


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs

    return {"runs": ensemble_runs(cfg, out, cfg["figures"]["clusters"]["ensemble"])}


def rule_options(cfg):
    from ..plan import figure_seed

    c = cfg["figures"]["clusters"]
    return dict(gap_fraction=c["gap_fraction"], min_grains=c["min_grains"], seed=figure_seed(cfg))
