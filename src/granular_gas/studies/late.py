"""The late-time regime against a sticky gas (Ben-Naim, Chen, Doolen & Redner,
PRL 83, 4069 (1999)): on a ring, does the inelastic gas cool as T ~ t^(-2/3),
with cluster masses growing as t^(2/3) and a shock-like velocity profile, as
ballistic aggregation does at equal n?

Time is t omega0 (initial collision times).  The rule, set in advance: beta
of T ~ t^(-beta) is fitted per seed over the last ``decades`` decades of t
before the run's end t_end (the same window for every alpha and for the
sticky gas), flagged if it starts before ``min_haff_times`` Haff times
1/(1 - alpha^2); mean and standard error over seeds.  Beside it, the local
exponent beta(t) = -d ln T / d ln t over a sliding window of
``local_decades`` decades, its band over seeds, shows how much the windowed
value depends on its window.  The sticky gas starts from the same states as
the inelastic gas (for each alpha, the runs' own seeds): beta and z are
compared seed by seed (paired differences).  The cluster mass of both gases
is one estimator, the velocity-correlation mass.  Regularisation variants
(paired by seed: same seed stream) give the paired difference of beta from
the scene's own regularisation.

run_sticky: the sticky gas (an engine step of its own, tables/late_sticky_runs.csv).
compute: the runs of every regularisation and the sticky table -> exponents,
local exponents, compensated curves T t^(2/3), cluster masses, the final velocity profile.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import pandas as pd

from ..analysis.late import band, cluster_masses, correlation_mass, fit_window, local_slope, mean_se, on_grid, paired, power_law, ring_gaps, run_curve
from ..output import open_run
from ..theory import BETA_STICKY, K_UNIFORM

log = logging.getLogger("granular_gas")

STICKY = "sticky"
INELASTIC = "inelastic"
CURVE_POINTS_PER_DECADE = 16
CURVE_FIRST = 0.01  # t omega0 of the first point of the curves


def sticky_options(config):
    """The sticky gas at the late ensemble's n and L, started from the states of its
    runs: for each (n, alpha), the random seeds of the inelastic runs (paired)."""
    from ..workflow import omega0, run_parameters, seeds_for

    spec = config["beyond"]["late"]
    ens = config["ensembles"][spec["ensemble"]]
    points = []
    for n in ens["n"]:
        for alpha in ens["alpha"]:
            seeds = [run_parameters(ens, n, alpha, s)["seed"] for s in seeds_for(ens, n)]
            points.append(dict(n=int(n), alpha=float(alpha), length=float(ens["length_per_grain"]) * n, seeds=seeds,
                               omega0=omega0(ens, n), collision_times=float(ens["collision_times"])))
    return dict(points=points, record_points=int(spec["sticky_points"]))


def run_sticky(points, record_points):
    """Ballistic aggregation for each point {n, length, seeds, omega0, collision_times[, alpha]}:
    one row per (seed, record) with T, the cluster count, the mean mass n / clusters and
    (from t omega0 = 1 on) the velocity-correlation mass of the grains, the inelastic gas's
    estimator.  ``alpha`` names the inelastic runs whose initial states the seeds are."""
    from ..sticky import simulate_sticky

    rows = []
    for p in points:
        end = float(p["collision_times"])
        s_rec = np.concatenate([[0.0], np.geomspace(CURVE_FIRST, end, int(record_points))])
        snap = s_rec[s_rec >= 1.0]
        for seed in p["seeds"]:
            clock = time.thread_time()
            ds = simulate_sticky(n=int(p["n"]), length=float(p["length"]), seed=int(seed), t_end=end / p["omega0"],
                                 record_t=s_rec / p["omega0"], snapshot_t=snap / p["omega0"])
            corr = dict(zip(snap, (correlation_mass(v) for v in ds["v_grain"].values)))
            cpu = time.thread_time() - clock
            log.info("sticky n %d seed %d: %d clusters at the end, %.2f CPU s", p["n"], seed, ds.attrs["final_clusters"], cpu)
            rows.append(pd.DataFrame({"n": int(p["n"]), "alpha": float(p.get("alpha", math.nan)), "length": float(p["length"]), "seed": int(seed),
                                      "omega0": float(p["omega0"]), "t_omega0": s_rec, "T": ds["T"].values, "clusters": ds["clusters"].values,
                                      "mean_mass": ds["mean_mass"].values, "correlation_mass": [corr.get(x, math.nan) for x in s_rec],
                                      "cpu_seconds": cpu}))
    return pd.concat(rows, ignore_index=True)


def load(inputs, groups):
    """``groups``: [(regularization, value, per-(n, alpha) lists of run paths)]; ``inputs["sticky"]``: the sticky table."""
    return {"groups": [(model, float(value), [[open_run(p) for p in paths] for paths in points]) for model, value, points in groups],
            "sticky": pd.read_csv(inputs["sticky"][0])}


# -- per seed -------------------------------------------------------------------
def _masses(s, gap, v, mean_gap, gap_fraction):
    """Cluster measures of one state: the compared mass is the velocity-correlation
    mass; the gap rule's n / clusters is kept beside it (it depends on its threshold)."""
    clusters, mean_mass, weighted = cluster_masses(gap, mean_gap, gap_fraction)
    return {"t_omega0": s, "mass": correlation_mass(v), "measure": "velocity correlation", "clusters": clusters,
            "gap_mean_mass": mean_mass, "gap_weighted_mass": weighted}


