"""Reliability, by attack: no hang, no deadlock, no lost run, no stale table, no silent corruption.

Each test does what a user, a scheduler or a failing disk might do (issue 13)
and checks the outcome: bad input is refused before any work with a message
naming the parameter and its range; a signal or a kill during a write leaves
the old file and no temporary file; a corrupt or missing run file is named;
the workflow refuses bad names and sizes before it plans a job.
"""

import math
import os
import random
import re
import shutil
import signal
import stat
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

import granular_gas as gg
from granular_gas import ParameterError
from granular_gas.atomic import TargetError, atomic_path, check_target, write_text
from granular_gas.output import CorruptFileError
from conftest import ROOT, copy_workflow, snakemake

CLI = [sys.executable, "-m", "granular_gas.cli", "simulate"]


def cli(*args, timeout=120, **kw):
    return subprocess.run([*CLI, *map(str, args)], capture_output=True, text=True, timeout=timeout, **kw)


def small_run(**kw):
    return gg.simulate(**{**dict(n=100, length=100.0, alpha=0.9, tau_end=2, record_tau=[0, 1, 2], seed=3), **kw})


# -- 1. non-finite or overflowing states are refused before any work ---------
@pytest.mark.parametrize(
    "kw, name, allowed",
    [
        (dict(n=1000, length=1000.0, init="gaussian", v_max=1e308), "v_max", "sqrt(1.8e308 / (4 n))"),
        (dict(n=1000, length=1000.0, init="uniform", v_max=1e308), "v_max", "at most 2.12e+152 at n = 1000"),
        (dict(x0=[0.0, 1.0], v0=[1e308, 0.0], length=2.0), "v0", "the sum of v0^2 is at most 1.8e308 / 4"),
        (dict(n=1000, length=1e308), "length", "1.8e308 / 4"),
        (dict(n=1000, length=1e-300), "length", "n * 2^-969"),
        (dict(n=10, length=10.0, v_max=1e150, t_end=1e300, tau_end=None), "t_end", "float range"),
        (dict(n=10, length=10.0, v_max=1e150, regularization="tc", t_c=1e300), "t_c", "float range"),
    ],
)
def test_overflowing_input_is_refused_with_the_safe_range(kw, name, allowed):
    kw = {"tau_end": 5.0, **kw}
    with pytest.raises(ParameterError) as err:
        gg.RunParameters(**{k: v for k, v in kw.items()})
    assert str(err.value).startswith(name) and allowed in str(err.value), str(err.value)


def test_the_cli_refuses_an_inf_start_instead_of_spinning(tmp_path):
    # on main this ran forever with inf velocities
    proc = cli("--n", 1000, "--length", 1000, "--init", "gaussian", "--v-max", 1e308, "--tau-end", 5,
               "--max-events", 1000, "--wall-time", 5, "--out", tmp_path / "x.nc", timeout=60)
    assert proc.returncode == 2 and "v_max must be" in proc.stderr and "at most" in proc.stderr, proc.stderr
    assert list(tmp_path.iterdir()) == []


def test_the_edges_of_the_safe_range_run_without_inf():
    from granular_gas import params as P

    n = 1000
    for kw in (
        dict(init="uniform", v_max=math.sqrt(P.FLOAT_MAX / (4 * n)), boundary="periodic"),
        dict(init="gaussian", v_max=math.sqrt(P.FLOAT_MAX / (4 * n)) / (P.GAUSS_SIGMAS / math.sqrt(3))),
        dict(v_max=P.V_MAX_MIN, length=P.GAP_MIN * n * 1.01),
        dict(length=P.LENGTH_MAX, boundary="periodic"),
    ):
        ds = gg.simulate(**{"n": n, "length": 1000.0, "tau_end": 5, "record_tau": [0, 5], "max_events": 10**6, "wall_time": 10, **kw})
        assert ds.attrs["status"] == "tau_end", kw
        assert np.all(np.isfinite(ds.ln_T.values)) and np.all(np.isfinite(ds.T.values)), kw


