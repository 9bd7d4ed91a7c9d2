"""The paper's figures 2-7, from the workflow's intermediate results."""

from __future__ import annotations

import math

import numpy as np

from ..theory import K_GAUSSIAN, K_UNIFORM
from .style import colours, figure, save


def _alpha_label(a):
    return f"α = {a:g}"


def temperature(curves, onsets, fits, outputs, log=False, style=None):
    """Figures 2 (T/T0 against tau) and 3 (ln T against tau, with the Haff fits).

    ``curves``: the haff study's temperature curves (one n, every alpha);
    bands are the seed-to-seed standard deviation; a cross marks each run's
    collapse onset.
    """
    alphas = sorted(curves["alpha"].unique())
    fig, ax = figure(figsize=(5.2, 3.6))
    cols = colours(len(alphas), (style or {}).get("cmap", "viridis"))
    n = int(curves["n"].iloc[0])
    for a, col in zip(alphas, cols):
        c = curves[curves["alpha"] == a]
        tau = c["tau"].values
        if log:
            y, sd = c["ln_T_rel_mean"].values, c["ln_T_sd"].values
        else:
            y, sd = c["T_rel_mean"].values, c["T_rel_sd"].values
        ax.plot(tau, y, color=col, lw=1.3, label=_alpha_label(a))
        ax.fill_between(tau, y - sd, y + sd, color=col, alpha=0.25, lw=0)
        o = onsets[(onsets["alpha"] == a) & (onsets["n"] == n)]["collapse_tau"].values
        if o.size:
            ax.plot(o, np.interp(o, tau, y), "x", color=col, ms=5, mew=1.2)
        if log:
            ax.plot(tau, -(1 - a * a) * tau, ls=":", color=col, lw=0.9)
            if fits is not None:
                row = fits[(fits["alpha"] == a) & (fits["n"] == n)]
                if len(row) and np.isfinite(row["two_gamma"].iloc[0]):
                    r = row.iloc[0]
                    t = np.linspace(r["window_tau_start"], r["window_tau_end"], 20)
                    ax.plot(t, -r["two_gamma"] * t, color="k", lw=2.2, alpha=0.45, solid_capstyle="butt")
    seeds = int(curves["seeds"].iloc[0])
    if log:
        lo = float(curves["ln_T_rel_mean"].min())
        ax.set_ylim(max(lo * 1.05, -12), 0.3)
        ax.set_ylabel("ln (T / T0)")
        ax.set_title(f"Figure 3: ln T(τ); n = {n}, L = n, {seeds} seeds. dotted: Haff with k = 1; grey: fit window")
    else:
        ax.set_ylabel("T / T0")
        ax.set_ylim(0, 1.02)
        ax.set_title(f"Figure 2: T(τ), lin-lin; n = {n}, L = n, {seeds} seeds (band: ±1 sd)")
    ax.set_xlabel("τ = 2N/n (collisions per grain)")
    ax.set_xlim(0, float(curves["tau"].max()))
    ax.legend(ncol=2, title="× collapse onset")
    save(fig, outputs)


def haff_fit(fits, ktab, outputs, style=None):
    """Figure 4: 2 gamma against alpha^2, one line per n, with the k regressions."""
    fig, ax = figure(figsize=(5.2, 3.8))
    ns = sorted(fits["n"].unique())
    cols = colours(len(ns), (style or {}).get("cmap", "viridis"))
    a2 = np.linspace(0, 1, 50)
    for n, col in zip(ns, cols):
        g = fits[fits["n"] == n]
        kr = ktab[ktab["n"] == n].iloc[0]
        ax.errorbar(g["alpha"] ** 2, g["two_gamma"], yerr=g["two_gamma_se"], fmt="o", ms=3.5, color=col, capsize=2,
                    label=f"n = {n:,}: k = {kr['k']:.4f} ± {kr['k_se']:.4f}")
        ax.plot(a2, kr["k"] * (1 - a2), color=col, lw=0.8)
    ax.plot(a2, K_GAUSSIAN * (1 - a2), "k--", lw=1, label=f"Haff, k = {K_GAUSSIAN:g}: 2γ = 1 − α²")
    ax.plot(a2, K_UNIFORM * (1 - a2), "k:", lw=1, label=f"molecular chaos, uniform start: k = {K_UNIFORM:g}")
    ax.set_xlabel("α²")
    ax.set_ylabel("2γ  (fitted: ln T = ln T0 − 2γτ)")
    lo = float((fits["alpha"] ** 2).min())
    ax.set_xlim(max(0, lo - 0.05), 1.0)
    ax.set_ylim(0, None)
    d0, d1 = float(fits["depth_start"].iloc[0]), float(fits["depth_end"].iloc[0])
    ax.set_title(f"Figure 4: Haff cooling rate; window: ln(T0/T) from {d0:g} to {d1:g}, before any collapse")
    ax.legend(fontsize=6.5)
    save(fig, outputs)


