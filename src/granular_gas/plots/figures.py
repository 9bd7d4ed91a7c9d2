"""The paper's figures 2-7, from the workflow's intermediate results."""

from __future__ import annotations

import math

import numpy as np

from ..theory import K_GAUSSIAN, K_UNIFORM
from .style import colours, figure, save


def _alpha_label(a):
    return f"α = {a:g}"


def _outside_legend(ax, handles=None, **kw):
    """A legend to the right of ``ax``, never over its data."""
    kw = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0, "frameon": False, **kw}
    return ax.legend(handles=handles, **kw) if handles is not None else ax.legend(**kw)


def temperature(curves, onsets, fits, outputs, log=False, style=None):
    """Figures 2 (T/T0 against tau) and 3 (ln T against tau in Haff times).

    ``curves``: the haff study's temperature curves (one n, every alpha);
    bands are the seed-to-seed standard deviation; a cross marks each run's
    collapse onset.

    A run cools over about 1/(1 - alpha^2) collisions per grain (one Haff
    time), so on a linear tau axis alpha = 0.6 ... 0.9 are squeezed into its
    first few per cent.  Figure 2 has a log tau axis, where every alpha gets
    the same width; its lower panel shows the seed-to-seed sd relative to the
    mean (on the T axis it is thinner than the line), drawn only where at
    least two seeds remain, dashed where some have stopped.  Figure 3 draws
    ln T against (1 - alpha^2) tau, Haff times: Haff's law is then one
    straight line for every alpha, ln T = -k (1 - alpha^2) tau, and the
    curves leave it where their gas stops cooling homogeneously.  Every
    alpha's fit window is the same band of cooling depth, shaded; a window
    cut short by a collapse ends in a bar on its curve.
    """
    from matplotlib.lines import Line2D

    alphas = sorted(curves["alpha"].unique())
    cols = colours(len(alphas), (style or {}).get("cmap", "viridis"))
    n = int(curves["n"].iloc[0])
    seeds = int(curves["seeds"].iloc[0])
    if log:
        fig, ax = figure(figsize=(6.4, 3.8))
        spread = None
    else:
        fig, (ax, spread) = figure(2, 1, figsize=(6.4, 4.6), sharex=True, gridspec_kw={"height_ratios": (3, 1.2)})
    fewer = False  # some seeds stopped before the end of a curve
    for a, col in zip(alphas, cols):
        c = curves[curves["alpha"] == a]
        tau = c["tau"].values
        count = c["count"].values if "count" in c else np.full(tau.size, seeds)
        haff_time = 1.0 / (1.0 - a * a)
        if log:
            y, sd = c["ln_T_rel_mean"].values, c["ln_T_sd"].values
            x = tau / haff_time
        else:
            y, sd = c["T_rel_mean"].values, c["T_rel_sd"].values
            keep = tau > 0  # log axis
            tau, y, sd, count = tau[keep], y[keep], sd[keep], count[keep]
            x = tau
        # the mean over every seed solid; where runs have stopped the mean is over those left
        # (it steps where one stops): dashed and faint, the band fainter
        full = count >= seeds
        ax.plot(x, np.where(full, y, np.nan), color=col, lw=1.3, label=_alpha_label(a), zorder=2)
        ax.fill_between(x, y - sd, y + sd, where=full, color=col, alpha=0.3, lw=0, zorder=1)
        if (~full).any():
            fewer = True
            part = ~full | np.r_[~full[1:], False]  # joined to the full part
            ax.plot(x, np.where(part, y, np.nan), color=col, lw=1.0, ls="--", alpha=0.6, zorder=2)
            ax.fill_between(x, y - sd, y + sd, where=part & (count >= 2), color=col, alpha=0.1, lw=0, zorder=1)
        o = onsets[(onsets["alpha"] == a) & (onsets["n"] == n)]["collapse_tau"].values
        if o.size:
            xo = o / haff_time if log else o
            ax.plot(xo, np.interp(xo, x, y), "x", color=col, ms=5, mew=1.2, zorder=4)
        if spread is not None:
            # an sd needs two seeds: none is drawn where one is left (it would read as 0 %)
            rel = np.where((y > 0) & (count >= 2), sd / np.where(y > 0, y, 1.0), np.nan)
            spread.plot(x, np.where(full, 100 * rel, np.nan), color=col, lw=1.1)
            if (~full & (count >= 2)).any():
                part = ~full | np.r_[~full[1:], False]  # joined to the full part
                spread.plot(x, np.where(part, 100 * rel, np.nan), color=col, lw=1.0, ls="--")
        if log and fits is not None:
            row = fits[(fits["alpha"] == a) & (fits["n"] == n)]
            if len(row) and np.isfinite(row["two_gamma"].iloc[0]) and "window_end_reason" in row and row["window_end_reason"].iloc[0] == "collapse":
                xe = float(row["window_tau_end"].iloc[0]) / haff_time
                ax.plot([xe], [np.interp(xe, x, y)], "|", color="k", ms=9, mew=1.4, zorder=4)
    handles, _ = ax.get_legend_handles_labels()
    if len(onsets[onsets["n"] == n]):
        handles.append(Line2D([], [], ls="none", marker="x", color="0.3", ms=5, mew=1.2, label="collapse onset (a run)"))
    if fewer:
        handles.append(Line2D([], [], color="0.3", lw=1.0, ls="--", alpha=0.6,
                              label="dashed: some seeds stopped,\nmean over those left" + ("" if log else "\n(lower panel: none\ndrawn below 2)")))
    if log:
        lo = float(curves["ln_T_rel_mean"].min())
        ax.set_ylim(max(lo * 1.05, -12), 0.3)
        right = float((curves["tau"] * (1 - curves["alpha"] ** 2)).max())
        ax.set_xlim(0, right)
        xs = np.array([0.0, right])
        ax.plot(xs, -K_GAUSSIAN * xs, ls=":", color="k", lw=0.9, zorder=3)
        ax.plot(xs, -K_UNIFORM * xs, ls="--", color="k", lw=0.8, zorder=3)
        handles.append(Line2D([], [], ls=":", color="k", lw=0.9, label=f"Haff, k = {K_GAUSSIAN:g}"))
        handles.append(Line2D([], [], ls="--", color="k", lw=0.8, label=f"k = {K_UNIFORM:g}: uniform start's\ninitial rate"))
        ax.set_ylabel("ln (T / T0)")
        ax.set_title(f"Figure 3: ln T against Haff times (1 − α²)τ; n = {n}, L = n, {seeds} seeds")
        if fits is not None and len(fits):
            d0, d1 = float(fits["depth_start"].iloc[0]), float(fits["depth_end"].iloc[0])
            ax.axhspan(-d1, -d0, color="0.85", lw=0, zorder=0)
            handles.append(_band_patch("0.75", f"fit window, every α:\nln(T0/T) from {d0:g} to {d1:g}\n(slopes: figure 4)"))
            if "window_end_reason" in fits and (fits[fits["n"] == n]["window_end_reason"] == "collapse").any():
                handles.append(Line2D([], [], ls="none", marker="|", color="k", ms=9, mew=1.4, label="window cut short\nby a collapse"))
        ax.set_xlabel("(1 − α²) τ  (Haff times; τ = 2N/n, collisions per grain)")
    else:
        ax.set_xscale("log")
        ax.set_ylabel("T / T0")
        ax.set_ylim(0, 1.02)
        ax.set_title(f"Figure 2: T(τ) on a log τ axis; n = {n}, L = n, {seeds} seeds")
        handles.append(_band_patch("0.6", "band: ±1 sd over seeds"))
        spread.set_ylabel("sd / mean (%)")
        spread.set_ylim(0, None)
        spread.set_xlabel("τ = 2N/n (collisions per grain)")
        positive = curves["tau"][curves["tau"] > 0]
        ax.set_xlim(float(positive.min()), float(curves["tau"].max()))
    _outside_legend(ax, handles)
    save(fig, outputs)


