"""Velocity distributions over seeds."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from ..output import seed_set_attributes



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
    ds.attrs.update(seed_set_attributes(runs[0].attrs))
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


# -- at equal physical time ------------------------------------------------------


def gaussian_tail(cut):
    """P(|c| > cut) of a standard Gaussian: erfc(cut / sqrt 2) (0.0027 at cut = 3)."""
    return math.erfc(float(cut) / math.sqrt(2.0))


def tail_fraction(counts, below, above, edges, n, cut):
    """Fraction of the n grains with |c| > ``cut`` from a histogram of c on ``edges``
    (``below``/``above``: grains outside the histogram's range, counted as beyond).

    ``cut`` must be a bin edge (within 1e-9 of one), so that no bin is split; a
    ValueError names it otherwise.  ``counts``: (..., bins); returns shape (...).
    """
    edges = np.asarray(edges, float)
    if not (0 < cut < edges[-1]) or np.min(np.abs(edges - cut)) > 1e-9 * max(1.0, cut) or np.min(np.abs(edges + cut)) > 1e-9 * max(1.0, cut):
        raise ValueError(f"figures.velocity.tail_cut must be a positive bin edge of the histogram inside its range "
                         f"(edges {edges[0]:g} ... {edges[-1]:g}, step {edges[1] - edges[0]:g}); got {cut!r}")
    outside = (edges[1:] <= -cut + 1e-9) | (edges[:-1] >= cut - 1e-9)
    counts = np.asarray(counts, float)
    return (counts[..., outside].sum(axis=-1) + np.asarray(below, float) + np.asarray(above, float)) / float(n)


def _bracket(t, target):
    """(k, w): ``target`` lies between t[k] and t[k + 1] at fraction w (t increasing; None outside)."""
    if not (t[0] <= target <= t[-1]):
        return None
    k = int(np.searchsorted(t, target, side="right")) - 1
    k = min(max(k, 0), t.size - 2)
    dt = t[k + 1] - t[k]
    return k, (float((target - t[k]) / dt) if dt > 0 else 0.0)


def seed_states(run, t_omega0, cut):
    """The velocity distribution of one run at the physical times ``t_omega0``
    (in initial collision times), at its clock's stall, and at its end.

    Histograms and moments are recorded on a tau grid; each quantity is
    interpolated linearly in t between the two records around the target (on
    a grid of 1 tau that is a step of at most a few per cent of t before the
    stall).  Returns {"states": [dict per state], "stall_t_omega0", "end_t_omega0"};
    a state has label, t_omega0, reached, past_stall, density (bins), kurtosis
    <c^4>/<c^2>^2, c2, c4 and tail (P(|c| > cut)); NaN where the run did not reach it.
    """
    from .collapse import initial_collision_frequency, slow_onset

    a = run.attrs
    w0 = initial_collision_frequency(int(a["n"]), float(a["length"]), float(a.get("v_max", 1.0)), str(a.get("init", "uniform")))
    n = int(run.attrs["n"])
    tau_rec, t_rec = np.asarray(run["tau"].values, float), np.asarray(run["physical_time"].values, float)
    htau = np.asarray(run["histogram_tau"].values, float)
    ht = np.interp(htau, tau_rec, t_rec) * w0  # exact at record points
    counts = np.asarray(run["histogram"].values, float)
    width = np.diff(run["c_edge"].values)
    tails = tail_fraction(counts, run["histogram_below"].values, run["histogram_above"].values, run["c_edge"].values, n, cut)
    mtau = np.asarray(run["moments_tau"].values, float) if "moments_tau" in run.coords else np.array([])
    mt = np.interp(mtau, tau_rec, t_rec) * w0
    c2 = np.asarray(run["c2"].values, float) if mtau.size else mtau
    c4 = np.asarray(run["c4"].values, float) if mtau.size else mtau
    slow_tau, slow_t = slow_onset(run)
    stall = slow_t * w0 if slow_t is not None else math.inf
    end = float(ht[-1]) if ht.size else math.nan

    def at(target, label):
        s = {"label": label, "t_omega0": float(target), "reached": False, "past_stall": bool(target > stall * (1 + 1e-12)),
             "density": np.full(width.size, np.nan), "tail": math.nan, "c2": math.nan, "c4": math.nan, "kurtosis": math.nan}
        b = _bracket(ht, target) if ht.size > 1 else None
        if b is not None:
            k, w = b
            s["reached"] = True
            s["density"] = ((1 - w) * counts[k] + w * counts[k + 1]) / (n * width)
            s["tail"] = float((1 - w) * tails[k] + w * tails[k + 1])
        m = _bracket(mt, target) if mt.size > 1 else None
        if m is not None:
            k, w = m
            s["c2"] = float((1 - w) * c2[k] + w * c2[k + 1])
            s["c4"] = float((1 - w) * c4[k] + w * c4[k + 1])
            s["kurtosis"] = s["c4"] / s["c2"] ** 2
        return s

    states = [at(float(s), "t") for s in t_omega0]
    if math.isfinite(stall):
        st = at(min(stall, end), "stall")
        st["past_stall"] = False
        states.append(st)
    states.append(dict(at(end, "end"), past_stall=bool(end > stall)))
    return {"states": states, "stall_t_omega0": stall, "end_t_omega0": end,
            "stall_tau": float(slow_tau) if slow_tau is not None else math.nan}


def mean_se(values):
    """Mean, standard error over seeds (NaN for fewer than two) and count of the finite values."""
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    if v.size == 0:
        return math.nan, math.nan, 0
    return float(v.mean()), (float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else math.nan), int(v.size)


def tail_excess(tails, cut):
    """P(|c| > cut) over seeds against the Gaussian's: a dict with the mean, its se
    over seeds, the seeds, the Gaussian value, the excess (mean - Gaussian) in
    units of the se (infinite if every seed has the same fraction), and the verdict: 'wider' / 'narrower' than a Gaussian's
    tails if the excess is beyond 2 se either way, else 'Gaussian-like'."""
    mean, se, count = mean_se(tails)
    g = gaussian_tail(cut)
    if math.isfinite(se) and se > 0:
        z = (mean - g) / se
    elif math.isfinite(se) and count > 1:  # every seed alike (no grain beyond the cut at all): the sign decides
        z = math.copysign(math.inf, mean - g) if mean != g else 0.0
    else:
        z = math.nan
    verdict = "wider" if z > 2 else "narrower" if z < -2 else "Gaussian-like" if math.isfinite(z) else "undetermined"
    return {"tail": mean, "tail_se": se, "seeds": count, "gaussian": g, "tail_z": z, "wings": verdict}


def flat_top_noise(distributions, draws=400, seed=0):
    """The 2.5% and 97.5% points of P(0)/max P that histograms of a single flat
    top give: grains drawn uniformly on |c| < sqrt(3) (the uniform start's
    shape, where P(0)/max P = 1), as many as the fewest any histogram of
    ``distributions`` has, binned like them and reduced as the shape table
    does (mean of the two bins nearest c = 0 over the largest).  A value in
    this band is what counting noise alone gives without a second peak; a
    rounder single top would give values nearer 1.  None without a
    ``grains`` column."""
    if "grains" not in distributions or not len(distributions):
        return None
    first = distributions[(distributions["alpha"] == distributions["alpha"].iloc[0]) & (distributions["tau"] == distributions["tau"].iloc[0])]
    c = np.sort(first["c"].values)
    half = np.diff(c).mean() / 2
    edges = np.concatenate([c - half, [c[-1] + half]])
    top = math.sqrt(3.0)
    p = np.clip(np.minimum(edges[1:], top) - np.maximum(edges[:-1], -top), 0, None)
    p /= p.sum()
    grains = int(distributions["grains"].min())
    centre = np.argsort(np.abs(c))[:2]
    counts = np.random.default_rng(seed).multinomial(grains, p, size=draws).astype(float)
    ratio = counts[:, centre].mean(axis=1) / counts.max(axis=1)
    return float(np.quantile(ratio, 0.025)), float(np.quantile(ratio, 0.975))
