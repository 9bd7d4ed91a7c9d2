"""What a figure or caption says about the runs of a scene, one row per run."""

from __future__ import annotations

import math

import numpy as np

from ..analysis.collapse import slow_onset


def run_row(r):
    """What a figure caption says about one run: model, collapse, and the snapshot's time."""
    a = r.attrs
    tau = float(r["snapshot_tau"].values[-1]) if "snapshot_tau" in r.coords else float(a["final_tau"])
    # physical time of the snapshot from the temperature record (exact at a record point)
    ln_t = float(np.interp(tau, r["tau"].values, r["ln_physical_time"].values)) if "tau" in r.coords else float(a["final_ln_t"])
    # the collapse the regularisation passes: the engine's onset, or where the physical clock stalled
    slow_tau, slow_t = slow_onset(r)
    onsets = [(float(a["collapse_tau"]), float(a["collapse_ln_t"]))] if a["collapse_detected"] else []
    if slow_tau is not None:
        onsets.append((slow_tau, math.log(slow_t) if slow_t > 0 else -math.inf))
    collapse_tau, collapse_ln_t = min(onsets) if onsets else (np.nan, np.nan)
    return {
        "seed": int(a["seed"]), "n": int(a["n"]), "length": float(a["length"]), "alpha": float(a["alpha"]),
        # t_c and delta are absent unless their regularisation is on
        "regularization": a["regularization"], "t_c": float(a.get("t_c", np.nan)), "delta": float(a.get("delta", np.nan)),
        "regularized_fraction": float(a["regularized_fraction"]), "status": a["status"],
        "snapshot_tau": tau, "snapshot_ln_t": ln_t,
        "collapse_tau": collapse_tau, "collapse_ln_t": collapse_ln_t,
    }


def regularization_note(model, t_c, delta, fraction):
    if model == "tc":
        return f"TC model (Luding & McNamara 1998), t_c = {t_c:g}: {100 * fraction:.3g}% of collisions made elastic"
    if model == "cutoff":
        return f"velocity cutoff δ = {delta:g}: {100 * fraction:.3g}% of collisions made elastic"
    return "no regularisation"


def past_collapse_note(runs):
    """'; t/t_collapse = ...' for a figure: how far past the collapse onset the shown state is."""
    past = np.exp(runs["snapshot_ln_t"] - runs["collapse_ln_t"])
    past = past[np.isfinite(past)]
    if past.size == 0:
        return "; no collapse detected"
    if past.size == 1:
        return f"; physical time {past[0]:.2f} × that of the collapse onset"
    return f"; physical time {past.min():.2f}–{past.max():.2f} × that of the collapse onset"
