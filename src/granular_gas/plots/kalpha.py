"""Figure 5 as the data ask for it: k_alpha = 2 gamma/(1 - alpha^2) against n, per alpha."""

from __future__ import annotations

import numpy as np

from ..theory import K_GAUSSIAN, K_UNIFORM
from .style import colours, figure, save

MARKERS = "os^Dv<>P"
# the trend lines of alphas whose k_alpha agree lie on one another: each its own dash pattern,
# and each later one thinner, so that coinciding lines show as nested stripes
DASHES = ["-", (0, (6, 2)), (0, (3, 1.5, 1, 1.5)), (0, (1.5, 1.5)), (0, (8, 2, 2, 2)), (0, (4, 1))]


def k_alpha_vs_n(fits, growth, old, outputs, style=None):
    """k_alpha(n) ± calibrated se per alpha, its fitted trend in log10 n, and the
    paper's single k (slope through the origin) as a labelled comparison.

    Each alpha has its own colour and marker (neighbouring alphas differ in
    both), and the series are offset sideways in n so that no error bar
    hides another.  The axis spans the points and the uniform start's k;
    Haff's k = 1 (a Gaussian start) is drawn only if it falls inside.
    """
    fig, ax = figure(figsize=(5.9, 3.8))
    alphas = sorted(fits["alpha"].unique())
    # more of the map than the default, and neighbouring alphas differ in marker and fill as well:
    # by colour alone the last two of six are hard to tell apart
    cols = colours(len(alphas), (style or {}).get("cmap", "viridis"), span=(0.0, 0.85))
    ns = np.sort(fits["n"].unique())
    # the alphas and then the paper's k side by side around each n, a tenth of a decade apart
    # at most (neighbouring n of the default run are half a decade apart)
    k = len(alphas) + 1
    width = min(0.3, 0.6 * float(np.min(np.diff(np.log10(ns))))) if len(ns) > 1 else 0.3
    shifts = np.linspace(-width / 2, width / 2, k) if k > 1 else np.zeros(1)
    per_alpha = growth[growth["alpha"].astype(str) != "pooled"] if len(growth) else growth
    for j, (a, col, d) in enumerate(zip(alphas, cols, shifts)):
        g = fits[fits["alpha"] == a].sort_values("n")
        # open markers hollow (not white-filled): an error bar shorter than the marker stays seen through it
        ax.errorbar(g["n"] * 10**d, g["k_alpha"], yerr=g["k_alpha_se"], fmt=MARKERS[j % len(MARKERS)], ms=3.8, color=col,
                    mfc=col if j % 2 == 0 else "none", capsize=2, lw=1, label=f"α = {a:g}")
        row = per_alpha[per_alpha["alpha"].astype(float) == a] if len(per_alpha) else per_alpha
        if len(row):
            r = row.iloc[0]
            x = np.log10(ns)
            ax.plot(ns * 10**d, r["k_at_n_min"] + r["slope"] * (x - x.min()), color=col, lw=1.6 * 0.85**j,
                    ls=DASHES[j % len(DASHES)])
    ax.errorbar(old["n"] * 10 ** shifts[-1], old["k"], yerr=old["k_se"], fmt="x--", color="0.4", ms=6, mew=1.4, capsize=2, lw=0.8,
                label="the paper's k: slope through\nthe origin (for comparison)")
    ax.axhline(K_UNIFORM, color="k", ls=":", lw=0.8, label=f"k = {K_UNIFORM:g}: uniform start's\ninitial rate")
    ax.set_xscale("log")
    ax.set_xlabel(f"n (grains; series offset sideways within ±{width / 2:.2g} decades)")
    ax.set_ylabel("k_α = 2γ / (1 − α²)")
    pooled = growth[growth["alpha"].astype(str) == "pooled"] if len(growth) else growth
    title = "Figure 5: k_α against n (± calibrated se; lines: weighted fit in log₁₀ n)"
    if len(pooled):
        p = pooled.iloc[0]
        title += f"\npooled slope dk_α/dlog₁₀n = {p['slope']:+.4f} [95%: {p['ci95_low']:+.4f}, {p['ci95_high']:+.4f}]"
    lows = np.concatenate([(fits["k_alpha"] - fits["k_alpha_se"]).values, (old["k"] - old["k_se"]).values, [K_UNIFORM]])
    highs = np.concatenate([(fits["k_alpha"] + fits["k_alpha_se"]).values, (old["k"] + old["k_se"]).values, [K_UNIFORM]])
    lo, hi = float(np.nanmin(lows)), float(np.nanmax(highs))
    pad = 0.08 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    if hi + pad >= K_GAUSSIAN:
        ax.axhline(K_GAUSSIAN, color="k", ls="--", lw=0.8, label=f"Haff, k = {K_GAUSSIAN:g}")
    else:
        title += f"; Haff's k = {K_GAUSSIAN:g} lies above"
    ax.set_title(title, fontsize=8)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: labels[i].startswith(("k =", "Haff")))  # results first, references last
    from matplotlib.lines import Line2D

    # the trend lines' patterns in the legend, beside each alpha's marker
    for i, (h, lab) in enumerate(zip(handles, labels)):
        if lab.startswith("α = "):
            j = alphas.index(float(lab[len("α = "):]))
            handles[i] = (h, Line2D([], [], color=cols[j], lw=1.6 * 0.85**j, ls=DASHES[j % len(DASHES)]))
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False,
              handlelength=3.2)
    save(fig, outputs)
