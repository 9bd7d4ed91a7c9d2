"""SIGTERM in the workflow, and a failing stderr under the CLI's progress
printer (issue 24, items 9 and 10)."""

import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import pytest
import yaml

from conftest import ROOT

pytestmark = pytest.mark.workflow


def workflow_copy(dst, change):
    """Snakefile, config, workflow/ and profiles/ (the installed package, whose kernels are compiled)."""
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / name, dst / name)
    shutil.copytree(ROOT / "workflow", dst / "workflow")
    shutil.copytree(ROOT / "profiles", dst / "profiles")
    quick = yaml.safe_load((ROOT / "workflow/presets/quick.yaml").read_text())
    quick["outdir"] = "out"
    change(quick)
    (dst / "quick.yaml").write_text(yaml.safe_dump(quick))


def wait_for(predicate, seconds, proc):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.2)
    return False


def test_sigterm_stops_a_running_simulation_in_the_workflow(tmp_path):
    import granular_gas.workflow as gw

    # one long simulation: n = 3000 to tau = 10^6 (1.5e9 collisions, many minutes)
    workflow_copy(tmp_path, lambda q: q["ensembles"]["velocity"].update(tau_end=1e6, record={}))
    quick = yaml.safe_load((tmp_path / "quick.yaml").read_text())
    ens = {**yaml.safe_load((ROOT / "config.yaml").read_text())["ensembles"]["velocity"], **quick["ensembles"]["velocity"]}
    target = gw.run_path("out", "velocity", ens["n"][0], ens["alpha"][0], 0)
    log = tmp_path / gw.run_log_path("out", "velocity", ens["n"][0], ens["alpha"][0], 0)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    # timeout only bounds the test; the signal goes to snakemake
    cmd = ["timeout", "-k", "10", "600", sys.executable, "-m", "snakemake", "--cores", "1", "--configfile", "quick.yaml", "--", target]
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        started = wait_for(lambda: log.exists() and "parameters:" in log.read_text(), 300, proc)
        assert started, proc.communicate(timeout=60)[0][-3000:]
        time.sleep(1.0)  # inside the engine's loop
        (child,) = (pathlib.Path("/proc") / str(proc.pid) / "task" / str(proc.pid) / "children").read_text().split()
        os.kill(int(child), signal.SIGTERM)  # to snakemake itself, as a scheduler or `timeout` sends it
        t0 = time.monotonic()
        out, _ = proc.communicate(timeout=120)
        stopped = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    # the simulation stopped at its next chunk (about 0.1 s; before, Snakemake waited for it)
    assert proc.returncode == 1, (proc.returncode, out[-3000:])  # snakemake's own status (timeout passes it on)
    assert stopped < 60, stopped
    assert "interrupted" in log.read_text()
    assert not (tmp_path / target).exists()
    assert not any((tmp_path / ".snakemake" / "locks").glob("*")), "the lock stayed"


# -- item 10: stderr that fails under the progress printer ----------------------
CLI_FAST_PROGRESS = (
    "import sys; import granular_gas.driver as d; d.PROGRESS_SECONDS = 0.0; "  # a report after every chunk
    "from granular_gas.cli import main; sys.exit(main(sys.argv[1:]))"
)


def cli_args(out):
    return ["simulate", "--n", "2000", "--length", "2000", "--alpha", "1", "--tau-end", "20000", "--out", str(out)]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
def test_a_full_stderr_does_not_stop_the_run(tmp_path):
    out = tmp_path / "p.nc"
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-c", CLI_FAST_PROGRESS, *cli_args(out)], stderr=full, timeout=300)
    assert proc.returncode == 0
    import granular_gas as gg

    assert gg.open_run(out).attrs["status"] == "tau_end"


def test_a_closed_stderr_pipe_does_not_stop_the_run(tmp_path):
    # `granular-gas simulate ... 2>&1 | head -c 10`: the reader is gone after the first bytes
    # (the run takes seconds, so even at the default 2 s between reports it reports)
    out = tmp_path / "p.nc"
    proc = subprocess.Popen([sys.executable, "-c", CLI_FAST_PROGRESS, *cli_args(out)], stderr=subprocess.PIPE)
    proc.stderr.read(10)
    proc.stderr.close()
    assert proc.wait(timeout=300) == 0
    import granular_gas as gg

    assert gg.open_run(out).attrs["status"] == "tau_end"
