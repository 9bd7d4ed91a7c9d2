"""Are the quoted errors right where they are quoted?  At published points of
the fitted ensemble, its own estimator (seed count, record grid, fit window
rule) repeated on R independent replicates; the scatter of 2 gamma over them
is what the quoted se of that point must be.  The variance model is fitted
to that scatter here (amplitude and, where the points span enough n and
alpha, the exponents) and the Haff study quotes its errors from it
(``tables/variance_calibration.csv``); each point's ratio se/scatter shows
how well the model holds point by point, and its leave-one-out ratio how well
it predicts a point it was not fitted to.

compute runs the engine (an engine step): the replicate runs live only in
memory.  Their seeds come from the stream ``calibration/<ensemble>``, which
no ensemble can share (a seed stream's name has no '/'), so no replicate
reuses a published run's initial state.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import pandas as pd

from ..analysis.calibration import calibration_ratios, point_scatter
from ..analysis.ensemble import temperature_series
from ..analysis.errors import fit_scatter_model, model_row, point_fit
from ..simulation import simulate
from ..workflow import run_parameters, seeds_for
from .haff import FIXED_C_EXPONENT, FIXED_N_EXPONENT, FREE_EXPONENT_VALUES

log = logging.getLogger("granular_gas")

# the range a calibrated point's ratio quoted se / replicate scatter must lie in
ACCEPTED = (0.9, 1.1)
# the ensemble keys that do not change a point's runs (leaving them out of the
# rule's params: adding an alpha to the ensemble reruns no calibration)
POINT_INDEPENDENT = ("n", "alpha", "description")


def stream_name(ensemble):
    return f"calibration/{ensemble}"


def rule_options(config):
    """The calibration rule's options from the expanded workflow config; refuses
    points that are not points of ``calibration.ensemble``, or a run too short
    for the fit window, naming the key.  The ensemble is named in the
    calibration block, not taken from haff_fit, so that fitting another
    ensemble (docs/adding-a-scene.md) reruns no calibration; the haff study
    then says which ensemble its errors were calibrated on."""
    cal = config["calibration"]
    name = cal["ensemble"]
    if name not in config["ensembles"]:
        raise ValueError(f"config: calibration.ensemble = {name!r} must name an ensemble (one of {', '.join(config['ensembles'])})")
    ens = config["ensembles"][name]
    for i, (n, alpha) in enumerate(cal["points"]):
        if int(n) not in [int(v) for v in ens["n"]] or float(alpha) not in [float(a) for a in ens["alpha"]]:
            raise ValueError(f"config: calibration.points[{i}] = [{n}, {alpha}] is not a point of the ensemble "
                             f"'{name}' (n in {ens['n']}, alpha in {ens['alpha']})")
    if ens.get("haff_times") is None:
        raise ValueError(f"config: calibration needs the ensemble '{name}' to end at haff_times (its runs' grid in Haff times)")
    if float(cal["haff_times"]) > float(ens["haff_times"]):
        raise ValueError(f"config: calibration.haff_times = {cal['haff_times']} must be at most ensembles.{name}.haff_times = {ens['haff_times']}")
    depth_end = float(config["haff_fit"]["depth"][1])
    if float(cal["haff_times"]) < 1.2 * depth_end:
        # the window ends where the ensemble mean has cooled by depth_end e-folds, ~depth_end/k Haff times (k ~ 0.9)
        raise ValueError(f"config: calibration.haff_times = {cal['haff_times']} must be at least 1.2 * haff_fit.depth[1] = "
                         f"{1.2 * depth_end:g} Haff times, or the runs end before the fit window does")
    return dict(
        ensemble=name,
        runs={k: v for k, v in ens.items() if k not in POINT_INDEPENDENT},
        points=[[int(n), float(a)] for n, a in cal["points"]],
        replicates=int(cal["replicates"]),
        haff_times=float(cal["haff_times"]),
        depth=list(config["haff_fit"]["depth"]),
        collapse_margin=float(config["haff_fit"]["collapse_margin"]),
        min_points=int(config["haff_fit"]["min_points"]),
    )


def point_runs(runs, stream, n, alpha, haff_times):
    """(seeds S, function replicate, seed -> simulate kwargs) of one point: the
    ensemble's own run parameters and record grid, cut at ``haff_times``."""
    ens = {**runs, "seed_stream": stream}
    S = len(seeds_for(ens, n))
    end = float(haff_times) / (1.0 - alpha * alpha)

    def kwargs(replicate, seed):
        kw = run_parameters(ens, n, alpha, replicate * S + seed)
        grid = [t for t in kw["record_tau"] if t <= end * (1 + 1e-12)]
        kw.update(tau_end=grid[-1], record_tau=grid, snapshot_tau=[], histogram_tau=[], moments_tau=[])
        return kw

    return S, kwargs