def _inelastic_seed(run, decades, gap_fraction):
    """Curve, fit and cluster masses of one engine run."""
    s, ln_rel, tau = run_curve(run)
    lo, hi = fit_window(s[-1], decades)
    slope, points = power_law(s, ln_rel, lo, hi)
    m = (s >= lo) & (s <= hi)
    n, length = int(run.attrs["n"]), float(run.attrs["length"])
    mean_gap = length / n
    masses = []
    if "snapshot_tau" in run.coords:
        # the snapshot's t from the record (log-log interpolation in tau; the record is dense)
        ok = (tau > 0) & np.isfinite(tau)
        for k, st in enumerate(run["snapshot_tau"].values):
            if st <= 0:
                continue
            ss = float(np.exp(np.interp(math.log(st), np.log(tau[ok]), np.log(s[ok]))))
            masses.append(_masses(ss, run["gap"].values[k], run["v"].values[k], mean_gap, gap_fraction))
    if "x_final" in run:
        masses.append(_masses(float(s[-1]), ring_gaps(run["x_final"].values, length), run["v_final"].values, mean_gap, gap_fraction))
    return {"s": s, "ln_rel": ln_rel, "beta": -slope, "points": points, "lo": lo, "hi": hi,
            "amplitude": float(np.exp(np.mean(ln_rel[m] + BETA_STICKY * np.log(s[m])))) if m.any() else math.nan,
            "masses": masses}


def _sticky_seed(table, decades):
    table = table.sort_values("t_omega0")
    s = table["t_omega0"].values
    ln_rel = np.log(table["T"].values) - math.log(table["T"].values[0])
    lo, hi = fit_window(s[-1], decades)
    slope, points = power_law(s, ln_rel, lo, hi)
    m = (s >= lo) & (s <= hi)
    corr = table["correlation_mass"].values if "correlation_mass" in table else np.full(s.size, np.nan)
    masses = [{"t_omega0": float(a), "mass": float(b), "measure": "velocity correlation", "clusters": int(c), "gap_mean_mass": float(g),
               "gap_weighted_mass": math.nan} for a, b, c, g in zip(s, corr, table["clusters"].values, table["mean_mass"].values)
              if a > 0 and math.isfinite(b)]
    return {"s": s, "ln_rel": ln_rel, "beta": -slope, "points": points, "lo": lo, "hi": hi,
            "amplitude": float(np.exp(np.mean(ln_rel[m] + BETA_STICKY * np.log(s[m])))) if m.any() else math.nan,
            "masses": masses}


def _decade_betas(r):
    """beta over each single decade of the fit window, latest first: {k: beta over [hi 10^-(k+1), hi 10^-k]}."""
    out = {}
    k = 0
    while r["hi"] * 10.0 ** -(k + 1) >= r["lo"] * (1 - 1e-12):
        out[k] = -power_law(r["s"], r["ln_rel"], r["hi"] * 10.0 ** -(k + 1), r["hi"] * 10.0 ** -k)[0]
        k += 1
    return out


