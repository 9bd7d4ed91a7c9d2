"""Figures of the physics beyond the paper."""

from __future__ import annotations

import math

import numpy as np

from ..theory import BETA_STICKY, K_GAUSSIAN, K_UNIFORM, KURTOSIS_GAUSSIAN, KURTOSIS_UNIFORM
from ..analysis.distributions import flat_top_noise
from .accuracy import log_ticks
from .style import colours, figure, save


def _outside_legend(ax, handles=None, **kw):
    kw = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0, "frameon": False, "fontsize": 7, **kw}
    return ax.legend(handles=handles, **kw) if handles is not None else ax.legend(**kw)


def k_windows(table, outputs):
    """k against n for each start and boundary, one panel per fit window.

    Walls and ring give the same k to within the error bars, so their series
    would hide one another: each (start, boundary) is offset sideways by a
    fifth of its n and has its own marker.  Each panel has its own k range
    (the windows' k differ by more than their error bars); the two theory
    lines are in every panel.
    """
    windows = list(dict.fromkeys(table["window"]))
    fig, axes = figure(1, len(windows), figsize=(3.3 * len(windows) + 1.8, 3.4), squeeze=False, layout="constrained")
    groups = list(dict.fromkeys(zip(table["init"], table["boundary"])))
    cols = colours(len(groups), "tab10" if len(groups) <= 10 else "viridis")
    markers = "o^sDvP<>"
    spread = 0.2  # fractional offset in n between neighbouring series (log axis)
    for ax, w in zip(axes[0], windows):
        t = table[table["window"] == w]
        for j, ((init, boundary), c) in enumerate(zip(groups, cols)):
            s = t[(t["init"] == init) & (t["boundary"] == boundary)].sort_values("n")
            shift = (1 + spread) ** (j - (len(groups) - 1) / 2)
            ax.errorbar(s["n"] * shift, s["k"], yerr=s["k_se"], fmt=markers[j % len(markers)] + ("-" if boundary == "walls" else "--"),
                        color=c, ms=4, capsize=2, mfc=c if boundary == "walls" else "white", label=f"{init}, {boundary}")
        ax.axhline(K_GAUSSIAN, color="k", ls="--", lw=0.8, label=f"k = {K_GAUSSIAN:g}: Gaussian start")
        ax.axhline(K_UNIFORM, color="k", ls=":", lw=0.8, label=f"k = {K_UNIFORM:g}: uniform start")
        ax.set_xscale("log")
        log_ticks(ax, "x")
        d0, d1 = float(t["depth_start"].iloc[0]), float(t["depth_end"].iloc[0])
        ax.set_title(f"window '{w}': ln(T0/T) from {d0:g} to {d1:g}", fontsize=8)
        ax.set_xlabel(f"n (series offset by ±{100 * ((1 + spread) ** ((len(groups) - 1) / 2) - 1):.0f}%)")
    axes[0, 0].set_ylabel("k (slope of 2γ against 1 − α²)")
    handles, labels = axes[0, -1].get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: labels[i].startswith("k ="))  # the series first, the theory lines last
    _outside_legend(axes[0, -1], [handles[i] for i in order], title="start, boundary\n(filled: walls, open: ring)", title_fontsize=7)
    fig.suptitle("k against n, by start, boundary and fit window; the theory lines: the initial cooling rate of each start", fontsize=8)
    save(fig, outputs)


