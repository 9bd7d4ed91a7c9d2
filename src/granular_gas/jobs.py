"""What each workflow rule does, as plain functions of paths and values.

The rules' scripts only unpack Snakemake's object and call one of these, so
every step can be run and tested without Snakemake.  Every output is written
under a temporary name and renamed.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import tempfile
import time

import numpy as np
import pandas as pd

log = logging.getLogger("granular_gas")


def _logging(path):
    """Send this package's log lines to the rule's log file."""
    logging.basicConfig(
        filename=path, level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s", force=True,
    )


def _write_text(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".", suffix=".tmp", dir=os.path.dirname(os.path.abspath(path)))
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def _write_csv(df, path):
    _write_text(path, df.to_csv(index=False, float_format="%.10g"))


# -- simulation ---------------------------------------------------------------
def warm_up(flag, log_path):
    """Compile every kernel once (or load it from the cache) and leave a flag."""
    _logging(log_path)
    t = time.perf_counter()
    import granular_gas as gg
    from .impl.jit import CACHE
    from .workflow import engine_digest

    gg.warm_up()
    log.info("kernels ready in %.2f s (numba cache: %s)", time.perf_counter() - t, CACHE)
    _write_text(flag, f"granular-gas {gg.__version__} engine {engine_digest()}\n")


def simulate(params, out, log_path):
    """One run: :func:`granular_gas.simulate` with ``params``, written to ``out``."""
    _logging(log_path)
    import granular_gas as gg

    log.info("parameters: %s", json.dumps(params, sort_keys=True))
    ds = gg.simulate(**params)
    a = ds.attrs
    log.info("status %s (%s); tau %.6g, collisions %d, %.3g collisions/s", a["status"], a["status_message"], a["final_tau"], a["collisions"], a["collisions_per_second"])
    if a["collapse_detected"]:
        log.info("collapse at tau %.6g (t %.6g): grains %d..%d", a["collapse_tau"], a["collapse_t"], a["collapse_first_grain"], a["collapse_last_grain"])
    gg.write_netcdf(ds, out)


def series(inputs, out, log_path):
    """Ensemble statistics over the seeds of one (n, alpha)."""
    _logging(log_path)
    from .analysis.ensemble import temperature_series
    from .output import write_netcdf

    ds = temperature_series(list(inputs))
    log.info("%d seeds, %d collapsed", ds.sizes["seed"], int(ds["collapsed"].sum()))
    write_netcdf(ds, out)


# -- Haff law -----------------------------------------------------------------
def haff_fits(inputs, out, depth, collapse_margin, min_points, log_path):
    """The table of 2 gamma +- se for every (n, alpha)."""
    _logging(log_path)
    from .analysis.haff import fit_table
    from .output import open_run

    table = fit_table([open_run(p) for p in inputs], depth=tuple(depth), collapse_margin=collapse_margin, min_points=min_points)
    for _, r in table.iterrows():
        log.info("n=%d alpha=%g: 2gamma=%.5g +- %.2g (%s; window %.4g..%.4g, %s)", r["n"], r["alpha"], r["two_gamma"], r["two_gamma_se"], r["status"], r["window_tau_start"], r["window_tau_end"], r["window_end_reason"])
    _write_csv(table, out)


def k_regression(fits_csv, out, log_path):
    """The table of k +- se for every n."""
    _logging(log_path)
    from .analysis.haff import k_table

    table = k_table(pd.read_csv(fits_csv))
    for _, r in table.iterrows():
        log.info("n=%d: k=%.5f +- %.5f (chi2/dof %.3g)", r["n"], r["k"], r["k_se"], r["chi2_per_dof"])
    _write_csv(table, out)


# -- figures ------------------------------------------------------------------
def figure_temperature(inputs, fits_csv, outputs, log_scale, style, log_path):
    _logging(log_path)
    from .output import open_run
    from .plots.figures import temperature

    fits = pd.read_csv(fits_csv) if fits_csv else None
    temperature([open_run(p) for p in inputs], outputs, log=log_scale, fits=fits, style=style)


def figure_haff(fits_csv, k_csv, outputs, style, log_path):
    _logging(log_path)
    from .plots.figures import haff_fit

    haff_fit(pd.read_csv(fits_csv), pd.read_csv(k_csv), outputs, style=style)


def figure_k(k_csv, outputs, style, log_path):
    _logging(log_path)
    from .plots.figures import k_vs_n

    k_vs_n(pd.read_csv(k_csv), outputs, style=style)


def _regularization_note(attrs, fraction):
    reg = attrs.get("regularization", "none")
    if reg == "tc":
        return f"TC model (Luding & McNamara 1998), t_c = {float(attrs['t_c']):g}: {100 * fraction:.3g}% of collisions made elastic"
    if reg == "cutoff":
        return f"velocity cutoff δ = {float(attrs['delta']):g}: {100 * fraction:.3g}% of collisions made elastic"
    return "no regularisation"


def clusters(inputs, out_csv, gap_fraction, min_grains, log_path):
    """Clusters in the final snapshot of every seed (one table)."""
    _logging(log_path)
    from .analysis.clusters import find_clusters
    from .output import open_run

    tables = []
    for path in inputs:
        r = open_run(path)
        snap = r.isel(snapshot_tau=-1)
        t = find_clusters(snap["x"].values, snap["v"].values, snap["gap"].values, float(r.attrs["length"]) / int(r.attrs["n"]), gap_fraction, min_grains)
        t.insert(0, "seed", int(r.attrs["seed"]))
        t.insert(1, "tau", float(snap["snapshot_tau"]))
        t["n"] = int(r.attrs["n"])
        t["regularized_fraction"] = float(r.attrs["regularized_fraction"])
        tables.append(t)
        log.info("seed %s: %d clusters holding %d of %d grains", r.attrs["seed"], len(t), int(t["grains"].sum()), int(r.attrs["n"]))
    _write_csv(pd.concat(tables, ignore_index=True), out_csv)


def figure_clusters(run, clusters_csv, seed, outputs, style, log_path):
    _logging(log_path)
    from .output import open_run
    from .plots.figures import clusters as plot

    r = open_run(run)
    table = pd.read_csv(clusters_csv)
    table = table[table["seed"] == seed]
    note = _regularization_note(r.attrs, float(r.attrs["regularized_fraction"]))
    plot(r.isel(snapshot_tau=-1), table, outputs, note, style=style)


def velocity(inputs, out, log_path):
    """Histograms pooled over seeds."""
    _logging(log_path)
    from .analysis.distributions import pooled_histograms
    from .output import write_netcdf

    write_netcdf(pooled_histograms(list(inputs)), out)


def figure_velocity(pooled_nc, outputs, style, log_path):
    _logging(log_path)
    from .output import open_run
    from .plots.figures import velocity_distributions

    p = open_run(pooled_nc)
    velocity_distributions(p, outputs, _regularization_note(p.attrs, float(p.attrs["regularized_fraction_mean"])), style=style)


# -- stability and accuracy ---------------------------------------------------
def stiff(cases, out, log_path):
    """Run a list of (name, variation, boundary, regularization, kwargs) cases; one row each."""
    _logging(log_path)
    from .analysis.cases import run_case

    rows = []
    for name, variation, boundary, reg, kw in cases:
        row = {"case": name, "variation": variation, "boundary": boundary, "regularization": reg, **run_case(kw)}
        log.info("%s: %s (%s)", name, row["status"], row["status_message"])
        rows.append(row)
    _write_csv(pd.DataFrame(rows), out)


def stiff_table(inputs, out, figure_outputs, log_path):
    _logging(log_path)
    from .plots.accuracy import stiff_matrix

    table = pd.concat([pd.read_csv(p, keep_default_na=False) for p in inputs], ignore_index=True)
    _write_csv(table, out)
    stiff_matrix(table, figure_outputs)


def numerics(spec, out, log_path):
    """The engine's own error against run time (energy ledger; alpha = 1 against the exact solution)."""
    _logging(log_path)
    from .analysis.cases import describe_run, elastic_error
    from .driver import simulate

    rows = []
    base = spec["ledger"]["base"]
    for tau_end in spec["ledger"]["tau_end"]:
        ds = simulate(**base, tau_end=float(tau_end))
        rows.append({"kind": "ledger", "tau_end": float(tau_end), "t_end": "none", "position_error": "none",
                     "speeds_exact": "n/a", "energy_sum_drift_max": float(ds.attrs["energy_sum_drift_max"]), **describe_run(ds)})
    base = spec["elastic"]["base"]
    for t_end in spec["elastic"]["t_end"]:
        ds, err, speeds = elastic_error({**base, "t_end": float(t_end)})
        rows.append({"kind": "elastic", "tau_end": "none", "t_end": float(t_end), "position_error": err,
                     "speeds_exact": bool(speeds), "energy_sum_drift_max": float(ds.attrs["energy_sum_drift_max"]), **describe_run(ds)})
    for r in rows:
        log.info("%s: events %d, ledger %.2e, position error %s, %.2f s", r["kind"], r["events"], r["energy_ledger_error"], r["position_error"], r["wall_time_s"])
    _write_csv(pd.DataFrame(rows), out)


