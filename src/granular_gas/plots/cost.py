"""Error against cost: the statistical error of 2 gamma against collisions, with 1/sqrt(cost) and the systematic floor."""

from __future__ import annotations

import numpy as np

from .style import colours, figure, save


def error_vs_cost(gamma, outputs):
    """One panel per start: the relative se of 2 gamma against the collisions of
    the S seeds a point uses (S: the ladder's seeds per point), from the
    variance model fitted to the ladder's own seeds (lines) and from the S seeds' own scatter
    (dots), with cost^(-1/2) and the systematic deviation from the initial
    kinetic theory.  The y axis spans the systematic line as well; the legend
    sits below the panels."""
    from matplotlib.lines import Line2D

    starts = list(dict.fromkeys(gamma["start"]))
    fig, axes = figure(1, len(starts), figsize=(4.6 * len(starts), 4.1), sharey=True, squeeze=False, layout="constrained")
    ns = sorted(gamma["n"].unique())
    cols = dict(zip(ns, colours(len(ns))))
    seeds = ", ".join(str(int(s)) for s in sorted(gamma["seeds"].unique()))
    values = [gamma["expected_relative_se"].values, (gamma["two_gamma_se_sample"] / gamma["two_gamma"]).values, gamma["full_relative_deviation"].values]
    allv = np.concatenate([v[np.isfinite(v) & (v > 0)] for v in values])
    for ax, start in zip(axes[0], starts):
        g = gamma[gamma["start"] == start]
        for n in sorted(g["n"].unique()):
            s = g[g["n"] == n].sort_values("seeds")
            ax.loglog(s["cost_collisions"], s["expected_relative_se"], "-", color=cols[n], lw=1.2)
            ax.loglog(s["cost_collisions"], s["two_gamma_se_sample"] / s["two_gamma"], "o", color=cols[n], ms=3)
        x = np.geomspace(g["cost_collisions"].min(), g["cost_collisions"].max(), 20)
        # every line is se ∝ cost^(-1/2) once n is fixed; the reference passes through the cheapest point
        i = g["cost_collisions"].idxmin()
        ax.loglog(x, g.loc[i, "expected_relative_se"] * np.sqrt(g.loc[i, "cost_collisions"] / x), ":", color="0.4", lw=0.9)
        floor = float(g["full_relative_deviation"].max())
        ax.axhline(floor, color="tab:red", lw=0.9, ls="--", label="systematic")
        ax.text(0.98, floor, f"systematic: {floor:.2g}", transform=ax.get_yaxis_transform(), ha="right", va="bottom",
                fontsize=7, color="tab:red")
        a = ", ".join(f"{x:g}" for x in sorted(g["alpha"].unique()))
        ax.set_title(f"{start} start, α = {a}", fontsize=8)
        ax.set_xlabel("cost: grain-grain collisions of the S seeds used")
    # room above the highest value (the systematic line and its label) and below the lowest
    axes[0, 0].set_ylim(float(allv.min()) / 1.3, float(allv.max()) * 1.6)
    axes[0, 0].set_ylabel("relative error of 2γ")
    handles = [Line2D([], [], color=cols[n], lw=1.2, marker="o", ms=3, label=f"n = {n:,}") for n in ns]
    handles += [
        Line2D([], [], color="0.3", lw=1.2, label="line: variance model of the ladder's seeds"),
        Line2D([], [], color="0.3", ls="none", marker="o", ms=3, label="dot: sample se of the S seeds"),
        Line2D([], [], color="0.4", ls=":", lw=0.9, label="∝ cost^(−1/2)"),
        Line2D([], [], color="tab:red", ls="--", lw=0.9, label="|2γ / theory − 1| (systematic)"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, frameon=False, fontsize=7)
    fig.suptitle(f"Relative error of 2γ against cost; S = {seeds} seeds per point.  Where a line meets the dashed one, "
                 "more seeds stop helping", fontsize=8)
    save(fig, outputs)
