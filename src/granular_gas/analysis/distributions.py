"""Velocity distributions over seeds."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr



def pooled_histograms(runs):
    """Histograms of v/sqrt(T) pooled over seeds (run Datasets), as probability densities."""
    taus = runs[0]["histogram_tau"].values
    counts = []
    for r in runs:
        h = r["histogram"]
        # runs stopped early (collapse) lack the late histograms
        counts.append(h.reindex(histogram_tau=taus, fill_value=0).values)
    counts = np.sum(counts, axis=0)
    reached = np.array([[int(t in r["histogram_tau"].values) for t in taus] for r in runs]).sum(axis=0)
    edges = runs[0]["c_edge"].values
    width = np.diff(edges)
    n = int(runs[0].attrs["n"])
    with np.errstate(invalid="ignore", divide="ignore"):
        density = counts / (np.maximum(reached, 1)[:, None] * n * width[None, :])
    ds = xr.Dataset(
        {
            "density": (("histogram_tau", "c"), density, {"long_name": "probability density of c = v/sqrt(T), pooled over seeds", "units": "1"}),
            "counts": (("histogram_tau", "c"), counts.astype(np.int64), {"long_name": "grains per bin, summed over seeds", "units": "1"}),
            "seeds": ("histogram_tau", reached.astype(np.int64), {"long_name": "seeds whose run reached this tau", "units": "1"}),
        },
        coords={
            "histogram_tau": ("histogram_tau", taus, {"long_name": "collisions per grain", "units": "1"}),
            "c": runs[0]["c"],
            "c_edge": runs[0]["c_edge"],
        },
    )
    for key in ("n", "length", "alpha", "boundary", "init", "regularization", "t_c", "delta"):
        ds.attrs[key] = runs[0].attrs[key]
    ds.attrs["regularized_fraction_mean"] = float(np.mean([r.attrs["regularized_fraction"] for r in runs]))
    return ds


def kurtosis_from_histogram(density, c, width):
    """<c^4>/<c^2>^2 of a binned density (bin centres)."""
    w = density * width
    m2 = np.sum(w * c**2, axis=-1) / np.sum(w, axis=-1)
    m4 = np.sum(w * c**4, axis=-1) / np.sum(w, axis=-1)
    return m4 / m2**2


def grain_kurtosis(runs):
    """Kurtosis <c^4>/<c^2>^2 of the grains' own velocities (not of clipped histograms),
    mean over the seeds that reached each tau, with its standard error over seeds."""
    rows = []
    taus = sorted({float(t) for r in runs if "moments_tau" in r.coords for t in r["moments_tau"].values})
    for tau in taus:
        have = [r for r in runs if "moments_tau" in r.coords and tau in r["moments_tau"].values]
        m2 = np.array([float(r["c2"].sel(moments_tau=tau)) for r in have])
        m4 = np.array([float(r["c4"].sel(moments_tau=tau)) for r in have])
        if len(have) >= 2:
            from .moments import moment_summary

            m = moment_summary(m2, m4)
            rows.append({"tau": tau, "seeds": len(have), "kurtosis": m["kurtosis"], "kurtosis_se": m["kurtosis_se"]})
        else:
            rows.append({"tau": tau, "seeds": len(have), "kurtosis": float(m4[0] / m2[0] ** 2), "kurtosis_se": np.nan})
    return pd.DataFrame(rows, columns=["tau", "seeds", "kurtosis", "kurtosis_se"])
