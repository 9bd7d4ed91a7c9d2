"""numba's on-disk cache: a read-only install without a writable cache
folder, and damaged cache files (issue 24, item 13)."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

# compiles one small kernel (a second or two), and prints its result
SMALL = "import numpy as np; from granular_gas.impl.observe import sum_squares; print('result', sum_squares(np.arange(4.0)))"


def run(code, env, cwd):
    return subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True, text=True, timeout=300)


def cache_env(cache):
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(cache)
    env.pop("GRANULAR_GAS_NUMBA_CACHE", None)
    return env


def entries(cache, suffix):
    return sorted(p for p in pathlib.Path(cache).rglob(f"observe.sum_squares-*{suffix}"))


@pytest.mark.parametrize("damage", ["truncate index", "truncate data", "flip data"])
def test_a_damaged_cache_entry_compiles_again_and_says_so(tmp_path, damage):
    cache = tmp_path / "cache"
    env = cache_env(cache)
    first = run(SMALL, env, tmp_path)
    assert first.returncode == 0 and "result 14.0" in first.stdout, first.stderr
    (index,) = entries(cache, ".nbi")
    (data,) = entries(cache, ".nbc")
    path = index if "index" in damage else data
    raw = bytearray(path.read_bytes())
    if damage.startswith("truncate"):
        raw = raw[: len(raw) // 2]
    elif damage.startswith("flip"):
        raw[len(raw) * 3 // 4] ^= 0x10
    else:
        raw = b""
    path.write_bytes(bytes(raw))
    second = run(SMALL, env, tmp_path)
    assert second.returncode == 0 and "result 14.0" in second.stdout, second.stderr[-2000:]
    assert "numba cache" in second.stderr and "compil" in second.stderr, second.stderr[-2000:]
    # the entry was rewritten: the next run loads it, silently
    third = run(SMALL, env, tmp_path)
    assert third.returncode == 0 and "result 14.0" in third.stdout and "numba cache" not in third.stderr, third.stderr[-2000:]


def test_a_read_only_install_without_a_cache_folder_compiles_and_says_so(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("a read-only file system needs root (mount -t tmpfs, remount ro)")
    where = tmp_path / "ro"
    where.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64m", "tmpfs", str(where)], capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    try:
        shutil.copytree(ROOT / "src" / "granular_gas", where / "granular_gas", ignore=shutil.ignore_patterns("__pycache__"))
        (where / "home").mkdir()
        subprocess.run(["mount", "-o", "remount,ro", str(where)], check=True)
        env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "GRANULAR_GAS_"))}
        env.update(PYTHONPATH=str(where), HOME=str(where / "home"), XDG_CACHE_HOME=str(where / "home" / ".cache"),
                   PYTHONDONTWRITEBYTECODE="1")
        proc = run(SMALL + "; import granular_gas, inspect; print(inspect.getfile(granular_gas))", env, tmp_path)
        assert proc.returncode == 0, proc.stderr[-2000:]
        assert "result 14.0" in proc.stdout and str(where) in proc.stdout
        assert "numba cache" in proc.stderr and "NUMBA_CACHE_DIR" in proc.stderr, proc.stderr[-2000:]
        assert proc.stderr.count("numba cache") == 1  # once, not once per kernel
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True)
