"""Statistical error against cost: which (n, seeds) buys a given error soonest.

compute: the series of the ladder ensembles (2 gamma at one alpha) and of the
Haff ensemble (k), with the benchmark record of every run -> error ladders
and the cheapest way to each target error.
"""

from __future__ import annotations

import pandas as pd

from ..analysis.cost import gamma_ladder, k_ladder, soonest
from ..output import open_run
from ..workflow import parse_run_path
from ..theory import k_theory


def cpu_times(benchmarks):
    """{(n, alpha, seed): CPU seconds} from Snakemake benchmark files named like their runs."""
    out = {}
    for path in benchmarks:
        _, n, alpha, seed = parse_run_path(path)
        out[(n, alpha, seed)] = float(pd.read_csv(path, sep="\t")["cpu_time"].iloc[0])
    return out


def load(inputs):
    """Inputs: ``series_<start>``/``bench_<start>`` per start, ``series_k``/``bench_k``."""
    data = {"gamma": {}, "k": None}
    for key in inputs:
        if key.startswith("series_") and key != "series_k":
            start = key[len("series_"):]
            data["gamma"][start] = ([open_run(p) for p in inputs[key]], cpu_times(inputs[f"bench_{start}"]))
    data["k"] = ([open_run(p) for p in inputs["series_k"]], cpu_times(inputs["bench_k"]))
    return data


def compute(data, ladder, targets):
    tables = []
    for start, (series, cpu) in data["gamma"].items():
        t = gamma_ladder(series, cpu, ladder, k_theory(series[0].attrs["init"]))
        t.insert(0, "start", start)
        tables.append(t)
    gamma = pd.concat(tables, ignore_index=True)
    series, cpu = data["k"]
    k = k_ladder(series, cpu, k_theory(series[0].attrs["init"]))
    best = []
    for start in gamma["start"].unique():
        b = soonest(gamma[gamma["start"] == start], "expected_relative_se", targets)
        b.insert(0, "quantity", f"2gamma relative se, {start} start")
        best.append(b)
    b = soonest(k, "expected_k_se", targets)
    b.insert(0, "quantity", f"k se, {series[0].attrs['init']} start")
    best.append(b)
    return {"gamma": gamma, "k": k, "soonest": pd.concat(best, ignore_index=True)}


def summarise(tables):
    return {"soonest": tables["soonest"].to_dict("records")}


def render(s):
    parts = [f"{r['quantity']} ≤ {r['target']:g}: n = {r['n']:,} with {r['seeds']} seeds ({r['cpu_s']:.0f} CPU s)" if r["reached"]
             else f"{r['quantity']} ≤ {r['target']:g}: not reached in the ladder" for r in s["soonest"]]
    return "Cheapest way to a statistical error (expected from each ladder's full scatter; `tables/soonest.csv`): " + "; ".join(parts) + "."


def plot(tables, outputs, style):
    from ..plots.accuracy import error_vs_cpu

    error_vs_cpu(tables["gamma"], tables["k"], outputs["error_vs_cpu"])