def _edge():
    import matplotlib.patheffects as pe

    return [pe.Stroke(linewidth=4.2, foreground="k"), pe.Normal()]


def _band_patch(colour, label):
    import matplotlib.patches as mpatches

    return mpatches.Patch(color=colour, alpha=0.5, lw=0, label=label)


def haff_fit(fits, ktab, outputs, style=None):
    """Figure 4: 2 gamma against alpha^2, one series per n, with the paper's k.

    The top panel draws every point at its own alpha^2: along a line of
    slope -k a sideways offset would move a point across the lines by as
    much as k differs between alpha, so the n
    series are told apart by ring size instead (hollow, the largest n
    smallest).  The series of all n lie on one another at this scale (2 gamma
    depends on n by less than a per cent), so a lower panel shows
    2 gamma / (1 - alpha^2) (each point's own k) with its error bar, where
    there is no slope and the series are offset sideways by a fraction of
    the alpha^2 spacing so that each n is seen.  The paper's single k per n
    (a slope through the origin) differs between the n by less than a line
    width here, so the top panel draws the lowest and the highest of them as
    a band, not one line per n (figure 5 has each); the uniform start's
    k = 0.9 would lie on that band, so it is drawn in the lower panel only.
    """
    from matplotlib.lines import Line2D

    fig, (ax, low) = figure(2, 1, figsize=(6.8, 5.6), sharex=True, gridspec_kw={"height_ratios": (1.6, 1)})
    ns = sorted(fits["n"].unique())
    cols = colours(len(ns), (style or {}).get("cmap", "viridis"))
    lo = float((fits["alpha"] ** 2).min())
    a2 = np.linspace(max(0, lo - 0.05), 1, 50)
    a2s = np.sort((fits["alpha"] ** 2).unique())
    step = float(np.min(np.diff(a2s))) if a2s.size > 1 else 0.05
    width = 0.7 * step  # the n series share 70% of the smallest alpha^2 gap
    handles = []
    for i, (n, col) in enumerate(zip(ns, cols)):
        g = fits[fits["n"] == n].sort_values("alpha")
        dx = (i - (len(ns) - 1) / 2) * width / max(len(ns) - 1, 1)
        x = g["alpha"].values ** 2 + dx
        c = 1 - g["alpha"].values ** 2
        ring = 2.5 + 1.5 * (len(ns) - 1 - i)  # hollow rings, nested: each n seen at the true alpha^2
        ax.plot(g["alpha"].values ** 2, g["two_gamma"], "o", ms=ring, mfc="none", mew=0.9, color=col, zorder=3)
        low.errorbar(x, g["two_gamma"] / c, yerr=g["two_gamma_se"] / c, fmt="o", ms=2.6, color=col, capsize=1.8, elinewidth=0.9, mew=0.9)
        handles.append(Line2D([], [], ls="none", marker="o", ms=ring, mfc="none", mew=0.9, color=col, label=f"n = {n:,}"))
    k_lo, k_hi = float(ktab["k"].min()), float(ktab["k"].max())
    ax.fill_between(a2, k_lo * (1 - a2), k_hi * (1 - a2), color="0.55", alpha=0.6, lw=0.8, zorder=2)
    handles.append(_band_patch("0.55", f"the paper's k, one per n\n(slope through the origin):\n{k_lo:.4f} … {k_hi:.4f} (figure 5)"))
    ax.plot(a2, K_GAUSSIAN * (1 - a2), "k--", lw=1)
    handles.append(Line2D([], [], color="k", ls="--", lw=1, label=f"Haff, k = {K_GAUSSIAN:g}: 2γ = 1 − α²"))
    handles.append(Line2D([], [], color="k", ls=":", lw=1, label=f"uniform start's initial\nrate: k = {K_UNIFORM:g}\n(lower panel)"))
    ax.set_ylabel("2γ  (fitted: ln T = ln T0 − 2γτ)")
    ax.set_xlim(max(0, lo - 0.05), 1.0)
    ax.set_ylim(0, 1.1 * float((fits["two_gamma"] + fits["two_gamma_se"]).max()))
    kp = fits["two_gamma"] / (1 - fits["alpha"] ** 2)
    ke = fits["two_gamma_se"] / (1 - fits["alpha"] ** 2)
    # the panel spans the points and the uniform start's k; Haff's k = 1 is drawn only if it falls inside
    top = max(K_UNIFORM, float((kp + ke).max()))
    bottom = min(K_UNIFORM, float((kp - ke).min()))
    pad = 0.08 * (top - bottom)
    low.set_ylim(bottom - pad, top + pad)
    low.axhline(K_UNIFORM, color="k", ls=":", lw=1)
    if top + pad >= K_GAUSSIAN:
        low.axhline(K_GAUSSIAN, color="k", ls="--", lw=1)
        low.set_title("each point's own k")
    else:
        low.set_title(f"each point's own k (Haff's k = {K_GAUSSIAN:g} lies above this panel)")
    low.set_ylabel("2γ / (1 − α²) ± se")
    low.set_xlabel(f"α²  (top: at α²; bottom: series offset sideways by n, within ±{width / 2:.2g})")
    d0, d1 = float(fits["depth_start"].iloc[0]), float(fits["depth_end"].iloc[0])
    ax.set_title(f"Figure 4: Haff cooling rate; window: ln(T0/T) from {d0:g} to {d1:g}, before any collapse")
    _outside_legend(ax, handles)
    save(fig, outputs)


