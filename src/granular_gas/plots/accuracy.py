"""Figures of the stability and accuracy report (stiff cases, numerics,
regularisation convergence, error against run time)."""

from __future__ import annotations

import matplotlib.patches as mpatches
import numpy as np

from .style import colours, figure, save

STATUS_COLOUR = {
    "tau_end": "#4caf50", "t_end": "#4caf50", "collapsed": "#ff9800", "event_budget": "#9e9e9e",
    "wall_time": "#9e9e9e", "no_more_collisions": "#2196f3", "tau_unreachable": "#2196f3", "rejected": "#f44336",
}


def stiff_matrix(table, outputs):
    """Status of every stiff case (colour) with its energy-ledger error (text)."""
    table = table.copy()
    table["column"] = table["boundary"] + "\n" + table["regularization"]
    rows = list(dict.fromkeys(table["variation"]))
    cols = list(dict.fromkeys(table["column"]))
    fig, ax = figure(figsize=(1.25 * len(cols) + 2.6, 0.32 * len(rows) + 1.4))
    ax.grid(False)
    for _, r in table.iterrows():
        i = rows.index(r["variation"])
        j = cols.index(r["column"])
        ax.add_patch(mpatches.Rectangle((j, i), 1, 1, color=STATUS_COLOUR.get(r["status"], "#ffffff"), alpha=0.75))
        err = r.get("energy_ledger_error")
        try:
            text = f"{float(err):.0e}" if float(err) > 0 else "0"
        except (TypeError, ValueError):
            text = "-"
        ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=6.5)
    ax.set_xlim(0, len(cols))
    ax.set_ylim(len(rows), 0)
    ax.set_xticks(np.arange(len(cols)) + 0.5, cols, fontsize=7)
    ax.set_yticks(np.arange(len(rows)) + 0.5, rows, fontsize=7)
    ax.xaxis.tick_top()
    handles = [mpatches.Patch(color=c, alpha=0.75, label=s) for s, c in STATUS_COLOUR.items() if s in set(table["status"])]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=7, title="status")
    ax.set_title("Stiff and extreme cases: status (colour) and energy-ledger error |T0 − T − Σ losses| / T0 (text)", fontsize=8, pad=28)
    save(fig, outputs)


def _below(ax, handles=None, ncol=1, **kw):
    """A legend under ``ax`` (below its x label), never over its data."""
    kw = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.2), "ncol": ncol, "frameon": False, "fontsize": 7, **kw}
    return ax.legend(handles=handles, **kw) if handles is not None else ax.legend(**kw)


