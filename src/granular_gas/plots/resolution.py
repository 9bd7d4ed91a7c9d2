"""Resolution inside clusters against the regularisation parameter."""

from __future__ import annotations

import numpy as np

from .style import figure, save


def resolution(table, outputs):
    """Zero-time fraction, smallest gap and collisions per unit time against t_c (TC) and delta (cutoff)."""
    fig, axes = figure(1, 3, figsize=(10.5, 3.3), layout="constrained")
    # the cutoff's markers hollow and larger: where both models give one value (e.g. no zero-time collisions) both show
    for model, mk, label, style in (("tc", "o-", "TC model: t_c", {"ms": 4}),
                                    ("cutoff", "s--", "velocity cutoff: δ", {"ms": 6.5, "mfc": "none", "mew": 1.1})):
        g = table[table["model"] == model].groupby("parameter")
        x = np.array(sorted(table[table["model"] == model]["parameter"].unique()))
        if not x.size:
            continue
        z = g["zero_time_fraction"].max().reindex(x).values
        axes[0].loglog(x, np.maximum(z, 1e-7), mk, label=label, **style)
        axes[1].loglog(x, g["min_gap_rel"].min().reindex(x).values, mk, label=label, **style)
        axes[2].loglog(x, g["collisions_per_t"].mean().reindex(x).values, mk, label=label, **style)
    axes[0].axhline(1e-3, color="tab:red", lw=0.8, ls=":", label="0.1% (target)")
    axes[0].set_ylabel("zero-time collisions (fraction; 1e-7: none)")
    axes[1].axhline(np.finfo(float).eps, color="0.4", lw=0.8, ls=":", label="machine ε")
    axes[1].set_ylabel("smallest gap / (L/n)")
    axes[2].set_ylabel("collisions per unit physical time")
    for ax in axes:
        ax.set_xlabel("t_c or δ")
        ax.legend(fontsize=6.5, loc="best")
    n, length = int(table["n"].iloc[0]), float(table["length"].iloc[0])
    fig.suptitle(f"Resolution inside clusters: n = {n}, L = {length:g}, walls, to τ = {float(table['final_tau'].max()):g} (worst seed)", fontsize=8)
    save(fig, outputs)
