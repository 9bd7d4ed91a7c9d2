import contextlib
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys

import numpy as np
import pytest
import yaml

import granular_gas as gg

# A shell without job control starts background commands (`cmd &`) with SIGINT
# ignored, and children inherit that: the tests that press Ctrl-C on a run or
# a workflow would then test nothing (Python keeps an ignored SIGINT ignored).
# Give this process, and so every child it starts, the default disposition.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session", autouse=True)
def _compile_once(tmp_path_factory):
    """Compile the kernels once per test run, so no test pays the JIT alone.

    numba's cache (the package's __pycache__, or NUMBA_CACHE_DIR) is shared by
    every process of the run: pytest-xdist's workers, the CLI and workflow
    subprocesses, and the workflow copies (copy_workflow).  The first worker
    compiles under a lock, the others then load the cache; two processes
    writing one cache entry at once can corrupt it (numba issues 4807, 10128).
    """
    import fcntl

    import compileall

    lock = run_folder(tmp_path_factory) / "granular-gas-compile.lock"
    with open(lock, "w") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        # the package's bytecode too, for the tests' many Python and Snakemake subprocesses
        # (and the workflow copies, which copy __pycache__): with PYTHONDONTWRITEBYTECODE
        # set, as on some CI machines, each would compile every module of it again
        compileall.compile_dir(ROOT / "src" / "granular_gas", quiet=1)
        gg.warm_up()


# tests that share an expensive fixture run on one pytest-xdist worker
# (--dist loadgroup), so that it is built once; all others go where there is room
SHARED_FIXTURES = {"quick_workflow": "quick", "bare_workflow": "bare"}  # fixture -> group


def pytest_collection_modifyitems(config, items):
    for item in items:
        groups = [group for name, group in SHARED_FIXTURES.items() if name in getattr(item, "fixturenames", ())]
        if groups:
            item.add_marker(pytest.mark.xdist_group(groups[0]))
    # longest first, so the short unit tests fill the workers' ends: pytest-xdist
    # hands out the shared groups first, then the other tests in this order (the
    # SLURM test, alone the longest, no longer waits behind a random share of the
    # suite); pytest-randomly's shuffle stays within each class (it runs before)
    items.sort(key=lambda item: 0 if item.get_closest_marker("slurm") else 1 if item.get_closest_marker("workflow") else 2)


def three_grain_collisions(alpha, v=(1, 0, -1), left_first=True, limit=100_000):
    """Exact collision count and final velocities of three grains in open space.

    Rational arithmetic, independent of the engine.  With point grains in 1D
    the order of collisions is forced: once a pair has collided it recedes,
    so the middle grain meets its left and right neighbour in turn until the
    pair whose turn it is no longer approaches.  Returns ``(None, v)`` if the
    sequence passes ``limit`` collisions (a collapse, or too close to one).
    """
    from fractions import Fraction

    a = Fraction(alpha)
    va, vb, vc = (Fraction(x) for x in v)

    def collide(u, w):
        c = (u + w) / 2
        h = a * (u - w) / 2
        return c - h, c + h

    left = left_first
    for count in range(limit + 1):
        if left:
            if not va > vb:
                return count, (va, vb, vc)
            va, vb = collide(va, vb)
        else:
            if not vb > vc:
                return count, (va, vb, vc)
            vb, vc = collide(vb, vc)
        left = not left
    return None, (va, vb, vc)


def assert_decoded_equal(a, b, ignore_attrs=("history", "wall_time_s", "cpu_time_s", "collisions_per_second")):
    """Datasets equal in decoded content (netCDF files are not byte-reproducible)."""
    import xarray as xr

    a = a.copy()
    b = b.copy()
    for key in ignore_attrs:
        a.attrs.pop(key, None)
        b.attrs.pop(key, None)
    xr.testing.assert_identical(a, b)


# -- the workflow in a temporary copy ------------------------------------------
def copy_workflow(dst):
    """Snakefile, config, workflow/ and the package sources (first on PYTHONPATH, so tests can edit them)."""
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / name, dst / name)
    shutil.copytree(ROOT / "workflow", dst / "workflow")
    shutil.copytree(ROOT / "profiles", dst / "profiles")
    # __pycache__ comes along: numba's cache of the kernels compiled by this
    # session (_compile_once) is valid in the copy, as copytree keeps every
    # source's mtime and size (numba's staleness check), so no workflow copy
    # compiles the kernels again; an edited kernel source still recompiles
    shutil.copytree(ROOT / "src", dst / "src", ignore=shutil.ignore_patterns("*.egg-info"))
    quick = yaml.safe_load((ROOT / "workflow/presets/quick.yaml").read_text())
    quick["outdir"] = "out"
    (dst / "quick.yaml").write_text(yaml.safe_dump(quick))


@pytest.fixture
def package_copy(tmp_path, monkeypatch):
    """A copy of the package's sources that granular_gas.studies digests instead of the real ones
    (for tests that edit a source and watch which digests change)."""
    from granular_gas import studies

    root = tmp_path / "granular_gas"
    shutil.copytree(studies.ROOT, root, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(studies, "ROOT", root)
    studies.digest.cache_clear()
    yield root
    studies.digest.cache_clear()


def step_digests(studies):
    """{(study, step): digest} of every step of ``studies``, computed afresh (for tests that edit sources)."""
    from granular_gas import studies as gs

    gs.digest.cache_clear()
    return {(s, step): gs.digest(s, step) for s in studies for step in ("compute", "summarise", "render", "plot")}


@contextlib.contextmanager
def restored(path):
    """``path`` put back byte for byte, with its times, however the block ends
    (a source's mtime is part of numba's cache key: a kept mtime keeps the cache)."""
    data, st = path.read_bytes(), path.stat()
    try:
        yield path
    finally:
        path.write_bytes(data)
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


def workflow_env(wd, extra=None):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(wd / "src") + os.pathsep + env.get("PYTHONPATH", "")
    env.update(extra or {})
    return env


def snakemake(wd, *args, check=True, env=None, timeout=900, cores=True):
    cmd = [sys.executable, "-m", "snakemake"] + (["--cores", "2"] if cores else []) + ["--configfile", "quick.yaml", *args]
    proc = subprocess.run(cmd, cwd=wd, env=workflow_env(wd, env), capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def planned(wd):
    """Jobs a dry run would run, as {rule: count}."""
    out = snakemake(wd, "-n").stdout
    if "Nothing to be done" in out:
        return {}
    table = out.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", table, re.M)}


def run_folder(tmp_path_factory):
    """A folder of this test run shared by all its pytest-xdist workers."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@pytest.fixture(scope="session")
def quick_workflow(tmp_path_factory):
    """A temporary copy of the workflow after one full local run of the quick preset.

    One per test run, not per worker: the first worker that asks builds it
    under a lock, the others wait for it (the SLURM test asks only after its
    own run, so the two quick runs go on side by side).  Its users that edit
    it restore every file, and all of them but the SLURM test's comparison
    run on one worker (SHARED_FIXTURES)."""
    import fcntl

    base = run_folder(tmp_path_factory)
    wd, done = base / "quick-workflow", base / "quick-workflow.done"
    with open(base / "quick-workflow.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.exists():
            shutil.rmtree(wd, ignore_errors=True)
            wd.mkdir()
            copy_workflow(wd)
            snakemake(wd)
            done.write_text("built\n")
    return wd