def numerics_figure(table_csv, figure_outputs, log_path):
    _logging(log_path)
    from .plots.accuracy import numerics as plot

    plot(pd.read_csv(table_csv), figure_outputs)


def regularization(variants, scene_specs, out, curves_out, figure_outputs, log_path):
    """Observables of the regularised scenes for every (scene, model, parameter)."""
    _logging(log_path)
    from .analysis.convergence import variant_row
    from .analysis.ensemble import temperature_series
    from .plots.accuracy import regularization as plot

    rows, curves, sizes = [], [], {}
    for scene, model, value, paths in variants:
        spec = scene_specs[scene]
        row, sz = variant_row(model, value, paths, spec.get("gap_fraction", 0.1), spec.get("min_grains", 10), spec.get("kurtosis_tau", ()))
        rows.append({"scene": scene, **row})
        sizes.setdefault(scene, []).extend({"model": model, "parameter": value, "grains": g} for g in sz)
        s = temperature_series(paths)
        ok = s["count"].values > 0
        for tau, m in zip(s["tau"].values[ok], (s["ln_T_mean"].values - s["ln_T_mean"].values[0])[ok]):
            curves.append({"scene": scene, "model": model, "parameter": value, "tau": float(tau), "ln_T_rel": float(m)})
        log.info("%s %s %g: %s", scene, model, value, row)
    table = pd.DataFrame(rows)
    curves = pd.DataFrame(curves)
    _write_csv(table, out)
    _write_csv(curves, curves_out)
    plot(table, curves, {k: pd.DataFrame(v) for k, v in sizes.items() if v}, figure_outputs)


