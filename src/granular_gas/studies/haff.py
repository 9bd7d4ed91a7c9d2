"""Figures 2-5: T(tau), ln T(tau) with the fit window, 2 gamma against alpha^2, k against n.

compute: the ensemble series of every (n, alpha) -> the fits of 2 gamma, k(n),
and the temperature curves of the figures' n.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.errors import fit_variance_model, model_from_row, model_sd_one, point_table, with_model_errors
from ..analysis.kfits import k_alpha_fit, k_growth, k_origin, k_small_n, k_vs_largest
from ..output import open_run
from .tables import md_table

# Exponents of the variance model, var of one seed's slope ~ (1 - alpha^2)^p n^-q,
# fixed where an ensemble cannot fit them well: p = 3.16 +- 0.06, q = 1.02 +- 0.04
# measured over n = 300-30000 with 8-24 seeds per point (bench/variance_model_check.py).
FIXED_C_EXPONENT = 3.16
FIXED_N_EXPONENT = 1.0
# an exponent is fitted only over at least this many distinct values and pooled degrees of freedom
FREE_EXPONENT_VALUES = 3
FREE_EXPONENT_DOF = 20


def load(inputs):
    """``series``: the fitted ensemble; ``figure_series``: the series figures 2 and 3 show (one n);
    ``calibration``: the variance model of the calibration scene (tables/variance_calibration.csv)."""
    from .tables import read_csv

    return {"series": [open_run(p) for p in inputs["series"]],
            "figure_series": [open_run(p) for p in inputs.get("figure_series", [])],
            "calibration": read_csv(inputs["calibration"][0]) if inputs.get("calibration") else None}


def point_fits(series, depth, collapse_margin, min_points, calibration=None):
    """2 gamma per (n, alpha) with a pooled error model, k_alpha and its error; (table, model).

    Each point's error comes from a variance model, not from the point's own
    few seeds, whose scatter would set the weights: the calibration scene's
    (``calibration``, one row of tables/variance_calibration.csv), fitted to
    the scatter of independent replicates of the published points, else one
    fitted over all the points of the ensemble
    (:func:`granular_gas.analysis.errors.fit_variance_model`).  The ensemble's
    own fit is kept beside the calibrated one (``own_*`` keys: its exponents,
    chi2 and ``own_sd_ratio``, the geometric mean over the points of its
    sd_one over the calibrated one).
    """
    points = [{"n": int(s.attrs["n"]), "alpha": float(s.attrs["alpha"]), "tau": s["tau"].values,
               "ln_T_seed": s["ln_T_seed"].values, "collapse_tau": s["collapse_tau"].values} for s in series]
    table = point_table(points, depth=tuple(depth), collapse_margin=collapse_margin, min_points=min_points)
    extra = pd.DataFrame([{"n": int(s.attrs["n"]), "alpha": float(s.attrs["alpha"]), "runs": int(s.sizes["seed"]),
                           "collapsed_seeds": int(s["collapsed"].sum())} for s in series])
    table = table.merge(extra, on=["n", "alpha"])
    table["depth_start"], table["depth_end"] = float(depth[0]), float(depth[1])
    dof = float((table["seeds"] - 1).clip(lower=0).sum())
    free = lambda column: table[column].nunique() >= FREE_EXPONENT_VALUES and dof >= FREE_EXPONENT_DOF  # noqa: E731
    model = fit_variance_model(
        table,
        n_exponent=None if free("n") else FIXED_N_EXPONENT,
        c_exponent=None if free("alpha") else FIXED_C_EXPONENT,
    )
    model["fixed"] = ", ".join(name for name, column in (("c_exponent", "alpha"), ("n_exponent", "n")) if not free(column)) or "none"
    model["calibrated"] = False
    if calibration is not None:
        own = model
        model = model_from_row(calibration)
        model["calibrated"] = True
        sd_own, _ = model_sd_one(own, table["n"].values, table["alpha"].values)
        sd_cal, _ = model_sd_one(model, table["n"].values, table["alpha"].values)
        model.update({f"own_{k}": own[k] for k in ("ln_A", "c_exponent", "c_exponent_se", "n_exponent", "n_exponent_se",
                                                  "chi2_per_dof", "dof", "fixed")})
        model["own_sd_ratio"] = float(np.exp(np.mean(np.log(sd_own / sd_cal))))
    return with_model_errors(table, model), model


def compute(data, depth, collapse_margin, min_points, figure_n):
    series = data["series"]
    fits, model = point_fits(series, depth, collapse_margin, min_points, calibration=data.get("calibration"))
    k_model, residuals = k_alpha_fit(fits)
    small, small_pooled = k_small_n(fits)
    if small_pooled:
        small = pd.concat([small, pd.DataFrame([small_pooled])], ignore_index=True)
    if small.empty:  # fewer than three n: no 1/n term to fit
        small = pd.DataFrame(columns=["alpha", "points", "n_min", "n_max", "k_inf", "k_inf_se", "n_ref", "d", "d_se",
                                      "chi2_per_dof", "dof", "rejected", "d_se_scaled", "z"])
    growth, pooled = k_growth(fits)
    if pooled:
        growth = pd.concat([growth, pd.DataFrame([pooled])], ignore_index=True)
    if growth.empty:  # a single n: no growth to fit
        growth = pd.DataFrame(columns=["alpha", "points", "n_min", "n_max", "k_at_n_min", "slope", "slope_se", "chi2_per_dof",
                                       "dof", "slope_se_scaled", "ci95_low", "ci95_high"])
    shown = data.get("figure_series") or [s for s in series if int(s.attrs["n"]) == int(figure_n)]
    return {
        "fits": fits,
        "k_model": k_model,
        "k_residuals": residuals,
        "k_growth": growth,
        "k_old": k_origin(fits, "se_sample"),
        "variance_model": pd.DataFrame([{k: v for k, v in model.items() if k != "cov"}]),
        "k_small_n": small,
        "k_vs_largest": k_vs_largest(fits),
        "curves": temperature_curves(shown),
        "onsets": collapse_onsets(shown),
    }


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
    fits, km, growth, old, vm = tables["fits"], tables["k_model"], tables["k_growth"], tables["k_old"], tables["variance_model"].iloc[0]
    per_alpha = growth[growth["alpha"].astype(str) != "pooled"] if len(growth) else growth
    pooled = growth[growth["alpha"].astype(str) == "pooled"] if len(growth) else growth
    small, vs = tables["k_small_n"], tables["k_vs_largest"]
    return {
        "k_alpha": [{"n": int(r.n), "alpha": float(r.alpha), "k_alpha": float(r.k_alpha), "se": float(r.k_alpha_se)} for r in fits.itertuples()],
        "k_model": [{"n": int(r.n), "a": float(r.a), "a_se": float(r.a_se_scaled), "b": float(r.b), "b_se": float(r.b_se_scaled),
                     "chi2_per_dof": float(r.chi2_per_dof), "dof": int(r.dof)} for r in km.itertuples()],
        "growth": [{"alpha": float(r.alpha), "slope": float(r.slope), "ci95": [float(r.ci95_low), float(r.ci95_high)],
                    "n_min": int(r.n_min), "n_max": int(r.n_max)} for r in per_alpha.itertuples()],
        "pooled_growth": ({"slope": float(pooled["slope"].iloc[0]), "ci95": [float(pooled["ci95_low"].iloc[0]), float(pooled["ci95_high"].iloc[0])]}
                          if len(pooled) else None),
        "k_old": [{"n": int(r.n), "k": float(r.k), "k_se": float(r.k_se), "chi2_per_dof": float(r.chi2_per_dof)} for r in old.itertuples()],
        "variance_model": _variance_model(vm),
        "small_n": [_small(r) for r in small[small["alpha"].astype(str) != "pooled"].itertuples()] if len(small) else [],
        "small_n_pooled": _small(next(small[small["alpha"].astype(str) == "pooled"].itertuples())) if len(small) and (small["alpha"].astype(str) == "pooled").any() else None,
        "vs_largest": [{"alpha": str(r.alpha), "n": int(r.n), "n_max": int(r.n_max), "diff": float(r.diff), "diff_se": float(r.diff_se),
                        "z": float(r.z)} for r in vs.itertuples()] if len(vs) else [],
        "alpha_range": [float(fits["alpha"].min()), float(fits["alpha"].max())],
        "points": int(len(fits)),
        "ok": int((fits["status"] == "ok").sum()),
        "window_depth": [float(fits["depth_start"].iloc[0]), float(fits["depth_end"].iloc[0])],
        "windows_ended_by_collapse": int((fits["window_end_reason"] == "collapse").sum()),
        "collapsed_runs": int(fits["collapsed_seeds"].sum()),
        "runs": int(fits["runs"].sum()),
    }


def _variance_model(vm):
    out = {"c_exponent": float(vm["c_exponent"]), "n_exponent": float(vm["n_exponent"]), "chi2_per_dof": float(vm["chi2_per_dof"]),
           "fixed": str(vm["fixed"]), "calibrated": bool(vm["calibrated"])}
    if out["calibrated"]:
        out.update(c_exponent_se=float(vm["c_exponent_se"]), n_exponent_se=float(vm["n_exponent_se"]),
                   points=int(vm["points"]), replicates=int(vm["replicates"]), n_range=[int(vm["n_min"]), int(vm["n_max"])],
                   alpha_range=[float(vm["alpha_min"]), float(vm["alpha_max"])],
                   own_c_exponent=float(vm["own_c_exponent"]), own_n_exponent=float(vm["own_n_exponent"]),
                   own_sd_ratio=float(vm["own_sd_ratio"]), ensemble=str(vm["ensemble"]))
    return out


def _small(r):
    return {"alpha": str(r.alpha), "n_ref": int(r.n_ref), "k_inf": float(r.k_inf), "k_inf_se": float(r.k_inf_se), "d": float(r.d),
            "d_se": float(r.d_se_scaled), "chi2_per_dof": float(r.chi2_per_dof), "dof": int(r.dof), "rejected": bool(r.rejected),
            "n_min": int(r.n_min), "n_max": int(r.n_max)}


def _small_n_lines(s):
    """The small-n effect: k_inf + d n_ref/n per alpha and pooled, and each alpha's smallest n against its largest."""
    if not s["small_n"]:
        return []
    first = s["small_n"][0]
    ref, n_min, n_max = first["n_ref"], first["n_min"], first["n_max"]
    largest = {(r["alpha"], r["n"]): r for r in s["vs_largest"]}
    lines = ["", (f"Is k_α different at small n? Fitted per α as k_α(n) = k∞ + d·({ref:,}/n) over n = {n_min:,} … {n_max:,} "
                  f"(`tables/k_small_n.csv`; d = k_α({ref:,}) − k∞, ± its se), and k_α at n = {n_min:,} against the largest n "
                  "(`tables/k_vs_largest.csv`, independent runs):"), "",
             f"| α | k∞ | d | χ²/dof | k_α({n_min:,}) − k_α({n_max:,}) |", "|---:|---:|---:|---:|---:|"]
    for r in s["small_n"] + ([s["small_n_pooled"]] if s["small_n_pooled"] else []):
        pooled = r["alpha"] == "pooled"
        v = largest.get((r["alpha"], r["n_min"]))
        diff = _pm(v["diff"], v["diff_se"]) if v else ""
        kinf = "(one per α)" if pooled else _pm(r["k_inf"], r["k_inf_se"])
        label = "pooled (one d)" if pooled else f"{float(r['alpha']):g}"
        lines.append(f"| {label} | {kinf} | {r['d']:+.4f} ± {r['d_se']:.4f} | {r['chi2_per_dof']:.2g} ({r['dof']} dof) | {diff} |")
    p = s["small_n_pooled"] or first
    z = p["d"] / p["d_se"] if p["d_se"] > 0 else float("nan")
    where = "pooled over α" if s["small_n_pooled"] else f"at α = {float(p['alpha']):g}"
    if abs(z) >= 2:
        side = "larger" if p["d"] > 0 else "smaller"
        verdict = (f"k_α is {side} at n = {ref:,} than as n → ∞ by {abs(p['d']):.4f} ± {p['d_se']:.4f} ({where}, {abs(z):.1f}σ): "
                   "a finite-n effect, if a small one")
    else:
        verdict = (f"no finite-n effect resolved: d = {p['d']:+.4f} ± {p['d_se']:.4f} ({where}, {abs(z):.1f}σ); "
                   f"these seeds resolve an excess of k_α at n = {ref:,} down to about {2 * p['d_se']:.4f} (2σ), "
                   "and a smaller one is not excluded")
    lines += ["", verdict + "."]
    return lines


