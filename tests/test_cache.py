"""Between-workflow caching of run files (docs/workflow.md): two clones on one
SNAKEMAKE_OUTPUT_CACHE, the second of which simulates nothing, and an engine
edit that gives new keys."""

import pytest

import granular_gas as gg
from conftest import assert_decoded_equal, copy_workflow, restored, snakemake

pytestmark = pytest.mark.workflow

# one (n, alpha) of the quick preset's haff ensemble: two seeds at n = 300
TARGET = "out/series/haff/n~300/alpha~0.9.nc"


def clone(tmp_path, name):
    wd = tmp_path / name
    wd.mkdir()
    copy_workflow(wd)
    return wd


def cache_moves(proc):
    """(run files stored into the cache, run files linked from it without being simulated)."""
    log = proc.stdout + proc.stderr
    stored = log.count(" to cache.")  # a finished job's file is moved there, then linked back
    return stored, log.count(" from cache.") - stored


def test_a_second_clone_links_every_run_from_the_cache(tmp_path):
    env = {"SNAKEMAKE_OUTPUT_CACHE": str(tmp_path / "cache")}
    (tmp_path / "cache").mkdir()
    first, second = clone(tmp_path, "first"), clone(tmp_path, "second")
    assert cache_moves(snakemake(first, "--cache", "--", TARGET, env=env)) == (2, 0)
    stored = sorted((tmp_path / "cache").iterdir())
    assert len(stored) == 2, stored  # the two seeds' run files
    proc = snakemake(second, "--cache", "--", TARGET, env=env)
    assert cache_moves(proc) == (0, 2), (proc.stdout + proc.stderr)[-3000:]
    runs = sorted((second / "out" / "runs").rglob("*.nc"))
    assert len(runs) == 2 and all(p.is_symlink() and p.resolve().parent == tmp_path / "cache" for p in runs), runs
    for run in runs:
        assert_decoded_equal(gg.open_run(first / run.relative_to(second)), gg.open_run(run), ignore_attrs=("history",))
    assert (second / TARGET).exists()


def test_an_engine_edit_gives_new_keys(tmp_path):
    env = {"SNAKEMAKE_OUTPUT_CACHE": str(tmp_path / "cache")}
    (tmp_path / "cache").mkdir()
    first, second = clone(tmp_path, "first"), clone(tmp_path, "second")
    snakemake(first, "--cache", "--", TARGET, env=env)
    with restored(second / "src" / "granular_gas" / "driver.py") as driver:
        driver.write_text(driver.read_text() + "\n# an edit of the engine\n")
        proc = snakemake(second, "--cache", "--", TARGET, env=env)
    assert cache_moves(proc) == (2, 0), (proc.stdout + proc.stderr)[-3000:]  # simulated anew, stored
    assert len(list((tmp_path / "cache").iterdir())) == 4  # stored under their new keys beside the old
