"""Every figure's layout: no legend over data, other legends or labels, no colliding
tick labels, no line or marker hidden under another, no axis range the data leave empty.

Figures are built from tables the way the workflow's figures rule builds them
(``study.plot(tables, outputs, style)``), kept open (``plots.style.KEEP``) and
inspected with :mod:`granular_gas.plots.checks`: from the quick preset's
tables (the session's ``quick_workflow``), and from synthetic tables the size
of the default run's (7 n, 6 alpha) for figures 2-5, where curves and series
crowd most.
"""

import contextlib

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from granular_gas import studies
from granular_gas.plots import checks, style
from granular_gas.studies.tables import read_csv


TABLES = studies.TABLES
FIGURES = studies.FIGURES


@contextlib.contextmanager
def kept():
    """Figures that plot functions save stay open, collected in a list."""
    style.KEEP = []
    try:
        yield style.KEEP
    finally:
        for fig in style.KEEP:
            plt.close(fig)
        style.KEEP = None


def build(study, tables, out):
    """{figure key: Figure} of ``study`` drawn from ``tables``; PNGs under ``out``."""
    outputs = {key: [out / f"{stem}.png"] for key, (stem, _, _) in FIGURES[study].items()}
    with kept() as figs:
        studies.module(study).plot(tables, outputs, {"cmap": "viridis"})
        assert len(figs) == len(outputs), f"{study}: saved {len(figs)} figures, expected {len(outputs)}"
        yield from zip(outputs, figs)


def assert_clean(study, tables, out, hidden=True):
    found = []
    for key, fig in build(study, tables, out):
        found += [f"{key}: {p}" for p in checks.problems(fig, hidden=hidden)]
    assert not found, "\n".join(found)


# -- the checks themselves ------------------------------------------------------
def test_checks_see_a_legend_over_data_and_colliding_ticks():
    fig, ax = style.figure()
    x = np.linspace(0, 1, 50)
    ax.plot(x, x, "o-", label="data")
    ax.legend(loc="center", fontsize=20)
    ax.set_xticks([0.5, 0.51], ["a long label", "another long one"])
    found = checks.problems(fig)
    plt.close(fig)
    assert any("legend" in p and "covers" in p for p in found), found
    assert any("tick labels" in p and "collide" in p for p in found), found


def test_checks_pass_a_clean_figure():
    fig, ax = style.figure()
    x = np.linspace(0, 1, 50)
    ax.plot(x, x, "o-", label="data")
    ax.axhline(0.5, color="k", ls=":")  # a reference line is not data
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1))
    found = checks.problems(fig)
    plt.close(fig)
    assert found == []


def test_checks_see_legends_over_legends_and_labels():
    fig, (left, right) = style.figure(1, 2, figsize=(6, 3))
    x = np.linspace(0, 1, 50)
    left.plot(x, x, label="data")
    right.plot(x, x, label="more data")
    left.set_ylabel("a long y label")
    right.set_ylabel("the right panel's y label")
    left.legend(loc="upper left", bbox_to_anchor=(0.9, 1.0), fontsize=12)  # over the right panel's y label and ticks
    fig.legend(loc="upper left", bbox_to_anchor=(0.45, 0.95), fontsize=12)  # over the first legend
    found = checks.problems(fig)
    plt.close(fig)
    assert any("overlap" in p and p.count("legend") == 2 for p in found), found
    assert any("covers the y label" in p for p in found), found
    assert any("covers the y tick label" in p for p in found), found


def test_checks_see_a_line_drawn_twice_and_covered_markers():
    fig, ax = style.figure()
    x = np.linspace(0, 1, 50)
    ax.plot(x, x**2, color="C0", lw=1.0, label="first")
    ax.plot(x, x**2, color="C1", lw=1.5, label="second, wider, on top")
    ax.plot(x, 1 - x, color="C2", lw=2.0, label="nested: wide")
    ax.plot(x, 1 - x, color="C3", lw=0.8, label="nested: thin on top")
    ax.plot([0.2, 0.5], [0.8, 0.5], "o", ms=4, color="C4", label="under")
    ax.plot([0.2, 0.8], [0.8, 0.2], "s", ms=5, color="C5", label="over")
    found = checks.problems(fig)
    plt.close(fig)
    assert any("'first' lies entirely under 'second, wider, on top'" in p for p in found), found
    assert not any("nested" in p for p in found), found  # a thinner line on top leaves the wider one seen
    assert any("1 of 2 markers of 'under'" in p and "'over'" in p for p in found), found