def k_vs_n(ktab, outputs, style=None):
    """Figure 5: k against n with error bars and the kinetic-theory lines."""
    fig, ax = figure(figsize=(5.2, 3.4))
    ax.errorbar(ktab["n"], ktab["k"], yerr=ktab["k_se"], fmt="o-", color=colours(1)[0], ms=4, capsize=3, label="this work (fit of 2γ vs 1 − α²)")
    ax.axhline(K_GAUSSIAN, color="k", ls="--", lw=1, label=f"Haff / Gaussian start: k = {K_GAUSSIAN:g}")
    ax.axhline(K_UNIFORM, color="k", ls=":", lw=1, label=f"molecular chaos, uniform start: k = {K_UNIFORM:g}")
    ax.set_xscale("log")
    ax.set_xlabel("n (grains)")
    ax.set_ylabel("k")
    lo = min(0.85, float((ktab["k"] - 3 * ktab["k_se"]).min()))
    hi = max(1.02, float((ktab["k"] + 3 * ktab["k_se"]).max()))
    ax.set_ylim(lo, hi)
    ax.set_title("Figure 5: slope k of 2γ against 1 − α², against n")
    ax.legend()
    save(fig, outputs)


def clusters(snapshot, table, run, outputs, regularization_note, style=None):
    """Figure 6: gaps (top) and velocities (bottom) of every grain, clusters shaded."""
    fig, (top, bottom) = figure(2, 1, figsize=(6.4, 4.6), sharex=True)
    x = snapshot["x"].values
    v = snapshot["v"].values
    gap = snapshot["gap_right"].values[:-1]  # the last grain has no right neighbour
    n = x.size
    idx = np.arange(n)
    mean_gap = float(run["length"]) / n
    rel = gap / mean_gap
    floor = 1e-12  # gaps inside a cluster can be as small as round-off; show them at a floor
    below = rel < floor
    top.semilogy(idx[:-1][~below] + 0.5, rel[~below], ".", ms=1.6, color="0.2")
    if below.any():
        top.semilogy(idx[:-1][below] + 0.5, np.full(below.sum(), floor), "v", ms=2.5, color="tab:red", label=f"gap < {floor:g} L/n ({below.sum()})")
        top.legend(loc="lower right")
    top.set_ylim(floor / 3, max(10.0, float(np.nanmax(rel)) * 3))
    top.set_ylabel("gap / (L/n)")
    bottom.plot(idx, v / math.sqrt(np.mean(v**2)), ".", ms=1.6, color="0.2")
    bottom.axhline(0, color="k", lw=0.5)
    bottom.set_ylabel("v / √T")
    bottom.set_xlabel("grain index")
    for _, row in table.iterrows():
        for ax in (top, bottom):
            ax.axvspan(row["first_grain"], row["last_grain"], color="tab:orange", alpha=0.25, lw=0)
    tau = float(snapshot["tau"].iloc[0])
    top.set_title(
        f"Figure 6: snapshot at τ = {tau:g}; n = {n}, L = {float(run['length']):g}, α = {float(run['alpha']):g}; "
        f"{len(table)} clusters shaded\n{regularization_note}",
        fontsize=8,
    )
    save(fig, outputs)


def velocity_distributions(distributions, run, outputs, regularization_note, style=None):
    """Figure 7: distributions of v/sqrt(T) at several tau, with a Gaussian of the same variance."""
    taus = sorted(distributions["tau"].unique())
    k = len(taus)
    cols = 4 if k > 6 else max(k, 1)
    rows = int(math.ceil(k / cols))
    fig, axes = figure(rows, cols, figsize=(1.9 * cols + 0.6, 1.7 * rows + 1.0), sharex=True, sharey=True, squeeze=False)
    first_seeds = int(distributions[distributions["tau"] == taus[0]]["seeds"].iloc[0]) if k else 0
    top = float(np.nanmax(distributions["density"].values)) if k else 1.0
    for i, ax in enumerate(axes.flat):
        if i >= k:
            ax.set_visible(False)
            continue
        d = distributions[distributions["tau"] == taus[i]]
        c = d["c"].values
        ax.step(c, d["density"].values, where="mid", color=colours(1)[0], lw=1.1)
        ax.plot(c, np.exp(-0.5 * c**2) / math.sqrt(2 * math.pi), "k--", lw=0.8)
        seeds = int(d["seeds"].iloc[0])
        ax.set_title(f"τ = {taus[i]:g}" + ("" if seeds == first_seeds else f" ({seeds} seeds)"))
        ax.set_ylim(0, max(0.75, top * 1.05))
    for ax in axes[-1]:
        ax.set_xlabel("v / √T")
    for ax in axes[:, 0]:
        ax.set_ylabel("P")
    height = 1.7 * rows + 1.0
    fig.suptitle(
        f"Figure 7: velocity distributions; α = {float(run['alpha']):g}, n = {int(run['n'])}, "
        f"L = {float(run['length']):g}; dashed: Gaussian of the same variance\n{regularization_note}",
        fontsize=8, y=1 - 0.05 / height, va="top",
    )
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.4 / height))
    save(fig, outputs)
