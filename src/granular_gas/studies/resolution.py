"""Resolution inside clusters, and the cost of late times: the figure-6 case
regularised by every t_c (TC model) and delta (velocity cutoff).

Per run: collisions that took zero floating-point time, the smallest gap of
the snapshots relative to L/n, collisions per unit of physical time, the
physical time reached per CPU second (machine-dependent: in the table, not
in the README block) and how the run ended.  compute runs the engine (an
engine step); the runs live only in memory.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import pandas as pd

from ..simulation import simulate
from ..workflow import stream_seed
from .tables import md_table

log = logging.getLogger("granular_gas")


def load(inputs):
    return {}


def measure(case, seed, tau_end, snapshots, **regularization):
    t0 = time.thread_time()
    ds = simulate(seed=seed, tau_end=tau_end, snapshot_tau=snapshots, **case, **regularization)
    cpu = time.thread_time() - t0
    a = ds.attrs
    events = int(a["events"])
    gaps = ds["gap"].values if "gap" in ds else np.array([])
    gaps = gaps[gaps > 0]  # a gap is exactly 0 right after its collision
    mean_gap = float(case["length"]) / int(case["n"])
    final_t = float(a["final_t"])
    return {
        "zero_time_fraction": int(a["zero_time_collisions"]) / max(events, 1),
        "min_gap_rel": float(gaps.min()) / mean_gap if gaps.size else math.nan,
        "collisions_per_t": events / final_t if final_t > 0 else math.nan,
        "t_per_cpu_s": final_t / cpu if cpu > 0 else math.nan,
        "regularized_fraction": float(a["regularized_fraction"]),
        "status": a["status"], "final_tau": float(a["final_tau"]), "final_t": final_t, "events": events,
    }


def compute(data, case, tau_end, snapshots, t_c, delta, seeds, stream="resolution"):
    rows = []
    n, length = int(case["n"]), float(case["length"])
    for model, key, values in (("tc", "t_c", t_c), ("cutoff", "delta", delta)):
        for value in values:
            for s in range(int(seeds)):
                r = measure(case, stream_seed(stream, n, float(case["alpha"]), s), float(tau_end), list(snapshots),
                            regularization=model, **{key: float(value)})
                rows.append({"model": model, "parameter": float(value), "seed_index": s, "n": n, "length": length, **r})
                log.info("%s %g seed %d: %s", model, value, s, r)
    return {"resolution": pd.DataFrame(rows)}


def summarise(tables):
    t = tables["resolution"]
    out = []
    for (model, value), g in t.groupby(["model", "parameter"], sort=True):
        out.append({"model": model, "parameter": float(value), "runs": int(len(g)),
                    "zero_time_max": float(g["zero_time_fraction"].max()), "min_gap_rel": float(g["min_gap_rel"].min()),
                    "collisions_per_t": float(g["collisions_per_t"].mean()),
                    "finished": int(g["status"].isin(["tau_end", "t_end"]).sum())})
    return {"n": int(t["n"].iloc[0]), "length": float(t["length"].iloc[0]), "tau_end": float(t["final_tau"].max()), "rows": out}


def render(s):
    rows = [[f"{'t_c' if r['model'] == 'tc' else 'δ'} = {r['parameter']:g}", f"{100 * r['zero_time_max']:.3g}%", f"{r['min_gap_rel']:.1e}",
             f"{r['collisions_per_t']:.3g}", f"{r['finished']}/{r['runs']}"] for r in s["rows"]]
    return (f"Resolution inside clusters (`tables/resolution.csv`): the figure-6 case (n = {s['n']}, L = {s['length']:g}) to "
            f"τ = {s['tau_end']:g} per regularisation; zero-time collisions: the largest fraction over the seeds.\n\n"
            + md_table(["regularisation", ":zero-time", ":smallest gap (L/n)", ":collisions per unit t", ":finished"], rows))


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "resolution": (
        "Resolution inside clusters: the paper's figure-6 case (n, L and alpha from "
        "``resolution.case`` in the config) run to tau_end with the TC model for every "
        "t_c and with the velocity cutoff for every delta.  Left: the fraction of "
        "collisions that took zero floating-point time (the engine keeps gaps and a "
        "clock relative to a moving origin, so it should be near none); middle: the "
        "smallest gap of the snapshots relative to the mean gap L/n; right: collisions "
        "per unit of physical time, the price of reaching late times."
    ),
}


def plot(tables, outputs, style):
    from ..plots.resolution import resolution

    resolution(tables["resolution"], outputs["resolution"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
ENGINE_STEP = True


def rule_options(cfg):
    return cfg["resolution"]
