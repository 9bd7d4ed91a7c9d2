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


# -- the numbers quoted in captions and the README --------------------------
def summary(k_csv, fits_csv, clusters_csv, pooled_nc, benchmarks, out, log_path):
    """Every number the README and captions quote, as JSON."""
    _logging(log_path)
    from .analysis.distributions import kurtosis_from_histogram
    from .output import open_run

    k = pd.read_csv(k_csv)
    fits = pd.read_csv(fits_csv)
    cl = pd.read_csv(clusters_csv)
    p = open_run(pooled_nc)
    kurt = kurtosis_from_histogram(p["density"].values, p["c"].values, np.diff(p["c_edge"].values))
    cpu = 0.0
    for path in benchmarks:
        b = pd.read_csv(path, sep="\t")
        cpu += float(b["s"].iloc[0])
    seeds = cl["seed"].nunique() if len(cl) else 0
    out_data = {
        "k": [{"n": int(r.n), "k": float(r.k), "k_se": float(r.k_se), "chi2_per_dof": float(r.chi2_per_dof)} for r in k.itertuples()],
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
    _write_text(out, json.dumps(out_data, indent=1) + "\n")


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