def error_vs_cpu(gamma_series, gamma_benchmarks, k_series, k_benchmarks, ladder, targets, out_gamma, out_k, out_soonest, figure_outputs, log_path):
    """Statistical error of 2 gamma and k against CPU time."""
    _logging(log_path)
    from .analysis.cost import cpu_times, gamma_ladder, k_ladder, soonest
    from .output import open_run
    from .plots.accuracy import error_vs_cpu as plot

    tables = []
    for start, paths in gamma_series.items():
        cpu = cpu_times(gamma_benchmarks[start])
        theory = 0.9 if start == "uniform" else 1.0
        t = gamma_ladder([open_run(p) for p in paths], cpu, ladder, theory)
        t.insert(0, "start", start)
        tables.append(t)
    gamma = pd.concat(tables, ignore_index=True)
    k = k_ladder([open_run(p) for p in k_series], cpu_times(k_benchmarks), 0.9)
    best = []
    for start in gamma["start"].unique():
        b = soonest(gamma[gamma["start"] == start], "expected_relative_se", targets)
        b.insert(0, "quantity", f"2gamma relative se, {start} start")
        best.append(b)
    b = soonest(k, "expected_k_se", targets)
    b.insert(0, "quantity", "k se, uniform start")
    best.append(b)
    _write_csv(gamma, out_gamma)
    _write_csv(k, out_k)
    _write_csv(pd.concat(best, ignore_index=True), out_soonest)
    plot(gamma, k, figure_outputs)


