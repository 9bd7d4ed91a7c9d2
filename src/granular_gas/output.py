"""Self-describing results: a run's :class:`~.result.RunResult` as an ``xarray.Dataset``.

Every variable carries ``units`` and ``long_name`` (reduced units: ``"1"``
with the reduction in ``long_name``); global attributes carry the resolved
parameters (one attribute each, absent where a parameter is None: written by
:func:`parameter_attributes`, read back by :func:`parameters_from_attributes`),
their hash, the package version and the engine's metrics.
:func:`describe` only formats: every number comes computed in the result.
Writing and reading the files is :mod:`.runfile`'s (its names are
re-exported here).
"""

from __future__ import annotations

import dataclasses
import datetime
import json

import numpy as np
import xarray as xr

from .params import RunParameters, parameters_digest
from .provenance import __version__, code_digest, command_line, software_versions
from .runfile import CorruptFileError, MissingFileError, content_digest, open_run, write_netcdf

# the run files' names, importable from here as before runfile.py held them
__all__ = ["describe", "parameter_attributes", "parameters_from_attributes", "seed_set_attributes",
           "write_netcdf", "open_run", "content_digest", "CorruptFileError", "MissingFileError"]

UNIT_NOTE = "reduced units: grain mass 1, lengths in units of the line length's unit, velocities in units of v_max's unit"


def _var(dims, data, long_name, units="1", **extra):
    return (dims, np.asarray(data), {"long_name": long_name, "units": units, **extra})


def parameter_attributes(resolved):
    """The resolved parameters (a dict as :meth:`RunParameters.as_dict` gives)
    as global attributes, one per parameter: a parameter that is None has no
    attribute, a flag is 0 or 1, a tau grid is JSON text (netCDF holds no empty
    list, and reads a one-element list back as a number).
    :func:`parameters_from_attributes` reads them back."""
    attrs = {}
    for key, value in resolved.items():
        if value is None:
            continue
        if isinstance(value, bool):
            value = int(value)
        elif isinstance(value, (list, tuple)):
            value = json.dumps(list(value))
        attrs[key] = value
    return attrs


def parameters_from_attributes(attrs):
    """The resolved parameters of a run from its global attributes: the dict
    :meth:`RunParameters.as_dict` gave when it was written (flags as bools,
    grids as lists, None where the attribute is absent), so that
    :func:`~.params.parameters_digest` of it is the file's ``parameters_hash``.

    Raises ValueError naming the first parameter that cannot be None and has no attribute.
    """
    resolved = {}
    for field in dataclasses.fields(RunParameters):
        name, default = field.name, field.default
        if name not in attrs:
            if default is not None:
                raise ValueError(f"the attributes hold no parameter {name!r} (not those of a run of granular-gas simulate)")
            resolved[name] = None
            continue
        value = attrs[name]
        if isinstance(default, tuple):
            value = json.loads(value) if isinstance(value, str) else np.atleast_1d(value).tolist()
        elif isinstance(default, bool):
            value = bool(value)
        elif isinstance(value, np.generic):
            value = value.item()  # netCDF gives numpy scalars; the dict holds Python's int, float, str
        resolved[name] = value
    return resolved


def seed_set_attributes(run_attrs):
    """The parameter attributes of a file made from several seeds' runs: those
    of a run (its ``attrs``) but for the seed, which varies among them."""
    params = parameters_from_attributes(run_attrs)
    del params["seed"]
    return parameter_attributes(params)


