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


# -- item 12: a real full disk -------------------------------------------------
@pytest.fixture
def small_disk(tmp_path):
    """A 1 MB tmpfs (root and mount(8) needed; skipped otherwise)."""
    where = tmp_path / "disk"
    where.mkdir()
    if os.geteuid() != 0:
        pytest.skip("a real small file system needs root (mount -t tmpfs)")
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(where)], capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot mount a 1 MB tmpfs here: {proc.stderr.strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True)


BIG = ["--n", "100000", "--length", "100000", "--tau-end", "0.01", "--snapshot-tau", "0", "--quiet"]  # about 2.4 MB of arrays


def test_a_full_disk_keeps_the_old_file_and_says_so(small_disk):
    cli = [sys.executable, "-m", "granular_gas.cli", "simulate"]
    target = small_disk / "run.nc"
    subprocess.run([*cli, "--n", "10", "--tau-end", "1", "--quiet", "--out", str(target)], check=True, timeout=300)
    before = target.read_bytes()
    proc = subprocess.run([*cli, *BIG, "--out", str(target)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    assert "could not write" in proc.stderr and "No space left on device" in proc.stderr, proc.stderr
    assert target.read_bytes() == before and [p.name for p in small_disk.iterdir()] == ["run.nc"]


def test_a_full_disk_is_an_oserror_of_write_netcdf(small_disk):
    import errno

    ds = gg.simulate(n=100000, length=100000, tau_end=0.01, snapshot_tau=[0])
    with pytest.raises(OSError) as info:
        gg.write_netcdf(ds, small_disk / "run.nc")
    assert info.value.errno == errno.ENOSPC and "run.nc" in str(info.value)
    assert list(small_disk.iterdir()) == []


# -- item 15: the command line --------------------------------------------------
def test_a_negative_grid_start_is_a_grid_not_a_flag(tmp_path):
    proc = subprocess.run([*CLI, "--record-tau", "-0.5:1:0.5", "--out", "r.nc"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2
    assert "record_tau must be finite tau values >= 0" in proc.stderr, proc.stderr
    assert "expected one argument" not in proc.stderr and list(tmp_path.iterdir()) == []


def test_restart_from_a_file_of_another_program_does_not_advise_deleting_it(tmp_path):
    other = tmp_path / "notes.txt"
    other.write_text("not a run\n")
    proc = subprocess.run([*CLI, "--restart", str(other), "--out", "r.nc"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2
    assert "restart must name a run file written with --final-state" in proc.stderr, proc.stderr
    assert "delete" not in proc.stderr and other.read_text() == "not a run\n"


def test_an_out_name_the_netcdf_library_cannot_take_is_refused_before_the_run(tmp_path):
    # a name that is not UTF-8 (a Latin-1 'é', as a non-UTF-8 locale passes it) reaches Python
    # with surrogates, which netCDF's C library cannot be given
    proc = subprocess.run([*CLI, "--out", b"caf\xe9.nc"], cwd=tmp_path, capture_output=True, timeout=300)
    err = proc.stderr.decode(errors="replace")
    assert proc.returncode == 2, err
    assert "out" in err and "UTF-8" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
