"""Bad input: one clear error naming the parameter and its range, before any work."""

import math
import subprocess
import sys

import numpy as np
import pytest

import granular_gas as gg
from granular_gas import ParameterError

GOOD = dict(n=10, length=10.0, alpha=0.9, tau_end=1.0)

BAD = [
    ("alpha", dict(alpha=0.0), "in (0, 1]"),
    ("alpha", dict(alpha=1.5), "in (0, 1]"),
    ("alpha", dict(alpha=math.nan), "in (0, 1]"),
    ("wall_alpha", dict(wall_alpha=-0.1), "in (0, 1]"),
    ("n", dict(n=0), "an integer in [1, "),
    ("n", dict(n=2.5), "an integer in [1, "),
    ("length", dict(length=0.0), "> 0"),
    ("length", dict(length=-3.0), "> 0"),
    ("length", dict(length=math.inf), "> 0"),
    ("v_max", dict(v_max=math.inf), ">= 0"),
    ("v_max", dict(v_max=-1.0), ">= 0"),
    ("boundary", dict(boundary="box"), "'walls', 'periodic'"),
    ("init", dict(init="maxwell"), "'uniform', 'gaussian'"),
    ("tau_end", dict(tau_end=-1.0), ">= 0"),
    ("tau_end", dict(tau_end=math.inf), "finite"),
    ("t_end", dict(t_end=math.nan), ">= 0"),
    ("record_tau", dict(record_tau=[0, 2, 1]), "strictly increasing"),
    ("record_tau", dict(record_tau=[0, 0.5, 0.5]), "strictly increasing"),
    ("record_tau", dict(record_tau=[0, 5]), "within [0, tau_end"),
    ("snapshot_tau", dict(snapshot_tau=[-1]), ">= 0"),
    ("histogram_bins", dict(histogram_bins=0), "[1, 100000]"),
    ("regularization", dict(regularization="soft"), "'none', 'tc', 'cutoff'"),
    ("t_c", dict(regularization="tc"), "> 0"),
    ("t_c", dict(regularization="tc", t_c=-1.0), "> 0"),
    ("t_c", dict(t_c=1.0), "left out unless"),
    ("delta", dict(regularization="cutoff"), "> 0"),
    ("on_collapse", dict(on_collapse="ignore"), "'stop', 'continue'"),
    ("seed", dict(seed=-1), "an integer in [0, "),
    ("max_events", dict(max_events=0), ">= 1"),
    ("wall_time", dict(wall_time=0.0), "> 0"),
]


@pytest.mark.parametrize("name, change, allowed", BAD, ids=[f"{b[0]}-{i}" for i, b in enumerate(BAD)])
def test_bad_parameter_is_named_with_its_range(name, change, allowed):
    with pytest.raises(ParameterError) as err:
        gg.simulate(**{**GOOD, **change})
    text = str(err.value)
    assert text.startswith(name), text
    assert allowed in text, text


def test_nothing_ends_the_run():
    with pytest.raises(ParameterError, match="tau_end"):
        gg.simulate(n=10, length=10.0)


@pytest.mark.parametrize(
    "x0, v0, name, allowed",
    [
        ([0.0, 2.0, 1.0], [0, 0, 0], "x0", "sorted"),
        ([0.0, 11.0], [0, 0], "x0", "inside [0, L]"),
        ([-1.0, 1.0], [0, 0], "x0", "inside [0, L]"),
        ([0.0, np.nan], [0, 0], "x0", "finite"),
        ([0.0, 1.0], [0, np.inf], "v0", "finite"),
        ([0.0, 1.0], [0, 0, 0], "x0 and v0", "equal length"),
    ],
)
def test_bad_initial_state(x0, v0, name, allowed):
    with pytest.raises(ParameterError) as err:
        gg.simulate(x0=x0, v0=v0, length=10.0, tau_end=1.0)
    assert str(err.value).startswith(name) and allowed in str(err.value)


def test_ring_positions_exclude_l():
    with pytest.raises(ParameterError, match=r"x0 must be inside \[0, L\)"):
        gg.simulate(x0=[0.0, 10.0], v0=[1, -1], length=10.0, boundary="periodic", tau_end=1.0)


def test_only_one_of_x0_v0():
    with pytest.raises(ParameterError, match="x0 and v0"):
        gg.simulate(x0=[1.0], length=10.0, tau_end=1.0)


def test_unknown_keyword():
    with pytest.raises(ParameterError, match="temperature"):
        gg.simulate(temperature=3, **GOOD)


def test_cli_rejects_bad_input_and_writes_nothing(tmp_path):
    out = tmp_path / "run.nc"
    proc = subprocess.run(
        [sys.executable, "-m", "granular_gas.cli", "simulate", "--n", "10", "--length", "10", "--alpha", "1.5", "--tau-end", "1", "--out", str(out)],
        capture_output=True, text=True,
    )
    assert proc.returncode == 2
    assert "alpha must be in (0, 1]" in proc.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_cli_rejects_a_bad_grid(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "granular_gas.cli", "simulate", "--n", "10", "--tau-end", "1", "--record-tau", "0:1:0", "--out", str(tmp_path / "x.nc")],
        capture_output=True, text=True,
    )
    assert proc.returncode == 2
    assert "step of a grid must be > 0" in proc.stderr
