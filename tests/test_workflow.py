"""The Snakemake workflow, for real, on the quick preset in a temporary copy.

One end-to-end run, then dry runs (``snakemake -n``) after each kind of change
to check that exactly what depends on it would rerun.
"""

import contextlib
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

pytestmark = pytest.mark.workflow

from conftest import ROOT, copy_workflow, planned, restored, snakemake


@pytest.fixture(scope="module")
def done(quick_workflow):
    return quick_workflow


@contextlib.contextmanager
def edited_quick(wd, change):
    """quick.yaml after ``change(config)``, restored byte for byte afterwards."""
    path = wd / "quick.yaml"
    saved = path.read_text()
    cfg = yaml.safe_load(saved)
    change(cfg)
    path.write_text(yaml.safe_dump(cfg))
    try:
        yield
    finally:
        path.write_text(saved)


FIGURES = ["fig2_temperature", "fig3_log_temperature", "fig4_haff_fit", "fig5_k_vs_n", "fig6_clusters", "fig7_velocity_distributions"]
PAPER_FIGURE_RULES = ["haff_figures", "clusters_figures", "velocity_figures"]
SIMULATION_RULES = ("warm_up", "simulate", "stiff_group", "numerics")


def test_quick_preset_runs_end_to_end(done):
    import matplotlib.image

    for f in FIGURES:
        # a whole picture with something drawn on it, and a complete PDF
        pixels = matplotlib.image.imread(done / "out" / "figures" / f"{f}.png")
        assert pixels.shape[0] > 300 and pixels.shape[1] > 300 and pixels[..., :3].std() > 0.05, f
        pdf = (done / "out" / "figures" / f"{f}.pdf").read_bytes()
        assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF"), f
    import pandas as pd

    quick = yaml.safe_load((done / "quick.yaml").read_text())
    fits = pd.read_csv(done / "out" / "tables" / "haff_fits.csv")
    h = quick["ensembles"]["haff"]
    assert len(fits) == len(h["n"]) * len(h["alpha"]) and fits["k_alpha_se"].gt(0).all()
    model = pd.read_csv(done / "out" / "tables" / "k_model.csv")
    assert sorted(model["n"]) == sorted(h["n"])  # one fit of k_alpha(alpha) per n
    calibration = pd.read_csv(done / "out" / "tables" / "error_calibration.csv")
    c = quick["calibration"]
    assert (calibration["replicates_run"] == c["replicates"]).all() and calibration["ratio"].gt(0).all()
    assert sorted(map(tuple, calibration[["n", "alpha"]].values.tolist())) == sorted(map(tuple, c["points"]))
    # the haff study quotes the calibration's model: its se at a calibration point is that point's se_quoted
    q = calibration.merge(fits, on=["n", "alpha"], suffixes=("_cal", ""))
    assert ((q["seeds"] != q["seeds_cal"]) | np.isclose(q["two_gamma_se"], q["se_quoted"], rtol=1e-9)).all()
    # every simulation job logged to its own file (jobs run in threads of one process: each
    # log must hold its own run's lines and no other's), and timings.json counts every run
    runs = sorted((done / "out" / "runs").rglob("*.nc"))
    for run in runs:
        log = done / "out" / "logs" / "simulate" / run.relative_to(done / "out" / "runs").with_suffix(".log")
        text = log.read_text()
        assert text.count("parameters: ") == 1 and text.count(" status ") == 1, (log, text)
    timings = json.loads((done / "out" / "timings.json").read_text())
    assert timings["simulate_jobs"] == len(runs) and timings["simulate_engine_cpu_seconds"] > 0


def test_second_run_does_nothing(done):
    assert planned(done) == {}


def test_adding_an_alpha_runs_only_its_simulations(done):
    with edited_quick(done, lambda c: c["ensembles"]["haff"]["alpha"].append(0.85)):
        jobs = planned(done)
    # n = 300, 1000 with max(2, ceil(600/n)) seeds: 2 + 2
    assert jobs["simulate"] == 4
    assert jobs["series"] == 2
    assert "warm_up" not in jobs and "velocity" not in jobs and "clusters" not in jobs
    assert jobs["haff"] == 1 and jobs["haff_figures"] == 1


def test_adding_a_seed_runs_only_that_seed(done):
    with edited_quick(done, lambda c: c["ensembles"]["velocity"].__setitem__("min_seeds", c["ensembles"]["velocity"]["min_seeds"] + 1)):
        jobs = planned(done)
    assert jobs["simulate"] == 1
    assert "series" not in jobs and "haff" not in jobs
    assert jobs["velocity"] == 1 and jobs["velocity_figures"] == 1


def test_a_figure_style_reruns_no_simulation(done):
    with edited_quick(done, lambda c: c["figures"].__setitem__("style", {"cmap": "plasma"})):
        jobs = planned(done)
    assert "simulate" not in jobs and "series" not in jobs and "haff" not in jobs
    assert set(PAPER_FIGURE_RULES) <= set(jobs)


def edited(done, relative, change):
    """Dry-run plan after ``change(text) -> text`` of one source file (then restored)."""
    with restored(done / "src" / "granular_gas" / relative) as path:
        path.write_text(change(path.read_text()))
        return planned(done)