def cost(runs, points, replicates, haff_times):
    """Grain-grain collisions the scene's runs make (at most: runs stopped by a
    collapse make fewer), tau_end n/2 per run; a dict per point and the total."""
    per = {}
    for n, alpha in points:
        S = len(seeds_for(runs, n))
        per[(int(n), float(alpha))] = replicates * S * (float(haff_times) / (1.0 - alpha * alpha)) * n / 2.0
    return per, sum(per.values())


def load(inputs):
    return {}


def compute(data, ensemble, runs, points, replicates, haff_times, depth, collapse_margin, min_points, stream=None):
    stream = stream or stream_name(ensemble)
    per, total = cost(runs, points, replicates, haff_times)
    log.info("calibration: %d points x %d replicates, at most %.3g collisions", len(points), replicates, total)
    rows = []
    for n, alpha in points:
        n, alpha = int(n), float(alpha)
        S, kwargs = point_runs(runs, stream, n, alpha, haff_times)
        c0 = time.thread_time()
        for r in range(int(replicates)):
            series = temperature_series([simulate(**kwargs(r, s)) for s in range(S)])
            f = point_fit(series["tau"].values, series["ln_T_seed"].values, series["collapse_tau"].values,
                          depth=tuple(depth), collapse_margin=collapse_margin, min_points=min_points)
            rows.append({"n": n, "alpha": alpha, "replicate": r, "seeds": f["seeds"], "runs": S,
                         "two_gamma": f["two_gamma"], "se_sample": f["se_sample"], "status": f["status"],
                         "window_tau_end": f["window_tau_end"], "window_end_reason": f["window_end_reason"],
                         "collapsed_seeds": int(series["collapsed"].sum())})
        log.info("n = %d, alpha = %g: %d replicates of %d seeds, %.1f CPU-s", n, alpha, replicates, S, time.thread_time() - c0)
    reps = pd.DataFrame(rows)
    ok = reps[reps["status"] == "ok"]
    # the quoted se is a full window's (it ends at its cooling depth); a window that a
    # collapse or the run's end cuts short is a shorter, noisier estimate: counted, and
    # the scatter with those windows kept beside (the haff study flags such points)
    pts = point_scatter(ok[ok["window_end_reason"] == "depth"])
    every = point_scatter(ok)[["n", "alpha", "sd", "replicates"]]
    pts = pts.merge(every.rename(columns={"sd": "sd_all_windows", "replicates": "replicates_all_windows"}), on=["n", "alpha"])
    extra = reps.groupby(["n", "alpha"]).agg(
        replicates_run=("replicate", "size"),
        windows_cut_by_run_end=("window_end_reason", lambda r: int((r == "end of runs").sum())),
        windows_cut_by_collapse=("window_end_reason", lambda r: int((r == "collapse").sum())),
        window_tau_end_mean=("window_tau_end", "mean"),
        collapsed_seeds=("collapsed_seeds", "sum")).reset_index()
    pts = pts.merge(extra, on=["n", "alpha"])
    pts["collisions_max"] = [per[(int(a), float(b))] for a, b in zip(pts["n"], pts["alpha"])]
    fixed = fixed_exponents(pts)
    model = fit_scatter_model(pts, **fixed)
    model["fixed"] = ", ".join(k for k in fixed) or "none"
    model["replicates"] = int(replicates)
    model["ensemble"] = ensemble
    model["n_min"], model["n_max"] = int(pts["n"].min()), int(pts["n"].max())
    model["alpha_min"], model["alpha_max"] = float(pts["alpha"].min()), float(pts["alpha"].max())
    table = calibration_ratios(pts, model, **fixed)
    table["ratio_all_windows"] = table["se_quoted"] / table["sd_all_windows"]
    table["accepted"] = (table["ratio"] >= ACCEPTED[0]) & (table["ratio"] <= ACCEPTED[1])
    return {"calibration": table, "numbers": reps, "model": pd.DataFrame([model_row(model)])}


def fixed_exponents(points):
    """The exponents the calibration points cannot fit (fewer than FREE_EXPONENT_VALUES distinct values), fixed."""
    fixed = {}
    if points["alpha"].nunique() < FREE_EXPONENT_VALUES:
        fixed["c_exponent"] = FIXED_C_EXPONENT
    if points["n"].nunique() < FREE_EXPONENT_VALUES:
        fixed["n_exponent"] = FIXED_N_EXPONENT
    return fixed


def summarise(tables):
    t = tables["calibration"]
    m = tables["model"].iloc[0]
    return {
        "ensemble": str(m["ensemble"]),
        "replicates": int(m["replicates"]),
        "accepted": list(ACCEPTED),
        "points": [{"n": int(r.n), "alpha": float(r.alpha), "seeds": int(r.seeds), "replicates": int(r.replicates),
                    "ratio": float(r.ratio), "ratio_se": float(r.ratio_se), "ratio_loo": float(r.ratio_loo),
                    "ratio_own_seeds": float(r.ratio_own_seeds), "sd_rel_se": float(r.sd_rel_se),
                    "cut_by_run_end": int(r.windows_cut_by_run_end), "cut_by_collapse": int(r.windows_cut_by_collapse),
                    "ratio_all_windows": float(r.ratio_all_windows)} for r in t.itertuples()],
        "in_range": int(t["accepted"].astype(bool).sum()),
        "model": {"c_exponent": float(m["c_exponent"]), "c_exponent_se": float(m["c_exponent_se"]),
                  "n_exponent": float(m["n_exponent"]), "n_exponent_se": float(m["n_exponent_se"]),
                  "chi2_per_dof": float(m["chi2_per_dof"]), "dof": int(m["dof"]), "fixed": str(m["fixed"])},
    }


