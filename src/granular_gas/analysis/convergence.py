"""How the regularised scenes (figures 6 and 7) depend on t_c and delta."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .clusters import find_clusters
from .distributions import kurtosis_from_histogram


def _mean_se(values):
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], float)
    if v.size == 0:
        return math.nan, math.nan
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else 0.0


def variant_row(model, value, runs, gap_fraction=0.1, min_grains=10, kurtosis_tau=()):
    """Observables of one (model, parameter) variant (its run Datasets), mean and error over its seeds."""
    reached = [r.attrs["status"] == "tau_end" for r in runs]
    row = {
        "model": model, "parameter": float(value), "seeds": len(runs), "reached_tau_end": int(sum(reached)),
        "collapsed": int(sum(int(r.attrs["collapse_detected"]) for r in runs)),
    }
    m, se = _mean_se([float(r.attrs["final_ln_T"]) - float(r["ln_T"].values[0]) for r, ok in zip(runs, reached) if ok])
    row.update(final_ln_T_rel=m, final_ln_T_rel_se=se)
    m, se = _mean_se([float(r.attrs["regularized_fraction"]) for r in runs])
    row.update(regularized_fraction=m, regularized_fraction_se=se)
    sizes = []
    if "snapshot_tau" in runs[0].coords:
        counts, frac = [], []
        for r, ok in zip(runs, reached):
            if not ok:
                continue
            snap = r.isel(snapshot_tau=-1)
            t = find_clusters(snap["x"].values, snap["v"].values, snap["gap"].values, float(r.attrs["length"]) / int(r.attrs["n"]), gap_fraction, min_grains)
            counts.append(len(t))
            frac.append(t["grains"].sum() / int(r.attrs["n"]))
            sizes.extend(t["grains"].tolist())
        row.update(zip(("clusters", "clusters_se"), _mean_se(counts)))
        row.update(zip(("cluster_fraction", "cluster_fraction_se"), _mean_se(frac)))
    for tau in kurtosis_tau:
        vals = []
        for r in runs:
            if "histogram_tau" in r.coords and tau in r["histogram_tau"].values:
                h = r["histogram"].sel(histogram_tau=tau).values.astype(float)
                vals.append(float(kurtosis_from_histogram(h, r["c"].values, np.diff(r["c_edge"].values))))
        row.update(zip((f"kurtosis_tau{tau:g}", f"kurtosis_tau{tau:g}_se"), _mean_se(vals)))
    return row, sizes
