"""What a newcomer meets first: the README's examples reach what they ask for,
a run that stops early says what it could not record, --help gives every
default, and run files say which software made them."""

import re
import shlex
import subprocess
import sys
import warnings

import pytest

import granular_gas as gg
from granular_gas.cli import build_parser
from granular_gas.driver import RunStoppedEarly

from conftest import ROOT


def readme_block(lang):
    text = (ROOT / "README.md").read_text()
    return re.findall(rf"```{lang}\n(.*?)```", text, re.S)


def test_the_readme_python_example_reaches_its_tau_without_a_collapse(tmp_path, monkeypatch):
    code = next(b for b in readme_block("python") if "gg.simulate(" in b)
    monkeypatch.chdir(tmp_path)
    scope = {}
    with warnings.catch_warnings():
        warnings.simplefilter("error", RunStoppedEarly)
        exec(compile(code, "README.md", "exec"), scope)
    ds = scope["ds"]
    assert ds.attrs["status"] == "tau_end" and "missing_records" not in ds.attrs
    assert ds.attrs["slow_collapse_detected"] == 0 and ds.attrs["collapse_detected"] == 0
    assert (tmp_path / "run.nc").exists()


def test_the_readme_cli_example_reaches_its_tau(tmp_path):
    block = next(b for b in readme_block("bash") if "granular-gas simulate --n" in b)
    # each command of the block in turn (continued lines joined, comments dropped): simulate, then show
    commands = [shlex.split(line, comments=True) for line in block.replace("\\\n", " ").splitlines() if line.strip()]
    assert [argv[:2] for argv in commands] == [["granular-gas", "simulate"], ["granular-gas", "show"]]
    for argv in commands:
        proc = subprocess.run([sys.executable, "-m", "granular_gas.cli", *argv[1:]], cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, f"{' '.join(argv)}: {proc.stderr}"
        assert "warning" not in proc.stderr.lower()
    ds = gg.open_run(tmp_path / "run.nc")
    assert ds.attrs["status"] == "tau_end" and ds.attrs["slow_collapse_detected"] == 0
    assert f"tau_end: {ds.attrs['status_message']}" in proc.stdout  # what show printed
    assert (tmp_path / "lnT.png").read_bytes()[:4] == b"\x89PNG"


def test_a_run_that_stops_early_warns_and_names_what_is_missing():
    with pytest.warns(RunStoppedEarly, match=r"snapshots at tau 40"):
        ds = gg.simulate(n=1000, length=1000.0, alpha=0.9, tau_end=40, record_tau=range(0, 41, 10), snapshot_tau=[40], max_events=10_000)
    assert ds.attrs["status"] == "event_budget"
    assert "snapshots at tau 40" in ds.attrs["missing_records"] and "temperature records at tau 20, 30, 40" in ds.attrs["missing_records"]


def test_the_cli_warns_on_stderr_and_gives_its_hint_in_cli_syntax(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "granular_gas.cli", "simulate", "--n", "1000", "--length", "1000", "--tau-end", "40",
                           "--snapshot-tau", "40", "--max-events", "10000", "--out", str(tmp_path / "x.nc")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0
    assert "RunStoppedEarly" in proc.stderr and "snapshots at tau 40" in proc.stderr
    assert "regularization='" not in proc.stderr  # no Python syntax in the CLI's messages


def test_help_gives_every_default():
    sub = build_parser()._subparsers._group_actions[0].choices["simulate"]
    for action in sub._actions:
        if action.dest in ("help", "out", "final_state", "quiet"):
            continue
        assert action.help and ("default" in action.help or "required" in action.help), action.dest


def test_run_files_carry_their_software_and_command():
    ds = gg.simulate(n=10, length=10.0, alpha=0.9, tau_end=1)
    for name in ("numpy", "numba", "xarray", "netCDF4", "granular-gas", "python"):
        assert name in ds.attrs["software"]
    assert "command:" in ds.attrs["history"]


def test_a_run_does_not_depend_on_how_it_is_cut_into_kernel_calls(monkeypatch):
    """The driver calls the kernel in chunks sized by wall-clock time; a stop at t_end
    must not depend on where those chunks fall (it did, by an ulp, when the stop
    time was recomputed against the moving clock origin between calls)."""
    import numpy as np

    import granular_gas.driver as D

    finals = []
    for seconds in (1.0, 1e-3):
        monkeypatch.setattr(D, "CHUNK_SECONDS", seconds)
        ds = gg.simulate(n=1000, length=1000.0, alpha=1.0, seed=1, t_end=1e4, final_state=True)
        finals.append((ds.attrs["events"], ds["x_final"].values, ds["v_final"].values))
    assert finals[0][0] == finals[1][0]
    assert np.array_equal(finals[0][1], finals[1][1]) and np.array_equal(finals[0][2], finals[1][2])