def clusters(snapshot, table, run, outputs, regularization_note, style=None):
    """Figure 6: gaps (top) and velocities (bottom) of every grain, clusters shaded.

    Neighbouring clusters alternate in colour and are outlined, so that two
    abutting clusters read as two; the legend sits outside the axes, clear of
    the smallest gaps.
    """
    fig, (top, bottom) = figure(2, 1, figsize=(7.6, 4.6), sharex=True)
    x = snapshot["x"].values
    v = snapshot["v"].values
    gap = snapshot["gap_right"].values[:-1]  # the last grain has no right neighbour
    n = x.size
    idx = np.arange(n)
    mean_gap = float(run["length"]) / n
    rel = gap / mean_gap
    # gaps are kept with relative precision, so every positive gap is drawn
    # where it is (inside a cluster down to 1e-20 L/n); only touching grains
    # (gap 0, or below 0 by round-off) sit on a marker row a decade below
    touching = ~(rel > 0.0)
    smallest = float(rel[~touching].min()) if (~touching).any() else 1.0
    floor = 10.0 ** (math.floor(math.log10(min(smallest, 1e-3))) - 1)
    top.semilogy(idx[:-1][~touching] + 0.5, rel[~touching], ".", ms=1.6, color="0.2", zorder=3)
    if touching.any():
        k = int(touching.sum())
        top.semilogy(idx[:-1][touching] + 0.5, np.full(k, floor), "v", ms=2.5, color="tab:red", zorder=3,
                     label=f"touching (gap 0)\n({k} pair{'' if k == 1 else 's'}, drawn at {floor:g})")
    top.set_ylim(floor / 3, max(10.0, float(np.nanmax(rel)) * 3))
    top.set_ylabel("gap / (L/n)")
    bottom.plot(idx, v / math.sqrt(np.mean(v**2)), ".", ms=1.6, color="0.2", zorder=3)
    bottom.axhline(0, color="k", lw=0.5)
    bottom.set_ylabel("v / √T")
    bottom.set_xlabel("grain index")
    shades = ("tab:orange", "tab:purple")
    for k, (_, row) in enumerate(table.sort_values("first_grain").iterrows()):
        colour = shades[k % 2]
        for ax in (top, bottom):
            ax.axvspan(row["first_grain"], row["last_grain"], facecolor=colour, alpha=0.18, lw=0, zorder=1)
            for edge in (row["first_grain"], row["last_grain"]):
                ax.axvline(edge, color=colour, lw=0.7, alpha=0.9, zorder=2)
    import matplotlib.patches as mpatches

    handles, _ = top.get_legend_handles_labels()
    handles.append(mpatches.Patch(facecolor=shades[0], alpha=0.35, edgecolor=shades[0], label="a cluster (neighbours\nalternate in colour)"))
    _outside_legend(top, handles, fontsize=7)
    tau = float(snapshot["tau"].iloc[0])
    top.set_title(
        f"Figure 6: snapshot at τ = {tau:g}; n = {n}, L = {float(run['length']):g}, α = {float(run['alpha']):g}; "
        f"{len(table)} clusters\n{regularization_note}",
        fontsize=8,
    )
    save(fig, outputs)


