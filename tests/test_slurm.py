"""The quick preset through a real single-node SLURM, against the local run.

Needs root on a Debian machine (it installs and starts munge, slurmctld and
slurmd): opt in with GRANULAR_GAS_TEST_SLURM=1, as .ci/run does.  The cluster
is started and stopped by profiles/slurm/local-cluster.sh, and the test checks
that every daemon it started is gone afterwards.
"""

import os
import subprocess

import pytest

import granular_gas as gg
from conftest import ROOT, assert_decoded_equal, copy_workflow, snakemake

pytestmark = pytest.mark.slurm

SCRIPT = ROOT / "profiles" / "slurm" / "local-cluster.sh"


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    if os.environ.get("GRANULAR_GAS_TEST_SLURM") != "1":
        pytest.skip("set GRANULAR_GAS_TEST_SLURM=1 (root, Debian) to run the workflow on a local SLURM")
    state = tmp_path_factory.mktemp("slurm")
    env = dict(os.environ, GG_SLURM_DIR=str(state))
    subprocess.run([str(SCRIPT), "start"], env=env, check=True, timeout=300)
    try:
        yield {"GG_SLURM_DIR": str(state), "SLURM_CONF": str(state / "slurm.conf")}
    finally:
        subprocess.run([str(SCRIPT), "stop"], env=env, timeout=120)
        status = subprocess.run([str(SCRIPT), "status"], env=env, capture_output=True, text=True)
        assert "running" not in status.stdout, status.stdout


def test_quick_preset_through_slurm_equals_the_local_run(cluster, tmp_path, request):
    wd = tmp_path / "wf"
    wd.mkdir()
    copy_workflow(wd)
    # the plugin asks sacct for job states when it exists; this cluster has no
    # accounting, so squeue is the status command (see ../shared notes)
    args = [
        "--profile", "profiles/slurm", "--jobs", "4",
        "--slurm-status-command", "squeue", "--slurm-init-seconds-before-status-checks", "2",
        "--slurm-no-account", "--slurm-keep-successful-logs", "--default-resources", "slurm_partition=debug",
        "mem_mb=500", "runtime=10",
    ]
    proc = snakemake(wd, *args, env=cluster, timeout=1200, cores=False)
    # every non-local job went through sbatch
    logs = list((wd / ".snakemake" / "slurm_logs").rglob("*.log"))
    assert logs, proc.stdout[-2000:]
    assert any("simulations" in str(p) or "group" in str(p) for p in logs)
    # the local run asked for only now: it is built beside this one (conftest.quick_workflow)
    quick_workflow = request.getfixturevalue("quick_workflow")
    local = sorted((quick_workflow / "out" / "runs").rglob("*.nc"))
    remote = sorted((wd / "out" / "runs").rglob("*.nc"))
    assert [p.relative_to(quick_workflow / "out") for p in local] == [p.relative_to(wd / "out") for p in remote]
    ignore = ("history", "wall_time_s", "cpu_time_s", "collisions_per_second", "code_digest")
    for a, b in zip(local, remote):
        assert_decoded_equal(gg.open_run(a), gg.open_run(b), ignore_attrs=ignore)
    for table in ("haff_fits.csv", "k_vs_n.csv", "clusters.csv"):
        assert (quick_workflow / "out" / "tables" / table).read_text() == (wd / "out" / "tables" / table).read_text()
    # what publishing would write (the README block and the gallery's PNGs) is
    # the same bytes from two clean runs on different executors: no timing,
    # date or path leaks into it, so a fresh full run leaves the repository clean
    assert (quick_workflow / "out" / "readme_block.md").read_bytes() == (wd / "out" / "readme_block.md").read_bytes()
    pngs = sorted(p.name for p in (quick_workflow / "out" / "figures").glob("*.png"))
    assert pngs
    for name in pngs:
        assert (quick_workflow / "out" / "figures" / name).read_bytes() == (wd / "out" / "figures" / name).read_bytes(), name
