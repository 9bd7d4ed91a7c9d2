"""Output paths and writes: names too long for their temporary file, a real
disk full (issue 24, items 11 and 12)."""

import os
import subprocess
import sys

import pytest

import granular_gas as gg
from granular_gas.atomic import TargetError, check_target, write_text

CLI = [sys.executable, "-m", "granular_gas.cli", "simulate", "--n", "10", "--tau-end", "1"]


def name_max(directory):
    try:
        return os.pathconf(directory, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def test_an_out_name_too_long_for_its_temporary_file_is_refused_before_the_run(tmp_path):
    # the name itself fits (233 + 3 bytes), its temporary name (host, PID, random part added) does not
    name = "c" * (name_max(tmp_path) - 22) + ".nc"
    proc = subprocess.run([*CLI, "--out", name], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert "out" in proc.stderr and "too long" in proc.stderr and f"{name_max(tmp_path)}" in proc.stderr
    assert "Traceback" not in proc.stderr and list(tmp_path.iterdir()) == []


def test_the_longest_accepted_name_is_written(tmp_path):
    for length in range(name_max(tmp_path), 0, -1):
        name = "d" * (length - 4) + ".csv"
        try:
            check_target(tmp_path / name)
        except TargetError as err:
            assert "too long" in str(err)
            continue
        break
    write_text(tmp_path / name, "x\n")
    assert (tmp_path / name).read_text() == "x\n"
    assert len(name) > 150  # the host name and PID are shorter than that
