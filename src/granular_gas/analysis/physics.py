"""Physics beyond the paper: fit windows and k, molecular chaos, cooling in
physical time, and the shape of the velocity distribution."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .haff import fit_table, k_table


def k_by_window(series_list, windows, collapse_margin, min_points):
    """k(n) for each named cooling-depth window: rows (window, n, k, k_se, ...)."""
    out = []
    for name, depth in windows.items():
        fits = fit_table(series_list, depth=tuple(depth), collapse_margin=collapse_margin, min_points=min_points)
        k = k_table(fits)
        k.insert(0, "window", name)
        k.insert(1, "depth_start", depth[0])
        k.insert(2, "depth_end", depth[1])
        k["fitted_points"] = [int(((fits["n"] == n) & (fits["status"] == "ok")).sum()) for n in k["n"]]
        out.append(k)
    return pd.concat(out, ignore_index=True)


def chaos_rates(run_series, runs):
    """Per tau: measured -d ln T/d tau, the collision average (1 - alpha^2) R and
    the molecular-chaos prediction (1 - alpha^2) <|g|^3>/(4 T <|g|>), over seeds.

    The measured rate is the centred difference of the ensemble-mean ln T; R
    comes from the engine's per-interval bookkeeping (exact on a ring, where
    no energy is lost at walls); the prediction uses the distribution measured
    at the same tau, with g the difference of two independent velocities.
    """
    alpha = float(run_series.attrs["alpha"])
    c = 1 - alpha * alpha
    tau = run_series["tau"].values
    ok = run_series["count"].values == run_series.sizes["seed"]
    mean = run_series["ln_T_mean"].values
    measured = np.full(tau.size, np.nan)
    measured[1:-1] = -(mean[2:] - mean[:-2]) / (tau[2:] - tau[:-2])
    r_interval = []
    for r in runs:
        v = np.full(tau.size, np.nan)
        m = r.sizes["tau"]
        v[:m] = r["R"].values
        r_interval.append(v)
    r_interval = np.nanmean(np.asarray(r_interval), axis=0)
    # R of the interval (tau[i-1], tau[i]] sits at its middle
    mid = np.concatenate([[np.nan], 0.5 * (tau[1:] + tau[:-1])])
    rows = []
    for i in range(1, tau.size - 1):
        if not (ok[i] and ok[i + 1]):
            break  # every seed must be in both neighbours of a centred difference
        rows.append({"alpha": alpha, "tau": float(tau[i]), "measured": float(measured[i]),
                     "tau_mid": float(mid[i]), "collision_average": float(c * r_interval[i])})
    table = pd.DataFrame(rows)
    pred = []
    for r in runs:
        if "moments_tau" in r.coords:
            pred.append(pd.DataFrame({"tau": r["moments_tau"].values, "prediction": c * r["chaos_rate"].values, "c4": r["c4"].values}))
    if pred:
        p = pd.concat(pred).groupby("tau").agg(prediction=("prediction", "mean"), prediction_sd=("prediction", "std"), c4=("c4", "mean"), seeds=("c4", "size")).reset_index()
        p.insert(0, "alpha", alpha)
    else:
        p = pd.DataFrame()
    return table, p


def initial_collision_frequency(attrs):
    """omega0 = d tau/dt at t = 0 = (n/L) <|v_i - v_j|> for independent initial velocities.

    Uniform on [-v, v]: <|g|> = 2v/3; Gaussian with variance v^2/3:
    <|g|> = 2 sigma / sqrt(pi).  Exact in expectation; a run's own value
    differs by O(n^-1/2).
    """
    rho = int(attrs["n"]) / float(attrs["length"])
    v = float(attrs["v_max"])
    if attrs["init"] == "uniform":
        return rho * 2.0 * v / 3.0
    return rho * 2.0 * (v / math.sqrt(3.0)) / math.sqrt(math.pi)


def haff_physical_time(series, runs):
    """Haff's law in physical time against the measured T(t), per seed.

    With d ln T/d tau = -2 gamma and d tau/dt = omega0 sqrt(T/T0) (a
    homogeneous gas), T(t) = T0 / (1 + gamma omega0 t)^2.  2 gamma is the
    first-e-fold fit and omega0 the exact initial collision frequency, so the
    comparison has no free parameter.
    """
    from .haff import fit_point

    fit = fit_point(series)
    two_gamma = fit["two_gamma"]
    tau = series["tau"].values
    rows = []
    for r in runs:
        t = r["physical_time"].values
        ln_temp = r["ln_T"].values - r["ln_T"].values[0]
        omega0 = initial_collision_frequency(r.attrs)
        haff = -2.0 * np.log1p(0.5 * two_gamma * omega0 * t)
        for ti, li, hi, ta in zip(t, ln_temp, haff, tau[: t.size]):
            rows.append({"seed": int(r.attrs["seed"]), "tau": float(ta), "t": float(ti), "ln_T_rel": float(li), "haff": float(hi), "omega0": omega0, "two_gamma": two_gamma})
    return pd.DataFrame(rows)


def late_exponent(runs, decades=1.0):
    """The exponent beta of T ~ t^-beta, fitted per seed over the last
    ``decades`` of physical time before the run's end (a rule set in advance:
    the latest regime each run reached); mean and standard error over seeds,
    and the range used (in initial collision times 1/omega0, seed average)."""
    betas, lo, hi = [], [], []
    for r in runs:
        t = r["physical_time"].values
        if t.size < 3 or not np.isfinite(t[-1]):
            continue
        s = t * initial_collision_frequency(r.attrs)
        m = (s >= s[-1] * 10.0**-decades) & (s > 0)
        if m.sum() < 5:
            continue
        slope = np.polyfit(np.log(s[m]), r["ln_T"].values[m], 1)[0]
        betas.append(-slope)
        lo.append(s[-1] * 10.0**-decades)
        hi.append(s[-1])
    betas = np.asarray(betas)
    if betas.size == 0:
        return math.nan, math.nan, 0, math.nan, math.nan
    se = float(betas.std(ddof=1) / math.sqrt(betas.size)) if betas.size > 1 else math.nan
    return float(betas.mean()), se, int(betas.size), float(np.mean(lo)), float(np.mean(hi))


def distribution_shape(runs):
    """Per histogram tau: depth ln(T0/T), kurtosis and a bimodality ratio
    (density at c = 0 over the largest density; < 1 means two peaks)."""
    from .distributions import kurtosis_from_histogram

    rows = []
    alpha = float(runs[0].attrs["alpha"])
    taus = runs[0]["histogram_tau"].values
    for tau in taus:
        counts = []
        depths = []
        for r in runs:
            if tau in r["histogram_tau"].values:
                counts.append(r["histogram"].sel(histogram_tau=tau).values.astype(float))
                # T0 from the histogram at tau = 0 (the grid starts there)
                depths.append(float(r["histogram_ln_T"].values[0] - r["histogram_ln_T"].sel(histogram_tau=tau)))
        if not counts:
            continue
        h = np.sum(counts, axis=0)
        c = runs[0]["c"].values
        width = np.diff(runs[0]["c_edge"].values)
        density = h / (h.sum() * width)
        centre = density[np.argsort(np.abs(c))[:2]].mean()
        rows.append({"alpha": alpha, "tau": float(tau), "depth": float(np.mean(depths)), "seeds": len(counts),
                     "kurtosis": float(kurtosis_from_histogram(h, c, width)),
                     "centre_over_peak": float(centre / density.max())})
    return pd.DataFrame(rows)
