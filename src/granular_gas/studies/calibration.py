"""Are the error bars right?  The whole Haff estimator (window, per-seed slopes,
the pooled variance model, k_alpha and its fits, the growth with n, the
paper's old k) repeated on R independent replicate ensembles, and each
reported standard error set against the scatter of its number over the
replicates.

compute runs the engine (an engine step): the replicate runs live only in
memory; nothing but their temperature series is used.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from ..analysis.ensemble import temperature_series
from ..analysis.calibration import calibration_table, estimator_numbers
from ..simulation import simulate
from ..workflow import stream_seed
from .haff import point_fits

log = logging.getLogger("granular_gas")

# a reported error is called calibrated if se / scatter lies in this range (and within its own sampling error)
ACCEPTED = (0.75, 1.33)
# the kinds of number the README quotes; the old noise-weighted k is shown for comparison only
QUOTED = ("two_gamma", "k_alpha", "a", "b", "slope_log10n", "pooled_slope")


def load(inputs):
    return {}


def replicate_series(replicate, n_values, alphas, seeds, haff_times, points, init, stream):
    """The temperature series of one replicate ensemble; its seeds are shared with no other point or replicate."""
    out = []
    for n in n_values:
        for alpha in alphas:
            tau_end = haff_times / (1.0 - alpha * alpha)
            grid = np.linspace(0.0, tau_end, points)
            runs = [simulate(n=int(n), length=float(n), alpha=float(alpha), init=init, tau_end=tau_end, record_tau=grid,
                             seed=stream_seed(stream, n, alpha, replicate * seeds + s)) for s in range(seeds)]
            out.append(temperature_series(runs))
    return out


def compute(data, replicates, seeds, n, alpha, haff_times, points, init, depth, collapse_margin, min_points, stream="calibration"):
    numbers = []
    for r in range(int(replicates)):
        series = replicate_series(r, n, alpha, int(seeds), float(haff_times), int(points), init, stream)
        fits, model = point_fits(series, depth, collapse_margin, min_points)
        nums = estimator_numbers(fits, model)
        nums.insert(0, "replicate", r)
        numbers.append(nums)
        log.info("replicate %d of %d done", r + 1, replicates)
    numbers = pd.concat(numbers, ignore_index=True)
    table = calibration_table(numbers)
    table["accepted"] = (table["ratio"] >= ACCEPTED[0]) & (table["ratio"] <= ACCEPTED[1])
    table["quoted"] = table["kind"].isin(QUOTED)
    return {"calibration": table, "numbers": numbers}


def summarise(tables):
    t = tables["calibration"]
    kinds = t[t["quantity"].str.startswith("all ")]
    per = t[~t["quantity"].str.startswith("all ")]
    quoted = per[per["quoted"].astype(bool)]
    return {
        "replicates": int(per["R"].max()) if len(per) else 0,
        "accepted": list(ACCEPTED),
        "kinds": [{"kind": r.kind, "ratio": float(r.ratio), "ratio_se": float(r.ratio_se), "quantities": int(r.quantities),
                   "quoted": r.kind in QUOTED} for r in kinds.itertuples()],
        "quoted_quantities": int(len(quoted)),
        "quoted_accepted": int(quoted["accepted"].astype(bool).sum()),
        "quoted_ratio_range": [float(quoted["ratio"].min()), float(quoted["ratio"].max())] if len(quoted) else [math.nan, math.nan],
    }


def render(s):
    kinds = "; ".join(f"{k['kind']} {k['ratio']:.2f} ± {k['ratio_se']:.2f}" + ("" if k["quoted"] else " (not quoted)") for k in s["kinds"])
    lo, hi = s["quoted_ratio_range"]
    return (f"Error calibration (`tables/error_calibration.csv`): the whole estimator on {s['replicates']} independent replicate "
            f"ensembles; reported se / replicate scatter, geometric mean per kind of number: {kinds}. "
            f"{s['quoted_accepted']} of {s['quoted_quantities']} quoted numbers lie in {s['accepted'][0]:g}–{s['accepted'][1]:g} "
            f"(range {lo:.2f}–{hi:.2f}).")


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "error_calibration": (
        "Error calibration: the whole Haff estimator (fit window, per-seed slopes, the "
        "pooled variance model, k_alpha and its fit in 1 - alpha^2, the slope against "
        "log10 n, and the paper's old noise-weighted k for comparison) repeated on "
        "{calibration[replicates]} independent replicate "
        "ensembles.  Each point is one reported number: its mean reported standard "
        "error over the scatter of the number between replicates, with the ratio's own "
        "sampling error.  A calibrated error sits at 1; the band is the accepted range."
    ),
}


def plot(tables, outputs, style):
    from ..plots.calibration import calibration

    calibration(tables["calibration"], ACCEPTED, outputs["error_calibration"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
ENGINE_STEP = True


def rule_options(cfg):
    fit = cfg["haff_fit"]
    return dict(**cfg["calibration"], depth=fit["depth"], collapse_margin=fit["collapse_margin"], min_points=fit["min_points"])
