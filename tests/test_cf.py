"""Run files a standard checker accepts: the IOOS compliance-checker's CF 1.10 suite
finds no error and no warning in any kind of file the package writes; a file
with the older variable names still opens, saying what changed."""

import json
import warnings

import numpy as np
import pytest
import xarray as xr
from compliance_checker.runner import CheckSuite, ComplianceChecker

import granular_gas as gg
from granular_gas.analysis.ensemble import temperature_series
from granular_gas.runfile import RenamedVariablesWarning
from granular_gas.sticky import simulate_sticky

SUITE = "cf:1.10"
with warnings.catch_warnings():  # the checker's other suites warn that they are deprecated
    warnings.simplefilter("ignore", DeprecationWarning)
    CheckSuite.load_all_available_checkers()  # what its command line does first (a class-wide registry)
BASE = dict(n=200, length=200.0, alpha=0.9, tau_end=4, seed=1)

# one file of each kind: what a config's `record:` options and the other writers can put in a run file
KINDS = {
    "records": lambda: gg.simulate(**BASE, record_tau=[0, 1, 2, 3, 4]),
    "snapshots": lambda: gg.simulate(**BASE, snapshot_tau=[1, 2]),
    "histograms": lambda: gg.simulate(**BASE, histogram_tau=[1, 2]),
    "moments": lambda: gg.simulate(**BASE, moments_tau=[1, 2]),
    "final state": lambda: gg.simulate(**BASE, final_state=True),
    "nothing recorded": lambda: gg.simulate(**BASE),
    "collapsed": lambda: gg.simulate(n=50, length=50.0, alpha=0.3, tau_end=50, record_tau=[0, 1, 2], seed=1),
    "ring, TC model": lambda: gg.simulate(**{**BASE, "boundary": "periodic"}, regularization="tc", t_c=1e-6,
                                          record_tau=[0, 1, 2], snapshot_tau=[2], histogram_tau=[2], moments_tau=[2], final_state=True),
    "sticky gas": lambda: simulate_sticky(n=100, length=100.0, seed=1, t_end=10.0, record_t=[1, 2, 5, 10]),
    "ensemble series": lambda: temperature_series([gg.simulate(**{**BASE, "seed": s}, record_tau=[0, 1, 2, 3, 4]) for s in (1, 2)]),
}


def cf_problems(path, tmp_path):
    """The checker's errors (high priority) and warnings (medium priority), as '[level] section: message' lines."""
    report = tmp_path / f"{path.stem}.cf.json"
    ComplianceChecker.run_checker(str(path), [SUITE], verbose=0, criteria="normal", output_filename=str(report), output_format="json")
    result = json.loads(report.read_text())[SUITE]
    problems = []
    for level, key in (("error", "high_priorities"), ("warning", "medium_priorities")):
        for check in result[key]:
            scored, possible = check["value"] if isinstance(check["value"], list) else (int(check["value"]), 1)
            if scored < possible or check["msgs"]:
                problems += [f"[{level}] {check['name']}: {msg}" for msg in check["msgs"] or ["(no message)"]]
    # the counts the checker reports itself, so that a failure without messages is not missed
    return problems, result["high_count"] + result["medium_count"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_of_run_file_passes_the_cf_checker(kind, tmp_path):
    ds = KINDS[kind]()
    if kind == "collapsed":
        assert ds.attrs["collapse_detected"] == 1  # its collapse attributes are in the checked file
    path = tmp_path / f"{kind.replace(' ', '_').replace(',', '')}.nc"
    gg.write_netcdf(ds, path)
    problems, count = cf_problems(path, tmp_path)
    assert not problems and count == 0, f"{SUITE} on a {kind} file:\n" + "\n".join(problems)


def test_the_checker_finds_what_the_files_used_to_have(tmp_path):
    # the control: a file with the older defects (a coordinate with a _FillValue,
    # names equal but for case) is reported, so a pass above is not a checker that sees nothing
    path = tmp_path / "old.nc"
    ds = xr.Dataset({"T": ("tau", [1.0, 0.5], {"units": "1", "long_name": "temperature"}),
                     "t": ("tau", [0.0, 1.0], {"units": "1", "long_name": "time"})},
                    coords={"tau": ("tau", [0.0, 1.0], {"units": "1", "long_name": "collisions per grain"})},
                    attrs={"Conventions": "CF-1.10", "title": "old", "history": "test"})
    ds.to_netcdf(path, engine="netcdf4")
    problems, count = cf_problems(path, tmp_path)
    text = "\n".join(problems)
    assert "[error]" in text and "'tau' must not have the _FillValue" in text, text
    assert "[warning]" in text and "Duplicate variables named: t" in text, text
    assert count >= 2


def test_a_file_with_the_older_names_opens_under_the_current_ones(tmp_path):
    ds = gg.simulate(**BASE, record_tau=[0, 1, 2, 3, 4])
    path = tmp_path / "old_names.nc"
    gg.write_netcdf(ds.rename({"physical_time": "t", "ln_physical_time": "ln_t"}), path)  # as written before the renaming
    with pytest.warns(RenamedVariablesWarning, match=r"'t' -> 'physical_time', 'ln_t' -> 'ln_physical_time'") as caught:
        read = gg.open_run(path)
    assert str(path) in str(caught[0].message) and caught[0].filename == __file__  # names the file, points at the caller
    assert "t" not in read.variables and "ln_t" not in read.variables
    np.testing.assert_array_equal(read["physical_time"].values, ds["physical_time"].values)
    np.testing.assert_array_equal(read["ln_physical_time"].values, ds["ln_physical_time"].values)
    assert read.encoding["renamed_variables"] == {"t": "physical_time", "ln_t": "ln_physical_time"}
    # a reader of the package works on it as on a current file
    from granular_gas.analysis.convergence import ln_T_at_time

    ln_t = float(ds["ln_physical_time"].values[2])
    assert ln_T_at_time(read, ln_t) == ln_T_at_time(ds, ln_t)


def test_a_current_file_opens_without_a_warning(tmp_path):
    path = tmp_path / "run.nc"
    gg.write_netcdf(gg.simulate(**BASE, record_tau=[0, 1, 2]), path)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RenamedVariablesWarning)
        read = gg.open_run(path)
    assert "renamed_variables" not in read.encoding
    # no two variable names the same but for case (CF 2.3; the temperature is T, so no time is t)
    names = [str(name).lower() for name in read.variables]
    assert len(names) == len(set(names)), sorted(read.variables)
