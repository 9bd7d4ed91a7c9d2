"""Self-describing, atomic netCDF output and the command line."""

import os
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest
import xarray as xr

import granular_gas as gg
from conftest import assert_decoded_equal
from granular_gas.driver import RunStoppedEarly


@pytest.fixture(scope="module")
def run():
    return gg.simulate(
        n=200, length=200.0, alpha=0.9, tau_end=10, record_tau=np.arange(0, 10.5, 0.5), snapshot_tau=[5, 10],
        histogram_tau=[0, 10], moments_tau=[0, 10], final_state=True, seed=2,
    )


def test_every_variable_has_units_and_long_name(run):
    for name, var in {**run.data_vars, **run.coords}.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name


def test_global_attributes_describe_the_run(run):
    a = run.attrs
    for key in ("Conventions", "title", "source", "history", "parameters_hash", "seed", "status",
                "collisions", "wall_hits", "wall_time_s", "cpu_time_s", "collisions_per_second", "zero_time_collisions",
                "tc_elastic_collisions", "cutoff_elastic_collisions", "collapse_detected", "code_digest"):
        assert key in a, key
    assert a["alpha"] == 0.9 and a["wall_alpha"] == 0.9 and a["n"] == 200 and a["regularization"] == "none"
    # a parameter that is None has no attribute: t_c is no string "none" beside regularization "none"
    assert not {"t_c", "delta", "t_end", "max_events", "wall_time", "x0", "v0", "missing_records"} & set(a)
    assert a["parameters_hash"] == gg.RunParameters(
        n=200, length=200.0, alpha=0.9, tau_end=10, record_tau=np.arange(0, 10.5, 0.5), snapshot_tau=[5, 10],
        histogram_tau=[0, 10], moments_tau=[0, 10], final_state=True, seed=2).digest()


# Runs whose parameters, between them, give every parameter a value (test below): a
# parameter the run file loses, or returns with another type, fails the round trip.
ROUND_TRIP = {
    "walls, no regularisation, every record": dict(
        n=20, length=20.0, alpha=0.9, tau_end=2, record_tau=[0, 1, 2], snapshot_tau=[2], histogram_tau=[0, 2],
        histogram_bins=10, histogram_range=3.0, moments_tau=[1, 2], final_state=True, seed=7),
    "ring, TC model, largest seed": dict(
        n=30, length=15.0, alpha=0.5, boundary="periodic", init="gaussian", regularization="tc", t_c=1e-6,
        tau_end=3.0, max_events=10**6, wall_time=1e6, on_collapse="continue", snapshot_tau=[1.5], seed=2**63 - 1),
    "walls, cutoff, ended by time": dict(
        n=12, length=7.5, alpha=0.8, wall_alpha=0.5, v_max=2.0, regularization="cutoff", delta=1e-3, t_end=3.0,
        collapse_run=50, record_tau=[0.25], seed=0),
    "explicit initial state": dict(
        x0=[1.0, 2.0, 3.0], v0=[0.5, -0.5, 0.125], length=4.0, alpha=0.7, t_end=10.0, record_tau=[0, 1], final_state=True),
}


def test_the_round_trip_runs_give_every_parameter_a_value():
    import dataclasses

    given = {k for kw in ROUND_TRIP.values() for k, v in gg.RunParameters(**kw).as_dict().items() if v not in (None, [])}
    assert given == {f.name for f in dataclasses.fields(gg.RunParameters)}


@pytest.mark.parametrize("name", ROUND_TRIP)
def test_a_run_file_gives_back_the_resolved_parameters(name, tmp_path):
    from granular_gas.output import parameters_from_attributes
    from granular_gas.params import parameters_digest

    params = gg.RunParameters(**ROUND_TRIP[name])
    path = tmp_path / "run.nc"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RunStoppedEarly)  # a short run may miss a record: not what is tested here
        gg.write_netcdf(gg.simulate(**ROUND_TRIP[name]), path)
    ds = gg.open_run(path)
    rebuilt = parameters_from_attributes(ds.attrs)
    expected = params.as_dict()
    assert rebuilt == expected
    # == takes 1 for 1.0 and for True: the types come back too (the hash tells them apart)
    assert {k: type(v) for k, v in rebuilt.items()} == {k: type(v) for k, v in expected.items()}
    assert parameters_digest(rebuilt) == ds.attrs["parameters_hash"] == params.digest()
    for key, value in expected.items():
        assert (key in ds.attrs) == (value is not None), key  # None: no attribute


def test_attributes_without_a_parameter_are_refused():
    from granular_gas.output import parameter_attributes, parameters_from_attributes

    attrs = parameter_attributes(gg.RunParameters(n=10, tau_end=1).as_dict())
    del attrs["alpha"]
    with pytest.raises(ValueError, match="no parameter 'alpha'"):
        parameters_from_attributes(attrs)