# -- per point ------------------------------------------------------------------
def _point(label, seeds, decades, local_decades):
    """The row, curve and cluster rows of one (gas, regularisation, n, alpha) from its per-seed results {seed: dict}."""
    gas, model, value, n, alpha = label
    beta, beta_se, count = mean_se([r["beta"] for r in seeds.values()])
    amp, amp_se, _ = mean_se([r["amplitude"] for r in seeds.values()])
    for r in seeds.values():
        r["z"] = math.nan
        if r["masses"]:
            ms = np.array([(m["t_omega0"], m["mass"]) for m in r["masses"]])
            r["z"] = power_law(ms[:, 0], np.log(ms[:, 1]), r["lo"], r["hi"])[0]
    z, z_se, _ = mean_se([r["z"] for r in seeds.values()])
    row = {"gas": gas, "regularization": model, "value": value, "alpha": alpha, "n": n, "seeds": count,
           "beta": beta, "beta_se": beta_se, "t_from": float(np.mean([r["lo"] for r in seeds.values()])),
           "t_to": float(np.mean([r["hi"] for r in seeds.values()])), "decades": float(decades),
           "fit_points": int(np.min([r["points"] for r in seeds.values()])),
           "start_haff_times": float(np.mean([r["lo"] for r in seeds.values()]) * (1 - alpha * alpha)) if math.isfinite(alpha) else math.inf,
           "amplitude": amp, "amplitude_se": amp_se, "mass_exponent": z, "mass_exponent_se": z_se,
           "mass_end": float(np.mean([r["masses"][-1]["mass"] for r in seeds.values() if r["masses"]])) if any(r["masses"] for r in seeds.values()) else math.nan,
           "mass_measure": next((r["masses"][0]["measure"] for r in seeds.values() if r["masses"]), ""),
           "gap_mean_mass_end": float(np.mean([r["masses"][-1]["gap_mean_mass"] for r in seeds.values() if r["masses"]])) if any(r["masses"] for r in seeds.values()) else math.nan}
    # the window dependence: beta over each single decade of the window, latest first
    decs = [_decade_betas(r) for r in seeds.values()]
    for k in sorted({k for d in decs for k in d}):
        b, e, _ = mean_se([d.get(k, math.nan) for d in decs])
        row[f"beta_decade{k}"], row[f"beta_decade{k}_se"] = b, e
    top = min(r["s"][-1] for r in seeds.values())
    grid = np.geomspace(CURVE_FIRST, top, max(2, int(round(CURVE_POINTS_PER_DECADE * math.log10(top / CURVE_FIRST))) + 1))
    ys = np.array([on_grid(r["s"], r["ln_rel"], grid) for r in seeds.values()])
    comp = np.exp(ys + BETA_STICKY * np.log(grid))
    local, local_se, local_n = band([local_slope(r["s"], r["ln_rel"], grid, 0.5 * local_decades) for r in seeds.values()])
    curve = pd.DataFrame({"gas": gas, "regularization": model, "value": value, "alpha": alpha, "n": n, "t_omega0": grid,
                          "T_rel": np.exp(ys.mean(axis=0)), "compensated": comp.mean(axis=0),
                          "compensated_se": comp.std(axis=0, ddof=1) / math.sqrt(len(ys)) if len(ys) > 1 else np.nan,
                          "beta_local": local, "beta_local_se": local_se, "beta_local_seeds": local_n,
                          "local_decades": float(local_decades),
                          "haff_rel": (1 + 0.5 * K_UNIFORM * (1 - alpha * alpha) * grid) ** -2.0 if gas == INELASTIC else np.nan})
    clusters = pd.DataFrame([{"gas": gas, "regularization": model, "value": value, "alpha": alpha, "n": n, "seed": k, **m}
                             for k, r in seeds.items() for m in r["masses"]])
    return row, curve, clusters