def chaos(rates, preds, onsets, outputs):
    """-d ln T/d tau measured, as a collision average, and predicted from the distribution.

    The measured rate and the collision average agree to within the line
    width (energy is lost in collisions only), so the average is drawn as
    open markers on the measured line, and a lower panel shows their
    difference at the measured rate's tau.
    """
    from matplotlib.lines import Line2D

    alphas = sorted(rates["alpha"].unique())
    fig, axes = figure(2, len(alphas), figsize=(4.0 * len(alphas) + 2.4, 4.4), squeeze=False, layout="constrained",
                       sharex="col", gridspec_kw={"height_ratios": (2.4, 1)})
    for ax, low, a in zip(axes[0], axes[1], alphas):
        r = rates[rates["alpha"] == a].sort_values("tau")
        p = preds[preds["alpha"] == a]
        c = 1 - a * a
        ax.plot(r["tau"], r["measured"] / c, color="k", lw=1.2, zorder=2)
        # every k-th interval: one marker per few points of the line keeps both visible
        every = max(1, len(r) // 45)
        ax.plot(r["tau_mid"].values[::every], (r["collision_average"] / c).values[::every], "o", color="tab:orange", mfc="none",
                ms=3.2, mew=0.9, zorder=3)
        if len(p):
            ax.plot(p["tau"], p["prediction"] / c, "s", color="tab:blue", ms=2.4, zorder=4)
        for x in onsets.get(a, []):
            for panel in (ax, low):
                panel.axvline(x, color="tab:red", lw=0.8, alpha=0.6)
        ax.axhline(K_UNIFORM, color="0.4", ls=":", lw=0.9)
        ax.set_ylabel("cooling rate / (1 − α²)")
        ax.set_title(f"α = {a:g}")
        tm = r["tau_mid"].values
        ok = np.isfinite(r["measured"].values) & (r["tau"].values > tm.min()) & (r["tau"].values < tm.max())
        ok[np.flatnonzero(ok)[-1:]] = False  # the last interval of a run that ended inside it is partial
        at = np.interp(r["tau"].values[ok], r["tau_mid"].values, r["collision_average"].values)
        low.plot(r["tau"].values[ok], (at - r["measured"].values[ok]) / c, color="tab:orange", lw=1.0)
        low.axhline(0.0, color="k", lw=0.6)
        low.set_xlabel("τ")
        low.set_ylabel("average − measured")
    handles = [
        Line2D([], [], color="k", lw=1.2, label="measured: −d ln T/dτ"),
        Line2D([], [], ls="none", marker="o", color="tab:orange", mfc="none", ms=3.2, mew=0.9, label="collision average: R = ⟨g²⟩/(4T)"),
        Line2D([], [], ls="none", marker="s", color="tab:blue", ms=2.4,
               label="molecular chaos, from the\nmeasured distribution: ⟨|g|³⟩/(4T⟨|g|⟩)"),
        Line2D([], [], color="0.4", ls=":", lw=0.9, label=f"{K_UNIFORM:g}: the uniform start's\nrate (kinetic theory)"),
    ]
    if any(len(v) for v in onsets.values()):
        handles.append(Line2D([], [], color="tab:red", lw=0.8, alpha=0.6, label="collapse onset (a run)"))
    _outside_legend(axes[0, -1], handles)
    _outside_legend(axes[1, -1], [Line2D([], [], color="tab:orange", lw=1.0, label="collision average −\nmeasured, / (1 − α²)")])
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
    ``centre_over_peak_se``: the standard error over seeds).  P(0)/max P of a
    histogram is below 1 from counting noise alone (the largest of many noisy
    bins is above their mean): a band shows the range a single flat top of as
    many grains gives (:func:`flat_top_noise`), so values in it say nothing of
    two peaks.
    """
    fig, (left, mid, right) = figure(1, 3, figsize=(12.0, 3.5), layout="constrained")
    alphas = sorted(table["alpha"].unique())
    cols = colours(len(alphas))
    # every alpha starts from the same state: its points at depth 0 coincide, so the series are offset sideways
    top = float(table["depth"].max()) if len(table) else 1.0
    shifts = np.linspace(-0.012, 0.012, len(alphas)) * top if len(alphas) > 1 else [0.0]
    for a, c, dx in zip(alphas, cols, shifts):
        s = table[table["alpha"] == a].sort_values("depth")
        for ax, col in ((left, "kurtosis"), (mid, "centre_over_peak")):
            err = s[col + "_se"] if col + "_se" in s else None
            ax.errorbar(s["depth"] + dx, s[col], yerr=err, fmt="o-", color=c, ms=3, capsize=2, label=f"α = {a:g}")
    left.axhline(KURTOSIS_UNIFORM, color="k", ls=":", lw=0.8)
    left.axhline(KURTOSIS_GAUSSIAN, color="k", ls="--", lw=0.8)
    offset = f"\n(series offset by ±{abs(shifts[0]):.2g})" if len(alphas) > 1 else ""
    left.set_xlabel("cooling depth ln(T0/T)" + offset)
    left.set_ylabel("kurtosis <c⁴>/<c²>²")
    left.set_title(f"dotted: uniform {KURTOSIS_UNIFORM:g}; dashed: Gaussian {KURTOSIS_GAUSSIAN:g}", fontsize=8)
    mid.axhline(1.0, color="k", lw=0.6)
    band = flat_top_noise(distributions)
    if band is not None:
        mid.axhspan(*band, color="0.8", lw=0, zorder=0)
    mid.set_xlabel("cooling depth ln(T0/T)" + offset)
    mid.set_ylabel("P(0) / max P  (below grey: two peaks)")
    mid.set_title("bimodality (grey: histogram noise)", fontsize=8)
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
    handles, _ = left.get_legend_handles_labels()
    if band is not None:
        import matplotlib.patches as mpatches

        handles.append(mpatches.Patch(color="0.8", lw=0, label=f"grey: histogram noise, 95% of what one flat top\n"
                                                               f"of {int(distributions['grains'].min()):,} grains gives (no second peak)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(alphas) + (band is not None), frameon=False, fontsize=7)
    _outside_legend(right)
    fig.suptitle("The velocity distribution's shape at equal cooling depths, for several α", fontsize=8)
    save(fig, outputs)