def describe(result):
    """The Dataset of a :class:`~granular_gas.result.RunResult`: its records as
    variables with units and long names, the rest as global attributes."""
    data_vars = {}
    coords = {}
    rec = result.records
    if rec is not None:
        coords["tau"] = ("tau", rec["tau"], {"long_name": "grain-grain collisions per grain, tau = 2N/n", "units": "1"})
        data_vars["ln_T"] = _var("tau", rec["ln_T"], "natural log of the granular temperature T = <v^2> (exact; use it where T underflows)")
        data_vars["T"] = _var("tau", np.exp(rec["ln_T"]), "granular temperature T = <v^2> (mean square velocity per grain; 0 where it underflows float64)")
        # not "t": netCDF names are case-insensitive to CF, and "T" is the temperature
        data_vars["physical_time"] = _var("tau", rec["t"], "physical time t since the start (inf beyond 1.8e308: use ln_physical_time)")
        data_vars["ln_physical_time"] = _var("tau", rec["ln_t"], "natural log of the physical time t (exact at any magnitude; -inf at t = 0)")
        data_vars["wall_hits"] = _var("tau", rec["wall_hits"], "wall collisions so far")
        data_vars["zero_time_collisions"] = _var("tau", rec["zero_time"], "events so far that took zero floating-point time (the clock moved by at most one ulp)")
        data_vars["tc_elastic_collisions"] = _var("tau", rec["tc_elastic"], "collisions so far made elastic by the TC model")
        data_vars["cutoff_elastic_collisions"] = _var("tau", rec["cutoff_elastic"], "collisions so far made elastic by the velocity cutoff")
        data_vars["R"] = _var(
            "tau", rec["R"],
            "collision average of g^2/(4T) since the previous record (-d ln T/d tau = (1 - alpha^2) R without walls)",
        )
    snap = result.snapshots
    if snap is not None:
        coords["snapshot_tau"] = ("snapshot_tau", snap["tau"], {"long_name": "tau of the snapshot", "units": "1"})
        data_vars["x"] = _var(("snapshot_tau", "grain"), snap["x"], "grain position (on a ring folded into [0, L))")
        data_vars["v"] = _var(("snapshot_tau", "grain"), snap["v"], "grain velocity")
        data_vars["gap"] = _var(
            ("snapshot_tau", "pair"), snap["gap"],
            "gap x[i+1] - x[i] between neighbours (on a ring the last is the gap across the seam)",
        )
    hist = result.histograms
    if hist is not None:
        edges = hist["edges"]
        coords["histogram_tau"] = ("histogram_tau", hist["tau"], {"long_name": "tau of the histogram", "units": "1"})
        coords["c"] = ("c", 0.5 * (edges[1:] + edges[:-1]), {"long_name": "scaled velocity v/sqrt(T), bin centre", "units": "1"})
        coords["c_edge"] = ("c_edge", edges, {"long_name": "scaled velocity v/sqrt(T), bin edges", "units": "1"})
        data_vars["histogram"] = _var(("histogram_tau", "c"), hist["counts"], "grains per bin of v/sqrt(T)")
        data_vars["histogram_ln_T"] = _var("histogram_tau", hist["ln_T"], "ln T at the histogram")
        data_vars["histogram_below"] = _var("histogram_tau", hist["below"], "grains below the first bin")
        data_vars["histogram_above"] = _var("histogram_tau", hist["above"], "grains above the last bin")
    mom = result.moments
    if mom is not None:
        coords["moments_tau"] = ("moments_tau", mom["tau"], {"long_name": "tau of the moments", "units": "1"})
        data_vars["c2"] = _var("moments_tau", mom["c2"], "<c^2>, c = v/sqrt(T) (1 by construction)")
        data_vars["c4"] = _var("moments_tau", mom["c4"], "<c^4> (kurtosis; 3 for a Gaussian, 1.8 for a uniform distribution)")
        data_vars["g1"] = _var("moments_tau", mom["g1"], "<|c_i - c_j|> over all pairs of grains")
        data_vars["g3"] = _var("moments_tau", mom["g3"], "<|c_i - c_j|^3> over all pairs of grains")
        data_vars["chaos_rate"] = _var(
            "moments_tau", mom["chaos_rate"],
            "molecular-chaos prediction of -d ln T/d tau / (1 - alpha^2) = <|g|^3>/(4 T <|g|>)",
        )
    if result.x_final is not None:
        data_vars["x_final"] = _var("grain", result.x_final, "final grain position (on a ring: from the grain nearest 0)")
        data_vars["v_final"] = _var("grain", result.v_final, "final grain velocity")

    ds = xr.Dataset(data_vars=data_vars, coords=coords)
    ds.attrs.update(_global_attributes(result))
    return ds


def _global_attributes(r):
    resolved = r.params.as_dict()  # hashes x0 and v0: computed once, used twice below
    attrs = {
        "Conventions": "CF-1.10",
        "title": "Free cooling of a one-dimensional granular gas (event-driven simulation)",
        "source": f"granular-gas {__version__}",
        "code_digest": code_digest(),
        "history": f"{datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')} granular_gas.simulate; command: {command_line()}",
        "software": software_versions(),
        "units_note": UNIT_NOTE,
        "temperature_convention": "T = <v^2> (twice the kinetic energy per grain); Haff: T = T0 exp(-2 gamma tau)",
        "parameters_hash": parameters_digest(resolved),
        "status": r.status,
        "status_message": r.status_message,
        "collisions": r.collisions,
        "wall_hits": r.wall_hits,
        "events": r.events,
        "final_tau": r.final_tau,
        "final_ln_T": r.final_ln_T,
        "final_t": r.final_t,
        "final_ln_t": r.final_ln_t,
        "wall_time_s": r.wall_time_s,
        "cpu_time_s": r.cpu_time_s,
        "collisions_per_second": r.collisions_per_second,
        "zero_time_collisions": r.zero_time_collisions,
        "tc_elastic_collisions": r.tc_elastic_collisions,
        "cutoff_elastic_collisions": r.cutoff_elastic_collisions,
        "regularized_fraction": r.regularized_fraction,
        "renormalisations": r.renormalisations,
        "queue_rebuilds": r.queue_rebuilds,
        "energy_ledger_error": r.energy_ledger_error,
        "energy_ledger_epoch_error_max": r.energy_ledger_epoch_error_max,
        "energy_sum_drift_max": r.energy_sum_drift_max,
        "com_velocity_removed": r.com_velocity_removed,
        "collapse_detected": int(r.collapse is not None),
    }
    if r.momentum_drift_max is not None:
        attrs["momentum_drift_max"] = r.momentum_drift_max
    if r.collapse is not None:
        c = r.collapse
        attrs.update({
            "collapse_tau": c["tau"],
            "collapse_t": c["t"],
            "collapse_ln_t": c["ln_t"],
            "collapse_detected_tau": c["detected_tau"],
            "collapse_detected_t": c["detected_t"],
            "collapse_first_grain": c["first_grain"],
            "collapse_last_grain": c["last_grain"],
            "collapse_grains": c["grains"],
            "collapse_position": c["position"],
            "zero_time_after_collapse": c["zero_time_after"],
            "zero_time_fraction_after_collapse": c["zero_time_fraction_after"],
        })
    attrs.update(parameter_attributes(resolved))
    if r.missing_records:  # absent where every record asked for was reached
        attrs["missing_records"] = "; ".join(r.missing_records)
    return attrs
