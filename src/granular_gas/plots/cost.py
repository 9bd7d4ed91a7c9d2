"""Error against cost: the statistical error of 2 gamma against collisions, with 1/sqrt(cost) and the systematic floor."""

from __future__ import annotations

import numpy as np

from .style import colours, figure, save


def error_vs_cost(gamma, outputs):
    starts = list(dict.fromkeys(gamma["start"]))
    fig, axes = figure(1, len(starts), figsize=(4.6 * len(starts), 3.6), sharey=True, squeeze=False)
    for ax, start in zip(axes[0], starts):
        g = gamma[gamma["start"] == start]
        ns = sorted(g["n"].unique())
        for n, c in zip(ns, colours(len(ns))):
            s = g[g["n"] == n].sort_values("seeds")
            ax.loglog(s["cost_collisions"], s["expected_relative_se"], "-", color=c, lw=1.2, label=f"n = {n:,}")
            ax.loglog(s["cost_collisions"], s["two_gamma_se_sample"] / s["two_gamma"], "o", color=c, ms=3)
        x = np.geomspace(g["cost_collisions"].min(), g["cost_collisions"].max(), 20)
        # every line is se ∝ cost^(-1/2) once n is fixed; the reference passes through the cheapest point
        i = g["cost_collisions"].idxmin()
        ax.loglog(x, g.loc[i, "expected_relative_se"] * np.sqrt(g.loc[i, "cost_collisions"] / x), ":", color="0.4", lw=0.9, label="∝ cost^(−1/2)")
        floor = float(g["full_relative_deviation"].max())
        ax.axhline(floor, color="tab:red", lw=0.9, ls="--", label=f"|2γ / theory − 1| = {floor:.2g} (systematic)")
        a = ", ".join(f"{x:g}" for x in sorted(g["alpha"].unique()))
        ax.set_title(f"{start} start, α = {a}", fontsize=8)
        ax.set_xlabel("cost: grain-grain collisions of the runs used")
        ax.legend(fontsize=6, loc="best")
    axes[0, 0].set_ylabel("relative error of 2γ")
    fig.suptitle("Relative error of 2γ against cost (lines: calibrated model, o: from the S seeds); where it meets the dashed line, more seeds stop helping", fontsize=8)
    fig.tight_layout()
    save(fig, outputs)