def log_ticks(ax, axis="both"):
    """Log axes labelled 1, 2, 5 x 10^k in plain numbers, minor ticks unlabelled
    (matplotlib otherwise labels minor ticks of a short range: 3x10^0, 4x10^0 collide)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    for which in ("x", "y") if axis == "both" else (axis,):
        a = ax.xaxis if which == "x" else ax.yaxis
        lo, hi = (ax.get_xlim() if which == "x" else ax.get_ylim())
        decades = np.log10(hi / lo) if lo > 0 and hi > 0 else 10
        subs = (1.0, 2.0, 5.0) if decades < 2.5 else (1.0,)
        a.set_major_locator(LogLocator(base=10, subs=subs))
        a.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        a.set_minor_formatter(NullFormatter())


def numerics(table, outputs):
    """The engine's own error: the energy ledger against events (left) and, at
    alpha = 1, the positions against the exact solution against the physical
    time t (right), beside the resolution of a position after time t,
    eps (L + v_max t) / (L/n): a position x0 + v t is a float of that size."""

    fig, (left, right) = figure(1, 2, figsize=(8.4, 3.9), layout="constrained")
    eps = np.finfo(float).eps
    led = table[table["kind"] == "ledger"]
    for col, label, mk in (("energy_ledger_error", "ledger, whole run (units of T0)", "o"),
                           ("energy_ledger_epoch_error_max", "ledger, worst renormalisation epoch (units of its T)", "s"),
                           ("energy_sum_drift_max", "running energy sum against exact", "^")):
        y = np.maximum(led[col].astype(float).values, 1e-18)
        # hollow markers of three shapes: where two errors are equal both stay visible
        left.loglog(led["events"], y, mk + "-", ms=5, mfc="none", mew=1.1, label=label)
    left.axhline(eps, color="k", lw=0.8, ls=":", label=f"machine epsilon ({eps:.1e})")
    left.set_xlabel("events")
    left.set_ylabel("relative error")
    left.set_title(f"α = {led['alpha'].iloc[0]:g}, n = {int(led['n'].iloc[0])}, {led['boundary'].iloc[0]}: energy ledger", fontsize=8)
    _below(left)
    el = table[table["kind"] == "elastic"]
    t = el["t_end"].astype(float).values
    err = el["position_error"].astype(float).values
    label = "max |x − x_exact| / (L/n)"
    if "position_resolution" in el:
        ratio = err / el["position_resolution"].astype(float).values
        label += f": {ratio.min():.2g} … {ratio.max():.2g} times the resolution"
    right.loglog(t, np.maximum(err, 1e-18), "o-", ms=4, color=colours(1)[0], label=label)
    if "position_resolution" in el:
        length, v_max = float(el["length"].iloc[0]), float(el["v_max"].iloc[0])
        right.loglog(t, el["position_resolution"].astype(float).values, "k:", lw=1.0,
                     label=f"a position's resolution: ε (L + v_max t) / (L/n), L = {length:g}, v_max = {v_max:g}")
    right.set_xlabel("physical time t")
    right.set_ylabel("position error (units of the mean gap)")
    events = ", ".join(f"{e:.0e}" for e in el["events"].astype(float))
    right.set_title(f"α = {el['alpha'].iloc[0]:g}, n = {int(el['n'].iloc[0])}, {el['boundary'].iloc[0]}: exact solution\n(events: {events})",
                    fontsize=8)
    _below(right)
    save(fig, outputs)


def regularization(table, curves, sizes, outputs):
    """Observables of figures 6 and 7 against t_c (TC) and delta (cutoff)."""
    from matplotlib.lines import Line2D

    scenes = list(dict.fromkeys(table["scene"]))
    fig, axes = figure(len(scenes), 3, figsize=(11.5, 4.3 * len(scenes)), squeeze=False, layout="constrained")
    for i, scene in enumerate(scenes):
        t = table[table["scene"] == scene]
        ax = axes[i, 0]
        drawn = 0  # lines so far in this panel (each later one thinner)
        for model, ls in (("tc", "-"), ("cutoff", "--")):
            sub = curves[(curves["scene"] == scene) & (curves["model"] == model)]
            values = sorted(sub["parameter"].unique())
            cols = colours(len(values), "viridis" if model == "tc" else "plasma")
            for v, c in zip(values, cols):
                s = sub[sub["parameter"] == v]
                # each later line thinner: curves that coincide show as nested stripes, none hidden
                ax.plot(s["tau"], s["ln_T_rel"], ls, color=c, lw=2.4 * 0.84**drawn, label=f"{'t_c' if model == 'tc' else 'δ'} = {v:g}")
                drawn += 1
        ax.set_xlabel("τ")
        ax.set_ylabel("ln(T/T0), mean over seeds")
        ax.set_title(f"{scene}: ln T(τ)")
        _below(ax, ncol=2)
        ax = axes[i, 1]
        if scene in sizes and len(sizes[scene]):
            drawn = 0
            for model, ls in (("tc", "-"), ("cutoff", "--")):
                sub = sizes[scene][sizes[scene]["model"] == model]
                values = sorted(sub["parameter"].unique())
                cols = colours(len(values), "viridis" if model == "tc" else "plasma")
                for v, c in zip(values, cols):
                    s = np.sort(sub[sub["parameter"] == v]["grains"].values)
                    if s.size:
                        ax.step(s, 1 - np.arange(s.size) / s.size, ls, where="post", color=c, lw=2.4 * 0.84**drawn)
                        drawn += 1
            ax.set_xscale("log")
            log_ticks(ax, "x")
            ax.set_xlabel("cluster size (grains)")
            ax.set_ylabel("fraction of clusters ≥ size")
            ax.set_title(f"{scene}: cluster sizes at the end (colours as ln T)")
        else:
            _kurtosis(fig, ax, t, scene)
        ax = axes[i, 2]
        ax2 = ax.twinx()
        handles = []
        for model, mk, colour in (("tc", "o-", "tab:blue"), ("cutoff", "s--", "tab:orange")):
            s = t[t["model"] == model].sort_values("parameter")
            h = ax.errorbar(s["parameter"], s["final_ln_T_rel"], yerr=s["final_ln_T_rel_se"], fmt=mk, ms=6.5 if model == "cutoff" else 4,
                            capsize=2, color=colour, mfc="none" if model == "cutoff" else colour, mew=1.1,
                            label=f"{model}: final ln(T/T0) ± se")
            handles.append(h)
            ax2.semilogx(s["parameter"], 100 * s["regularized_fraction"], mk[0] + ":", color=colour, alpha=0.45, ms=3)
            bad = s[s["reached_tau_end"] < s["seeds"]]
            if len(bad):
                # at the foot of the axes, whatever its limits, under the point whose mean is over fewer seeds
                ax.plot(bad["parameter"], np.full(len(bad), 0.04), "x", color="tab:red", ms=7, mew=1.6, clip_on=False,
                        transform=ax.get_xaxis_transform(), zorder=5)
        for _, r in t[t["reached_tau_end"] < t["seeds"]].sort_values(["model", "parameter"]).iterrows():
            left, seeds = int(r["reached_tau_end"]), int(r["seeds"])
            why = "collapsed" if int(r["collapsed"]) >= seeds - left else "stopped early"
            handles.append(Line2D([], [], ls="none", marker="x", color="tab:red", ms=7, mew=1.6,
                                  label=f"{'t_c' if r['model'] == 'tc' else 'δ'} = {r['parameter']:g}: {seeds - left} of {seeds} seeds {why},\n"
                                        f"the point is the mean of the {left} left"))
        for model, mk, colour in (("tc", "o", "tab:blue"), ("cutoff", "s", "tab:orange")):
            handles.append(Line2D([], [], ls=":", marker=mk, color=colour, alpha=0.45, ms=3, label=f"{model}: % collisions made elastic (right axis)"))
        ax.set_xscale("log")
        ax.set_xlabel("t_c (TC) or δ (cutoff)")
        ax.set_ylabel("final ln(T/T0)")
        ax2.set_ylabel("% collisions made elastic (faint)", color="0.35")
        ax.set_title(f"{scene}: end state")
        _below(ax, handles)
    save(fig, outputs)


def _kurtosis(fig, ax, t, scene):
    """The kurtosis of the velocity distribution against t_c or delta, one panel per tau
    (stacked in the place of ``ax``): the tau differ by more than the variants do."""
    kcols = [c for c in t.columns if c.startswith("kurtosis_tau") and not c.endswith("_se")]
    spec = ax.get_subplotspec()
    ax.remove()
    grid = spec.subgridspec(max(len(kcols), 1), 1)
    panels = [fig.add_subplot(grid[j]) for j in range(len(kcols))]
    for j, (kc, panel) in enumerate(zip(kcols, panels)):
        lo, hi = np.inf, -np.inf
        for model, mk, colour in (("tc", "o-", "tab:blue"), ("cutoff", "s--", "tab:orange")):
            s = t[t["model"] == model].sort_values("parameter")
            # the cutoff's markers hollow and larger: where both models agree both stay visible
            panel.errorbar(s["parameter"], s[kc], yerr=s[kc + "_se"], fmt=mk, ms=6.5 if model == "cutoff" else 4, capsize=2,
                           color=colour, mfc="none" if model == "cutoff" else colour, mew=1.1, label=f"{model} ± se")
            if len(s):
                lo, hi = min(lo, float((s[kc] - s[kc + "_se"]).min())), max(hi, float((s[kc] + s[kc + "_se"]).max()))
        tau = kc[len("kurtosis_tau"):]
        if np.isfinite(lo) and lo - (hi - lo) <= 3 <= hi + (hi - lo):
            panel.axhline(3, color="k", lw=0.6, ls=":", label="Gaussian: 3")
            lo, hi = min(lo, 3.0), max(hi, 3.0)
            pad = 0.08 * (hi - lo)
            panel.set_ylim(lo - pad, hi + pad)  # the line off the frame
            title = f"kurtosis at τ = {tau}"
        else:
            title = f"kurtosis at τ = {tau} (Gaussian's 3 off the panel)"
        panel.set_title(title, fontsize=8, pad=2)
        panel.set_xscale("log")
        panel.set_ylabel("<c⁴>/<c²>²")
        if j < len(kcols) - 1:
            panel.tick_params(labelbottom=False)
        else:
            panel.set_xlabel("t_c (TC) or δ (cutoff)")
    if panels:
        panels[0].set_title(f"{scene}: velocity distribution\n{panels[0].get_title()}", fontsize=8, pad=2)
        handles = {h.get_label(): h for p in panels for h in p.get_legend_handles_labels()[0]}
        _below(panels[-1], list(handles.values()), ncol=3, bbox_to_anchor=(0.5, -0.45))
