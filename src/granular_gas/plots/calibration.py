"""The error-calibration figure: quoted se over replicate scatter, per published point."""

from __future__ import annotations

import numpy as np

from .style import figure, save


def calibration(table, accepted, outputs):
    """One row per calibration point: quoted se / replicate scatter ± its sampling
    error (filled), the same from the model refitted without that point (open),
    and each replicate's own-seed se (grey crosses, for comparison); the band is
    the accepted range, the line a perfect calibration."""
    t = table.sort_values(["n", "alpha"]).reset_index(drop=True)
    y = np.arange(len(t))
    fig, ax = figure(figsize=(6.4, 0.3 * len(t) + 1.5))
    ax.axvspan(*accepted, color="tab:green", alpha=0.12, lw=0, label=f"accepted {accepted[0]:g}–{accepted[1]:g}")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.errorbar(t["ratio"], y, xerr=t["ratio_se"], fmt="o", ms=4, color="tab:blue", capsize=2, lw=0.8,
                label="quoted se (calibrated model)")
    ax.plot(t["ratio_loo"], y + 0.2, "o", ms=4, mfc="none", color="tab:blue", label="model fitted without this point")
    ax.plot(t["ratio_own_seeds"], y - 0.2, "x", ms=4, color="0.5", label="each replicate's own-seed se")
    ax.set_yticks(y, [f"n = {int(r.n):,}, α = {r.alpha:g} ({int(r.seeds)} seeds)" for r in t.itertuples()], fontsize=7)
    ax.set_ylim(len(t) - 0.5, -0.5)
    ax.set_xlabel("se / sd of 2γ over independent replicates")
    # "replicates": the full windows a ratio is taken over; every replicate run beside, where the table has it
    runs = t["replicates_all_windows"] if "replicates_all_windows" in t else t["replicates"]
    R = int(runs.max()) if len(t) else 0
    cut = int((runs - t["replicates"]).sum()) if len(t) else 0
    title = f"Error calibration at the published points: {R} replicates each"
    if cut:
        title += f" ({cut} cut-short windows left out)"
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1))
    # the range of the points, the accepted band and 1 (a fixed 0.5-1.5 left 40% of it empty)
    values = np.concatenate([t["ratio"] + t["ratio_se"], t["ratio"] - t["ratio_se"], t["ratio_loo"], t["ratio_own_seeds"], list(accepted), [1.0]])
    lo, hi = float(np.nanmin(values)), float(np.nanmax(values))
    pad = 0.08 * (hi - lo)
    ax.set_xlim(lo - pad, hi + pad)
    save(fig, outputs)
