"""docs/adding-a-scene.md, done exactly as it says, on a scratch copy of the
quick workflow after its run: the page's config file, its dry run (only the new
ensemble's jobs and the haff scene's), its real run, and the way back."""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import ROOT, snakemake, workflow_env
from granular_gas.studies.tables import read_csv

pytestmark = pytest.mark.workflow

PAGE = ROOT / "docs" / "adding-a-scene.md"
SIMULATION_RULES = {"warm_up", "simulate", "series", "stiff_group", "numerics"}
OTHER_SCENES = {"clusters", "velocity", "k_windows", "chaos", "late", "shape", "regularization", "stiff", "numerics", "cost"}


def page_blocks(kind):
    return re.findall(rf"```{kind}\n(.*?)```", PAGE.read_text(), re.S)


def page_commands():
    """The page's commands on the quick preset, in its order: the dry run, the run, the report."""
    lines = [" ".join(line.split()) for block in page_blocks("bash") for line in block.splitlines()]
    return [line for line in lines if "workflow/presets/quick.yaml my-scene.yaml" in line]


def page_step(wd, command):
    """A command of the page as written, on the copy (whose quick preset is quick.yaml, results under out/)."""
    line = command.replace("workflow/presets/quick.yaml", "quick.yaml").replace("--cores all", "--cores 2")
    env = workflow_env(wd, {"PATH": str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")})
    proc = subprocess.run(["bash", "-c", line], cwd=wd, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, f"{command!r}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


def jobs(proc):
    out = proc.stdout
    if "Nothing to be done" in out:
        return {}
    table = out.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", table, re.M)}


@pytest.fixture(scope="module")
def scene(quick_workflow, tmp_path_factory):
    """The page done step by step on a copy of the finished quick workflow (results,
    metadata, numba cache): what each step planned or changed, for the tests to check."""
    wd = tmp_path_factory.mktemp("scene") / "wf"
    shutil.copytree(quick_workflow, wd, symlinks=True, ignore=shutil.ignore_patterns("report*.html"))
    (wd / "my-scene.yaml").write_text(page_blocks("yaml")[0])
    figures = ("fig2_temperature.png", "fig6_clusters.png")
    steps = {"wd": wd, "before": {f: (wd / "out" / "figures" / f).stat().st_mtime_ns for f in figures}}
    dry, run, report = page_commands()
    steps["dry run"] = jobs(page_step(wd, dry))
    page_step(wd, run)
    steps["after"] = {f: (wd / "out" / "figures" / f).stat().st_mtime_ns for f in figures}
    steps["second dry run"] = jobs(page_step(wd, dry))
    page_step(wd, report)
    steps["report"] = wd / shlex.split(report)[-1]
    steps["way back"] = jobs(snakemake(wd, "-n"))
    return steps


def test_the_page_shows_a_dry_run_a_run_and_a_report():
    dry, run, report = page_commands()
    assert " -n " in f"{dry} " and "--cores" in run and "--report" in report


def test_the_pages_report_is_built(scene):
    html = scene["report"]
    assert html.stat().st_size > 100_000 and b"<html" in html.read_bytes()[:2000].lower()


def test_the_scene_file_is_what_the_page_says():
    scene = yaml.safe_load(page_blocks("yaml")[0])
    assert scene["haff_fit"]["ensemble"] == "haff_dense" == scene["figures"]["temperature"]["ensemble"]
    assert scene["ensembles"]["haff_dense"]["alpha"] == [0.85, 0.9, 0.93, 0.96]


def test_dry_run_plans_only_the_new_ensemble_and_the_haff_scene(scene):
    planned = scene["dry run"]
    ens = yaml.safe_load(page_blocks("yaml")[0])["ensembles"]["haff_dense"]
    points = len(ens["alpha"]) * len(ens["n"])
    assert planned.get("simulate") == points * 2, planned  # 2 seeds per (n, alpha), as the page says
    assert planned.get("series") == points, planned
    assert planned.get("haff") == 1 and planned.get("haff_figures") == 1, planned
    assert "warm_up" not in planned, planned
    assert not OTHER_SCENES & set(planned), planned
    assert not {f"{s}_figures" for s in OTHER_SCENES} & set(planned), planned


def test_real_run_redraws_figures_2_to_5_from_the_new_alphas(scene):
    wd = scene["wd"]
    curves = read_csv(wd / "out" / "tables" / "temperature_curves.csv")
    assert sorted(curves["alpha"].unique()) == [0.85, 0.9, 0.93, 0.96]
    assert sorted(read_csv(wd / "out" / "tables" / "haff_fits.csv")["alpha"].unique()) == [0.85, 0.9, 0.93, 0.96]
    assert len(list((wd / "out" / "runs" / "haff_dense").rglob("*.nc"))) == 8
    assert scene["after"]["fig2_temperature.png"] > scene["before"]["fig2_temperature.png"]
    assert scene["after"]["fig6_clusters.png"] == scene["before"]["fig6_clusters.png"]
    assert scene["second dry run"] == {}  # a second run with the same files does nothing


def test_going_back_reruns_no_simulation(scene):
    planned = scene["way back"]
    assert planned.get("haff") == 1 and planned.get("haff_figures") == 1, planned
    assert not SIMULATION_RULES & set(planned), planned
    assert not OTHER_SCENES & set(planned), planned