def _point(p):
    return f"n = {p['n']:,}, α = {p['alpha']:g} ({p['seeds']} seeds)"


def _num(x):
    return f"{x:.3f}" if math.isfinite(x) else "–"


def render(s):
    m = s["model"]
    rows = ["| point | quoted se / scatter | ± | leave-one-out | own seeds' se / scatter |", "|---|---:|---:|---:|---:|"]
    rows += [f"| {_point(p)} | {p['ratio']:.3f} | {p['ratio_se']:.3f} | {_num(p['ratio_loo'])} | {p['ratio_own_seeds']:.3f} |"
             for p in s["points"]]
    exps = []
    for key, label in (("c_exponent", "(1 − α²)^"), ("n_exponent", "n^−")):
        fixed = key in m["fixed"]
        exps.append(f"{label}{m[key]:.2f}" + (" (fixed)" if fixed else f" ± {m[key + '_se']:.2f}"))
    lo, hi = s["accepted"]
    cut = sum(p["cut_by_run_end"] for p in s["points"])
    worst = max(p["sd_rel_se"] for p in s["points"])
    fit = (f"(χ²/dof {m['chi2_per_dof']:.2g}, {m['dof']} dof)" if m["dof"] > 0
           else "(as many parameters as points: the ratios test nothing but the fit)")
    text = "\n".join([
        f"Error calibration (`tables/error_calibration.csv`): at {len(s['points'])} points of the `{s['ensemble']}` ensemble,",
        f"its own estimator (seed count, record grid, fit window) on {s['replicates']} independent replicates each "
        f"(seeds no published run uses); the scatter of 2γ over them is known to ± {100 * worst:.1f}% or better.",
        f"The variance model the quoted errors use is fitted to that scatter: var(2γ of one seed) ∝ {exps[0]} {exps[1]} {fit}.",
        f"{s['in_range']} of {len(s['points'])} points have quoted se / scatter in {lo:g}–{hi:g} (leave-one-out: the model "
        "fitted to the other points only)"])
    if cut:
        text += f"; {cut} replicate windows ended with the runs (calibration.haff_times too short)"
    collapsed = [p for p in s["points"] if p["cut_by_collapse"]]
    if collapsed:
        worst = min(collapsed, key=lambda p: p["ratio_all_windows"])
        text += (f".\nThe scatter is that of full windows (ending at their depth), as the quoted se is a full window's; "
                 f"{sum(p['cut_by_collapse'] for p in collapsed)} replicate windows that a collapse cut short are left out "
                 f"(with them, {_point(worst)} would read {worst['ratio_all_windows']:.3f})")
    return "\n".join([text + ":", ""] + rows)


def headline(s):
    lo, hi = s["accepted"]
    ratios = [p["ratio"] for p in s["points"]]
    return [("quoted se of 2γ / its scatter over independent replicates",
             f"{min(ratios):.2f}–{max(ratios):.2f} at {len(ratios)} published points ({s['in_range']} in {lo:g}–{hi:g}), "
             f"{s['replicates']} replicates each" + _left_out(s), "tables/error_calibration.csv")]


def _left_out(s):
    cut = sum(p["cut_by_collapse"] + p["cut_by_run_end"] for p in s["points"])
    return f" ({cut} cut-short windows left out)" if cut else ""


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "error_calibration": (
        "Error calibration at the published points: at each chosen point of the fitted "
        "ensemble, its own estimator (seed count, record grid, fit window) repeated on "
        "{calibration[replicates]} independent replicates.  Each row is one point: the "
        "quoted standard error of 2 gamma (from the variance model fitted to the "
        "replicates' scatter, the model the Haff study quotes) over the scatter of 2 gamma "
        "between replicates whose fit window ran to its full depth, as the quoted error is a "
        "full window's (windows that a collapse or the run's end cut short are left out; "
        "the title counts them), with the ratio's own sampling error (filled); the same with "
        "the model fitted without that point (open: a prediction); and each replicate's "
        "error from its own few seeds (grey crosses, for comparison only).  A calibrated "
        "error sits at 1; the band is the accepted range."
    ),
}


def plot(tables, outputs, style):
    from ..plots.calibration import calibration

    calibration(tables["calibration"], ACCEPTED, outputs["error_calibration"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
ENGINE_STEP = True

# rule_options: above (it checks the points against the fitted ensemble)
