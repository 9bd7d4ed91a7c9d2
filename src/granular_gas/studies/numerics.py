"""The engine's own error as runs get longer: the energy ledger as T falls by
hundreds of orders of magnitude, and at alpha = 1 the positions against the
exact (ghost-particle) solution.  compute runs the engine (an engine step).
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from ..cases import describe_run, elastic_error
from ..simulation import simulate

log = logging.getLogger("granular_gas")


def _case(ds):
    a = ds.attrs
    return {"n": int(a["n"]), "alpha": float(a["alpha"]), "boundary": a["boundary"]}


def load(inputs):
    return {}  # an engine step: it runs its own cases


def compute(data, ledger, elastic):
    rows = []
    for tau_end in ledger["tau_end"]:
        ds = simulate(**ledger["base"], tau_end=float(tau_end))
        rows.append({"kind": "ledger", **_case(ds), "tau_end": float(tau_end), "t_end": "none", "position_error": "none",
                     "length": float(ds.attrs["length"]), "v_max": float(ds.attrs["v_max"]), "position_resolution": "none",
                     "speeds_exact": "n/a", "energy_sum_drift_max": float(ds.attrs["energy_sum_drift_max"]), **describe_run(ds)})
    for t_end in elastic["t_end"]:
        ds, err, speeds = elastic_error({**elastic["base"], "t_end": float(t_end)})
        # the resolution of a position after time t: a float of size L + v_max t (x0 + v t), in mean gaps
        length, v_max = float(ds.attrs["length"]), float(ds.attrs["v_max"])
        floor = float(np.finfo(float).eps * (length + v_max * float(ds.attrs["final_t"])) / (length / int(ds.attrs["n"])))
        rows.append({"kind": "elastic", **_case(ds), "tau_end": "none", "t_end": float(t_end), "position_error": err,
                     "length": length, "v_max": v_max, "position_resolution": floor,
                     "speeds_exact": bool(speeds), "energy_sum_drift_max": float(ds.attrs["energy_sum_drift_max"]), **describe_run(ds)})
    for r in rows:
        log.info("%s: events %d, ledger %.2e, position error %s, %.2f s", r["kind"], r["events"], r["energy_ledger_error"], r["position_error"], r["wall_time_s"])
    return {"error": pd.DataFrame(rows)}


def summarise(tables):
    nm = tables["error"]
    led = nm[nm["kind"] == "ledger"]
    el = nm[nm["kind"] == "elastic"]
    return {
        "ledger_events_max": int(led["events"].max()),
        "ledger_error_max": float(led["energy_ledger_error"].max()),
        "epoch_error_max": float(led["energy_ledger_epoch_error_max"].max()),
        "elastic_events_max": int(el["events"].max()),
        "elastic_position_error_max": float(pd.to_numeric(el["position_error"]).max()),
    }


def render(m):
    return (f"Engine error: energy ledger ≤ {m['ledger_error_max']:.1e} of T0 (worst epoch {m['epoch_error_max']:.1e}) over "
            f"{m['ledger_events_max']:.2g} events; at α = 1, positions within {m['elastic_position_error_max']:.1e} mean gaps "
            f"of the exact solution after {m['elastic_events_max']:.2g} events.")


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "numerics_error": (
        "The engine's own error. Left, against the events of runs of increasing tau_end "
        "(alpha = {numerics[ledger][base][alpha]}, n = {numerics[ledger][base][n]}): "
        "the energy ledger (sum of the per-collision losses against T0 - T), its worst "
        "renormalisation epoch, the drift of the running energy sum; dotted, machine epsilon. Right, "
        "for alpha = 1 (n = {numerics[elastic][base][n]}, L = {numerics[elastic][base][length]}), against the "
        "physical time t of runs of increasing t_end (the title gives their events): the "
        "largest position error against the exact solution (free ghost particles reflected at the "
        "walls, computed in exact rationals so that it carries no rounding of its own), in mean gaps "
        "L/n. Dotted: the resolution of a position after time t, eps (L + v_max t) / (L/n), since a "
        "position x0 + v t is a float of that size; machine epsilon in mean gaps would be the wrong "
        "floor once v_max t exceeds L, where the error rises with t, at least as fast as that "
        "resolution; the legend gives the smallest and largest ratio of the error to the resolution."
    ),
}


def headline(m):
    return [("engine: energy-ledger error (of T0)", f"≤ {m['ledger_error_max']:.1e} over {m['ledger_events_max']:.2g} events", "tables/numerics_error.csv")]


def plot(tables, outputs, style):
    from ..plots.accuracy import numerics

    numerics(tables["error"], outputs["numerics_error"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
ENGINE_STEP = True


def rule_options(cfg):
    return dict(ledger=cfg["numerics"]["ledger"], elastic=cfg["numerics"]["elastic"])