# -- the numbers quoted in captions and the README --------------------------
def summary(inputs, benchmarks, out, log_path):
    """Every number the README and captions quote, as JSON (``inputs``: named table paths)."""
    _logging(log_path)
    from .analysis.distributions import kurtosis_from_histogram
    from .output import open_run

    read = lambda key: pd.read_csv(inputs[key], keep_default_na=False) if key in ("stiff",) else pd.read_csv(inputs[key])  # noqa: E731
    k, fits, cl = read("k"), read("fits"), read("clusters")
    p = open_run(inputs["velocity"])
    kurt = kurtosis_from_histogram(p["density"].values, p["c"].values, np.diff(p["c_edge"].values))
    cpu = sum(float(pd.read_csv(path, sep="\t")["cpu_time"].iloc[0]) for path in benchmarks)
    seeds = cl["seed"].nunique() if len(cl) else 0
    data = {
        "k": [{"n": int(r.n), "k": float(r.k), "k_se": float(r.k_se), "chi2_per_dof": float(r.chi2_per_dof)} for r in k.itertuples()],
        "k_point_range": [float(fits["k_point"].min()), float(fits["k_point"].max())],
        "fits": {
            "points": int(len(fits)),
            "ok": int((fits["status"] == "ok").sum()),
            "window_depth": [float(fits["depth_start"].iloc[0]), float(fits["depth_end"].iloc[0])],
            "windows_ended_by_collapse": int((fits["window_end_reason"] == "collapse").sum()),
            "collapsed_runs": int(fits["collapsed_seeds"].sum()),
            "runs": int(fits["seeds"].sum()),
        },
        "clusters": {
            "seeds": int(seeds),
            "clusters_per_seed": float(len(cl) / seeds) if seeds else 0.0,
            "grains_in_clusters_fraction": float(cl["grains"].sum() / cl.groupby("seed")["n"].first().sum()) if seeds else 0.0,
            "regularized_fraction": float(cl.groupby("seed")["regularized_fraction"].first().mean()) if seeds else 0.0,
        },
        "velocity": {
            "tau": [float(t) for t in p["histogram_tau"].values],
            "kurtosis": [float(x) for x in kurt],
            "regularized_fraction": float(p.attrs["regularized_fraction_mean"]),
        },
        "simulate_cpu_seconds": cpu,
        "simulate_jobs": len(benchmarks),
    }
    if "stiff" in inputs:
        st = read("stiff")
        led = pd.to_numeric(st["energy_ledger_error"], errors="coerce")
        text = st.astype(str).apply(lambda col: col.str.lower())
        data["stiff"] = {
            "cases": int(len(st)),
            "statuses": {k2: int(v) for k2, v in st["status"].value_counts().items()},
            "ledger_error_max": float(led.max()),
            "nan_or_inf_cells": int(text.isin(["nan", "inf", "-inf"]).sum().sum()),
        }
    if "numerics" in inputs:
        nm = read("numerics")
        led = nm[nm["kind"] == "ledger"]
        el = nm[nm["kind"] == "elastic"]
        data["numerics"] = {
            "ledger_events_max": int(led["events"].max()),
            "ledger_error_max": float(led["energy_ledger_error"].max()),
            "epoch_error_max": float(led["energy_ledger_epoch_error_max"].max()),
            "elastic_events_max": int(el["events"].max()),
            "elastic_position_error_max": float(pd.to_numeric(el["position_error"]).max()),
        }
    if "soonest" in inputs:
        so = read("soonest")
        data["soonest"] = [{k2: (v.item() if hasattr(v, "item") else v) for k2, v in r.items()} for r in so.to_dict("records")]
    if "k_windows" in inputs:
        kw = read("k_windows")
        g = kw.groupby(["window", "init", "boundary"]).agg(k=("k", "mean"), k_min=("k", "min"), k_max=("k", "max")).reset_index()
        data["k_windows"] = g.to_dict("records")
    if "late" in inputs:
        le = read("late")
        data["late_exponent"] = [{"t_c": float(r.t_c), "alpha": float(r.alpha), "beta": float(r.beta), "beta_se": float(r.beta_se), "t_from": float(r.t_from), "t_to": float(r.t_to), "regularized_fraction": float(r.regularized_fraction)} for r in le.itertuples()]
    if "regularization" in inputs:
        rg = read("regularization")
        data["regularization"] = rg[["scene", "model", "parameter", "seeds", "collapsed", "final_ln_T_rel", "final_ln_T_rel_se", "regularized_fraction"]].to_dict("records")
    if "chaos" in inputs:
        ch = read("chaos")
        pr = read("chaos_prediction")
        rows = []
        for a in sorted(ch["alpha"].unique()):
            c = ch[ch["alpha"] == a]
            q = pr[pr["alpha"] == a]
            pred = np.interp(c["tau"], q["tau"], q["prediction"])
            gap = np.abs(c["measured"].values / pred - 1)
            parted = c["tau"].values[np.argmax(gap > 0.05)] if np.any(gap > 0.05) else float("nan")
            rows.append({"alpha": float(a), "tau_parted_5pct": float(parted), "initial_rate": float(c["collision_average"].iloc[0] / (1 - a * a))})
        data["chaos"] = rows
    if "shape" in inputs:
        sh = read("shape")
        rows = []
        for a in sorted(sh["alpha"].unique()):
            s2 = sh[sh["alpha"] == a]
            i = int(np.argmin(np.abs(s2["depth"].values - 1.5)))
            rows.append({"alpha": float(a), "depth": float(s2["depth"].iloc[i]), "centre_over_peak": float(s2["centre_over_peak"].iloc[i]), "kurtosis": float(s2["kurtosis"].iloc[i])})
        data["shape"] = rows
    _write_text(out, json.dumps(data, indent=1, default=float) + "\n")


