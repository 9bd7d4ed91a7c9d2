"""The late-time regime against the sticky gas: one figure of five panels."""

from __future__ import annotations

import math

import numpy as np

from ..theory import BETA_STICKY
from .style import colours, figure, save

LEGEND = 8  # pt: the figure is printed at about half a page's width per panel


def _label(row):
    return "sticky gas" if row["gas"] == "sticky" else f"α = {row['alpha']:g} ({row['regularization']} {row['value']:g})"


def _pm(x, e, digits=3):
    """x ± e with at least ``digits`` decimals, more where the se needs them for its first two digits (at most 6)."""
    if not math.isfinite(e):
        return f"{x:.{digits}f}"
    if e > 0:
        digits = min(6, max(digits, 1 - math.floor(math.log10(e))))
    return f"{x:.{digits}f} ± {e:.{digits}f}"


def late_regime(exponents, curves, clusters, profile, outputs):
    """(a) the local exponent beta(t) = -d ln T/d ln t with its band over seeds, for every
    alpha and the sticky gas; (b) T t^(2/3); (c) the cluster mass (one estimator for both
    gases); (d, e) the final velocity profile of one seed against position and grain
    index, over a window of its grains where the table keeps only part of them."""
    import matplotlib.pyplot as plt

    from .style import RC

    with plt.rc_context(RC):
        fig = plt.figure(figsize=(10.0, 13.0), layout="constrained")
        grid = fig.add_gridspec(3, 2, height_ratios=(1.1, 1, 1))
        local = fig.add_subplot(grid[0, :])
        comp = fig.add_subplot(grid[1, 0])
        mass = fig.add_subplot(grid[1, 1])
        vx = fig.add_subplot(grid[2, 0])
        vi = fig.add_subplot(grid[2, 1])
    base = exponents[exponents["gas"] == "inelastic"].iloc[0]
    keys = list(dict.fromkeys(zip(exponents["gas"], exponents["regularization"], exponents["value"].fillna(-1), exponents["alpha"].fillna(-1),
                                  exponents["n"])))
    inel = [k for k in keys if k[0] == "inelastic"]
    cols = dict(zip(inel, colours(len(inel))))
    width = float(curves["local_decades"].iloc[0]) if "local_decades" in curves else math.nan
    for k in keys:
        gas, model, value, alpha, n = k
        sel = lambda t: ((t["gas"] == gas) & (t["regularization"] == model) & (t["value"].fillna(-1) == value)  # noqa: E731
                         & (t["alpha"].fillna(-1) == alpha) & (t["n"] == n))
        row = exponents[sel(exponents)].iloc[0]
        own = gas == "inelastic" and model == base["regularization"] and value == base["value"]
        c = "k" if gas == "sticky" else cols[k]
        ls = "-" if gas == "sticky" or own else "--"
        cu = curves[sel(curves)]
        tag = f", n = {int(n):,}" if exponents["n"].nunique() > 1 else ""
        label = f"{_label(row)}{tag}: β = {_pm(row['beta'], row['beta_se'])} ({int(row['seeds'])} seeds)"
        if "beta_local" in cu:
            b, e = cu["beta_local"].values, cu["beta_local_se"].values
            local.semilogx(cu["t_omega0"], b, color=c, ls=ls, lw=1.4 if gas == "sticky" else 1.1, label=label)
            local.fill_between(cu["t_omega0"], b - e, b + e, color=c, alpha=0.2, lw=0)
        comp.loglog(cu["t_omega0"], cu["compensated"], color=c, ls=ls, lw=1.4 if gas == "sticky" else 1.0)
        if gas == "inelastic" and own:
            comp.loglog(cu["t_omega0"], cu["haff_rel"] * cu["t_omega0"] ** BETA_STICKY, color=c, ls=":", lw=0.8)
        cl = clusters[sel(clusters)]
        if len(cl):
            g = cl.groupby("t_omega0")["mass"].mean()
            z = f"z = {_pm(row['mass_exponent'], row['mass_exponent_se'], 2)}"
            if gas == "sticky":
                mass.loglog(g.index, g.values, color=c, lw=1.4, label=f"sticky gas: {z}")
            else:
                # hollow rings, larger for the earlier alphas: where two alphas' masses agree both stay seen
                ring = 3.0 + 1.6 * (len(inel) - 1 - inel.index(k))
                mass.loglog(cl["t_omega0"], cl["mass"], "o" if own else "x", color=c, ms=ring, mfc="none", mew=0.8, ls="none", alpha=0.7,
                            label=f"{_label(row)}: {z}")
        if np.isfinite(row["t_from"]):
            for ax in (local, comp, mass):  # z is fitted over the same window as beta
                ax.axvspan(row["t_from"], row["t_to"], color="0.85", alpha=0.12, lw=0)
    local.axhline(BETA_STICKY, color="0.4", ls=":", lw=1.0, label="β = 2/3 (Ben-Naim et al.)")
    local.set_xlabel("t ω0 (initial collision times)")
    local.set_ylabel("local β(t) = −d ln T / d ln t")
    local.set_title(f"the local exponent: slope over a sliding {width:g}-decade window, mean ± se over seeds (bands); "
                    "shaded: the fit window of β", fontsize=9)
    finite = curves["beta_local"][np.isfinite(curves["beta_local"])] if "beta_local" in curves else []
    if len(finite):
        local.set_ylim(max(-0.1, float(finite.min()) - 0.05), min(2.5, float(finite.max()) + 0.05))
    local.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=LEGEND, ncol=2, frameon=False)
    comp.set_xlabel("t ω0")
    comp.set_ylabel("(T/T0) (t ω0)^(2/3)")
    comp.set_title("T t^(2/3): flat where β = 2/3 (dotted: Haff)", fontsize=9)
    comp.set_ylim(bottom=max(1e-2, float(np.nanmin(curves["compensated"])) * 0.8))
    below = dict(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=LEGEND, ncol=1, frameon=False)
    s = np.geomspace(max(1.0, float(clusters["t_omega0"].min())), float(clusters["t_omega0"].max()), 20)
    mass.loglog(s, s ** BETA_STICKY, color="0.5", ls=":", lw=0.8, label="t^(2/3)")
    mass.set_xlabel("t ω0")
    mass.set_ylabel("cluster mass (grains)")
    mass.set_title("grains moving together (2 × the lag where the velocity\ncorrelation falls to 1/2), both gases; z: fit of mass ~ t^z\n"
                   "over the shaded window (as β's)", fontsize=9)
    mass.legend(**below)
    # one n only (the smallest): the profiles of several n would not share an axis
    profile = profile[profile["n"] == profile["n"].min()] if len(profile) else profile
    groups = list(dict.fromkeys(zip(profile["regularization"], profile["value"], profile["alpha"])))
    pc = colours(len(groups))
    shown = total = None
    for k, (g, c) in enumerate(zip(groups, pc)):
        p = profile[(profile["regularization"] == g[0]) & (profile["value"] == g[1]) & (profile["alpha"] == g[2])]
        shown, total = len(p), int(p["grains_total"].iloc[0]) if "grains_total" in p else len(p)
        off = 3.0 * k
        lab = f"α = {g[2]:g} ({g[0]} {g[1]:g}), t ω0 = {p['t_omega0'].iloc[0]:.3g}" + (f", offset {off:g}" if k else "")
        vx.plot(p["x"], p["v_scaled"] + off, ".", color=c, ms=1.0, label=lab)
        vi.plot(p["grain"], p["v_scaled"] + off, "-", color=c, lw=0.6, label=lab)
    window = f"\n(a window: grains 0–{shown - 1:,} of {total:,} shown)" if shown is not None and shown < total else ""
    vx.set_xlabel("position x (mean gap 1)" + window)
    vi.set_xlabel("grain index" + window)
    for ax in (vx, vi):
        ax.set_ylabel("v / √T at t_end")
    under = {**below, "bbox_to_anchor": (0.5, -0.24 if window else -0.14)}  # below a two-line axis label
    vx.legend(**under, markerscale=5)
    vi.legend(**under)
    vx.set_title("velocity profile at t_end, one seed:\na sawtooth (ramps ending in shocks)", fontsize=9)
    vi.set_title("the same against grain index:\nclusters are plateaus", fontsize=9)
    fig.suptitle("The late-time regime of the 1D inelastic gas against ballistic aggregation (Ben-Naim et al. 1999)", fontsize=10)
    save(fig, outputs)
