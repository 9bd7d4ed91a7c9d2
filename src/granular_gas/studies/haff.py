"""Figures 2-5: T(tau), ln T(tau) with the fit window, 2 gamma against alpha^2, k against n.

compute: the ensemble series of every (n, alpha) -> the fits of 2 gamma, k(n),
and the temperature curves of the figures' n.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.haff import fit_table, k_table
from ..output import open_run


def load(inputs):
    return {"series": [open_run(p) for p in inputs["series"]]}


def compute(data, depth, collapse_margin, min_points, figure_n):
    series = data["series"]
    fits = fit_table(series, depth=tuple(depth), collapse_margin=collapse_margin, min_points=min_points)
    shown = [s for s in series if int(s.attrs["n"]) == int(figure_n)]
    return {"fits": fits, "k": k_table(fits), "curves": temperature_curves(shown), "onsets": collapse_onsets(shown)}


def temperature_curves(series):
    """Long table (alpha, tau, ...) of the ensemble-mean T/T0 and ln(T/T0) with their sd over seeds."""
    rows = []
    for s in sorted(series, key=lambda s: float(s.attrs["alpha"])):
        ok = s["count"].values > 0
        mean = s["ln_T_mean"].values
        rows.append(pd.DataFrame({
            "n": int(s.attrs["n"]), "alpha": float(s.attrs["alpha"]), "seeds": int(s.sizes["seed"]),
            "tau": s["tau"].values[ok], "count": s["count"].values[ok],
            "ln_T_rel_mean": (mean - mean[0])[ok], "ln_T_sd": s["ln_T_sd"].values[ok],
            "T_rel_mean": s["T_rel_mean"].values[ok], "T_rel_sd": s["T_rel_sd"].values[ok],
        }))
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def collapse_onsets(series):
    """One row per seed that collapsed: (n, alpha, seed, collapse_tau)."""
    rows = []
    for s in series:
        for seed, onset in zip(s["seed"].values, s["collapse_tau"].values):
            if np.isfinite(onset):
                rows.append({"n": int(s.attrs["n"]), "alpha": float(s.attrs["alpha"]), "seed": int(seed), "collapse_tau": float(onset)})
    return pd.DataFrame(rows, columns=["n", "alpha", "seed", "collapse_tau"])


def summarise(tables):
    k, fits = tables["k"], tables["fits"]
    return {
        "k": [{"n": int(r.n), "k": float(r.k), "k_se": float(r.k_se), "chi2_per_dof": float(r.chi2_per_dof)} for r in k.itertuples()],
        "k_point_range": [float(fits["k_point"].min()), float(fits["k_point"].max())],
        "alpha_range": [float(fits["alpha"].min()), float(fits["alpha"].max())],
        "points": int(len(fits)),
        "ok": int((fits["status"] == "ok").sum()),
        "window_depth": [float(fits["depth_start"].iloc[0]), float(fits["depth_end"].iloc[0])],
        "windows_ended_by_collapse": int((fits["window_end_reason"] == "collapse").sum()),
        "collapsed_runs": int(fits["collapsed_seeds"].sum()),
        "runs": int(fits["seeds"].sum()),
    }


def render(s):
    lines = ["| n | k (slope of 2γ against 1 − α²) | χ²/dof |", "|---:|---:|---:|"]
    lines += [f"| {r['n']:,} | {r['k']:.4f} ± {r['k_se']:.4f} | {r['chi2_per_dof']:.2g} |" for r in s["k"]]
    lo, hi = s["k_point_range"]
    a0, a1 = s["alpha_range"]
    lines += ["", (
        f"Fit window: ln(T0/T) of the ensemble mean from {s['window_depth'][0]:g} to {s['window_depth'][1]:g}; "
        f"{s['ok']} of {s['points']} (n, α) points fitted from {s['runs']} runs, of which {s['collapsed_runs']} "
        f"stopped at an inelastic collapse after the window ({s['windows_ended_by_collapse']} windows were cut short by one). "
        f"2γ/(1 − α²) ranges over {lo:.3f} … {hi:.3f} from α = {a0:g} to {a1:g}."
    )]
    return "\n".join(lines)


def plot(tables, outputs, style):
    from ..plots.figures import haff_fit, k_vs_n, temperature

    temperature(tables["curves"], tables["onsets"], None, outputs["fig2"], log=False, style=style)
    temperature(tables["curves"], tables["onsets"], tables["fits"], outputs["fig3"], log=True, style=style)
    haff_fit(tables["fits"], tables["k"], outputs["fig4"], style=style)
    k_vs_n(tables["k"], outputs["fig5"], style=style)