def publish(figures, summary_json, gallery_dir, readme, flag, log_path):
    """Copy the PNGs into the committed gallery and refresh the README's block of numbers."""
    _logging(log_path)
    from .report import readme_block, splice

    os.makedirs(gallery_dir, exist_ok=True)
    for src in figures:
        dst = os.path.join(gallery_dir, os.path.basename(src))
        fd, tmp = tempfile.mkstemp(dir=gallery_dir, suffix=".png")
        os.close(fd)
        shutil.copyfile(src, tmp)
        os.replace(tmp, dst)
    with open(summary_json) as fh:
        numbers = json.load(fh)
    with open(readme) as fh:
        text = fh.read()
    _write_text(readme, splice(text, readme_block(numbers)))
    _write_text(flag, "published\n")


# -- physics beyond the paper -------------------------------------------------
def k_windows(series_by_ensemble, windows, collapse_margin, min_points, out, figure_outputs, log_path):
    """k(n) for every ensemble (start x boundary) and every fit window."""
    _logging(log_path)
    from .analysis.physics import k_by_window
    from .output import open_run
    from .plots.physics import k_windows as plot

    tables = []
    for name, paths in series_by_ensemble.items():
        series = [open_run(p) for p in paths]
        t = k_by_window(series, windows, collapse_margin, min_points)
        t.insert(0, "ensemble", name)
        t.insert(1, "init", series[0].attrs["init"])
        t.insert(2, "boundary", series[0].attrs["boundary"])
        tables.append(t)
    table = pd.concat(tables, ignore_index=True)
    for _, r in table.iterrows():
        log.info("%s %s n=%d: k=%.4f +- %.4f", r["ensemble"], r["window"], r["n"], r["k"], r["k_se"])
    _write_csv(table, out)
    plot(table, figure_outputs)