def test_checks_see_an_empty_axis_range_and_a_line_on_the_frame():
    fig, ax = style.figure()
    x = np.linspace(0, 1, 50)
    ax.plot(x, 0.5 + 0.1 * x)
    ax.set_ylim(0, 2)  # the data fill 5% of it
    empty = checks.problems(fig)
    ax.set_ylim(0.45, 0.65)
    floor = ax.axhline(0.65, color="r", ls="--", label="a floor")  # on the top edge
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1))
    edge = checks.problems(fig)
    floor.set_ydata([0.62, 0.62])
    clean = checks.problems(fig)
    plt.close(fig)
    assert any("span 5% of the y axis" in p for p in empty), empty
    assert any("labelled horizontal line lies on the frame" in p for p in edge), edge
    assert clean == [], clean


# -- the figures, from the quick preset's tables --------------------------------
@pytest.fixture(scope="module")
def quick_tables(quick_workflow):
    def tables(study):
        return {name: read_csv(quick_workflow / "out" / "tables" / f"{stem}.csv") for name, stem in TABLES[study].items()}
    return tables


# figures drawn by functions another change is rewriting; their known defects are listed here
# figures with a known layout defect on the quick run (xfail with the reason); none at present
KNOWN = {}


@pytest.mark.workflow
@pytest.mark.parametrize("study", [pytest.param(s, marks=pytest.mark.xfail(reason=KNOWN[s], strict=False)) if s in KNOWN else s
                                   for s in studies.STUDIES if s in FIGURES])
def test_quick_figures_have_clean_layouts(study, quick_tables, tmp_path):
    assert_clean(study, quick_tables(study), tmp_path)


# -- figures 2-5 at the size of the default run (synthetic tables) ---------------
def haff_tables(ns=(1000, 3000, 10_000, 30_000, 100_000, 300_000, 1_000_000), alphas=(0.6, 0.7, 0.8, 0.9, 0.95, 0.98), figure_n=10_000, seeds=3):
    """The haff study's own tables at the size of the default run, from synthetic runs (k ~ 0.9, noisy, 8 Haff times)."""
    from granular_gas.analysis.ensemble import temperature_series
    from granular_gas.studies import haff
    from synthetic import haff_runs

    rng = np.random.default_rng(1)
    series = [temperature_series(haff_runs(n, a, range(seeds), haff_clock=True, k=0.9 - 0.04 * a**4, noise=0.02 / np.sqrt(n / 1000),
                                                      tau_end=8 / (1 - a * a), rng=rng))
              for n in ns for a in alphas]
    return haff.compute({"series": series}, depth=(0.0, 1.0), collapse_margin=0.9, min_points=5, figure_n=figure_n)


def test_paper_figures_at_the_default_size_have_clean_layouts(tmp_path):
    assert_clean("haff", haff_tables(), tmp_path)


def test_figure_4_separates_the_n_series(tmp_path):
    """One series per n must be told apart: their points may not sit on one another;
    the top panel (2 gamma against alpha^2, slope -k) draws every point at its true alpha^2,
    since a sideways offset there moves a point across the lines of k."""
    tables = haff_tables()
    figs = dict(build("haff", tables, tmp_path))
    fig = figs["fig4"]
    fig.canvas.draw()
    top = fig.axes[0]
    true = np.unique(tables["fits"]["alpha"].values ** 2)
    marked = [ln for ln in top.lines if ln.get_marker() not in ("None", None, "")]
    assert len(marked) == tables["fits"]["n"].nunique()
    for ln in marked:
        assert np.allclose(np.sort(ln.get_xdata()), true, rtol=0, atol=1e-12), "top panel: points off their alpha^2"
    sizes = [ln.get_markersize() for ln in marked]
    assert len(set(sizes)) == len(sizes), "top panel: the n series at one alpha^2 need rings of distinct sizes"
    for ax in fig.axes[1:]:
        centres = [np.round(c.get_offsets() if hasattr(c, "get_offsets") else c.get_xydata(), 9)
                   for c in ax.lines if c.get_marker() not in ("None", None, "") and c.get_linestyle() in ("None", "none")]
        if len(centres) < 2:
            continue
        points = np.concatenate(centres)
        assert len(np.unique(points, axis=0)) == len(points), "two n series share points: dodge them"