def compute(data, decades, min_haff_times=10.0, gap_fraction=0.1, profile_grains=10000, local_decades=0.5):
    """``local_decades``: the width (decades of t) of the sliding window of the local exponent beta(t)."""
    if not (local_decades > 0 and math.isfinite(local_decades)):
        raise ValueError(f"beyond.late.local_decades must be a finite number > 0; got {local_decades!r}")
    rows, curves, clusters, profiles, per_seed = [], [], [], [], {}
    for model, value, points in data["groups"]:
        for runs in points:
            a = runs[0].attrs
            n, alpha = int(a["n"]), float(a["alpha"])
            seeds = {int(r.attrs["seed"]): _inelastic_seed(r, decades, gap_fraction) for r in runs}
            row, curve, cl = _point((INELASTIC, model, value, n, alpha), seeds, decades, local_decades)
            row["in_late_regime"] = bool(row["start_haff_times"] >= min_haff_times)
            row["reached_end"] = int(sum(r.attrs["status"] == "t_end" for r in runs))
            row["regularized_fraction"] = float(np.mean([float(r.attrs["regularized_fraction"]) for r in runs]))
            row["zero_time_collisions"] = int(sum(int(r["zero_time_collisions"].values[-1]) for r in runs if "zero_time_collisions" in r))
            row["run_seconds"] = float(sum(float(r.attrs.get("wall_time_s", math.nan)) for r in runs))
            rows.append(row)
            curves.append(curve)
            clusters.append(cl)
            per_seed[(model, value, n, alpha)] = seeds
            first = runs[0]
            if "x_final" in first:
                v = first["v_final"].values
                k = min(int(profile_grains), v.size)
                profiles.append(pd.DataFrame({"regularization": model, "value": value, "alpha": alpha, "n": n, "seed": int(first.attrs["seed"]),
                                              "t_omega0": float(seeds[int(first.attrs["seed"])]["s"][-1]), "grain": np.arange(k),
                                              "grains_total": int(v.size),
                                              "x": first["x_final"].values[:k], "v": v[:k], "v_scaled": v[:k] / math.sqrt(np.mean(v * v))}))
            log.info("%s %g, alpha %g: beta = %.4f +- %.4f (%d seeds, t omega0 %.3g-%.3g)", model, value, alpha, row["beta"], row["beta_se"],
                     row["seeds"], row["t_from"], row["t_to"])
    # the sticky gas, one point per n: its runs start from the inelastic runs' states (every alpha's), keyed by random seed
    sticky = {}
    for n, table in data["sticky"].groupby("n"):
        seeds = {int(k): _sticky_seed(t, decades) for k, t in table.groupby("seed")}
        row, curve, cl = _point((STICKY, "none", math.nan, int(n), math.nan), seeds, decades, local_decades)
        row.update({"in_late_regime": True, "reached_end": len(seeds), "regularized_fraction": 0.0, "zero_time_collisions": 0,
                    "run_seconds": float(table.groupby("seed")["cpu_seconds"].first().sum())})
        sticky[int(n)] = seeds
        rows.append(row)
        curves.append(curve)
        clusters.append(cl)
        log.info("sticky n %d: beta = %.4f +- %.4f (%d seeds)", n, row["beta"], row["beta_se"], row["seeds"])
    # against 2/3, the sticky gas from the same states (paired), and the scene's own regularisation (paired by seed)
    base = data["groups"][0][:2]
    for row in rows:
        row["beta_minus_two_thirds"] = row["beta"] - BETA_STICKY
        row["z_two_thirds"] = row["beta_minus_two_thirds"] / row["beta_se"] if row["beta_se"] > 0 else math.nan
        if row["gas"] != INELASTIC:
            continue
        key = (row["regularization"], row["value"], row["n"], row["alpha"])
        mine = per_seed[key]
        ref = sticky.get(row["n"])
        if ref is not None:
            d, d_se, d_count = paired({k: r["beta"] for k, r in mine.items()}, {k: r["beta"] for k, r in ref.items()})
            dz, dz_se, _ = paired({k: r["z"] for k, r in mine.items()}, {k: r["z"] for k, r in ref.items()})
            amp = [mine[k]["amplitude"] / ref[k]["amplitude"] for k in sorted(set(mine) & set(ref))]
            row.update({"beta_minus_sticky": d, "beta_minus_sticky_se": d_se, "sticky_pairs": d_count,
                        "z_minus_sticky": dz, "z_minus_sticky_se": dz_se,
                        "amplitude_over_sticky": float(np.mean(amp)) if amp else math.nan})
        ref_key = (*base, row["n"], row["alpha"])
        if key != ref_key and ref_key in per_seed:
            d, d_se, d_count = paired({k: r["beta"] for k, r in mine.items()}, {k: r["beta"] for k, r in per_seed[ref_key].items()})
            row.update({"paired_with": f"{base[0]} {base[1]:g}", "paired_diff": d, "paired_diff_se": d_se, "paired_seeds": d_count})
    exponents = pd.DataFrame(rows)
    for col in ("beta_minus_sticky", "beta_minus_sticky_se", "sticky_pairs", "z_minus_sticky", "z_minus_sticky_se", "amplitude_over_sticky",
                "paired_with", "paired_diff", "paired_diff_se", "paired_seeds"):
        if col not in exponents:
            exponents[col] = math.nan
    profile = pd.concat(profiles, ignore_index=True) if profiles else pd.DataFrame(
        columns=["regularization", "value", "alpha", "n", "seed", "t_omega0", "grain", "grains_total", "x", "v", "v_scaled"])
    return {"exponents": exponents, "curves": pd.concat(curves, ignore_index=True),
            "clusters": pd.concat(clusters, ignore_index=True), "profile": profile}


