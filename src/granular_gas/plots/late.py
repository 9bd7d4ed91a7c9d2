"""The late-time regime against the sticky gas: one figure of four panels."""

from __future__ import annotations

import math

import numpy as np

from ..theory import BETA_STICKY
from .style import colours, figure, save


def _label(row):
    return "sticky gas" if row["gas"] == "sticky" else f"α = {row['alpha']:g} ({row['regularization']} {row['value']:g})"


def late_regime(exponents, curves, clusters, profile, outputs):
    """(a) T t^(2/3) against t omega0 for every alpha and the sticky gas, (b) the
    mean cluster mass, (c, d) the final velocity profile against position and grain index."""
    fig, axes = figure(2, 2, figsize=(9.5, 9.5))
    (comp, mass), (vx, vi) = axes
    base = exponents[exponents["gas"] == "inelastic"].iloc[0]
    keys = list(dict.fromkeys(zip(exponents["gas"], exponents["regularization"], exponents["value"].fillna(-1), exponents["alpha"].fillna(-1))))
    inel = [k for k in keys if k[0] == "inelastic"]
    cols = dict(zip(inel, colours(len(inel))))
    for k in keys:
        gas, model, value, alpha = k
        sel = lambda t: (t["gas"] == gas) & (t["regularization"] == model) & (t["value"].fillna(-1) == value) & (t["alpha"].fillna(-1) == alpha)  # noqa: E731
        row = exponents[sel(exponents)].iloc[0]
        own = gas == "inelastic" and model == base["regularization"] and value == base["value"]
        c = "k" if gas == "sticky" else cols[k]
        ls = "-" if gas == "sticky" or own else "--"
        cu = curves[sel(curves)]
        label = f"{_label(row)}: β = {row['beta']:.3f} ± {row['beta_se']:.3f}" if math.isfinite(row["beta_se"]) else f"{_label(row)}: β = {row['beta']:.3f}"
        comp.loglog(cu["t_omega0"], cu["compensated"], color=c, ls=ls, lw=1.4 if gas == "sticky" else 1.0, label=label)
        if gas == "inelastic" and own:
            comp.loglog(cu["t_omega0"], cu["haff_rel"] * cu["t_omega0"] ** BETA_STICKY, color=c, ls=":", lw=0.8)
        cl = clusters[sel(clusters)]
        if len(cl):
            if gas == "sticky":
                g = cl.groupby("t_omega0")["mass"].mean()
                mass.loglog(g.index, g.values, color=c, lw=1.4, label=f"sticky gas, n / clusters: z = {row['mass_exponent']:.2f}")
            else:
                mass.loglog(cl["t_omega0"], cl["mass"], "o" if own else "x", color=c, ms=3.5, ls="none",
                            label=f"{_label(row)}: z = {row['mass_exponent']:.2f}")
        if np.isfinite(row["t_from"]):
            comp.axvspan(row["t_from"], row["t_to"], color="0.85", alpha=0.15, lw=0)
    comp.set_xlabel("t ω0 (initial collision times)")
    comp.set_ylabel("(T/T0) (t ω0)^(2/3)")
    comp.set_title("T t^(2/3): flat in the sticky-gas regime (shaded: fit windows; dotted: Haff)", fontsize=8)
    comp.set_ylim(bottom=max(1e-2, float(np.nanmin(curves["compensated"])) * 0.8))
    below = dict(loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=6, ncol=2, frameon=False)
    comp.legend(**below)
    s = np.geomspace(max(1.0, float(clusters["t_omega0"].min())), float(clusters["t_omega0"].max()), 20)
    mass.loglog(s, s ** BETA_STICKY, color="0.5", ls=":", lw=0.8, label="t^(2/3)")
    mass.set_xlabel("t ω0")
    mass.set_ylabel("cluster mass (grains)")
    mass.set_title("sticky gas: n / clusters; inelastic: grains moving together\n(2 × the lag where the velocity correlation falls to 1/2); z: fit of mass ~ t^z", fontsize=8)
    mass.legend(**below)
    groups = list(dict.fromkeys(zip(profile["regularization"], profile["value"], profile["alpha"])))
    pc = colours(len(groups))
    for k, (g, c) in enumerate(zip(groups, pc)):
        p = profile[(profile["regularization"] == g[0]) & (profile["value"] == g[1]) & (profile["alpha"] == g[2])]
        off = 3.0 * k
        lab = f"α = {g[2]:g} ({g[0]} {g[1]:g}), t ω0 = {p['t_omega0'].iloc[0]:.3g}" + (f", offset {off:g}" if k else "")
        vx.plot(p["x"], p["v_scaled"] + off, ".", color=c, ms=1.0, label=lab)
        vi.plot(p["grain"], p["v_scaled"] + off, "-", color=c, lw=0.6, label=lab)
    vx.set_xlabel("position x (mean gap 1)")
    vi.set_xlabel("grain index")
    for ax in (vx, vi):
        ax.set_ylabel("v / √T at t_end")
    vx.legend(**{**below, "ncol": 1}, markerscale=5)
    vi.legend(**{**below, "ncol": 1})
    vx.set_title("velocity profile at t_end: a sawtooth (ramps ending in shocks)", fontsize=8)
    vi.set_title("the same against grain index: clusters are plateaus", fontsize=8)
    fig.suptitle("The late-time regime of the 1D inelastic gas against ballistic aggregation (Ben-Naim et al. 1999)", fontsize=9)
    fig.tight_layout()
    save(fig, outputs)
