"""Synthetic runs with known answers, shaped like the engine's run Datasets,
for the studies' unit tests (no simulation)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from granular_gas.output import parameter_attributes
from granular_gas.params import RunParameters


def run(seed, n=1000, alpha=0.9, tau=None, ln_T=None, t=None, init="uniform", boundary="walls", regularization="none",
        t_c=None, delta=None, collapse_tau=None, collapse_t=None, regularized_fraction=0.0, **data):
    """A run Dataset with the attributes the studies read (every parameter, as a run file holds them);
    ``data``: extra variables (name -> (dims, values[, coords]))."""
    coords, data_vars = {}, {}
    if tau is not None:
        tau = np.asarray(tau, float)
        coords["tau"] = ("tau", tau)
        data_vars["ln_T"] = ("tau", np.asarray(ln_T, float))
        t = np.asarray(t if t is not None else tau, float)
        data_vars["physical_time"] = ("tau", t)
        with np.errstate(divide="ignore"):
            data_vars["ln_physical_time"] = ("tau", np.log(t))
    for name, spec in data.items():
        if name.endswith("_coord"):
            coords[name[: -len("_coord")]] = spec
        else:
            data_vars[name] = spec
    ds = xr.Dataset(data_vars, coords=coords)
    collapsed = collapse_tau is not None
    params = RunParameters(n=n, length=float(n), alpha=alpha, boundary=boundary, init=init, regularization=regularization,
                           t_c=t_c, delta=delta, tau_end=float(tau[-1]) if tau is not None else 0.0, seed=seed)
    ds.attrs.update(parameter_attributes(params.as_dict()))
    ds.attrs.update({
        "parameters_hash": params.digest(),
        "status": "collapsed" if collapsed else "tau_end", "final_tau": float(tau[-1]) if tau is not None else 0.0,
        "final_ln_T": float(ln_T[-1]) if ln_T is not None else 0.0, "final_t": float(t[-1]) if tau is not None else 0.0,
        "final_ln_t": float(np.log(t[-1])) if tau is not None else 0.0,
        "regularized_fraction": regularized_fraction, "wall_time_s": 0.01, "collapse_detected": int(collapsed),
    })
    if collapsed:
        ds.attrs.update({"collapse_tau": collapse_tau, "collapse_t": collapse_t, "collapse_ln_t": float(np.log(collapse_t))})
    return ds


def haff_runs(n, alpha, seeds, k=0.9, noise=0.0, tau_end=None, points=81, rng=None, haff_clock=False):
    """Runs whose ln T falls exactly as Haff's law with 2 gamma = k (1 - alpha^2), plus white noise.

    The physical clock is t = tau, or with ``haff_clock`` the one Haff's law gives (dt/dtau ∝ T^(-1/2));
    t = tau reads as a stalling clock where T has fallen far (a collapse at the same Haff time for
    every alpha), which figure tests that go that deep must avoid."""
    rng = rng or np.random.default_rng(0)
    two_gamma = k * (1 - alpha * alpha)
    tau = np.linspace(0.0, tau_end if tau_end is not None else 3.0 / two_gamma, points)
    t = (np.exp(0.5 * two_gamma * tau) - 1) / (0.5 * two_gamma) if haff_clock else tau
    out = []
    for s in seeds:
        y = -two_gamma * tau + noise * rng.standard_normal(tau.size)
        y[0] = 0.0
        out.append(run(s, n=n, alpha=alpha, tau=tau, ln_T=y, t=np.maximum(t, 1e-300)))
    return out
