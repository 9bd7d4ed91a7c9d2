"""The presets next to config.yaml: each is a valid configuration that adds or
removes only what it says (dry runs from scratch, no job is run)."""

import re
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT, copy_workflow, workflow_env

pytestmark = pytest.mark.workflow


def planned(wd, *args):
    """{rule: count} of a dry run of the default study (plus ``args``) from scratch."""
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "-n", "--config", "publish=False", *args]
    proc = subprocess.run(cmd, cwd=wd, env=workflow_env(wd), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    table = proc.stdout.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", table, re.M)}


@pytest.fixture(scope="module")
def wd(tmp_path_factory):
    d = tmp_path_factory.mktemp("presets")
    copy_workflow(d)
    return d


def test_checks_preset_adds_only_the_late_delta_check_runs(wd):
    check = yaml.safe_load((ROOT / "workflow/presets/checks.yaml").read_text())["beyond"]["late"]["variants"]
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    late = cfg["ensembles"][cfg["beyond"]["late"]["ensemble"]]
    seeds = max(late["min_seeds"], -(-late["grains_per_point"] // late["n"][0]))
    extra = sum(len(v["alpha"]) for v in check) * len(late["n"]) * seeds
    default = planned(wd)
    with_checks = planned(wd, "--configfile", "workflow/presets/checks.yaml")
    assert extra == 3
    assert with_checks.pop("simulate") == default.pop("simulate") + extra
    assert with_checks == default  # no other job added or removed


def refused(wd, *configfiles):
    """The text of a dry run with these config files, which must fail before any job is planned."""
    # one --configfile with several files: a repeated --configfile keeps only the last
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "-n", "--configfile", *configfiles]
    proc = subprocess.run(cmd, cwd=wd, env=workflow_env(wd), capture_output=True, text=True, timeout=300)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Job stats" not in text, text[-2000:]
    return text


def test_a_late_variant_at_an_alpha_the_scene_lacks_is_refused(wd):
    bad = {"beyond": {"late": {"variants": [{"regularization": "cutoff", "value": 0.003, "alpha": [0.8]}]}}}
    (wd / "bad.yaml").write_text(yaml.safe_dump(bad))
    text = refused(wd, "bad.yaml")
    assert "beyond.late.variants[0].alpha [0.8]" in text and "ensembles.late.alpha" in text


def test_a_late_variant_equal_to_the_scene_is_refused(wd):
    # it would be the scene's own ensemble, whose alpha list the variant's would replace
    same = {"beyond": {"late": {"variants": [{"regularization": "cutoff", "value": 0.01, "alpha": [0.9]}]}}}
    (wd / "same.yaml").write_text(yaml.safe_dump(same))
    assert "is the scene's own setting" in refused(wd, "same.yaml")


def test_checks_preset_after_the_quick_one_is_refused_by_name(wd):
    # quick.yaml's late scene has other alphas: the check would have nothing to pair with
    text = refused(wd, "quick.yaml", "workflow/presets/checks.yaml")
    assert "beyond.late.variants[0].alpha [0.9]" in text