def velocity_distributions(distributions, moments, runs, run, outputs, regularization_note, style=None, tail_states=6):
    """Figure 7: distributions of v/sqrt(T) at equal physical time t omega0, with a Gaussian of the same variance.

    One panel per time on linear axes, and one for each seed's state at its
    clock's stall (after which t hardly advances: later tau show the same
    frozen state); below them every state on one log axis, where the tails
    show, and the kurtosis and the tail fraction P(|c| > cut) against t
    omega0 with their standard errors over seeds, the stalls marked.
    """
    import matplotlib.pyplot as plt

    from ..analysis.distributions import gaussian_tail
    from .style import RC

    shown = distributions[distributions["state"] != "end"]
    keys = list(dict.fromkeys(zip(shown["state"], shown["t_omega0"])))
    k = len(keys)
    cols = 4 if k > 6 else max(k, 1)
    rows = int(math.ceil(k / cols))
    seeds_all = int(len(runs))
    stall = runs["stall_t_omega0"][np.isfinite(runs["stall_t_omega0"])]

    def title(state, when, seeds, past):
        head = f"t ω0 = {when:.3g}" if state == "t" else f"at the stall (t ω0 ≈ {when:.3g})"
        extra = [f"{seeds} seeds"] if seeds != seeds_all else []
        if past:
            extra.append(f"{past} past the stall")
        return head + (f" ({', '.join(extra)})" if extra else "")

    with plt.rc_context(RC):  # axes take the shared look when they are made
        fig = plt.figure(figsize=(2.0 * cols + 2.4, 1.55 * rows + 5.0), layout="constrained")
        grid = fig.add_gridspec(rows + 2, cols, height_ratios=[1] * rows + [1.9, 1.6])
        gauss_peak = 1 / math.sqrt(2 * math.pi)
        top = max(float(np.nanmax(shown["density"].values)) if k else 0.0, gauss_peak)
        first = None
        for i, key in enumerate(keys):
            ax = fig.add_subplot(grid[i // cols, i % cols], sharex=first, sharey=first)
            first = first or ax
            d = shown[(shown["state"] == key[0]) & (shown["t_omega0"] == key[1])]
            c = d["c"].values
            ax.step(c, d["density"].values, where="mid", color="tab:red" if key[0] == "stall" else colours(1)[0], lw=1.1)
            ax.plot(c, np.exp(-0.5 * c**2) / math.sqrt(2 * math.pi), "k--", lw=0.8)
            ax.set_title(title(key[0], key[1], int(d["seeds"].iloc[0]), int(d["seeds_past_stall"].iloc[0])), fontsize=7, pad=2)
            ax.set_ylim(0, top * 1.08)
            if i % cols:
                ax.tick_params(labelleft=False)
            else:
                ax.set_ylabel("P")
            if i < k - cols:
                ax.tick_params(labelbottom=False)
        tails = fig.add_subplot(grid[rows, :])
        # at most tail_states states on the log panel (a dozen shades of one map cannot be told apart):
        # evenly over the list, the first and the last (the stall) always among them
        pick = keys if k <= tail_states else [keys[i] for i in np.unique(np.round(np.linspace(0, k - 1, tail_states)).astype(int))]
        tcols = colours(len(pick), (style or {}).get("cmap", "viridis"))
        for key, colour in zip(pick, tcols):
            d = shown[(shown["state"] == key[0]) & (shown["t_omega0"] == key[1])]
            dens = d["density"].values.astype(float)
            label = f"t ω0 = {key[1]:.3g}" if key[0] == "t" else "at the stall"
            tails.step(d["c"].values, np.where(dens > 0, dens, np.nan), where="mid", color="tab:red" if key[0] == "stall" else colour,
                       lw=1.3 if key[0] == "stall" else 1.0, label=label)
        cc = np.linspace(float(distributions["c"].min()), float(distributions["c"].max()), 300) if k else np.linspace(-4, 4, 300)
        tails.plot(cc, np.exp(-0.5 * cc**2) / math.sqrt(2 * math.pi), "k--", lw=0.9, label="Gaussian")
        tails.set_yscale("log")
        positive = shown["density"][shown["density"] > 0]
        if len(positive):
            tails.set_ylim(0.5 * float(positive.min()), 2 * top)
        tails.set_xlabel("v / √T")
        tails.set_ylabel("P (log)")
        tails.set_title("the tails on a log scale: " + ("every state above" if len(pick) == k else f"{len(pick)} of the {k} states above"),
                        fontsize=8, pad=2)
        _outside_legend(tails)
        # the statistics against t, with the stalls marked
        kurt = fig.add_subplot(grid[rows + 1, : max(cols // 2, 1)])
        tail = fig.add_subplot(grid[rows + 1, max(cols // 2, 1):] if cols > 1 else grid[rows + 1, 0])
        cut = float(moments["tail_cut"].iloc[0])
        for state, marker, colour, lab in (("t", "o", colours(1)[0], "at equal t"), ("stall", "s", "tab:red", "at each seed's stall"),
                                           ("end", "^", "0.4", "at τ_end (frozen)")):
            m = moments[(moments["state"] == state) & (moments["seeds"] > 0)]
            if not len(m):
                continue
            kurt.errorbar(m["t_omega0"], m["kurtosis"], yerr=m["kurtosis_se"], fmt=marker, ms=3, color=colour, capsize=2, lw=0.9, label=lab)
            tail.errorbar(m["t_omega0"], 100 * m["tail"], yerr=100 * m["tail_se"], fmt=marker, ms=3, color=colour, capsize=2, lw=0.9, label=lab)
        kurt.axhline(3.0, color="k", ls="--", lw=0.8)
        kurt.axhline(1.8, color="k", ls=":", lw=0.8)
        tail.axhline(100 * gaussian_tail(cut), color="k", ls="--", lw=0.8, label=f"Gaussian: {100 * gaussian_tail(cut):.2f}%")
        for ax in (kurt, tail):
            if len(stall):
                ax.axvspan(float(stall.min()), float(stall.max()), color="tab:red", alpha=0.15, lw=0, label="clock stalls (slow collapse)")
            ax.set_xlabel("t ω0 (initial collision times)")
        kurt.set_ylabel("kurtosis ± se")
        kurt.set_title("kurtosis ⟨c⁴⟩/⟨c²⟩² (dashed: Gaussian 3, dotted: uniform 1.8)", fontsize=7, pad=2)
        tail.set_ylabel(f"P(|c| > {cut:g}) (%) ± se")
        tail.set_title(f"wide wings? the tail fraction against a Gaussian's", fontsize=7, pad=2)
        _outside_legend(tail)
    fig.suptitle(
        f"Figure 7: velocity distributions at equal physical time; α = {float(run['alpha']):g}, n = {int(run['n'])}, "
        f"L = {float(run['length']):g}, {seeds_all} seeds; dashed: Gaussian of the same variance\n{regularization_note}",
        fontsize=8,
    )
    save(fig, outputs)
