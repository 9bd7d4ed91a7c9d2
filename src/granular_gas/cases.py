"""Matrices of single runs that are judged by their attributes: the stiff and
extreme cases, and the engine's numerical error against run time.

A table row never holds NaN or inf: a value that does not exist is written as
a short text saying why ("no collapse", "t = 0", "beyond float range").
"""

from __future__ import annotations

import math
import time

import numpy as np

from .params import ParameterError, RunParameters

NO_COLLAPSE = "no collapse"


def stiff_cases(spec):
    """``[(case name, variation, boundary, regularization, simulate kwargs)]`` from the config."""
    out = []
    for boundary in spec["boundaries"]:
        for reg, reg_spec in spec["regularizations"].items():
            for variation, change in spec["variations"].items():
                p = {**spec["base"], **change}
                kw = _kwargs(p, boundary, reg, reg_spec or {}, spec.get("budget", {}))
                out.append((f"{variation} | {boundary} | {reg}", variation, boundary, reg, kw))
    return out


def _kwargs(p, boundary, reg, reg_spec, budget):
    n = int(p["n"])
    length = float(p["length"]) if "length" in p else float(p["length_per_grain"]) * n
    v_max = float(p.get("v_max", 1.0))
    kw = dict(n=n, length=length, alpha=float(p["alpha"]), v_max=v_max, init=p.get("init", "uniform"),
              boundary=boundary, seed=int(p.get("seed", 0)), tau_end=float(p["tau_end"]), regularization=reg)
    if reg == "tc":
        # t_c relative to the initial mean free time (L/n)/v_max, so that it means the same at any scale
        kw["t_c"] = float(reg_spec["t_c_rel"]) * (length / n) / v_max if v_max > 0 else float(reg_spec["t_c_rel"])
    elif reg == "cutoff":
        kw["delta"] = float(reg_spec["delta_rel"]) * v_max if v_max > 0 else float(reg_spec["delta_rel"])
    for key in ("max_events", "wall_time"):
        if key in budget:
            kw[key] = budget[key]
    return kw


def _number(x, missing):
    return missing if x is None or not math.isfinite(x) else float(x)


def describe_run(ds):
    """The table columns of one finished run."""
    a = ds.attrs
    events = int(a["events"])
    finished = a["status"] in ("tau_end", "t_end")
    final_t = float(a["final_t"])
    ln_t = float(a["final_ln_t"])
    row = {
        "finished": bool(finished),
        "status": a["status"],
        "status_message": a["status_message"],
        "events": events,
        "collisions": int(a["collisions"]),
        "final_tau": float(a["final_tau"]),
        "final_ln_T": _number(float(a["final_ln_T"]), "T = 0 (at rest)"),
        "final_t": _number(final_t, "beyond float range" if final_t == math.inf else "none"),
        "final_ln_t": "t = 0" if final_t == 0 else _number(ln_t, "none"),
        "collapse_tau": float(a["collapse_tau"]) if a["collapse_detected"] else NO_COLLAPSE,
        "collapse_t": float(a["collapse_t"]) if a["collapse_detected"] else NO_COLLAPSE,
        "collapse_grains": int(a["collapse_grains"]) if a["collapse_detected"] else 0,
        "regularized_fraction": float(a["regularized_fraction"]),
        "zero_time_fraction": int(a["zero_time_collisions"]) / events if events else 0.0,
        "energy_ledger_error": float(a["energy_ledger_error"]),
        "energy_ledger_epoch_error_max": float(a["energy_ledger_epoch_error_max"]),
        "momentum_error": float(a["momentum_drift_max"]) if "momentum_drift_max" in a else "walls: not conserved",
        "renormalisations": int(a["renormalisations"]),
        "wall_time_s": float(a["wall_time_s"]),
    }
    return row


def run_case(kw):
    """Run one case; a parameter the engine rejects is a row too (with its message)."""
    # the engine is imported here, not above: the workflow checks the cases at every start, without it
    from .simulation import simulate

    t0 = time.perf_counter()
    try:
        ds = simulate(**kw)
    except ParameterError as err:
        return {"finished": False, "status": "rejected", "status_message": str(err), "wall_time_s": time.perf_counter() - t0}
    return describe_run(ds)


def exact_elastic_positions(x0, v0, length, t):
    """Sorted positions at time t of an elastic gas between walls (exact).

    Equal masses exchange velocities, so the gas is a set of free "ghost"
    particles that pass through each other and reflect at the walls; each
    ghost unfolds onto a circle of circumference 2L.  Computed in exact
    rationals of the float inputs and rounded once: in floats x0 + v t would
    itself carry a rounding of about eps (L + |v| t), as large as the error
    it is meant to measure once |v| t >> L.
    """
    from fractions import Fraction

    circle, half, tt = Fraction(2 * float(length)), Fraction(float(length)), Fraction(float(t))
    y = []
    for x, v in zip(np.asarray(x0, float).tolist(), np.asarray(v0, float).tolist()):
        u = (Fraction(x) + Fraction(v) * tt) % circle
        y.append(float(circle - u if u > half else u))
    return np.sort(np.asarray(y, float))


def elastic_error(kw):
    """Run an elastic case to t_end with its final state; the largest position
    error against the exact solution, in units of the mean gap L/n."""
    from .simulation import simulate
    from .state import initial_state

    params = RunParameters(**dict(kw, final_state=True))
    ds = simulate(params=params)
    x0, v0, _ = initial_state(params)
    exact = exact_elastic_positions(x0, v0, params.length, float(ds.attrs["final_t"]))
    err = float(np.max(np.abs(ds["x_final"].values - exact)) / (params.length / params.n))
    speeds_exact = bool(np.array_equal(np.sort(np.abs(ds["v_final"].values)), np.sort(np.abs(v0))))
    return ds, err, speeds_exact