def chaos(series_paths, run_groups, out_rates, out_prediction, figure_outputs, log_path):
    """The molecular-chaos test for every alpha of the chaos ensemble."""
    _logging(log_path)
    from .analysis.physics import chaos_rates
    from .output import open_run
    from .plots.physics import chaos as plot

    rates, preds, onsets = [], [], {}
    for s_path, paths in zip(series_paths, run_groups):
        s = open_run(s_path)
        runs = [open_run(p) for p in paths]
        r, p = chaos_rates(s, runs)
        rates.append(r)
        preds.append(p)
        onsets[float(s.attrs["alpha"])] = [float(x) for x in s["collapse_tau"].values if np.isfinite(x)]
    rates = pd.concat(rates, ignore_index=True)
    preds = pd.concat(preds, ignore_index=True)
    _write_csv(rates, out_rates)
    _write_csv(preds, out_prediction)
    plot(rates, preds, onsets, figure_outputs)


def physical_time(variants, decades, out_curves, out_exponents, figure_outputs, log_path):
    """T(t) against Haff's law, and the late exponent of T ~ t^-beta, for every t_c and alpha.

    ``variants``: [(t_c, (series paths, per-point run paths))].
    """
    _logging(log_path)
    from .analysis.physics import haff_physical_time, late_exponent
    from .output import open_run
    from .plots.physics import physical_time as plot

    curves, rows = [], []
    for t_c, (series_paths, run_groups) in variants:
        for s_path, paths in zip(series_paths, run_groups):
            s = open_run(s_path)
            runs = [open_run(p) for p in paths]
            c = haff_physical_time(s, runs)
            c.insert(0, "alpha", float(s.attrs["alpha"]))
            c.insert(0, "t_c", float(t_c))
            curves.append(c)
            beta, se, count, t_from, t_to = late_exponent(runs, decades)
            rows.append({"t_c": float(t_c), "alpha": float(s.attrs["alpha"]), "beta": beta, "beta_se": se, "seeds": count,
                         "t_from": t_from, "t_to": t_to,
                         "regularized_fraction": float(np.mean(s["regularized_fraction"].values)),
                         "reached_end": int(sum(1 for r in runs if r.attrs["status"] == "tau_end")),
                         "end_tau_min": float(np.min(s["stop_tau"].values))})
            log.info("t_c %g alpha %g: beta = %.3f +- %.3f (%d seeds)", t_c, rows[-1]["alpha"], beta, se, count)
    curves = pd.concat(curves, ignore_index=True)
    table = pd.DataFrame(rows)
    _write_csv(curves, out_curves)
    _write_csv(table, out_exponents)
    plot(curves, table, figure_outputs)


def velocity_shape(run_groups, out, figure_outputs, log_path):
    """Kurtosis and bimodality of v/sqrt(T) over tau for every alpha."""
    _logging(log_path)
    from .analysis.physics import distribution_shape
    from .output import open_run
    from .plots.physics import velocity_shape as plot

    tables, pooled = [], {}
    for paths in run_groups:
        runs = [open_run(p) for p in paths]
        tables.append(distribution_shape(runs))
        pooled[float(runs[0].attrs["alpha"])] = runs
    table = pd.concat(tables, ignore_index=True)
    _write_csv(table, out)
    plot(table, pooled, figure_outputs)
