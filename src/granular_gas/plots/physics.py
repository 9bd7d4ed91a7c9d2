"""Figures of the physics beyond the paper."""

from __future__ import annotations

import math

import numpy as np

from ..theory import BETA_STICKY, K_GAUSSIAN, K_UNIFORM, KURTOSIS_GAUSSIAN, KURTOSIS_UNIFORM
from .style import colours, figure, save


def _outside_legend(ax, handles=None, **kw):
    kw = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0, "frameon": False, "fontsize": 7, **kw}
    return ax.legend(handles=handles, **kw) if handles is not None else ax.legend(**kw)


def k_windows(table, outputs):
    """k against n for each start and boundary, one panel per fit window.

    Walls and ring give the same k to within the error bars, so their series
    would hide one another: each (start, boundary) is offset sideways by a few
    per cent in n, and has its own marker.
    """
    windows = list(dict.fromkeys(table["window"]))
    fig, axes = figure(1, len(windows), figsize=(3.3 * len(windows) + 1.6, 3.4), sharey=True, squeeze=False, layout="constrained")
    groups = list(dict.fromkeys(zip(table["init"], table["boundary"])))
    cols = colours(len(groups), "tab10" if len(groups) <= 10 else "viridis")
    markers = "o^sDvP<>"
    spread = 0.06  # fractional offset in n between neighbouring series (log axis)
    for ax, w in zip(axes[0], windows):
        t = table[table["window"] == w]
        for j, ((init, boundary), c) in enumerate(zip(groups, cols)):
            s = t[(t["init"] == init) & (t["boundary"] == boundary)].sort_values("n")
            shift = (1 + spread) ** (j - (len(groups) - 1) / 2)
            ax.errorbar(s["n"] * shift, s["k"], yerr=s["k_se"], fmt=markers[j % len(markers)] + ("-" if boundary == "walls" else "--"),
                        color=c, ms=4, capsize=2, mfc=c if boundary == "walls" else "white", label=f"{init}, {boundary}")
        ax.axhline(K_GAUSSIAN, color="k", ls="--", lw=0.8)
        ax.axhline(K_UNIFORM, color="k", ls=":", lw=0.8)
        ax.set_xscale("log")
        d0, d1 = float(t["depth_start"].iloc[0]), float(t["depth_end"].iloc[0])
        ax.set_title(f"window '{w}': ln(T0/T) from {d0:g} to {d1:g}", fontsize=8)
        ax.set_xlabel(f"n (series offset by ±{100 * spread * (len(groups) - 1) / 2:.0f}%)")
    axes[0, 0].set_ylabel("k (slope of 2γ against 1 − α²)")
    _outside_legend(axes[0, -1], title="start, boundary\n(filled: walls, open: ring)", title_fontsize=7)
    fig.suptitle(f"k against n, by start, boundary and fit window (dashed: k = {K_GAUSSIAN:g}, Gaussian start; dotted: {K_UNIFORM:g}, uniform start)", fontsize=8)
    save(fig, outputs)


def chaos(rates, preds, onsets, outputs):
    """-d ln T/d tau measured, as a collision average, and predicted from the distribution."""
    alphas = sorted(rates["alpha"].unique())
    fig, axes = figure(1, len(alphas), figsize=(4.0 * len(alphas) + 2.2, 3.3), squeeze=False, layout="constrained")
    for ax, a in zip(axes[0], alphas):
        r = rates[rates["alpha"] == a]
        p = preds[preds["alpha"] == a]
        c = 1 - a * a
        ax.plot(r["tau"], r["measured"] / c, color="k", lw=1.2, label="measured: −d ln T/dτ")
        ax.plot(r["tau_mid"], r["collision_average"] / c, color="tab:orange", lw=1, ls="--", label="collision average: R = ⟨g²⟩/(4T)")
        if len(p):
            ax.plot(p["tau"], p["prediction"] / c, "o", color="tab:blue", ms=3, label="molecular chaos, from the\nmeasured distribution: ⟨|g|³⟩/(4T⟨|g|⟩)")
        for k, x in enumerate(onsets.get(a, [])):
            ax.axvline(x, color="tab:red", lw=0.8, alpha=0.6, label="collapse onset" if k == 0 else None)
        ax.axhline(K_UNIFORM, color="0.5", ls=":", lw=0.8)
        ax.set_xlabel("τ")
        ax.set_ylabel("cooling rate / (1 − α²)")
        ax.set_title(f"α = {a:g}")
    _outside_legend(axes[0, -1])
    fig.suptitle("Molecular chaos: the measured cooling rate, its collision average, and the prediction from the measured distribution", fontsize=8)
    save(fig, outputs)


