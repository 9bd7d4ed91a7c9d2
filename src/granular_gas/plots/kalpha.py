"""Figure 5 as the data ask for it: k_alpha = 2 gamma/(1 - alpha^2) against n, per alpha."""

from __future__ import annotations

import numpy as np

from ..theory import K_GAUSSIAN, K_UNIFORM
from .style import colours, figure, save


def k_alpha_vs_n(fits, growth, old, outputs, style=None):
    """k_alpha(n) ± calibrated se per alpha, its fitted trend in log10 n, and the
    paper's single k (slope through the origin) as a labelled comparison."""
    fig, ax = figure(figsize=(5.6, 3.8))
    alphas = sorted(fits["alpha"].unique())
    cols = colours(len(alphas), (style or {}).get("cmap", "viridis"))
    ns = np.sort(fits["n"].unique())
    # offset the alphas a little in n so that their error bars do not hide each other
    spread = np.linspace(-0.04, 0.04, len(alphas)) if len(alphas) > 1 else [0.0]
    per_alpha = growth[growth["alpha"].astype(str) != "pooled"] if len(growth) else growth
    for a, col, d in zip(alphas, cols, spread):
        g = fits[fits["alpha"] == a].sort_values("n")
        ax.errorbar(g["n"] * 10**d, g["k_alpha"], yerr=g["k_alpha_se"], fmt="o", ms=3.5, color=col, capsize=2, lw=1, label=f"α = {a:g}")
        row = per_alpha[per_alpha["alpha"].astype(float) == a] if len(per_alpha) else per_alpha
        if len(row):
            r = row.iloc[0]
            x = np.log10(ns)
            ax.plot(ns * 10**d, r["k_at_n_min"] + r["slope"] * (x - x.min()), color=col, lw=0.8)
    ax.errorbar(old["n"], old["k"], yerr=old["k_se"], fmt="s--", color="0.55", ms=3, capsize=2, lw=0.8,
                label="the paper's k: slope through\nthe origin (for comparison)")
    ax.axhline(K_GAUSSIAN, color="k", ls="--", lw=0.8)
    ax.axhline(K_UNIFORM, color="k", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("n (grains)")
    ax.set_ylabel("k_α = 2γ / (1 − α²)")
    pooled = growth[growth["alpha"].astype(str) == "pooled"] if len(growth) else growth
    title = "Figure 5: k_α against n (± calibrated se; lines: weighted fit in log₁₀ n)"
    if len(pooled):
        p = pooled.iloc[0]
        title += f"\npooled slope dk_α/dlog₁₀n = {p['slope']:+.4f} [95%: {p['ci95_low']:+.4f}, {p['ci95_high']:+.4f}]"
    ax.set_title(title + f"; dashed: k = {K_GAUSSIAN:g}, dotted: {K_UNIFORM:g}", fontsize=8)
    lo = float(np.nanmin(np.concatenate([(fits["k_alpha"] - 2 * fits["k_alpha_se"]).values, (old["k"] - 2 * old["k_se"]).values])))
    ax.set_ylim(min(lo, K_UNIFORM) - 0.01, K_GAUSSIAN + 0.01)
    ax.legend(fontsize=6.5, loc="center left", bbox_to_anchor=(1.01, 0.5))
    save(fig, outputs)