def _finite(x):
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


def _local_range(curves, row):
    """(min, max) of the mean local exponent over the row's fit window, or (None, None)."""
    c = curves[(curves["gas"] == row["gas"]) & (curves["regularization"] == row["regularization"]) & (curves["n"] == row["n"])
               & (curves["value"].fillna(-1) == (-1 if pd.isna(row["value"]) else row["value"]))
               & (curves["alpha"].fillna(-1) == (-1 if pd.isna(row["alpha"]) else row["alpha"]))]
    b = c[(c["t_omega0"] >= row["t_from"] * (1 - 1e-9)) & (c["t_omega0"] <= row["t_to"] * (1 + 1e-9))]["beta_local"]
    b = b[np.isfinite(b)]
    return (float(b.min()), float(b.max())) if len(b) else (None, None)


def summarise(tables):
    le, curves = tables["exponents"], tables["curves"]
    keep = ["gas", "regularization", "value", "alpha", "n", "seeds", "beta", "beta_se", "t_from", "t_to", "start_haff_times", "in_late_regime",
            "beta_minus_sticky", "beta_minus_sticky_se", "sticky_pairs", "z_minus_sticky", "z_minus_sticky_se",
            "amplitude", "amplitude_se", "amplitude_over_sticky", "mass_exponent", "mass_exponent_se", "mass_end",
            "paired_diff", "paired_diff_se", "regularized_fraction", "run_seconds"]
    keep += sorted(c for c in le.columns if c.startswith("beta_decade"))
    rows = []
    for r in le.to_dict("records"):
        out = {k: _finite(r[k].item() if hasattr(r[k], "item") else r[k]) for k in keep if k in r}
        out["beta_local_min"], out["beta_local_max"] = _local_range(curves, r)
        rows.append(out)
    return {"beta_theory": BETA_STICKY, "decades": float(le["decades"].iloc[0]), "local_decades": float(curves["local_decades"].iloc[0]),
            "rows": rows}


def _pm(x, e, digits=3):
    if x is None:
        return "–"
    return f"{x:.{digits}f} ± {e:.{digits}f}" if e is not None else f"{x:.{digits}f}"


def _decades(r):
    """'β(10²–10³) b ± e, β(10³–10⁴) b ± e': beta over each single decade of the window, earliest first."""
    ks = sorted((int(k[len("beta_decade"):]) for k in r if k.startswith("beta_decade") and not k.endswith("_se")), reverse=True)
    parts = []
    for k in ks:
        lo, hi = r["t_to"] * 10.0 ** -(k + 1), r["t_to"] * 10.0 ** -k
        parts.append(f"{lo:.3g}–{hi:.3g}: {_pm(r[f'beta_decade{k}'], r.get(f'beta_decade{k}_se'))}")
    return "; ".join(parts) or "–"


