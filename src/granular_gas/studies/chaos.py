"""Molecular chaos on a ring: the measured cooling rate against the collision
average and against the prediction from the measured velocity distribution.

compute: per alpha, the ensemble series and its runs -> rates, predictions and
the collapse onsets.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.physics import chaos_rates
from ..output import open_run

# "parted" from the prediction: the relative gap at which the summary says correlations have set in
PARTING = 0.05


def load(inputs, groups):
    """``groups``: per alpha the run paths, in the order of ``inputs["series"]``."""
    return {"points": [(open_run(s), [open_run(p) for p in paths]) for s, paths in zip(inputs["series"], groups)]}


def compute(data):
    rates, preds, onsets = [], [], []
    for series, runs in data["points"]:
        r, p = chaos_rates(series, runs)
        rates.append(r)
        preds.append(p)
        alpha = float(series.attrs["alpha"])
        onsets += [{"alpha": alpha, "collapse_tau": float(x)} for x in series["collapse_tau"].values if np.isfinite(x)]
    return {"rates": pd.concat(rates, ignore_index=True), "prediction": pd.concat(preds, ignore_index=True),
            "onsets": pd.DataFrame(onsets, columns=["alpha", "collapse_tau"])}


def summarise(tables):
    ch, pr = tables["rates"], tables["prediction"]
    rows = []
    for a in sorted(ch["alpha"].unique()):
        c = ch[ch["alpha"] == a]
        q = pr[pr["alpha"] == a]
        gap = np.abs(c["measured"].values / np.interp(c["tau"], q["tau"], q["prediction"]) - 1)
        parted = float(c["tau"].values[np.argmax(gap > PARTING)]) if np.any(gap > PARTING) else float("nan")
        rows.append({"alpha": float(a), "tau_parted": parted, "initial_rate": float(c["collision_average"].iloc[0] / (1 - a * a))})
    return {"parting": PARTING, "alphas": rows}


def render(s):
    parts = [f"α = {r['alpha']:g}: starts at {r['initial_rate']:.3f}, parts from the prediction by {100 * s['parting']:g}% at τ = {r['tau_parted']:.3g}"
             for r in s["alphas"]]
    return "Molecular chaos (cooling rate over 1 − α², ring): " + "; ".join(parts) + "."


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "molecular_chaos": (
        'The molecular-chaos test on a ring (ensemble ``{beyond[chaos]}``, n = '
        '{ensembles[chaos][n][0]}): the measured cooling rate ``-d ln T/d tau`` (centred '
        'difference of the ensemble mean; black line), the collision average ``(1 - alpha^2) R`` with ``R'
        ' = <g^2>/(4T)`` over the collisions of each interval (exact energy bookkeeping; open circles, a '
        'subset of the intervals) and the prediction ``(1 - alpha^2) <|g|^3>/(4T <|g|>)`` with g the '
        'difference of two independent velocities drawn from the distribution measured at the same tau '
        "(squares, over the seeds still running). All three are shown divided by ``1 - alpha^2``; dotted: "
        "0.9, the uniform start's rate from kinetic theory. The measured rate and the collision average "
        'are taken over every seed: each series stops at the first tau where a seed has ended (at its '
        'collapse or its tau_end). Where the measured rate dips before the collapse onsets (vertical '
        'lines; at the smaller alpha it falls nearly to zero and recovers), the collision average dips '
        'with it: the dip is the gas\'s, not an error of the measurement, as collisions concentrate '
        'inside forming clusters whose small relative velocities remove little energy per collision. '
        'The lower panels show the collision average (at the measured rate\'s tau) minus the measured '
        'rate: the check that the engine\'s per-collision bookkeeping and the change of ln T agree. Their '
        'steady one-signed offset is the bookkeeping\'s own: R divides g^2 by T after each collision, ln T '
        'changes by ln(1 - x) with x the energy fraction a collision removes, of order (1 - alpha^2)/n, and '
        'the two differ at second order in x: relatively about (1 - alpha^2) <g^4>/(4 n T <g^2>) over the '
        'collisions: (10/7) (1 - alpha^2)/n for the uniform start, 2 (1 - alpha^2)/n for a Gaussian, '
        'so that the drawn offset falls with the rate and with 1 - alpha^2; beyond it the two agree to '
        'the noise of the record.'
    ),
}


def headline(s):
    parted = ", ".join(f"α = {r['alpha']:g}: τ = {r['tau_parted']:.3g}" for r in s["alphas"])
    return [(f"molecular chaos: cooling rate {100 * s['parting']:g}% off its prediction from", parted, "tables/chaos_rates.csv")]


def plot(tables, outputs, style):
    from ..plots.physics import chaos

    onsets = {float(a): g["collapse_tau"].tolist() for a, g in tables["onsets"].groupby("alpha")}
    chaos(tables["rates"], tables["prediction"], onsets, outputs["molecular_chaos"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs, series_groups

    return {"series": series_groups(cfg, out, cfg["beyond"]["chaos"])[0], "runs": ensemble_runs(cfg, out, cfg["beyond"]["chaos"])}


def rule_load(cfg, out):
    from ..plan import series_groups

    return dict(groups=series_groups(cfg, out, cfg["beyond"]["chaos"])[1])
