"""The temperature series of one (n, alpha) point over its seeds."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ..output import open_run, seed_set_attributes
from .collapse import slow_onset


def temperature_series(paths):
    """Per-seed and ensemble statistics of ln T(tau) for runs that differ only by seed
    (``paths``: run files, or run Datasets already open).

    Runs that stopped early (at a collapse) are shorter; ``count`` says how
    many seeds reached each tau, and the statistics at a tau use those seeds
    only.  Per-seed values past a run's end are missing (netCDF fill value).
    """
    runs = [p if isinstance(p, xr.Dataset) else open_run(p) for p in paths]
    paths = [f"seed {int(p.attrs['seed'])}" if isinstance(p, xr.Dataset) else str(p) for p in paths]
    if not runs:
        raise ValueError("temperature_series needs at least one run")
    tau = max(runs, key=lambda r: r.sizes.get("tau", 0))["tau"].values
    for r, path in zip(runs, paths):
        if not np.array_equal(r["tau"].values, tau[: r.sizes["tau"]]):
            raise ValueError(f"runs of one point must share their tau grid; {path} differs")
    seeds = np.array([int(r.attrs["seed"]) for r in runs])
    # the ensemble: one row per seed on the longest grid, missing past a run's end
    per_seed = xr.concat([r[["ln_T", "ln_physical_time"]].reindex(tau=tau) for r in runs], dim="seed", join="override")
    ln_temp = per_seed["ln_T"]
    multi = ln_temp.count("seed") > 1

    def over_seeds(x):
        """Mean and sd over the seeds that reached each tau (the sd 0 where only one did)."""
        return x.mean("seed").values, x.std("seed", ddof=1).where(multi, 0.0).values

    mean, sd = over_seeds(ln_temp)
    rel_mean, rel_sd = over_seeds(np.exp(ln_temp - ln_temp.isel(tau=0)))  # T/T0 per seed
    count = ln_temp.count("seed").values
    ref = runs[0]
    engine = np.array([float(r.attrs.get("collapse_tau", np.nan)) for r in runs])
    slow = [slow_onset(r) for r in runs]
    slow_tau = np.array([np.nan if tau is None else tau for tau, _ in slow])
    slow_t = np.array([np.nan if t is None else t for _, t in slow])
    # the onset of a collapse by either sign: the engine's (zero-time runs,
    # merged velocities) or a stalled physical clock (analysis.collapse)
    onset = np.fmin(engine, slow_tau)
    collapsed = np.isfinite(onset).astype(np.int64)
    ds = xr.Dataset(
        {
            "ln_T_seed": (("seed", "tau"), ln_temp.values, {"long_name": "ln T per seed (missing past the run's end)", "units": "1"}),
            "ln_physical_time_seed": (("seed", "tau"), per_seed["ln_physical_time"].values, {"long_name": "ln of physical time per seed", "units": "1"}),
            "ln_T_mean": ("tau", mean, {"long_name": "mean over seeds of ln T", "units": "1"}),
            "ln_T_sd": ("tau", sd, {"long_name": "standard deviation over seeds of ln T", "units": "1"}),
            "T_rel_mean": ("tau", rel_mean, {"long_name": "mean over seeds of T/T0", "units": "1"}),
            "T_rel_sd": ("tau", rel_sd, {"long_name": "standard deviation over seeds of T/T0", "units": "1"}),
            "count": ("tau", count.astype(np.int64), {"long_name": "seeds whose run reached tau", "units": "1"}),
            "collapsed": ("seed", collapsed, {"long_name": "1 if the run collapsed (detected by the engine or by a stalled clock)", "units": "1"}),
            "collapse_tau": ("seed", onset, {"long_name": "tau of the collapse onset, the earlier of the engine's and the stalled clock's (missing: none)", "units": "1"}),
            "engine_collapse_tau": ("seed", engine, {"long_name": "tau of the collapse onset the engine detected (missing: none)", "units": "1"}),
            "slow_collapse_tau": ("seed", slow_tau, {"long_name": "tau at which the physical clock began to stall (analysis.collapse; missing: never)", "units": "1"}),
            "slow_collapse_t": ("seed", slow_t, {"long_name": "physical time at which the clock began to stall (missing: never)", "units": "1"}),
            "stop_tau": ("seed", np.array([float(r.attrs["final_tau"]) for r in runs]), {"long_name": "tau at the end of the run", "units": "1"}),
            "regularized_fraction": ("seed", np.array([float(r.attrs["regularized_fraction"]) for r in runs]), {"long_name": "fraction of collisions made elastic", "units": "1"}),
            "wall_time_s": ("seed", np.array([float(r.attrs["wall_time_s"]) for r in runs]), {"long_name": "engine wall time", "units": "s"}),
        },
        coords={
            "tau": ("tau", tau, {"long_name": "collisions per grain", "units": "1"}),
            "seed": ("seed", seeds, {"long_name": "random seed", "units": "1"}),
        },
    )
    ds.attrs.update({
        "Conventions": "CF-1.10",
        "title": "Temperature series of one (n, alpha) of a granular gas over its seeds",
        "history": "granular_gas.analysis.ensemble.temperature_series of the runs in the attribute 'runs'",
    })
    ds.attrs.update(seed_set_attributes(ref.attrs))  # the seed is a coordinate here
    ds.attrs["runs"] = json.dumps([str(p) for p in paths])
    return ds