def test_observables_are_consistent(run):
    assert run.x.shape == (2, 200) and run.gap.shape == (2, 199)
    np.testing.assert_allclose(run.gap.values, np.diff(run.x.values, axis=1), atol=1e-12)
    assert np.all(run.gap.values >= 0)
    # histogram counts plus the tails are all the grains
    total = run.histogram.sum("c") + run.histogram_below + run.histogram_above
    assert np.all(total.values == 200)
    # the uniform start: kurtosis 1.8 up to sampling error, <c^2> = 1
    assert abs(float(run.c4[0]) - 1.8) < 0.15
    np.testing.assert_allclose(run.c2.values, 1.0, rtol=1e-12)
    # ln T at the snapshot equals ln <v^2> of the snapshot
    for k, tau in enumerate(run.snapshot_tau.values):
        assert np.isclose(float(run.ln_T.sel(tau=tau)), np.log(np.mean(run.v.values[k] ** 2)), rtol=1e-10)


def test_netcdf_round_trip(run, tmp_path):
    path = tmp_path / "run.nc"
    gg.write_netcdf(run, path)
    assert_decoded_equal(gg.open_run(path), run, ignore_attrs=())
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_failed_write_leaves_nothing(tmp_path):
    ds = xr.Dataset({"bad": ("x", np.array([object(), object()]))})
    with pytest.raises(Exception):
        gg.write_netcdf(ds, tmp_path / "bad.nc")
    assert list(tmp_path.iterdir()) == []


def test_only_what_was_asked_is_recorded():
    ds = gg.simulate(n=50, length=50.0, tau_end=2, snapshot_tau=[2])
    assert set(ds.data_vars) == {"x", "v", "gap"}
    ds = gg.simulate(n=50, length=50.0, tau_end=2, record_tau=[0, 2])
    assert "x" not in ds and "histogram" not in ds and "ln_T" in ds


def test_cli_writes_the_same_run(tmp_path):
    out = tmp_path / "cli.nc"
    cmd = [sys.executable, "-m", "granular_gas.cli", "simulate", "--n", "100", "--length", "100", "--alpha", "0.9",
           "--tau-end", "5", "--record-tau", "0:5:1", "--seed", "4", "--out", str(out), "--final-state"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    ref = gg.simulate(n=100, length=100.0, alpha=0.9, tau_end=5, record_tau=[0, 1, 2, 3, 4, 5], seed=4, final_state=True)
    assert_decoded_equal(gg.open_run(out), ref, ignore_attrs=("history", "wall_time_s", "cpu_time_s", "collisions_per_second", "code_digest"))
    # and restarts from it
    out2 = tmp_path / "restart.nc"
    proc = subprocess.run([sys.executable, "-m", "granular_gas.cli", "simulate", "--restart", str(out), "--length", "100",
                           "--tau-end", "1", "--record-tau", "0,1", "--out", str(out2), "--quiet"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert np.isclose(float(gg.open_run(out2).ln_T[0]), float(ref.ln_T[-1]), rtol=1e-12)


def test_the_cli_offers_every_parameter_with_the_library_s_defaults():
    import argparse
    import dataclasses

    from granular_gas.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)).choices["simulate"]
    options = {a.dest: a for a in sub._actions}
    fields = {f.name: f.default for f in dataclasses.fields(gg.RunParameters)}
    internal = {"collapse_run", "x0", "v0"}  # set by the library or by --restart
    assert set(fields) - internal <= set(options), set(fields) - internal - set(options)
    for name, default in fields.items():
        if name in internal:
            continue
        action = options[name]
        parsed = action.default if action.default is not None else None
        assert (tuple(parsed) if isinstance(parsed, (list, tuple)) else parsed) == default, (name, parsed, default)
        # a default the help text states is the one argparse uses
        match = re.search(r"\(default ([^:)]+)\)", action.help or "")
        if match:
            assert float(match.group(1)) == default if isinstance(default, float) else match.group(1) == str(default), (name, action.help)
    # and the installed command prints it
    proc = subprocess.run([sys.executable, "-m", "granular_gas.cli", "simulate", "--help"], capture_output=True, text=True)
    assert proc.returncode == 0 and all(f"--{name.replace('_', '-')}" in proc.stdout for name in set(fields) - internal)


def test_ring_final_state_restarts():
    # on a ring the final state starts at the grain nearest 0, so it is a valid x0
    ds = gg.simulate(n=200, length=200.0, alpha=0.95, boundary="periodic", tau_end=30, final_state=True, snapshot_tau=[30], seed=8)
    x, v = ds.x_final.values, ds.v_final.values
    assert np.all(np.diff(x) >= 0) and 0 <= x[0] and x[-1] < 200.0
    # the same grains as the snapshot, up to the rotation of labels
    np.testing.assert_array_equal(np.sort(x), np.sort(ds.x.values[0]))
    np.testing.assert_array_equal(np.sort(v), np.sort(ds.v.values[0]))
    again = gg.simulate(x0=x, v0=v, length=200.0, alpha=0.95, boundary="periodic", tau_end=1, record_tau=[0, 1])
    assert np.isclose(float(again.ln_T[0]), float(ds.attrs["final_ln_T"]), rtol=1e-12)


def test_the_run_layer_is_layered():
    # the driver runs without xarray and pandas (a simulation job can leave
    # them out); output formats a result and does not import the driver
    def loaded(module, names):
        code = f"import sys, {module}; print(*[m in sys.modules for m in {names!r}])"
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()

    assert loaded("granular_gas.driver", ("xarray", "pandas", "granular_gas.output")) == ["False"] * 3
    assert loaded("granular_gas.output", ("granular_gas.driver", "granular_gas.simulation")) == ["False"] * 2