# -- Ctrl-C and SIGTERM during a run ------------------------------------------
@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_during_the_run_stops_it_and_leaves_no_partial_file(tmp_path, signum, status):
    # alpha = 1 never collapses: 2.5e8 collisions, tens of seconds
    proc = subprocess.Popen([*CLI, "--n", "100000", "--length", "100000", "--alpha", "1", "--tau-end", "5000", "--quiet", "--out", "run.nc"],
                            cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    time.sleep(4)
    assert proc.poll() is None
    proc.send_signal(signum)
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise AssertionError("the run did not stop after the signal")
    names = [p.name for p in tmp_path.iterdir()]
    if proc.returncode == status:  # stopped: nothing written
        assert names == [] and "Traceback" not in err, err
    else:  # or stopped early and wrote a complete file that says so
        assert proc.returncode == 0 and names == ["run.nc"], err
        assert gg.open_run(tmp_path / "run.nc").attrs["status"] != "tau_end"


# -- 2 and 5. signals and kills during a write ---------------------------------
def _start_write(tmp_path, script):
    """Start a process that writes tmp_path/run.nc over an old one; return it once its temporary file exists."""
    old = tmp_path / "run.nc"
    gg.write_netcdf(small_run(), old)
    os.chmod(old, 0o640)
    before = old.read_bytes()
    proc = subprocess.Popen(script, cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if [p for p in tmp_path.iterdir() if p.name != "run.nc"]:
            break
        if proc.poll() is not None:
            raise AssertionError(f"the writer ended before writing: {proc.stderr.read()}")
        time.sleep(0.02)
    else:
        proc.kill()
        raise AssertionError("no temporary file appeared")
    time.sleep(0.2)  # inside the writer
    return proc, old, before


BIG = ["--n", 200_000, "--length", 200_000, "--tau-end", 1, "--snapshot-tau", "0:1:0.05", "--quiet", "--out", "run.nc"]


@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_during_the_write_keeps_the_old_file_and_never_deadlocks(tmp_path, signum, status):
    # on main, SIGINT here deadlocked inside xarray's lock, and SIGTERM left run.nc.*.tmp
    proc, old, before = _start_write(tmp_path, [*CLI, *map(str, BIG)])
    proc.send_signal(signum)
    try:
        proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise AssertionError("deadlock: the writer did not stop after the signal")
    assert proc.returncode == status, proc.stderr.read()
    assert old.read_bytes() == before and stat.S_IMODE(old.stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]
    gg.open_run(old)


def test_a_second_signal_during_the_write_stops_at_once(tmp_path):
    proc, old, before = _start_write(tmp_path, [*CLI, *map(str, BIG)])
    proc.send_signal(signal.SIGINT)
    # the first is acted on when the writer's current C call returns: its temporary file goes
    deadline = time.monotonic() + 60
    while [p for p in tmp_path.iterdir() if p.name != "run.nc"] and time.monotonic() < deadline:
        time.sleep(0.01)
    assert proc.poll() is None, "the write ended before the second signal; make it bigger"
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=60)  # a deadlock would hang here
    # -SIGINT: the second signal ended it at once; 130: the first one's clean exit won the race
    # (it can finish between the poll above and the second signal): either way stopped, old file kept
    assert proc.returncode in (-signal.SIGINT, 130)
    assert old.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_sigterm_in_a_library_write_ends_the_process_as_sigterm_does(tmp_path):
    # a workflow job (no CLI, default SIGTERM): cleaned up, then killed by the signal
    code = (
        "import granular_gas as gg, numpy as np;"
        "ds = gg.simulate(n=200000, length=2e5, tau_end=1, snapshot_tau=np.arange(0, 1.01, 0.05));"
        "gg.write_netcdf(ds, 'run.nc')"
    )
    proc, old, before = _start_write(tmp_path, [sys.executable, "-c", code])
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=120)
    assert proc.returncode == -signal.SIGTERM
    assert old.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_kill_9_leaves_a_hidden_temporary_file_that_the_next_write_removes(tmp_path):
    proc, old, before = _start_write(tmp_path, [*CLI, *map(str, BIG)])
    proc.kill()
    proc.wait(timeout=60)
    left = [p.name for p in tmp_path.iterdir() if p.name != "run.nc"]
    assert old.read_bytes() == before
    assert len(left) == 1 and left[0].startswith(".run.nc.") and left[0].endswith(".tmp"), left
    gg.write_netcdf(small_run(), old)  # the next write of the same file cleans up after the dead process
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_files_get_the_umask_mode_and_replaced_files_keep_theirs(tmp_path):
    old_umask = os.umask(0o002)
    try:
        gg.write_netcdf(small_run(), tmp_path / "a.nc")
        write_text(tmp_path / "a.csv", "x\n1\n")
    finally:
        os.umask(old_umask)
    # mkstemp made every file 0600 whatever the umask
    assert stat.S_IMODE((tmp_path / "a.nc").stat().st_mode) == 0o664
    assert stat.S_IMODE((tmp_path / "a.csv").stat().st_mode) == 0o664
    os.chmod(tmp_path / "a.nc", 0o644)
    gg.write_netcdf(small_run(seed=4), tmp_path / "a.nc")
    assert stat.S_IMODE((tmp_path / "a.nc").stat().st_mode) == 0o644