def physical_time(curves, table, outputs):
    """T(t) on log-log axes with Haff's law and the late exponent, one panel per t_c."""
    tcs = sorted(table["t_c"].unique())
    fig, axes = figure(1, len(tcs), figsize=(4.0 * len(tcs), 3.6), sharey=True, squeeze=False)
    for ax, t_c in zip(axes[0], tcs):
        sub = curves[curves["t_c"] == t_c]
        tab = table[table["t_c"] == t_c]
        alphas = sorted(sub["alpha"].unique())
        for a, c in zip(alphas, colours(len(alphas))):
            s = sub[sub["alpha"] == a]
            g = s.groupby("tau").agg(t=("t", "mean"), ln_T_rel=("ln_T_rel", "mean"), haff=("haff", "mean"), omega0=("omega0", "mean")).reset_index()
            g = g[g["t"] > 0]
            x = g["t"] * g["omega0"]
            row = tab[tab["alpha"] == a].iloc[0]
            ax.loglog(x, np.exp(g["ln_T_rel"]), color=c, lw=1.2, label=f"α = {a:g}: β = {row['beta']:.3f} ± {row['beta_se']:.3f}")
            ax.loglog(x, np.exp(g["haff"]), color=c, lw=0.8, ls=":")
            if np.isfinite(row["t_from"]) and np.isfinite(row["t_to"]):
                xs = np.geomspace(row["t_from"], row["t_to"], 10)
                y0 = float(np.exp(np.interp(math.log(row["t_from"]), np.log(np.maximum(x, 1e-300)), g["ln_T_rel"])))
                ax.loglog(xs, 1.6 * y0 * (xs / xs[0]) ** (-BETA_STICKY), "--", color=c, lw=0.9)
        ax.plot([], [], "k--", lw=0.9, label="t^(−2/3) over the fit range (offset)")
        ax.set_xlabel("t ω0 (initial collision times)")
        ax.set_title(f"TC model, t_c = {t_c:g}: {100 * tab['regularized_fraction'].mean():.0f}% elastic", fontsize=8)
        ax.legend(fontsize=6)
    axes[0, 0].set_ylabel("T / T0")
    decades = float(table["decades"].iloc[0])
    fig.suptitle(f"Cooling in physical time. Dotted: Haff, T0/(1 + γ ω0 t)², no free parameter; β: fitted over the last {decades:g} decade(s) each run reached", fontsize=8)
    fig.tight_layout()
    save(fig, outputs)


def velocity_shape(table, distributions, depth, outputs):
    """Kurtosis and bimodality over the cooling depth, for every alpha, and the
    distributions at one depth.

    Error bars are drawn where the table has them (``kurtosis_se``,
    ``centre_over_peak_se``: the standard error over seeds).
    """
    fig, (left, mid, right) = figure(1, 3, figsize=(12.0, 3.5), layout="constrained")
    alphas = sorted(table["alpha"].unique())
    cols = colours(len(alphas))
    for a, c in zip(alphas, cols):
        s = table[table["alpha"] == a].sort_values("depth")
        for ax, col in ((left, "kurtosis"), (mid, "centre_over_peak")):
            err = s[col + "_se"] if col + "_se" in s else None
            ax.errorbar(s["depth"], s[col], yerr=err, fmt="o-", color=c, ms=3, capsize=2, label=f"α = {a:g}")
    left.axhline(KURTOSIS_UNIFORM, color="k", ls=":", lw=0.8)
    left.axhline(KURTOSIS_GAUSSIAN, color="k", ls="--", lw=0.8)
    left.set_xlabel("cooling depth ln(T0/T)")
    left.set_ylabel("kurtosis <c⁴>/<c²>²")
    left.set_title(f"dotted: uniform {KURTOSIS_UNIFORM:g}; dashed: Gaussian {KURTOSIS_GAUSSIAN:g}", fontsize=8)
    mid.axhline(1.0, color="k", lw=0.6)
    mid.set_xlabel("cooling depth ln(T0/T)")
    mid.set_ylabel("P(0) / max P  (< 1: two peaks)")
    mid.set_title("bimodality", fontsize=8)
    for a, c in zip(alphas, cols):
        s = table[table["alpha"] == a]
        tau = float(s.iloc[int(np.argmin(np.abs(s["depth"].values - depth)))]["tau"])
        d = distributions[(distributions["alpha"] == a) & (distributions["tau"] == tau)]
        right.step(d["c"].values, d["density"].values, where="mid", color=c, lw=1, label=f"α = {a:g} (τ = {tau:.3g})")
    cc = np.linspace(-4, 4, 200)
    right.plot(cc, np.exp(-cc**2 / 2) / math.sqrt(2 * math.pi), "k--", lw=0.8, label="Gaussian")
    right.set_xlabel("c = v/√T")
    right.set_ylabel("P(c)")
    right.set_title(f"at cooling depth ≈ {depth:g}", fontsize=8)
    _outside_legend(left, loc="upper left", bbox_to_anchor=(0.0, -0.22), ncol=len(alphas))
    _outside_legend(right)
    fig.suptitle("The velocity distribution's shape at equal cooling depths, for several α", fontsize=8)
    save(fig, outputs)
