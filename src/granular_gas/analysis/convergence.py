"""How the regularised scenes (figures 6 and 7) depend on t_c and delta.

Observables are taken per seed; a variant's row is their mean and standard
error over seeds, and, because every variant starts from the same states as
the scene's own setting (a shared seed stream), each variant is also compared
with it seed by seed: the paired difference and its standard error.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .clusters import find_clusters
from .distributions import kurtosis_from_histogram


def mean_se(values):
    """Mean and standard error of the finite values (se NaN for fewer than two)."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], float)
    if v.size == 0:
        return math.nan, math.nan
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else math.nan


def _kurtosis_at(r, tau):
    """Kurtosis of the grains' velocities at tau (their own moments if recorded, else the histogram's)."""
    if "moments_tau" in r.coords and tau in r["moments_tau"].values:
        return float(r["c4"].sel(moments_tau=tau) / r["c2"].sel(moments_tau=tau) ** 2)
    if "histogram_tau" in r.coords and tau in r["histogram_tau"].values:
        h = r["histogram"].sel(histogram_tau=tau).values.astype(float)
        return float(kurtosis_from_histogram(h, r["c"].values, np.diff(r["c_edge"].values)))
    return math.nan


def ln_T_at_time(r, ln_t):
    """ln(T/T0) of a run at physical time exp(ln_t), interpolated in ln t on its record (NaN outside it)."""
    x, y = r["ln_physical_time"].values, r["ln_T"].values - r["ln_T"].values[0]
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 2 or not (x[0] <= ln_t <= x[-1]):
        return math.nan
    return float(np.interp(ln_t, x, y))


def seed_observables(r, gap_fraction=0.1, min_grains=10, kurtosis_tau=()):
    """The observables of one run; NaN where the run did not reach its end (a collapse)."""
    reached = r.attrs["status"] == "tau_end"
    out = {"seed": int(r.attrs["seed"]), "reached": bool(reached), "collapsed": int(r.attrs["collapse_detected"]),
           "regularized_fraction": float(r.attrs["regularized_fraction"]),
           "final_ln_T_rel": float(r.attrs["final_ln_T"]) - float(r["ln_T"].values[0]) if reached else math.nan,
           "final_ln_t": float(r.attrs["final_ln_t"]) if reached else math.nan, "sizes": []}
    if "snapshot_tau" in r.coords:
        out["clusters"] = out["cluster_fraction"] = math.nan
        if reached:
            snap = r.isel(snapshot_tau=-1)
            t = find_clusters(snap["x"].values, snap["v"].values, snap["gap"].values, float(r.attrs["length"]) / int(r.attrs["n"]), gap_fraction, min_grains)
            out.update(clusters=float(len(t)), cluster_fraction=float(t["grains"].sum() / int(r.attrs["n"])), sizes=t["grains"].tolist())
    for tau in kurtosis_tau:
        out[f"kurtosis_tau{tau:g}"] = _kurtosis_at(r, tau)
    return out


OBSERVABLES = ("final_ln_T_rel", "clusters", "cluster_fraction")


def variant_row(model, value, runs, gap_fraction=0.1, min_grains=10, kurtosis_tau=()):
    """Observables of one (model, parameter) variant (its run Datasets), mean and error over its seeds; (row, cluster sizes)."""
    obs = [seed_observables(r, gap_fraction, min_grains, kurtosis_tau) for r in runs]
    row = {"model": model, "parameter": float(value), "seeds": len(runs), "reached_tau_end": int(sum(o["reached"] for o in obs)),
           "collapsed": int(sum(o["collapsed"] for o in obs))}
    # a run stopped by a collapse before its snapshot has no cluster observables: NaN, left out of the mean
    keys = list(dict.fromkeys(k for o in obs for k in o if k in OBSERVABLES or k.startswith("kurtosis_tau"))) + ["regularized_fraction"]
    for key in keys:
        row[key], row[f"{key}_se"] = mean_se([o.get(key, math.nan) for o in obs])
    return row, [g for o in obs for g in o["sizes"]]


def paired_rows(reference, variants, gap_fraction=0.1, min_grains=10, kurtosis_tau=()):
    """Each variant against the reference, seed by seed: mean difference and paired se.

    ``reference``: its run Datasets; ``variants``: [(model, value, runs)].
    At equal tau (the runs' end) for every observable, and at equal physical
    time for ln(T/T0): at the earlier of the two runs' final times.  Seeds
    that did not reach their end in either run are left out, and counted.
    """
    ref = {o["seed"]: (o, r) for r in reference for o in [seed_observables(r, gap_fraction, min_grains, kurtosis_tau)]}
    rows = []
    for model, value, runs in variants:
        diffs, pairs, skipped = {}, 0, 0
        for r in runs:
            o = seed_observables(r, gap_fraction, min_grains, kurtosis_tau)
            if o["seed"] not in ref:
                continue
            o0, r0 = ref[o["seed"]]
            if not (o["reached"] and o0["reached"]):
                skipped += 1
                continue
            pairs += 1
            for key in [k for k in o if k in OBSERVABLES or k.startswith("kurtosis_tau")]:
                diffs.setdefault(key, []).append(o[key] - o0.get(key, math.nan))
            t_common = min(o["final_ln_t"], o0["final_ln_t"])
            diffs.setdefault("ln_T_rel_equal_t", []).append(ln_T_at_time(r, t_common) - ln_T_at_time(r0, t_common))
        row = {"model": model, "parameter": float(value), "pairs": pairs, "pairs_left_out": skipped}
        for key, d in diffs.items():
            row[f"delta_{key}"], row[f"delta_{key}_se"] = mean_se(d)
        rows.append(row)
    return pd.DataFrame(rows)