def render(s):
    lines = [f"Late cooling T ~ t^(−β) on a ring (`tables/late_exponent.csv`): β fitted per seed over the last {s['decades']:g} decades "
             "of t ω0 before t_end (mean ± se over seeds);",
             f"beside it β over each decade of that window and the range of the local exponent β(t) (slope over a sliding "
             f"{s['local_decades']:g}-decade window, mean over seeds) inside it.",
             "Ben-Naim et al.: β = 2/3, as for the sticky gas (ballistic aggregation), here started from the same states as the "
             "inelastic runs of every α,",
             "so that β − β_sticky and z − z_sticky are paired seed by seed (pairs in brackets); z: cluster mass ~ t^z, one estimator "
             "for both gases (the velocity-correlation mass).", "",
             "| gas | α | β | β per decade | local β(t) | β − β_sticky (pairs) | z | z − z_sticky | t ω0 | seeds |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in s["rows"]:
        gas = "sticky gas" if r["gas"] == STICKY else f"{r['regularization']} {r['value']:g}"
        alpha = "–" if r["alpha"] is None else f"{r['alpha']:g}"
        beta = _pm(r["beta"], r["beta_se"])
        if r.get("paired_diff") is not None:
            beta += f" (paired Δβ {_pm(r['paired_diff'], r['paired_diff_se'], 4)})"
        if not r["in_late_regime"]:
            beta += " (window in the Haff regime)"
        local = f"{r['beta_local_min']:.3f} … {r['beta_local_max']:.3f}" if r["beta_local_min"] is not None else "–"
        diff = f"{_pm(r['beta_minus_sticky'], r['beta_minus_sticky_se'], 4)} ({r['sticky_pairs']:.0f})" if r.get("beta_minus_sticky") is not None else "–"
        lines.append(f"| {gas} | {alpha} | {beta} | {_decades(r)} | {local} | {diff} | "
                     f"{_pm(r['mass_exponent'], r['mass_exponent_se'], 3)} | {_pm(r.get('z_minus_sticky'), r.get('z_minus_sticky_se'), 3)} | "
                     f"{r['t_from']:.3g}–{r['t_to']:.3g} | {r['seeds']} |")
    return "\n".join(lines)


def headline(s):
    rows = []
    sticky = next((r for r in s["rows"] if r["gas"] == STICKY), None)
    if sticky is not None:
        rows.append(("late regime: β of the sticky gas (Ben-Naim et al.: 2/3)", f"{_pm(sticky['beta'], sticky['beta_se'])} ({sticky['seeds']} seeds)",
                     "tables/late_exponent.csv"))
    paired = [r for r in s["rows"] if r.get("beta_minus_sticky") is not None]
    if paired:
        several = len({(r["regularization"], r["value"]) for r in paired}) > 1
        cells = ", ".join(f"α = {r['alpha']:g}" + (f" ({r['regularization']} {r['value']:g})" if several else "") + ": "
                          f"{_pm(r['beta_minus_sticky'], r['beta_minus_sticky_se'], 4)}" for r in paired)
        rows.append((f"late regime: β − β_sticky, inelastic gas with cutoff, paired ({paired[0]['sticky_pairs']:.0f} pairs)", cells,
                     "tables/late_exponent.csv"))
    return rows


# the figures' captions (the report's; rendered with the expanded config by
# str.format, e.g. {figures[clusters][min_grains]})
CAPTIONS = {
    "late_regime": (
        'The late-time regime on a ring against the sticky gas (ballistic aggregation) started from the '
        'same states. (a) The local exponent beta(t) = -d ln T / d ln t (least-squares slope over a '
        'sliding window of t, mean over seeds; bands: its standard error over seeds), per alpha and for '
        'the sticky gas (black), against beta = 2/3 (Ben-Naim, Chen, Doolen & Redner, PRL 83, 4069, '
        '1999); shaded: the fit windows of the tabled beta (the last decades before t_end, set in '
        'advance); the legend gives each windowed beta. (b) T/T0 (t omega0)^(2/3), mean over seeds: flat '
        "where T ~ t^(-2/3); dotted: Haff's law with k = 0.9, no free parameter. (c) Cluster mass against"
        ' t omega0, one estimator for both gases: the size of the groups of grains moving together, twice'
        ' the lag at which the velocity correlation along the ring falls to 1/2 (rings: the inelastic gas '
        'per seed, larger for the smaller alpha so that agreeing values stay seen; black line: the sticky '
        'gas, mean over seeds); dotted: t^(2/3); shaded: the fit window, the same as beta\'s; the legend '
        'gives each fitted exponent z of mass ~ t^z. (d, e) The velocity profile v/sqrt(T) at t_end of one seed per '
        'alpha, against position and against grain index, offset by 3 per alpha; where the axis label '
        'says so, a window of the grains.'
    ),
}


def plot(tables, outputs, style):
    from ..plots.late import late_regime

    late_regime(tables["exponents"], tables["curves"], tables["clusters"], tables["profile"], outputs["late_regime"])


# -- what the workflow's compute rule reads (granular_gas.studies.compute_rule) --
def rule_inputs(cfg, out):
    from ..plan import ensemble_runs, late_variants, table_path

    return {"runs": [p for _, _, name in late_variants(cfg) for p in ensemble_runs(cfg, out, name)],
            "sticky": [table_path(out, "late_sticky_runs")]}


def rule_load(cfg, out):
    from ..plan import late_variants, series_groups

    return dict(groups=[(model, value, series_groups(cfg, out, name)[1]) for model, value, name in late_variants(cfg)])


def rule_options(cfg):
    spec = cfg["beyond"]["late"]
    return dict(decades=spec["decades"], min_haff_times=spec["min_haff_times"], gap_fraction=spec["gap_fraction"],
                profile_grains=spec["profile_grains"], local_decades=spec["local_decades"])