def _pm(x, e, digits=4):
    return f"{x:.{digits}f} ± {e:.{digits}f}"


def render(s):
    alphas = sorted({r["alpha"] for r in s["k_alpha"]})
    ns = sorted({r["n"] for r in s["k_alpha"]})
    cell = {(r["n"], r["alpha"]): r for r in s["k_alpha"]}
    calibrated = "calibrated" if s["variance_model"]["calibrated"] else "model (uncalibrated)"
    lines = [f"k_α = 2γ/(1 − α²) per (n, α), ± its {calibrated} standard error (`tables/haff_fits.csv`; "
             "theory: 0.9 for this uniform start, 1 for a Gaussian one):", "",
             "| n | " + " | ".join(f"α = {a:g}" for a in alphas) + " |", "|---:|" + "---:|" * len(alphas)]
    for n in ns:
        lines.append(f"| {n:,} | " + " | ".join(_pm(cell[(n, a)]["k_alpha"], cell[(n, a)]["se"], 3) if (n, a) in cell else "" for a in alphas) + " |")
    lines += ["", "k_α is not one number: fitted per n as k_α = a + b (1 − α²) (`tables/k_model.csv`):", "",
              "| n | a (k as α → 1) | b | χ²/dof |", "|---:|---:|---:|---:|"]
    lines += [f"| {r['n']:,} | {_pm(r['a'], r['a_se'])} | {_pm(r['b'], r['b_se'], 3)} | {r['chi2_per_dof']:.2g} ({r['dof']} dof) |" for r in s["k_model"]]
    if s["growth"]:
        g0 = s["growth"][0]
        rows = [[f"{r['alpha']:g}", f"{r['slope']:+.4f}", f"[{r['ci95'][0]:+.4f}, {r['ci95'][1]:+.4f}]"] for r in s["growth"]]
        if s["pooled_growth"]:
            p = s["pooled_growth"]
            rows.append(["pooled (one slope, an intercept per α)", f"{p['slope']:+.4f}", f"[{p['ci95'][0]:+.4f}, {p['ci95'][1]:+.4f}]"])
        lines += ["", f"Does k grow with n? The slope of k_α against log₁₀ n, n = {g0['n_min']:,} … {g0['n_max']:,} (`tables/k_growth.csv`):", "",
                  md_table([":α", ":slope per decade of n", ":95% interval"], rows)]
    lines += _small_n_lines(s)
    vm = s["variance_model"]
    a0, a1 = s["alpha_range"]
    if vm["calibrated"]:
        (n0, n1), (c0, c1) = vm["n_range"], vm["alpha_range"]
        exps = " ".join(f"{label}{vm[key]:.2f}" + (" (fixed)" if key in vm["fixed"] else f" ± {vm[key + '_se']:.2f}")
                        for key, label in (("c_exponent", "(1 − α²)^"), ("n_exponent", "n^−")))
        errors = [f"Errors: one variance model, var(2γ of one seed) ∝ {exps},",
                  f"fitted to the scatter of 2γ over {vm['replicates']} independent replicates at each of {vm['points']} points of the "
                  f"`{vm['ensemble']}` ensemble (n = {n0:,} … {n1:,}, α = {c0:g} … {c1:g}; the calibration scene, χ²/dof {vm['chi2_per_dof']:.2g}).",
                  f"This ensemble's own few seeds per point would give (1 − α²)^{vm['own_c_exponent']:.2f} n^−{vm['own_n_exponent']:.2f} "
                  f"and an sd {vm['own_sd_ratio']:.2f} times the calibrated one (geometric mean over the points)."]
    else:
        errors = [f"Errors: one variance model fitted to this ensemble's own seeds, not calibrated, var(2γ of one seed) ∝ "
                  f"(1 − α²)^{vm['c_exponent']:.2f} n^−{vm['n_exponent']:.2f} (χ²/dof {vm['chi2_per_dof']:.2g}; exponents fixed: {vm['fixed']})."]
    lines += ["", *errors,
              f"Fit window: ln(T0/T) of the ensemble mean from {s['window_depth'][0]:g} to {s['window_depth'][1]:g}, ending before "
              "any collapse onset (engine or stalled clock);",
              f"{s['ok']} of {s['points']} points fitted from {s['runs']} runs, {s['collapsed_runs']} of which collapsed later "
              f"({s['windows_ended_by_collapse']} windows cut short by one" + (
                  "; a shortened window's quoted se is a full window's, and so too small: the calibration vouches for full windows"
                  if s["windows_ended_by_collapse"] else "") + ").", "",
              f"For comparison with the paper only, its single slope k of 2γ against 1 − α² through the origin, per n, "
              f"α = {a0:g} … {a1:g} (weights from each point's own seeds; `tables/k_vs_n.csv`):", "",
              md_table([":n", ":k", ":χ²/dof"], [[f"{r['n']:,}", _pm(r["k"], r["k_se"]), f"{r['chi2_per_dof']:.2g}"] for r in s["k_old"]])]
    return "\n".join(lines)