def many_taus(distributions, times=(0, 5, 10, 20, 40, 70, 100, 150, 200, 250, 300)):
    """The quick preset's distributions, relabelled to the default run's eleven times and its stall."""
    equal_t = distributions[distributions["state"] == "t"]
    have = sorted(equal_t["t_omega0"].unique())
    parts = []
    for i, when in enumerate(times):
        d = equal_t[equal_t["t_omega0"] == have[min(i * len(have) // len(times), len(have) - 1)]].copy()
        d["t_omega0"] = float(when)
        parts.append(d)
    return pd.concat(parts + [distributions[distributions["state"] != "t"]], ignore_index=True)


@pytest.mark.workflow
def test_figure_7_with_eleven_times_and_the_stall_has_a_clean_layout(quick_tables, tmp_path):
    tables = quick_tables("velocity")
    tables["distributions"] = many_taus(tables["distributions"])
    # the twelve tau are copies of the quick run's five, drawn on one another by construction: layout only
    assert_clean("velocity", tables, tmp_path, hidden=False)


def test_figure_6_draws_every_positive_gap_where_it_is(tmp_path):
    """Gaps are resolved far below 1e-12 L/n: none is clipped; only touching pairs sit on the marker row."""
    from granular_gas.plots import figures

    n = 60
    gaps = np.ones(n)
    gaps[10:20] = np.logspace(-20, -5, 10)  # a cluster, L/n = 1
    gaps[25] = 0.0  # two grains touching
    snapshot = pd.DataFrame({"x": np.cumsum(gaps), "v": np.linspace(-1, 1, n), "gap_right": gaps, "tau": 10.0})
    table = pd.DataFrame({"first_grain": [10], "last_grain": [20]})
    with kept() as figs:
        figures.clusters(snapshot, table, {"length": float(n), "alpha": 0.9}, [tmp_path / "fig6.png"], "a note")
    top = figs[0].axes[0]
    lines = [line for line in top.lines if line.get_marker() not in ("None", None, "")]
    dots = np.concatenate([line.get_ydata() for line in lines if line.get_marker() == "."])
    marks = np.concatenate([line.get_ydata() for line in lines if line.get_marker() == "v"])
    assert np.isclose(dots.min(), 1e-20, rtol=1e-12) and len(dots) == n - 2  # every positive gap, at its value
    assert len(marks) == 1 and marks[0] < 1e-20  # the touching pair, below the smallest gap
    assert top.get_ylim()[0] < marks[0]


@pytest.mark.parametrize("log", [False, True])
def test_figures_2_3_draw_the_mean_solid_only_over_every_seed(log, tmp_path):
    """Where runs have stopped the mean is over fewer seeds (it steps): dashed and faint there, never solid."""
    from granular_gas.plots import figures

    tau = np.linspace(0, 20, 41)
    count = np.where(tau <= 12, 3, 2)
    ln_t = -0.1 * tau
    curves = pd.DataFrame({"n": 1000, "alpha": 0.9, "seeds": 3, "tau": tau, "count": count, "ln_T_rel_mean": ln_t,
                           "ln_T_sd": 0.01, "T_rel_mean": np.exp(ln_t), "T_rel_sd": 0.01})
    onsets = pd.DataFrame({"n": [1000], "alpha": [0.9], "seed": [1], "collapse_tau": [12.5]})
    with kept() as figs:
        figures.temperature(curves, onsets, None, [tmp_path / "f.png"], log=log)
    ax = figs[0].axes[0]
    solid = [ln for ln in ax.lines if ln.get_label() == "α = 0.9"][0]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--" and ln.get_color() == solid.get_color()]
    x = np.asarray(solid.get_xdata(), float)
    y = np.asarray(solid.get_ydata(), float)
    full = np.asarray(count[tau > 0] if not log else count) >= 3
    assert np.isfinite(y[full]).all() and np.isnan(y[~full]).all(), "solid where a seed has stopped"
    assert len(dashed) == 1 and np.isfinite(np.asarray(dashed[0].get_ydata(), float)[~full]).all()
    assert len(x) == len(full)
