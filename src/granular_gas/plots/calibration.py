"""The error-calibration figure: reported se over replicate scatter, per number."""

from __future__ import annotations

import numpy as np

from .style import colours, figure, save


def calibration(table, accepted, outputs):
    """One point per reported number (ratio ± its sampling error), grouped by kind;
    the band is the accepted range, the line a perfect calibration."""
    per = table[~table["quantity"].str.startswith("all ")].reset_index(drop=True)
    kinds = list(dict.fromkeys(per["kind"]))
    fig, ax = figure(figsize=(6.4, 0.22 * len(per) + 1.4))
    ax.axvspan(*accepted, color="tab:green", alpha=0.12, lw=0, label=f"accepted {accepted[0]:g}–{accepted[1]:g}")
    ax.axvline(1.0, color="k", lw=0.8)
    for kind, col in zip(kinds, colours(len(kinds), "tab10")):
        g = per[per["kind"] == kind]
        ax.errorbar(g["ratio"], g.index, xerr=g["ratio_se"], fmt="o", ms=3, color=col, capsize=2, lw=0.8, label=kind)
    ax.set_yticks(per.index, per["quantity"], fontsize=6)
    ax.set_ylim(len(per) - 0.5, -0.5)
    ax.set_xlabel("reported se / sd over replicates")
    R = int(per["R"].max()) if len(per) else 0
    ax.set_title(f"Error calibration: {R} independent replicate ensembles", fontsize=8)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set_xlim(0, max(2.0, float(np.nanmax(per["ratio"] + per["ratio_se"])) * 1.05))
    save(fig, outputs)
