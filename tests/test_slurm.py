"""The quick preset's figures 2-6 and an engine step through a real single-node
SLURM, against the local run: every kind of job the workflow submits (the
warm-up, a group of simulations, an engine step, then the local studies and
figures) goes through sbatch; the whole preset runs locally in the other tests.

Needs root on a Debian machine (it installs and starts munge, slurmctld and
slurmd): opt in with GRANULAR_GAS_TEST_SLURM=1, as .ci/run does.  The cluster
is started and stopped by profiles/slurm/local-cluster.sh, and the test checks
that every daemon it started is gone afterwards.
"""

import os
import subprocess

import pandas as pd
import pytest

import granular_gas as gg
from granular_gas.studies.tables import read_csv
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


# what the cluster run builds: figures 2-6 with their tables, and the numerics engine step
STUDIES = ("haff", "clusters", "numerics")
FIGURE_STUDIES = ("haff", "clusters")


def targets():
    from granular_gas import studies

    tables = [f"out/tables/{stem}.csv" for s in STUDIES for stem in studies.TABLES[s].values()]
    figures = [f"out/figures/{stem}.png" for s in FIGURE_STUDIES for stem, _, _ in studies.FIGURES[s].values()]
    return tables, figures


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
    tables, figures = targets()
    proc = snakemake(wd, *args, "--", *tables, *figures, env=cluster, timeout=1200, cores=False)
    # every non-local job went through sbatch
    logs = list((wd / ".snakemake" / "slurm_logs").rglob("*.log"))
    assert logs, proc.stdout[-2000:]
    assert any("simulations" in str(p) or "group" in str(p) for p in logs)
    assert any("numerics" in str(p) for p in logs), sorted(map(str, logs))
    # the local run asked for only now: it is built beside this one (conftest.quick_workflow)
    quick_workflow = request.getfixturevalue("quick_workflow")
    remote = sorted((wd / "out" / "runs").rglob("*.nc"))
    assert len(remote) > 5, remote
    ignore = ("history", "wall_time_s", "cpu_time_s", "collisions_per_second", "code_digest")
    for b in remote:
        a = quick_workflow / b.relative_to(wd)
        assert_decoded_equal(gg.open_run(a), gg.open_run(b), ignore_attrs=ignore)
    # tables (timing columns aside) and the gallery's PNGs are the same from the two executors
    for table in tables:
        a, b = (read_csv(root / table) for root in (quick_workflow, wd))
        timing = [c for c in a.columns if c.endswith(("time_s", "per_second"))]
        pd.testing.assert_frame_equal(a.drop(columns=timing), b.drop(columns=timing), obj=table)
    for png in figures:
        assert (quick_workflow / png).read_bytes() == (wd / png).read_bytes(), png