def headline(s):
    rows = []
    top = max(r["n"] for r in s["k_alpha"])
    for r in s["k_alpha"]:
        if r["n"] == top and r["alpha"] == 0.9:
            rows.append((f"k_α = 2γ/(1 − α²) at n = {top:,}, α = 0.9 (kinetic theory 0.9)", _pm(r["k_alpha"], r["se"]), "tables/haff_fits.csv"))
    for r in s["k_model"]:
        if r["n"] == top:
            rows.append((f"k as α → 1 at n = {top:,} (a of k_α = a + b (1 − α²))", _pm(r["a"], r["a_se"]) + f" (χ²/dof {r['chi2_per_dof']:.2g})",
                         "tables/k_model.csv"))
    if s["pooled_growth"]:
        g = s["pooled_growth"]
        rows.append(("slope of k_α in log₁₀ n, pooled over α (95% interval)", f"{g['slope']:+.4f} [{g['ci95'][0]:+.4f}, {g['ci95'][1]:+.4f}]",
                     "tables/k_growth.csv"))
    if s["small_n_pooled"]:
        p = s["small_n_pooled"]
        rows.append((f"k_α({p['n_ref']:,}) − k∞, pooled over α (k∞ + d·{p['n_ref']:,}/n)", f"{p['d']:+.4f} ± {p['d_se']:.4f}", "tables/k_small_n.csv"))
    return rows


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "fig2": (
        'Figure 2 of the paper: T/T0 against tau (log tau axis, so that every alpha, cooling over about '
        '1/(1 - alpha^2) collisions per grain, gets the same width) for every alpha of ensemble '
        '``{figures[temperature][ensemble]}`` at n = {figures[temperature][n]} (L = n, walls). Lines: '
        'mean over seeds, solid while every seed runs, dashed and faint where some have stopped (the '
        'mean of those left, which steps where one stops); bands: one standard deviation between seeds '
        "(fainter where some have stopped); crosses: each run's collapse onset"
        ' (no regularisation is used in this scene). Lower panel: the standard deviation between seeds as'
        ' a percentage of the mean, since the band is thinner than the line on the T axis: solid while '
        'every seed runs, dashed where some have stopped at a collapse (taken over those left), and not '
        'drawn where fewer than two are left.'
    ),
    "fig3": (
        'Figure 3 of the paper: ln(T/T0) against (1 - alpha^2) tau, the time in Haff times, same runs as '
        "figure 2, lines and bands as there (solid: the mean over every seed; dashed and faint: over the "
        "seeds left once some have stopped). On this axis Haff's law is one straight line for every "
        "alpha, ln(T/T0) = -k (1 - alpha^2) tau: dotted, k = 1; dashed, k = 0.9, the uniform start's "
        'initial rate. Every curve leaves the dashed line at the same Haff time, all alpha together: the '
        'cooling slows as velocity correlations grow and the collision rate falls below the '
        "molecular-chaos value (figure molecular_chaos). The crosses, later and sooner for smaller alpha, "
        'are the collapse onsets of single runs; past an onset a curve '
        'flattens, since tau then counts the collisions inside the collapsing cluster while the rest of '
        'the gas, which holds T, hardly collides. Shaded: the '
        'objective fit window, the same cooling depth for every alpha ({haff_fit[depth]} e-folds of the '
        'ensemble mean, ending before any collapse; a bar marks a window that a collapse cut short); the '
        'slopes fitted there are the 2 gamma of figure 4 and of the table haff_fits.csv.'
    ),
    "fig4": (
        'Figure 4 of the paper: the fitted cooling rate 2 gamma against alpha^2, one colour per n, each '
        'point at its own alpha^2 as a hollow ring, the larger n the smaller its ring (their errors are '
        "too small to see at this scale). Grey band: the paper's single k per n, "
        'the slope 2 gamma = k (1 - alpha^2) through the origin with its own weights, from the lowest to '
        'the highest k over the n (the legend gives both; one line per n would lie on one another), for '
        "comparison only (figure 5 has each n's k and k_alpha); dashed: Haff's k = 1. Lower panel: "
        '2 gamma / (1 - alpha^2), each '
        "point's own k, with its calibrated standard error, on the range of the points and (dotted) the molecular-chaos value k = 0.9 for the "
        "uniform start (its title says when Haff's k = 1 lies above it), the n series offset sideways (within the range the "
        'axis label states) so that each can be told apart.'
    ),
    "fig5": (
        'Figure 5 of the paper, as k_alpha = 2 gamma/(1 - alpha^2) against n: one colour, marker and fill'
        ' per alpha, each point with its calibrated standard error (the variance model checked by the '
        'calibration scene), the alphas offset sideways in n (within the range the axis label states) so '
        'that their error bars do not hide each other (open markers are hollow, so that a bar shorter than '
        'its marker shows through); lines: the weighted fit of k_alpha against log10 n per alpha, in '
        "its colour and its own dash pattern (the legend's), each later one thinner so that fits that "
        'agree show as nested stripes; the title gives their pooled slope and its 95% interval. Grey crosses, dashed: '
        "the paper's single k per n (slope of 2 gamma against 1 - alpha^2 through the origin), for "
        "comparison only. Dotted: k = 0.9, molecular chaos for the paper's uniform start. The axis spans "
        "the points and k = 0.9; Haff's k = 1 (molecular chaos for a Gaussian start) is drawn only if it "
        'falls inside, else the title says it lies above.'
    ),
}
# the README gallery's row of each figure: (this work, what the paper showed)
GALLERY = {
    "fig2": (
        "T(τ) for every α at n = 10⁴ on a log τ axis: mean over seeds, ±1 sd band, × at each run's collapse onset; below, the sd over seeds as a percentage of T, where at least two seeds remain",
        'Fig. 2: T(τ) for several α',
    ),
    "fig3": (
        "ln T against Haff times (1 − α²)τ, where Haff's law is one straight line for every α: all curves leave it together as correlations grow, then flatten at collapse onsets (×, sooner for smaller α); shaded: the objective fit window; dashed: fewer seeds left",
        'Fig. 3: the same on a log scale',
    ),
    "fig4": (
        "2γ against α² (each point at its α²), one colour per n from 10³ to 10⁶; grey band: the paper's slopes through the origin, lowest to highest over n (for comparison); below, 2γ/(1 − α²) ± se, the n series offset sideways",
        'Fig. 4: 2γ against α² per n (n up to ~3·10⁴)',
    ),
    "fig5": (
        "k_α = 2γ/(1 − α²) ± calibrated se against n, per α, with its fitted trend in log₁₀ n; grey: the paper's single k; dotted: kinetic theory's 0.9 for this uniform start",
        'Fig. 5: k < 1, "growing toward 1 with n"',
    ),
}


def plot(tables, outputs, style):
    from ..plots.figures import haff_fit, temperature
    from ..plots.kalpha import k_alpha_vs_n

    temperature(tables["curves"], tables["onsets"], None, outputs["fig2"], log=False, style=style)
    temperature(tables["curves"], tables["onsets"], tables["fits"], outputs["fig3"], log=True, style=style)
    haff_fit(tables["fits"], tables["k_old"], outputs["fig4"], style=style)
    k_alpha_vs_n(tables["fits"], tables["k_growth"], tables["k_old"], outputs["fig5"], style=style)


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_series

    from . import TABLES

    fig = cfg["figures"]["temperature"]
    return {"series": ensemble_series(cfg, out, cfg["haff_fit"]["ensemble"]),
            # the variance model the calibration scene fits to its replicates: the errors haff quotes
            "calibration": [f"{out}/tables/{TABLES['calibration']['model']}.csv"],
            "figure_series": ensemble_series(cfg, out, fig["ensemble"], fig["n"])}


def rule_options(cfg):
    fit = cfg["haff_fit"]
    return dict(depth=fit["depth"], collapse_margin=fit["collapse_margin"], min_points=fit["min_points"],
                figure_n=cfg["figures"]["temperature"]["n"])