def test_plotting_code_change_reruns_only_the_figures_that_use_it(done):
    # plots/figures.py draws figures 2-7 only: the other studies' figures stay
    jobs = edited(done, "plots/figures.py", lambda t: t + "\n# a change\n")
    assert set(jobs) == set(PAPER_FIGURE_RULES) | {"all"}, jobs


def test_a_study_render_reruns_only_the_readme_block(done):
    jobs = edited(done, "studies/clusters.py", lambda t: t.replace('f"Figure 6: ', 'f"Figure six: '))
    assert set(jobs) == {"readme_block", "all"}, jobs


def test_a_study_compute_reruns_its_tables_figures_and_summary_only(done):
    jobs = edited(done, "studies/clusters.py", lambda t: t.replace("    tables, runs, snapshot = [], [], None", "    tables, runs, snapshot = [], [], None  # a change"))
    assert set(jobs) == {"clusters", "clusters_figures", "summarise", "summary", "readme_block", "all"}, jobs
    assert jobs["summarise"] == 1


def test_a_study_summary_reruns_no_table(done):
    jobs = edited(done, "studies/velocity.py", lambda t: t.replace("def summarise(tables):", "def summarise(tables):  # a change"))
    assert set(jobs) == {"summarise", "summary", "readme_block", "all"}, jobs


def test_an_estimator_change_reruns_analysis_but_no_simulation(done):
    jobs = edited(done, "analysis/haff.py", lambda t: t + "\n# a change\n")
    assert "haff" in jobs and "haff_figures" in jobs
    for rule in SIMULATION_RULES + ("series",):
        assert rule not in jobs, rule


def test_engine_change_reruns_every_simulation(done):
    with restored(done / "src" / "granular_gas" / "impl" / "engine.py") as path:
        path.write_text(path.read_text() + "\n# a change\n")
        jobs = planned(done)
    total = sum(1 for _ in (done / "out" / "runs").rglob("*.nc"))
    assert jobs["warm_up"] == 1
    assert jobs["simulate"] == total
    assert planned(done) == {}


def test_a_bad_config_stops_before_any_job_with_its_key(done):
    # the workflow calls granular_gas.config.expand (every refusal: tests/test_config.py)
    with edited_quick(done, lambda c: c["ensembles"]["haff"].__setitem__("alpha", [0.5, 1.5])):
        proc = snakemake(done, "-n", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Job stats" not in text, text[-2000:]
    assert "config: ensembles.haff.alpha[1]" in text and "1.5" in text, text[-2000:]


def test_lint_is_clean():
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0
    assert "Lints for" not in proc.stdout + proc.stderr, proc.stdout[-2000:]


def test_report_contains_every_figure(done):
    snakemake(done, "--report", "report.html")
    html = (done / "report.html").read_text(errors="replace") if (done / "report.html").exists() else ""
    assert html, "no report written"
    for f in FIGURES:
        assert f in html


def test_a_published_quick_run_republishes_byte_for_byte(tmp_path, request):
    """A quick run with publishing on, in a git copy of the project, changes only
    the gallery and the README's block; drawing every figure and the block again
    from its tables republishes the very same bytes, so the tree stays clean:
    no date, timing, path or machine load leaks into what is published.  (The
    runs themselves are reproducible bit for bit: test_output, test_slurm.)
    The session's quick run supplies the results (asked for in the test, not as a
    fixture argument, so that this test is not tied to the quick run's worker)."""
    import shutil

    from granular_gas import studies

    repo = tmp_path / "repo"
    repo.mkdir()
    copy_workflow(repo)
    for name in ("README.md", ".gitignore"):
        shutil.copy(ROOT / name, repo / name)
    shutil.copytree(ROOT / "docs", repo / "docs")

    def git(*args):
        return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=repo,
                              capture_output=True, text=True, check=True).stdout

    git("init", "-q")
    (repo / ".git" / "info" / "exclude").write_text("/out/\n")  # the quick run's outdir, ignored like results/
    git("add", "-A")
    git("commit", "-qm", "the project")
    # the finished quick run, results and Snakemake's records (mtimes kept: nothing is stale)
    quick = request.getfixturevalue("quick_workflow")
    shutil.copytree(quick / "out", repo / "out", symlinks=True)
    shutil.copytree(quick / ".snakemake" / "metadata", repo / ".snakemake" / "metadata")
    cfg = yaml.safe_load((repo / "quick.yaml").read_text())
    cfg["publish"] = True
    (repo / "quick.yaml").write_text(yaml.safe_dump(cfg))
    git("commit", "-qam", "publish on")
    proc = snakemake(repo)
    assert "rule simulate:" not in proc.stdout + proc.stderr  # the quick run's results were reused (no simulate job)
    changed = {line[3:] for line in git("status", "--porcelain", "--untracked-files=all").splitlines()}
    gallery = {f"docs/figures/{stem}.png" for figures in studies.FIGURES.values() for stem, _, _ in figures.values()}
    assert "README.md" in changed and changed <= {"README.md", "docs/results.md"} | gallery, changed  # nothing else, nothing untracked
    git("commit", "-qam", "published")
    redraw = [f"{study}_figures" for study in studies.FIGURES] + ["readme_block"]
    proc = snakemake(repo, "--forcerun", *redraw)
    assert "rule publish:" in proc.stdout + proc.stderr  # published again
    assert git("status", "--porcelain", "--untracked-files=all") == ""
