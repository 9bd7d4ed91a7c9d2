"""Self-describing, atomic netCDF output and the command line."""

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import granular_gas as gg
from conftest import assert_decoded_equal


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
    for key in ("Conventions", "title", "source", "history", "parameters_hash", "parameters_json", "seed", "status",
                "collisions", "wall_hits", "wall_time_s", "cpu_time_s", "collisions_per_second", "zero_time_collisions",
                "tc_elastic_collisions", "cutoff_elastic_collisions", "collapse_detected", "code_digest"):
        assert key in a, key
    params = json.loads(a["parameters_json"])
    assert params["alpha"] == 0.9 and params["wall_alpha"] == 0.9 and params["n"] == 200
    assert a["parameters_hash"] == gg.RunParameters(**{k: v for k, v in params.items() if k not in ("x0", "v0")}).digest()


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