def test_a_failed_write_disk_full_keeps_the_old_file(tmp_path, monkeypatch):
    import errno

    path = tmp_path / "run.nc"
    gg.write_netcdf(small_run(), path)
    before = path.read_bytes()

    def full(self, *a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("xarray.Dataset.to_netcdf", full)
    with pytest.raises(OSError, match="No space left"):
        gg.write_netcdf(small_run(seed=5), path)
    assert path.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["run.nc"]


# -- 3. the output path is checked before the run ------------------------------
def _unwritable_dir(tmp_path):
    if os.geteuid() == 0:  # root writes anywhere but on read-only file systems
        return "/proc"
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o500)
    return str(d)


@pytest.mark.parametrize("kind", ["read-only directory", "a directory", "empty", "parent is a file", "missing parent in read-only"])
def test_an_unwritable_target_is_refused_before_the_run(tmp_path, kind):
    ro = _unwritable_dir(tmp_path)
    (tmp_path / "afile").write_text("x")
    out = {
        "read-only directory": f"{ro}/run.nc",
        "a directory": str(tmp_path),
        "empty": "",
        "parent is a file": str(tmp_path / "afile" / "run.nc"),
        "missing parent in read-only": f"{ro}/sub/dir/run.nc",
    }[kind]
    # a run of hours (alpha = 1 never cools): refused after it, the call would time out
    proc = cli("--n", 100_000, "--length", 100_000, "--alpha", 1, "--tau-end", 1e6, "--out", out, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "out must" in proc.stderr or "out " in proc.stderr, proc.stderr
    with pytest.raises(TargetError):
        check_target(out)


def test_a_missing_parent_that_can_be_created_is_accepted(tmp_path):
    out = tmp_path / "new" / "dir" / "run.nc"
    assert check_target(out) == str(out)
    assert not (tmp_path / "new").exists()  # checking creates nothing
    proc = cli("--n", 50, "--length", 50, "--tau-end", 1, "--out", out, "--quiet")
    assert proc.returncode == 0 and out.exists()


def test_atomic_path_leaves_nothing_when_the_body_fails(tmp_path):
    with pytest.raises(RuntimeError):
        with atomic_path(tmp_path / "x.txt") as tmp:
            open(tmp, "w").write("half")
            raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


# -- 6. corruption is noticed and named --------------------------------------
@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("corrupt") / "run.nc"
    ds = gg.simulate(n=300, length=300.0, alpha=0.9, tau_end=5, record_tau=np.linspace(0, 5, 51), snapshot_tau=[5], final_state=True, seed=1)
    gg.write_netcdf(ds, path)
    return path, gg.open_run(path)


def test_a_flipped_bit_in_the_data_is_named(run_file, tmp_path):
    path, good = run_file
    raw = bytearray(path.read_bytes())
    # the tau coordinate is stored uncompressed: flip a bit of one of its values
    where = bytes(raw).find(good.tau.values.tobytes()[8 * 3 : 8 * 5])
    assert where > 0
    raw[where + 2] ^= 0x10
    bad = tmp_path / "bad.nc"
    bad.write_bytes(bytes(raw))
    with pytest.raises(CorruptFileError, match="bad.nc"):
        gg.open_run(bad)


def test_no_random_byte_flip_changes_the_data_silently(run_file, tmp_path):
    import xarray as xr

    path, good = run_file
    raw = path.read_bytes()
    rng = random.Random(13)
    silent = []
    caught = 0
    bad = tmp_path / "bad.nc"
    for _ in range(300):
        b = bytearray(raw)
        k = rng.randrange(len(b))
        b[k] ^= 1 << rng.randrange(8)
        bad.write_bytes(bytes(b))
        try:
            read = gg.open_run(bad)
        except CorruptFileError as err:
            assert "bad.nc" in str(err)
            caught += 1
            continue
        try:
            xr.testing.assert_identical(read, good)
        except AssertionError:
            silent.append(k)
    assert silent == [] and caught > 0


def test_a_truncated_or_missing_file_is_named(run_file, tmp_path):
    path, _ = run_file
    cut = tmp_path / "cut.nc"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(CorruptFileError, match=r"cut\.nc.*corrupt or truncated"):
        gg.open_run(cut)
    with pytest.raises(FileNotFoundError, match=r"gone\.nc.*does not exist"):
        gg.open_run(tmp_path / "gone.nc")
    # and the command line says so for a restart
    proc = cli("--restart", cut, "--length", 300, "--tau-end", 1, "--out", tmp_path / "r.nc")
    assert proc.returncode == 2 and "cut.nc" in proc.stderr and "truncated" in proc.stderr


# -- 8. size guards ----------------------------------------------------------
def test_n_beyond_the_memory_is_refused_with_the_limit_and_the_override(monkeypatch):
    monkeypatch.setenv("GRANULAR_GAS_MEMORY_LIMIT", "8G")
    with pytest.raises(ParameterError) as err:
        gg.RunParameters(n=2**31 - 2, length=1e9, tau_end=1)
    text = str(err.value)
    assert text.startswith("n must be at most") and "GRANULAR_GAS_MEMORY_LIMIT" in text and "8 GB" in text, text
    # snapshots count
    with pytest.raises(ParameterError, match="with 200 snapshots"):
        gg.RunParameters(n=10**6, length=1e6, tau_end=1, snapshot_tau=np.linspace(0, 1, 200))
    monkeypatch.setenv("GRANULAR_GAS_MEMORY_LIMIT", "none")
    gg.RunParameters(n=2**31 - 2, length=1e9, tau_end=1)
    monkeypatch.delenv("GRANULAR_GAS_MEMORY_LIMIT")
    with pytest.raises(ParameterError, match="this (machine|container)"):
        gg.RunParameters(n=2**31 - 2, length=1e9, tau_end=1)


def test_tau_end_and_grids_have_caps():
    with pytest.raises(ParameterError, match=r"tau_end must be a finite number >= 0 and at most 1\.8e\+13 at n = 1000.*2\^53"):
        gg.RunParameters(n=1000, length=1000.0, tau_end=1e15)
    with pytest.raises(ParameterError, match="record_tau must be .* at most 1,000,000"):
        gg.RunParameters(n=10, length=10.0, tau_end=1, record_tau=np.linspace(0, 1, 1_000_001))
    # linear in the grid's size (about 0.2 s here); a quadratic check would never end.  Enough
    # grains that no two of the 10^6 values fall on one collision (which is refused)
    start = time.monotonic()
    gg.RunParameters(n=4_000_000, length=4e6, tau_end=1, record_tau=np.linspace(0, 1, 1_000_000))
    assert time.monotonic() - start < 30


# -- 9. strict types, and a suggestion for a misspelled keyword ----------------
@pytest.mark.parametrize(
    "change, name, allowed",
    [
        (dict(alpha="0.9"), "alpha", "in (0, 1]"),
        (dict(final_state="no"), "final_state", "True or False"),
        (dict(n="10"), "n", "an integer"),
        (dict(seed=True), "seed", "an integer"),
        (dict(length=[10.0]), "length", "finite number"),
        (dict(boundary=["walls"]), "boundary", "one of"),
        (dict(record_tau="0,1"), "record_tau", "finite tau values"),
        (dict(record_tau=["0", "1"]), "record_tau", "finite tau values"),
    ],
)
def test_wrong_types_are_refused(change, name, allowed):
    with pytest.raises(ParameterError) as err:
        gg.simulate(**{**dict(n=10, length=10.0, tau_end=1.0), **change})
    assert str(err.value).startswith(name) and allowed in str(err.value), str(err.value)


def test_a_misspelled_keyword_gets_a_suggestion():
    with pytest.raises(ParameterError) as err:
        gg.simulate(n=10, length=10.0, tau_end=1.0, alfa=0.9)
    text = str(err.value)
    assert text.startswith("alfa is not a parameter") and "did you mean 'alpha'?" in text and "__init__" not in text
    with pytest.raises(ParameterError, match="did you mean 'tau_end'"):
        gg.RunParameters(n=10, length=10.0, tauend=1.0)


@pytest.mark.parametrize("grid", ["0:inf:1", "0:nan:1", "0:1e300:1e-300", "0,inf", "5:1:1"])
def test_a_bad_cli_grid_is_a_message_not_a_traceback(tmp_path, grid):
    proc = cli("--n", 10, "--length", 10, "--tau-end", 1, "--record-tau", grid, "--out", tmp_path / "x.nc")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and "grid" in proc.stderr, proc.stderr


# -- the workflow on a bare copy (bad configs: tests/test_config.py) --------------
@pytest.fixture(scope="module")
def bare_workflow(tmp_path_factory):
    wd = tmp_path_factory.mktemp("wf-bare")
    copy_workflow(wd)
    (wd / "quick.orig").write_text((wd / "quick.yaml").read_text())
    return wd


def _full_ensemble(**change):
    base = yaml.safe_load((ROOT / "config.yaml").read_text())["ensembles"]["haff_gauss"]
    return {**base, "n": [100], "alpha": [0.9], **change}


# -- 6 and 7 in the workflow: deleted and corrupt run files, interrupted runs --
RUN = "out/runs/haff/n~300/alpha~0.9/seed~0.nc"
SERIES = "out/series/haff/n~300/alpha~0.9.nc"


@pytest.fixture(scope="module")
def built(bare_workflow):
    """The bare copy with one series and its runs built for real (a few seconds, not the whole preset)."""
    wd = bare_workflow
    (wd / "quick.yaml").write_text((wd / "quick.orig").read_text())
    snakemake(wd, "--", SERIES)
    assert "Nothing to be done" in snakemake(wd, "-n", "--", SERIES).stdout
    return wd


@pytest.mark.workflow
def test_a_deleted_run_file_is_named_and_rebuilt_by_the_documented_command(built, tmp_path):
    wd = built
    run = wd / RUN
    backup = tmp_path / "run.nc"
    shutil.copy2(run, backup)
    run.unlink()
    try:
        proc = snakemake(wd, "-n", "--", SERIES)
        # Snakemake's rule: a deleted intermediate is rebuilt only when a consumer must rerun
        assert "Nothing to be done" in proc.stdout
        assert "missing now (deleted?)" in proc.stderr and RUN in proc.stderr, proc.stderr[-2000:]
        jobs = snakemake(wd, "-n", "--", RUN).stdout
        assert re.search(r"^simulate\s+1\s*$", jobs, re.M) and re.search(r"^total\s+1\s*$", jobs, re.M), jobs[-1500:]
    finally:
        shutil.copy2(backup, run)
    assert "Nothing to be done" in snakemake(wd, "-n", "--", SERIES).stdout


@pytest.mark.workflow
def test_a_corrupt_run_file_stops_its_reader_with_its_name(built, tmp_path):
    wd = built
    run, series = wd / RUN, wd / SERIES
    keep_run, keep_series = tmp_path / "run.nc", tmp_path / "series.nc"
    shutil.copy2(run, keep_run)
    shutil.copy2(series, keep_series)
    try:
        run.write_bytes(keep_run.read_bytes()[: keep_run.stat().st_size // 2])
        proc = snakemake(wd, "--cores", "1", "--forcerun", "series", "--", SERIES, check=False, cores=False)
        text = proc.stdout + proc.stderr
        assert proc.returncode != 0 and "corrupt or truncated" in text and "seed~0.nc" in text, text[-3000:]
        # delete it, and the same command rebuilds it first
        run.unlink()
        jobs = snakemake(wd, "-n", "--", SERIES).stdout
        assert re.search(r"^simulate\s+1\s*$", jobs, re.M) and re.search(r"^series\s+1\s*$", jobs, re.M), jobs[-1500:]
    finally:
        for keep, path in ((keep_run, run), (keep_series, series)):
            path.parent.mkdir(parents=True, exist_ok=True)  # Snakemake removes a failed job's empty folders
            shutil.copy2(keep, path)
    assert "Nothing to be done" in snakemake(wd, "-n", "--", SERIES).stdout


def _slow_target(wd):
    cfg = yaml.safe_load((wd / "quick.yaml").read_text())
    cfg["ensembles"]["slow"] = _full_ensemble(n=[1_000_000], tau_end=200.0, haff_times=None, record={"temperature": {"points": 11}})
    cfg["ensembles"]["slow"].pop("haff_times")
    (wd / "quick.yaml").write_text(yaml.safe_dump(cfg))
    return "out/runs/slow/n~1000000/alpha~0.9/seed~0.nc", wd / "out/logs/simulate/slow/n~1000000/alpha~0.9/seed~0.log"


def _start_and_stop(wd, target, log, signum):
    from conftest import workflow_env

    cmd = [sys.executable, "-m", "snakemake", "--cores", "1", "--configfile", "quick.yaml", "--", target]
    proc = subprocess.Popen(cmd, cwd=wd, env=workflow_env(wd), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    while not log.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
    time.sleep(1.0)
    assert proc.poll() is None, proc.stdout.read()
    os.killpg(proc.pid, signum)  # the terminal's Ctrl-C or kill -9 reach the whole group
    out, _ = proc.communicate(timeout=120)
    return out


@pytest.mark.workflow
def test_an_interrupted_workflow_resumes_as_the_readme_says(built):
    wd = built
    original = (wd / "quick.yaml").read_text()
    target, log = _slow_target(wd)
    try:
        # kill -9: the lock stays; --unlock, and nothing else, resumes
        _start_and_stop(wd, target, log, signal.SIGKILL)
        assert not (wd / target).exists()
        proc = snakemake(wd, "--cores", "1", "--", target, check=False, cores=False)
        assert proc.returncode != 0 and "--unlock" in proc.stdout + proc.stderr
        snakemake(wd, "--unlock", cores=False)
        jobs = snakemake(wd, "-n", "--", target).stdout
        assert re.search(r"^simulate\s+1\s*$", jobs, re.M) and "rerun-incomplete" not in jobs
        # Ctrl-C: Snakemake stops its jobs and unlocks; the same command resumes
        log.unlink()
        _start_and_stop(wd, target, log, signal.SIGINT)
        locks = wd / ".snakemake" / "locks"
        assert not (wd / target).exists() and not (locks.exists() and list(locks.iterdir()))
        proc = snakemake(wd, "-n", "--", target)
        assert re.search(r"^simulate\s+1\s*$", proc.stdout, re.M) and "rerun-incomplete" not in proc.stdout + proc.stderr
    finally:
        (wd / "quick.yaml").write_text(original)
    # the page that says what to do, and the README's link to it
    page = (ROOT / "docs" / "what-happens-when.md").read_text()
    assert "--unlock" in page and "--rerun-incomplete" in page and page.startswith("# What happens when")
    assert "(docs/what-happens-when.md)" in (ROOT / "README.md").read_text()


def test_a_corrupt_string_heap_is_refused_before_hdf5_reads_it(run_file, tmp_path):
    """Some flipped bytes (a string attribute's global heap) made the HDF5 library
    loop for minutes inside open: the file's own byte checksum is checked first."""
    path, _ = run_file
    raw = bytearray(path.read_bytes())
    # every byte of the file, HDF5 structure included, is covered: flip one in each tenth
    for k in range(0, len(raw) - 100, max(1, len(raw) // 10)):
        b = bytearray(raw)
        b[k] ^= 0x10
        bad = tmp_path / "bad.nc"
        bad.write_bytes(bytes(b))
        start = time.monotonic()
        with pytest.raises(CorruptFileError, match=r"bad\.nc"):
            gg.open_run(bad)
        assert time.monotonic() - start < 30  # refused in milliseconds; HDF5 itself looped for minutes


def test_editing_only_the_layout_recompiles_the_kernels(tmp_path):
    # numba would reload a cached kernel as long as its own file is unchanged,
    # with the layout's old indices frozen into it; the cache is keyed on all
    # of impl/ (impl/jit.py).  A kernel compiled and cached, then H and V
    # swapped in layout.py alone: the kernel must follow the new layout
    shutil.copytree(ROOT / "src", tmp_path / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    code = ("import numpy as np; from granular_gas.impl import engine, layout as L;"
            "rec = np.zeros((3, L.REC_NCOL)); rec[:, L.H] = [1.0, 2.0, 3.0]; out = np.empty(3);"
            "engine.gaps_at(0.0, rec, np.zeros(2, dtype=np.int32), np.zeros((1, L.C_NCOL)), np.zeros(L.P_NINT, dtype=np.int64), out);"
            " print(out.tolist())")
    env = dict(os.environ, PYTHONPATH=str(tmp_path / "src"), GRANULAR_GAS_NUMBA_CACHE="1")
    env.pop("NUMBA_CACHE_DIR", None)

    def gaps():
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout.strip()

    assert gaps() == "[1.0, 2.0, 3.0]"
    assert list((tmp_path / "src" / "granular_gas" / "impl" / "__pycache__").glob("engine.gaps_at-*.nbc"))  # cached
    layout = tmp_path / "src" / "granular_gas" / "impl" / "layout.py"
    text = layout.read_text()
    assert "\nH = 0 " in text and "\nV = 1 " in text
    layout.write_text(text.replace("\nH = 0 ", "\nH = 1 ").replace("\nV = 1 ", "\nV = 0 "))
    assert gaps() == "[1.0, 2.0, 3.0]"
