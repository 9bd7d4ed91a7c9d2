"""Cooling in physical time: T(t) against Haff's law with no free parameter,
and the late exponent of T ~ t^(-beta) for every t_c and alpha.

compute: per (t_c, alpha) the ensemble series and its runs -> curves and exponents.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from ..analysis.physics import haff_physical_time, late_exponent
from ..output import open_run
from ..theory import BETA_STICKY

log = logging.getLogger("granular_gas")


def load(inputs, variants):
    """``variants``: [(t_c, (series paths, per-point run paths))]."""
    return {"variants": [(t_c, [(open_run(s), [open_run(p) for p in paths]) for s, paths in zip(series, groups)])
                         for t_c, (series, groups) in variants]}


def compute(data, decades):
    curves, rows = [], []
    for t_c, points in data["variants"]:
        for s, runs in points:
            c = haff_physical_time(s, runs)
            c.insert(0, "alpha", float(s.attrs["alpha"]))
            c.insert(0, "t_c", float(t_c))
            curves.append(c)
            beta, se, count, t_from, t_to = late_exponent(runs, decades)
            rows.append({"t_c": float(t_c), "alpha": float(s.attrs["alpha"]), "beta": beta, "beta_se": se, "seeds": count,
                         "t_from": t_from, "t_to": t_to, "decades": float(decades),
                         "regularized_fraction": float(np.mean(s["regularized_fraction"].values)),
                         "reached_end": int(sum(1 for r in runs if r.attrs["status"] == "tau_end")),
                         "end_tau_min": float(np.min(s["stop_tau"].values))})
            log.info("t_c %g alpha %g: beta = %.3f +- %.3f (%d seeds)", t_c, rows[-1]["alpha"], beta, se, count)
    return {"curves": pd.concat(curves, ignore_index=True), "exponents": pd.DataFrame(rows)}


def summarise(tables):
    le = tables["exponents"]
    return {"beta_theory": BETA_STICKY, "decades": float(le["decades"].iloc[0]),
            "rows": le[["t_c", "alpha", "beta", "beta_se", "t_from", "t_to", "regularized_fraction"]].to_dict("records")}


def _pm(x, e, digits=3):
    return f"{x:.{digits}f} ± {e:.{digits}f}" if math.isfinite(e) else f"{x:.{digits}f}"


def render(s):
    rows = s["rows"]
    alphas = sorted({r["alpha"] for r in rows})
    lines = [f"Late cooling T ~ t^(−β) over the last {s['decades']:g} decade(s) of t each run reached (Ben-Naim et al.: β = 2/3):", "",
             "| t_c (TC) | " + " | ".join(f"α = {a:g}" for a in alphas) + " |", "|---|" + "---:|" * len(alphas)]
    for t_c in sorted({r["t_c"] for r in rows}):
        cells = [f"{t_c:g}"]
        for a in alphas:
            r = [x for x in rows if x["t_c"] == t_c and x["alpha"] == a][0]
            cells.append(f"{_pm(r['beta'], r['beta_se'])} (t ω0 {r['t_from']:.3g}–{r['t_to']:.3g}; {100 * r['regularized_fraction']:.0f}% elastic)")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot(tables, outputs, style):
    from ..plots.physics import physical_time

    physical_time(tables["curves"], tables["exponents"], outputs["physical_time"])
