"""Stiff and extreme cases: every variation x boundary x regularisation must
end by its budget with a readable status (no NaN, no freeze).

run_group (an engine step, one job per boundary and regularisation) runs its
cases; compute joins the groups.
"""

from __future__ import annotations

import logging
import math

import pandas as pd

from ..cases import run_case
from .tables import read_csv

log = logging.getLogger("granular_gas")


def run_group(cases):
    """One row per (name, variation, boundary, regularization, simulate kwargs) case."""
    rows = []
    for name, variation, boundary, reg, kw in cases:
        row = {"case": name, "variation": variation, "boundary": boundary, "regularization": reg, **run_case(kw)}
        log.info("%s: %s (%s)", name, row["status"], row["status_message"])
        rows.append(row)
    return pd.DataFrame(rows)


def load(inputs):
    return {"groups": [read_csv(p) for p in inputs["groups"]]}


def compute(data):
    return {"cases": pd.concat(data["groups"], ignore_index=True)}


def non_finite_cells(table):
    """Cells holding NaN or inf, as a number or as text (a row should say why a value is missing)."""
    def bad(x):
        if isinstance(x, str):
            return x.strip().lower() in ("nan", "inf", "-inf", "+inf")
        return isinstance(x, (float, int)) and not math.isfinite(x)

    return int(table.map(bad).to_numpy().sum())


def summarise(tables):
    st = tables["cases"]
    led = pd.to_numeric(st["energy_ledger_error"], errors="coerce")
    return {
        "cases": int(len(st)),
        "statuses": {k: int(v) for k, v in st["status"].value_counts().items()},
        "ledger_error_max": float(led.max()),
        "nan_or_inf_cells": non_finite_cells(st),
    }


def render(s):
    statuses = ", ".join(f"{v} {k}" for k, v in s["statuses"].items())
    return (f"Stiff and extreme cases: {s['cases']} runs, all ended with a status ({statuses}); "
            f"largest energy-ledger error {s['ledger_error_max']:.1e}; {s['nan_or_inf_cells']} NaN or inf cells in the table.")


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "stiff_cases": (
        "Stiff and extreme cases: one cell per run, a row per change of the base case "
        "(alpha, n, density, v_max, a long run) and a column per boundary and "
        "regularisation.  The colour is the run's status; the text is its energy-ledger "
        "error abs(T0 - T - sum of losses) / T0.  Every run ends by its budget with a "
        "status; the table stiff_cases.csv also has each run's collapse onset, fractions "
        "of regularised and zero-time collisions, momentum error on a ring, final ln T "
        "and wall time, with a value that does not exist written as text (for example "
        "\"no collapse\")."
    ),
}


def headline(s):
    return [("stiff and extreme cases", f"{s['cases']} runs, each ended with a status; {s['nan_or_inf_cells']} NaN or inf cells", "tables/stiff_cases.csv")]


def plot(tables, outputs, style):
    from ..plots.accuracy import stiff_matrix

    stiff_matrix(tables["cases"], outputs["stiff_cases"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import stiff_group_tables

    return {"groups": stiff_group_tables(cfg, out)}
