"""What a figure or caption says about the runs of a scene, one row per run."""

from __future__ import annotations

import numpy as np


def run_row(r):
    """What a figure caption says about one run: model, collapse, and the snapshot's time."""
    a = r.attrs
    tau = float(r["snapshot_tau"].values[-1]) if "snapshot_tau" in r.coords else float(a["final_tau"])
    # physical time of the snapshot from the temperature record (exact at a record point)
    ln_t = float(np.interp(tau, r["tau"].values, r["ln_t"].values)) if "tau" in r.coords else float(a["final_ln_t"])
    collapsed = bool(a["collapse_detected"])
    return {
        "seed": int(a["seed"]), "n": int(a["n"]), "length": float(a["length"]), "alpha": float(a["alpha"]),
        "regularization": a["regularization"], "t_c": float(a["t_c"]) if a["t_c"] != "none" else np.nan,
        "delta": float(a["delta"]) if a["delta"] != "none" else np.nan,
        "regularized_fraction": float(a["regularized_fraction"]), "status": a["status"],
        "snapshot_tau": tau, "snapshot_ln_t": ln_t,
        "collapse_tau": float(a["collapse_tau"]) if collapsed else np.nan,
        "collapse_ln_t": float(a["collapse_ln_t"]) if collapsed else np.nan,
    }


def regularization_note(model, t_c, delta, fraction):
    if model == "tc":
        return f"TC model (Luding & McNamara 1998), t_c = {t_c:g}: {100 * fraction:.3g}% of collisions made elastic"
    if model == "cutoff":
        return f"velocity cutoff δ = {delta:g}: {100 * fraction:.3g}% of collisions made elastic"
    return "no regularisation"
