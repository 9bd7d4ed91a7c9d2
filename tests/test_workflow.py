"""The Snakemake workflow, for real, on the quick preset in a temporary copy.

One end-to-end run, then dry runs (``snakemake -n``) after each kind of change
to check that exactly what depends on it would rerun.
"""

import json
import subprocess
import sys

import pytest
import yaml

pytestmark = pytest.mark.workflow

from conftest import ROOT, planned, snakemake


@pytest.fixture(scope="module")
def done(quick_workflow):
    return quick_workflow


def edit_quick(wd, change):
    path = wd / "quick.yaml"
    cfg = yaml.safe_load(path.read_text())
    change(cfg)
    path.write_text(yaml.safe_dump(cfg))


FIGURES = ["fig2_temperature", "fig3_log_temperature", "fig4_haff_fit", "fig5_k_vs_n", "fig6_clusters", "fig7_velocity_distributions"]
PAPER_FIGURE_RULES = ["haff_figures", "clusters_figures", "velocity_figures"]
SIMULATION_RULES = ("warm_up", "simulate", "stiff_group", "numerics")


def test_quick_preset_runs_end_to_end(done):
    for f in FIGURES:
        for ext in ("png", "pdf"):
            assert (done / "out" / "figures" / f"{f}.{ext}").stat().st_size > 1000
    import pandas as pd

    quick = yaml.safe_load((done / "quick.yaml").read_text())
    fits = pd.read_csv(done / "out" / "tables" / "haff_fits.csv")
    h = quick["ensembles"]["haff"]
    assert len(fits) == len(h["n"]) * len(h["alpha"]) and fits["k_alpha_se"].gt(0).all()
    model = pd.read_csv(done / "out" / "tables" / "k_model.csv")
    assert sorted(model["n"]) == sorted(h["n"])  # one fit of k_alpha(alpha) per n
    assert (done / "out" / "tables" / "error_calibration.csv").stat().st_size > 100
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
    edit_quick(done, lambda c: c["ensembles"]["haff"]["alpha"].append(0.85))
    try:
        jobs = planned(done)
        # n = 300, 1000 with max(2, ceil(600/n)) seeds: 2 + 2
        assert jobs["simulate"] == 4
        assert jobs["series"] == 2
        assert "warm_up" not in jobs and "velocity" not in jobs and "clusters" not in jobs
        assert jobs["haff"] == 1 and jobs["haff_figures"] == 1
    finally:
        edit_quick(done, lambda c: c["ensembles"]["haff"]["alpha"].remove(0.85))
    assert planned(done) == {}


def test_adding_a_seed_runs_only_that_seed(done):
    edit_quick(done, lambda c: c["ensembles"]["velocity"].__setitem__("min_seeds", 3))
    try:
        jobs = planned(done)
        assert jobs["simulate"] == 1
        assert "series" not in jobs and "haff" not in jobs
        assert jobs["velocity"] == 1 and jobs["velocity_figures"] == 1
    finally:
        edit_quick(done, lambda c: c["ensembles"]["velocity"].__setitem__("min_seeds", 2))


def test_a_figure_style_reruns_no_simulation(done):
    edit_quick(done, lambda c: c["figures"].__setitem__("style", {"cmap": "plasma"}))
    try:
        jobs = planned(done)
        assert "simulate" not in jobs and "series" not in jobs and "haff" not in jobs
        assert set(PAPER_FIGURE_RULES) <= set(jobs)
    finally:
        edit_quick(done, lambda c: c["figures"].pop("style"))


def edited(done, relative, change):
    """Dry-run plan after ``change(text) -> text`` of one source file (then restored)."""
    path = done / "src" / "granular_gas" / relative
    text = path.read_text()
    path.write_text(change(text))
    try:
        return planned(done)
    finally:
        path.write_text(text)


def test_plotting_code_change_reruns_only_figures(done):
    jobs = edited(done, "plots/figures.py", lambda t: t + "\n# a change\n")
    assert set(PAPER_FIGURE_RULES) <= set(jobs)
    assert set(jobs) <= {r for r in jobs if r.endswith("_figures")} | {"all"}, jobs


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
    path = done / "src" / "granular_gas" / "impl" / "engine.py"
    text = path.read_text()
    path.write_text(text + "\n# a change\n")
    try:
        jobs = planned(done)
        total = sum(1 for _ in (done / "out" / "runs").rglob("*.nc"))
        assert jobs["warm_up"] == 1
        assert jobs["simulate"] == total
    finally:
        path.write_text(text)
    assert planned(done) == {}


def test_bad_config_stops_before_any_job(done):
    edit_quick(done, lambda c: c["ensembles"]["haff"].__setitem__("alpha", [0.5, 1.5]))
    try:
        proc = snakemake(done, "-n", check=False)
        assert proc.returncode != 0
        assert "alpha" in proc.stdout + proc.stderr and "1.5" in proc.stdout + proc.stderr
    finally:
        edit_quick(done, lambda c: c["ensembles"]["haff"].__setitem__("alpha", [0.8, 0.9, 0.95]))
    edit_quick(done, lambda c: c["figures"]["temperature"].__setitem__("n", 12345))
    try:
        proc = snakemake(done, "-n", check=False)
        assert proc.returncode != 0 and "figures.temperature.n" in proc.stdout + proc.stderr
    finally:
        edit_quick(done, lambda c: c["figures"]["temperature"].__setitem__("n", 1000))


def test_unknown_config_key_is_named(done):
    edit_quick(done, lambda c: c.__setitem__("colour", "red"))
    try:
        proc = snakemake(done, "-n", check=False)
        assert proc.returncode != 0 and "colour" in proc.stdout + proc.stderr
    finally:
        edit_quick(done, lambda c: c.pop("colour"))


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
