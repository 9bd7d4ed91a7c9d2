"""Each study's compute, summarise and render on synthetic inputs with known
answers (no simulation), and the digests that decide what the workflow reruns."""

import ast
import math

import numpy as np
import pandas as pd
import pytest

import granular_gas.studies as gs
from granular_gas.analysis.ensemble import temperature_series
from granular_gas.studies import chaos, clusters, cost, haff, k_windows, late, shape, stiff, velocity
from granular_gas.theory import BETA_STICKY, K_UNIFORM, KURTOSIS_UNIFORM
from granular_gas.workflow import parse_run_path, run_path

from conftest import step_digests
from synthetic import haff_runs, run


def haff_series(ns, alphas, k=K_UNIFORM, seeds=3, noise=0.0):
    return [temperature_series(haff_runs(n, a, range(seeds), k=k, noise=noise)) for n in ns for a in alphas]


def test_haff_recovers_an_exact_cooling_rate_and_k():
    # noise 1e-4 in ln T over ~30 points per window: slopes exact to ~1e-4 relative
    series = haff_series([100, 1000], [0.6, 0.8, 0.9], noise=1e-4)
    tables = haff.compute({"series": series}, depth=(0.0, 1.0), collapse_margin=0.9, min_points=5, figure_n=1000)
    fits = tables["fits"]
    assert len(fits) == 6 and (fits["status"] == "ok").all()
    np.testing.assert_allclose(fits["two_gamma"], K_UNIFORM * fits["one_minus_alpha2"], rtol=2e-3)
    np.testing.assert_allclose(tables["k_old"]["k"], K_UNIFORM, rtol=1e-3)
    np.testing.assert_allclose(fits["k_alpha"], K_UNIFORM, rtol=2e-3)
    # k_alpha does not depend on alpha here: a = 0.9, b = 0 within errors, and no growth with n
    km = tables["k_model"]
    np.testing.assert_allclose(km["a"], K_UNIFORM, atol=5 * km["a_se"].max())
    assert (np.abs(km["b"]) < 5 * km["b_se"]).all()
    pooled = tables["k_growth"][tables["k_growth"]["alpha"] == "pooled"].iloc[0]
    assert pooled["ci95_low"] < 0 < pooled["ci95_high"]
    # the window is the first e-fold of cooling
    np.testing.assert_allclose(fits["window_tau_end"] * fits["two_gamma"], 1.0, atol=0.05)
    curves = tables["curves"]
    assert set(curves["n"]) == {1000} and set(curves["alpha"]) == {0.6, 0.8, 0.9}
    np.testing.assert_allclose(curves["T_rel_mean"], np.exp(curves["ln_T_rel_mean"]), rtol=1e-3)
    assert tables["onsets"].empty
    s = haff.summarise(tables)
    assert s["alpha_range"] == [0.6, 0.9] and s["ok"] == 6
    text = haff.render(s)
    assert "| 1,000 | 0.900" in text and "α = 0.6 … 0.9" in text


def test_haff_lists_collapse_onsets_of_the_figure_n():
    runs = haff_runs(1000, 0.9, range(3), noise=1e-4)
    runs[1].attrs.update(collapse_detected=1, collapse_tau=3.5)
    other = temperature_series(haff_runs(1000, 0.8, range(3), noise=1e-4))
    tables = haff.compute({"series": [temperature_series(runs), other]}, depth=(0.0, 1.0), collapse_margin=0.9, min_points=5, figure_n=1000)
    assert tables["onsets"].to_dict("records") == [{"n": 1000, "alpha": 0.9, "seed": 1, "collapse_tau": 3.5}]
    # and the window ends before 0.9 times the earliest onset
    fits = tables["fits"].set_index("alpha")
    assert fits.loc[0.9, "window_tau_end"] < 0.9 * 3.5 and fits.loc[0.9, "window_end_reason"] == "collapse"


def cluster_run(seed, collapse=True):
    """A snapshot with two clusters: grains 100-119 (gaps 1e-6) and 500-549 (gaps 0.01)."""
    n = 1000
    gap = np.ones(n - 1)
    gap[100:119] = 1e-6
    gap[500:549] = 0.01
    x = np.concatenate([[0.0], np.cumsum(gap)])
    v = np.where((np.arange(n) >= 500) & (np.arange(n) <= 549), 0.5, 1.0)
    tau = np.linspace(0, 100, 11)
    r = run(seed, n=n, tau=tau, ln_T=-0.01 * tau, t=np.linspace(0, 50, 11), regularization="tc", t_c=1e-8,
            collapse_tau=20.0 if collapse else None, collapse_t=10.0 if collapse else None, regularized_fraction=0.2,
            x=(("snapshot_tau", "grain"), x[None]), v=(("snapshot_tau", "grain"), v[None]), gap=(("snapshot_tau", "pair"), gap[None]),
            snapshot_tau_coord=("snapshot_tau", [100.0]))
    return r


def test_clusters_finds_the_planted_clusters_and_the_time_past_collapse():
    tables = clusters.compute({"runs": [cluster_run(0), cluster_run(1)]}, gap_fraction=0.1, min_grains=10, seed=1)
    cl = tables["clusters"]
    assert cl[cl["seed"] == 0][["first_grain", "last_grain", "grains"]].values.tolist() == [[100, 119, 20], [500, 549, 50]]
    snap = tables["snapshot"]
    assert (snap["seed"] == 1).all() and len(snap) == 1000 and np.isnan(snap["gap_right"].iloc[-1])
    s = clusters.summarise(tables)
    assert s["clusters_per_seed"] == 2 and s["grains_in_clusters_fraction"] == pytest.approx(0.07)
    assert s["t_over_t_collapse"] == pytest.approx([5.0, 5.0])  # t = 50 at the snapshot, 10 at the collapse
    assert "2.0 clusters per run holding 7%" in clusters.render(s)


def _velocity_run(seed, speed, stall_tau=None, n=1000):
    """A figure-7 run whose t omega0 = speed * tau and whose state at t omega0 = s has
    s grains per thousand beyond |c| = 3 and a kurtosis 1.8 + 0.01 s (records at tau = 0 ... 10)."""
    edges = np.linspace(-4, 4, 81)
    c = 0.5 * (edges[1:] + edges[:-1])
    tau = np.arange(11.0)
    s = speed * tau
    counts = np.zeros((tau.size, c.size), int)
    counts[:, 75] = s.astype(int)           # the bin [3.5, 3.6]: beyond the cut
    counts[:, 40] = n - s.astype(int)       # the rest at c = 0.05
    attrs = {"slow_collapse_detected": int(stall_tau is not None)}
    if stall_tau is not None:
        attrs.update(slow_collapse_tau=float(stall_tau), slow_collapse_t=float(speed * stall_tau * 1.5))
    r = run(seed, n=n, tau=tau, ln_T=-0.1 * tau, t=1.5 * s,  # omega0 = 2/3 for L = n, uniform start
            histogram=(("histogram_tau", "c"), counts), histogram_below=("histogram_tau", np.zeros(tau.size, int)),
            histogram_above=("histogram_tau", np.zeros(tau.size, int)), histogram_tau_coord=("histogram_tau", tau),
            c_coord=("c", c), c_edge_coord=("c_edge", edges),
            c2=("moments_tau", np.ones(tau.size)), c4=("moments_tau", 1.8 + 0.01 * s), moments_tau_coord=("moments_tau", tau))
    r.attrs.update(attrs)
    return r


def test_velocity_reads_every_seed_at_equal_physical_time_up_to_its_stall(tmp_path):
    # seed 0: t omega0 = tau (no stall); seed 1: t omega0 = 2 tau, its clock stalls at tau = 8 (t omega0 = 16)
    runs = [_velocity_run(0, 1.0), _velocity_run(1, 2.0, stall_tau=8.0)]
    tables = velocity.compute({"runs": runs}, t_omega0=[5.0, 15.0, 18.0], tail_cut=3.0)
    m = tables["moments"].set_index(["state", "t_omega0"])
    # t omega0 = 5 is a record of seed 0 and lies between two records of seed 1: both read 5 per thousand
    assert m.loc[("t", 5.0), "seeds"] == 2
    assert m.loc[("t", 5.0), "tail"] == pytest.approx(0.005) and m.loc[("t", 5.0), "tail_se"] == pytest.approx(0.0, abs=1e-15)
    assert m.loc[("t", 5.0), "kurtosis"] == pytest.approx(1.85)
    # seed 0 ends at t omega0 = 10: later times have seed 1 only, past its stall at 18
    assert m.loc[("t", 15.0), "seeds"] == 1 and m.loc[("t", 15.0), "seeds_past_stall"] == 0
    assert m.loc[("t", 15.0), "tail"] == pytest.approx(0.015)
    assert m.loc[("t", 18.0), "seeds_past_stall"] == 1
    stall = tables["moments"][tables["moments"]["state"] == "stall"].iloc[0]
    assert stall["seeds"] == 1 and stall["t_omega0"] == pytest.approx(16.0) and stall["tail"] == pytest.approx(0.016)
    runs_table = tables["runs"].set_index("seed")
    assert runs_table.loc[1, "t_advance_after_stall"] == pytest.approx(20.0 / 16.0 - 1)
    assert not np.isfinite(runs_table.loc[0, "stall_t_omega0"])
    d = tables["distributions"]
    for _, g in d.groupby(["state", "t_omega0"]):
        assert float(np.sum(g["density"] * (g["c_hi"] - g["c_lo"]))) == pytest.approx(1.0)
    s = velocity.summarise(tables)
    text = velocity.render(s)
    assert "| at equal t | 5 | 2 (0) | 1.850 ± 0.000 | 0.500 ± 0.000 |" in text
    assert "in 1 of 2 seeds, at t ω0 = 16 … 16" in text and "advances by only 25 … 25%" in text
    velocity.plot(tables, {"fig7": [tmp_path / "fig7.png"]}, {})
    assert (tmp_path / "fig7.png").stat().st_size > 10_000


def test_tail_fraction_counts_the_grains_beyond_the_cut_and_outside_the_histogram():
    from granular_gas.analysis.distributions import tail_fraction

    rng = np.random.default_rng(3)
    c = 1.3 * rng.standard_normal(20000)  # wide: some grains beyond the histogram's range 4
    edges = np.linspace(-4, 4, 81)
    counts, _ = np.histogram(c, edges)
    below, above = int(np.sum(c < -4)), int(np.sum(c > 4))
    assert below > 0 and above > 0
    for cut in (1.0, 3.0, 3.5):
        assert tail_fraction(counts, below, above, edges, c.size, cut) == pytest.approx(np.mean(np.abs(c) > cut), abs=1e-12)
    with pytest.raises(ValueError, match="tail_cut must be a positive bin edge"):
        tail_fraction(counts, below, above, edges, c.size, 3.05)


def test_tail_excess_against_a_gaussian_with_its_error_over_seeds():
    from granular_gas.analysis.distributions import gaussian_tail, tail_excess

    g = math.erfc(3 / math.sqrt(2))
    assert gaussian_tail(3.0) == pytest.approx(0.0026998, rel=1e-4)
    # 32 seeds at g + d +- e: mean g + d, se = e sqrt(32/31) / sqrt(32) = e / sqrt(31)
    e, d = 0.001, 0.0006
    r = tail_excess([g + d + e * (-1) ** k for k in range(32)], 3.0)
    assert r["tail"] == pytest.approx(g + d) and r["tail_se"] == pytest.approx(e / math.sqrt(31)) and r["seeds"] == 32
    assert r["tail_z"] == pytest.approx(d / (e / math.sqrt(31))) and r["wings"] == "wider"
    assert tail_excess([g - d + e * (-1) ** k for k in range(32)], 3.0)["wings"] == "narrower"
    assert tail_excess([g + 0.1 * d + e * (-1) ** k for k in range(32)], 3.0)["wings"] == "Gaussian-like"
    # Gaussian grains: P(|c| > 3) per seed from 32 seeds of 30,000 grains agrees with erfc(3/sqrt 2)
    rng = np.random.default_rng(7)
    fractions = []
    for _ in range(32):
        v = rng.standard_normal(30000)
        fractions.append(float(np.mean(np.abs(v / np.sqrt(np.mean(v * v))) > 3)))
    r = tail_excess(fractions, 3.0)
    assert abs(r["tail_z"]) < 3 and r["tail_se"] == pytest.approx(math.sqrt(g * (1 - g) / 30000 / 32), rel=0.3)
    # uniform grains have no tail at all: every seed 0, narrower than a Gaussian's
    assert tail_excess([0.0] * 8, 3.0)["wings"] == "narrower"


def test_k_windows_gives_the_exact_k_in_every_window():
    series = haff_series([1000], [0.7, 0.9], k=0.95, noise=1e-5)
    tables = k_windows.compute({"ensembles": {"gauss": series}}, {"early": [0, 0.25], "late": [1, 2]}, 0.9, 5)
    np.testing.assert_allclose(tables["k"]["k"], 0.95, rtol=2e-4)
    s = k_windows.summarise(tables)
    assert "| uniform, walls | 0.950 (0.950–0.950) | 0.950 (0.950–0.950) |" in k_windows.render(s)


def test_chaos_rate_equals_the_prediction_when_both_are_exact():
    alpha, rate = 0.9, 0.9
    tau = np.linspace(0, 10, 41)
    c = 1 - alpha * alpha
    runs = [run(s, n=1000, alpha=alpha, boundary="periodic", tau=tau, ln_T=-rate * c * tau, t=np.maximum(tau, 1e-300),
                R=("tau", np.full(tau.size, rate)), chaos_rate=("moments_tau", np.full(3, rate)), c4=("moments_tau", np.full(3, 1.8)),
                moments_tau_coord=("moments_tau", [0.0, 5.0, 10.0])) for s in range(2)]
    tables = chaos.compute({"points": [(temperature_series(runs), runs)]})
    np.testing.assert_allclose(tables["rates"]["measured"] / c, rate, rtol=1e-9)
    s = chaos.summarise(tables)
    assert math.isnan(s["alphas"][0]["tau_parted"]) and s["alphas"][0]["initial_rate"] == pytest.approx(rate)


def _late_runs(alpha, beta, seeds, delta=1e-2, n=20000, s_end=1e4, mass_exponent=BETA_STICKY, offset=0.0):
    """Ring runs with T/T0 = (t omega0)^(-beta - offset * seed) for t omega0 > 1, and snapshots and
    a final state of clusters of mass (t omega0)^mass_exponent: gaps of 1e-6
    inside, velocities constant per cluster in the pattern +1 +1 -1 -1 (no
    correlation between neighbouring clusters)."""
    omega0 = 2.0 / 3.0  # uniform start, L = n
    s = np.concatenate([[0.0], np.geomspace(1e-2, s_end / 2, 120)])
    tau = s.copy()  # tau = t omega0 here
    snap_tau = np.array([10.0, 100.0, 1000.0])

    def state(sv):
        m = max(1, int(round(sv**mass_exponent)))
        g = np.full(n, 1e-6)
        g[m - 1 :: m] = 1.0
        g *= n / g.sum()
        v = np.array([1.0, 1.0, -1.0, -1.0])[(np.arange(n) // m) % 4]
        return g, v

    out = []
    for k in seeds:
        b = beta + offset * k
        ln_T = math.log(1 / 3) - b * np.log(np.maximum(s, 1.0))
        g_final, v_final = state(s_end)
        x_final = np.concatenate([[0.0], np.cumsum(g_final[:-1])])
        snaps = [state(v) for v in snap_tau]
        r = run(k, n=n, alpha=alpha, boundary="periodic", regularization="cutoff", delta=delta, tau=tau, ln_T=ln_T, t=s / omega0,
                gap=(("snapshot_tau", "pair"), np.stack([g for g, _ in snaps])), v=(("snapshot_tau", "grain"), np.stack([v for _, v in snaps])),
                snapshot_tau_coord=("snapshot_tau", snap_tau), x_final=("grain", x_final), v_final=("grain", v_final),
                zero_time_collisions=("tau", np.zeros(s.size, int)))
        r.attrs.update({"status": "t_end", "final_t": s_end / omega0, "final_ln_T": math.log(1 / 3) - b * math.log(s_end),
                        "final_tau": s_end})
        out.append(r)
    return out


def _sticky_table(beta, seeds, n=20000, s_end=1e4, offset=0.0):
    """The sticky gas with T/T0 = (t omega0)^(-beta - offset * seed) and cluster masses (t omega0)^(2/3)."""
    s = np.concatenate([[0.0], np.geomspace(1e-2, s_end, 61)])
    rows = []
    for k in seeds:
        mass = np.maximum(s, 1.0) ** BETA_STICKY
        rows.append(pd.DataFrame({"n": n, "alpha": 0.7, "length": float(n), "seed": k, "omega0": 2 / 3, "t_omega0": s,
                                  "T": (1 / 3) * np.maximum(s, 1.0) ** -(beta + offset * k), "clusters": np.round(n / mass).astype(int),
                                  "mean_mass": mass, "correlation_mass": np.where(s >= 1, mass, np.nan), "cpu_seconds": 0.1}))
    return pd.concat(rows, ignore_index=True)


def test_late_recovers_exponents_against_the_sticky_gas(tmp_path):
    groups = [("cutoff", 1e-2, [_late_runs(0.7, 0.6, range(3)), _late_runs(0.9, BETA_STICKY, range(3))]),
              ("cutoff", 3e-3, [_late_runs(0.9, BETA_STICKY, range(3), delta=3e-3)])]
    # the sticky gas from the same states (seeds 0-2) and one of its own (seed 7: no partner)
    tables = late.compute({"groups": groups, "sticky": _sticky_table(BETA_STICKY, [0, 1, 2, 7])}, decades=2.0, min_haff_times=10.0)
    e = tables["exponents"].set_index(["gas", "value", "alpha"], drop=False)
    assert len(e) == 4
    a = e.loc[("inelastic", 1e-2, 0.7)]
    assert a["beta"] == pytest.approx(0.6, rel=1e-9) and a["seeds"] == 3
    assert a["t_from"] == pytest.approx(100.0) and a["t_to"] == pytest.approx(1e4)
    assert a["start_haff_times"] == pytest.approx(100 * 0.51) and a["in_late_regime"]
    sticky = tables["exponents"][tables["exponents"]["gas"] == "sticky"].iloc[0]
    assert sticky["beta"] == pytest.approx(BETA_STICKY, rel=1e-9) and sticky["mass_exponent"] == pytest.approx(BETA_STICKY, rel=1e-9)
    assert a["beta_minus_sticky"] == pytest.approx(0.6 - BETA_STICKY, rel=1e-9) and a["sticky_pairs"] == 3
    assert sticky["seeds"] == 4
    # beta over each decade of the window, and the local exponent: 0.6 wherever its window lies in t omega0 > 1
    assert a["beta_decade0"] == pytest.approx(0.6, rel=1e-9) and a["beta_decade1"] == pytest.approx(0.6, rel=1e-9)
    c07 = tables["curves"][(tables["curves"]["gas"] == "inelastic") & (tables["curves"]["alpha"] == 0.7)]
    inside = c07[(c07["t_omega0"] > 10) & np.isfinite(c07["beta_local"])]
    assert len(inside) > 20 and np.allclose(inside["beta_local"], 0.6, rtol=1e-9) and (inside["beta_local_seeds"] == 3).all()
    b = e.loc[("inelastic", 1e-2, 0.9)]
    # T t^(2/3) is flat at 1 for beta = 2/3: equal amplitudes
    assert b["amplitude"] == pytest.approx(1.0, rel=1e-6) and b["amplitude_over_sticky"] == pytest.approx(1.0, rel=1e-6)
    # the velocity-correlation mass recovers the cluster masses (rounding and the ring's ends: a few per cent)
    assert b["mass_exponent"] == pytest.approx(BETA_STICKY, abs=0.03)
    assert b["mass_end"] == pytest.approx(1e4 ** BETA_STICKY, rel=0.03)
    assert b["gap_mean_mass_end"] == pytest.approx(20000 / (20000 // 464), rel=0.01)
    # the variant is paired with the scene's own regularisation by seed: identical runs differ by 0
    v = e.loc[("inelastic", 3e-3, 0.9)]
    assert v["paired_diff"] == pytest.approx(0.0, abs=1e-12) and v["paired_seeds"] == 3
    assert math.isnan(b["paired_diff"])
    curves = tables["curves"]
    flat = curves[(curves["gas"] == "sticky") & (curves["t_omega0"] > 1.0)]
    np.testing.assert_allclose(flat["compensated"], 1.0, rtol=1e-9)
    assert set(tables["profile"]["alpha"]) == {0.7, 0.9} and tables["profile"]["grain"].max() == 9999
    text = late.render(late.summarise(tables))
    assert "0.600 ± 0.000" in text and "sticky gas" in text and "paired" in text and "-0.0667 ± 0.0000 (3)" in text
    # the figure, from the tables as the workflow stores them
    from granular_gas.studies.tables import read_csv, write_csv

    for name, table in tables.items():
        write_csv(table, tmp_path / f"{name}.csv")
    stored = {name: read_csv(tmp_path / f"{name}.csv") for name in tables}
    assert late.render(late.summarise(stored)) == text
    late.plot(stored, {"late_regime": [tmp_path / "late.png"]}, {})
    assert (tmp_path / "late.png").stat().st_size > 10_000


def test_late_pairs_the_sticky_gas_with_the_runs_from_the_same_states():
    # beta of seed k: 0.6 + 0.02 k (cutoff), 2/3 + 0.02 k (sticky, same states): the seeds scatter by 0.02 but the
    # pairs differ by 0.6 - 2/3 exactly, with no scatter; unpaired, the se would be 0.02 sqrt(2)
    groups = [("cutoff", 1e-2, [_late_runs(0.7, 0.6, range(4), offset=0.02)])]
    tables = late.compute({"groups": groups, "sticky": _sticky_table(BETA_STICKY, range(4), offset=0.02)}, decades=2.0)
    a = tables["exponents"].iloc[0]
    assert a["beta_se"] == pytest.approx(0.02 * np.std(range(4), ddof=1) / 2, rel=1e-9)
    assert a["beta_minus_sticky"] == pytest.approx(0.6 - BETA_STICKY, rel=1e-9)
    assert a["beta_minus_sticky_se"] == pytest.approx(0.0, abs=1e-12) and a["sticky_pairs"] == 4
    # z from the one estimator for both gases: both (t omega0)^(2/3), paired difference 0 up to the clusters' rounding
    assert a["z_minus_sticky"] == pytest.approx(0.0, abs=0.03)


def test_late_sticky_points_start_from_the_late_runs_states(tmp_path):
    import granular_gas.config as gc
    from granular_gas.workflow import run_parameters, seeds_for
    from test_config import load

    out = gc.expand({**load("quick"), "outdir": str(tmp_path / "out")})
    ens = out["ensembles"][out["beyond"]["late"]["ensemble"]]
    opts = late.sticky_options(out)
    assert [(p["n"], p["alpha"]) for p in opts["points"]] == [(n, a) for n in ens["n"] for a in ens["alpha"]]
    for p in opts["points"]:
        assert p["seeds"] == [run_parameters(ens, p["n"], p["alpha"], s)["seed"] for s in seeds_for(ens, p["n"])]
    assert opts["record_points"] == out["beyond"]["late"]["sticky_points"]


def test_local_slope_follows_a_kinked_power_law_and_bands_over_seeds():
    from granular_gas.analysis.late import band, local_slope

    s = np.geomspace(1.0, 1e4, 161)  # 40 points per decade
    y = np.where(s < 100, -0.5 * np.log(s), -0.5 * math.log(100) - 0.8 * np.log(s / 100))
    centres = np.array([1.0, 10.0, 1000.0, 1e4])
    b = local_slope(s, y, centres, 0.25)
    # windows running off the record are left out; inside, the exponent of each branch
    assert math.isnan(b[0]) and math.isnan(b[3]) and b[1] == pytest.approx(0.5, rel=1e-9) and b[2] == pytest.approx(0.8, rel=1e-9)
    mid = local_slope(s, y, [100.0], 0.25)[0]
    assert 0.5 < mid < 0.8
    rows = np.array([[0.5, 0.6, np.nan], [0.7, 0.6, np.nan], [0.6, np.nan, np.nan]])
    mean, se, count = band(rows)
    assert mean[0] == pytest.approx(0.6) and se[0] == pytest.approx(0.1 / math.sqrt(3)) and count.tolist() == [3, 2, 0]
    assert mean[1] == pytest.approx(0.6) and se[1] == pytest.approx(0.0) and math.isnan(mean[2])


def test_late_flags_a_window_in_the_haff_regime():
    groups = [("cutoff", 1e-2, [_late_runs(0.9, 0.7, range(2), s_end=100.0)])]
    tables = late.compute({"groups": groups, "sticky": _sticky_table(BETA_STICKY, range(2), s_end=100.0)}, decades=2.0)
    row = tables["exponents"].iloc[0]
    assert not row["in_late_regime"] and "Haff regime" in late.render(late.summarise(tables))


def test_ensembles_end_at_collision_times():
    from granular_gas.analysis.physics import initial_collision_frequency
    from granular_gas.params import RunParameters
    from granular_gas.workflow import omega0, run_parameters

    for init in ("uniform", "gaussian"):
        ens = {"boundary": "periodic", "init": init, "length_per_grain": 2.5, "collision_times": 100.0, "tau_end": 1e4,
               "seed_stream": "x", "final_state": True, "record": {"temperature": {"log_points": 10, "first": 0.1}}}
        w = initial_collision_frequency({"n": 40, "length": 100.0, "v_max": 1.0, "init": init})
        assert omega0(ens, 40) == pytest.approx(w, rel=1e-12)
        p = run_parameters(ens, 40, 0.9, 0)
        assert p["t_end"] == pytest.approx(100.0 / w) and p["tau_end"] == 1e4 and p["final_state"]
        RunParameters(**p)
    alone = dict(ens, tau_end=None, record={"snapshot": [1.0, 10.0]})
    p = run_parameters(alone, 40, 0.9, 0)
    assert p["tau_end"] is None and p["snapshot_tau"] == [1.0, 10.0]
    with pytest.raises(ValueError, match="tau_end"):
        run_parameters(dict(alone, record={"temperature": {"points": 5}}), 40, 0.9, 0)


def test_late_sticky_runs_a_small_ring():
    table = late.run_sticky([dict(n=200, length=200.0, seeds=[1, 2], omega0=2 / 3, collision_times=100.0)], record_points=20)
    assert sorted(table["seed"].unique()) == [1, 2] and len(table) == 2 * 21
    assert table["t_omega0"].max() == pytest.approx(100.0)
    first = table[table["t_omega0"] == 0]
    assert (first["clusters"] == 200).all()
    assert (table.groupby("seed")["clusters"].apply(lambda c: c.is_monotonic_decreasing)).all()
    # the sticky gas's velocity-correlation mass, from t omega0 = 1 on: about one grain at the start, growing
    m = table[np.isfinite(table["correlation_mass"])]
    assert m["t_omega0"].min() >= 1.0 and (m.groupby("seed")["correlation_mass"].last() > m.groupby("seed")["correlation_mass"].first()).all()


def test_sticky_grain_velocities_are_the_clusters_in_ring_order():
    from granular_gas.sticky import simulate_sticky

    ds = simulate_sticky(n=300, length=300.0, seed=4, t_end=50.0, record_t=[10.0, 50.0], snapshot_t=[0.0, 10.0, 50.0])
    v = ds["v_grain"].values
    assert v.shape == (3, 300)
    # T is the grains' mean square velocity; at t = 0 every grain is its own cluster
    np.testing.assert_allclose(np.mean(v[1:] ** 2, axis=1), ds["T"].values, rtol=1e-12)
    assert len(np.unique(v[0])) == 300
    # at t = 50 the grains of a cluster share one velocity: as many runs of equal values (around the ring) as clusters
    runs = int(np.count_nonzero(v[2] != np.roll(v[2], 1)))
    assert runs == int(ds["clusters"].values[-1])


def test_shape_of_a_uniform_distribution_has_no_peak_at_zero():
    edges = np.linspace(-4, 4, 81)
    c = 0.5 * (edges[1:] + edges[:-1])
    h = np.where(np.abs(c) < math.sqrt(3), 10, 0)
    runs = [run(s, n=1000, histogram=(("histogram_tau", "c"), np.stack([h, h])), histogram_ln_T=("histogram_tau", [0.0, -1.5]),
                histogram_tau_coord=("histogram_tau", [0.0, 5.0]), c_coord=("c", c), c_edge_coord=("c_edge", edges)) for s in range(2)]
    tables = shape.compute({"points": [runs]})
    s = shape.summarise(tables)
    r = s["alphas"][0]
    assert r["depth"] == pytest.approx(1.5) and r["centre_over_peak"] == pytest.approx(1.0)
    assert r["kurtosis"] == pytest.approx(KURTOSIS_UNIFORM, abs=0.03)
    # one flat top is never called two peaks: not below the band its own counting noise gives
    lo, hi = s["noise_band"]
    assert 0 < lo < hi <= 1 and not r["below_noise"]
    assert "below the noise band" not in shape.render(s).split("\n\n", 1)[1]  # the table, after the sentence naming the band


def test_stiff_counts_statuses_and_non_finite_cells():
    a = pd.DataFrame({"case": ["a", "b"], "status": ["tau_end", "collapsed"], "energy_ledger_error": [1e-15, "none"]})
    b = pd.DataFrame({"case": ["c", "d"], "status": ["tau_end", "inf"], "energy_ledger_error": [float("nan"), float("-inf")]})
    s = stiff.summarise(stiff.compute({"groups": [a, b]}))
    assert s["cases"] == 4 and s["statuses"] == {"tau_end": 2, "collapsed": 1, "inf": 1}
    assert s["ledger_error_max"] == 1e-15 and s["nan_or_inf_cells"] == 3


def test_cost_ladder_error_shrinks_as_one_over_root_seeds_and_costs_collisions():
    rng = np.random.default_rng(3)
    series = [temperature_series(haff_runs(n, 0.9, range(8), noise=0.05, rng=rng)) for n in (100, 1000)]
    tables = cost.compute({"gamma": {"uniform": series}}, ladder=[2, 8], targets=[1.0, 1e-9], depth=(0, 1), collapse_margin=0.9, min_points=5)
    g = tables["gamma"]
    for n in (100, 1000):
        rows = g[g["n"] == n].sort_values("seeds")
        assert rows["expected_relative_se"].values[0] / rows["expected_relative_se"].values[1] == pytest.approx(2.0)
        tau_end = float(series[0]["stop_tau"].values[0])
        assert rows["cost_collisions"].tolist() == pytest.approx([2 * n * tau_end / 2, 8 * n * tau_end / 2])
    # the synthetic runs follow the theory exactly: no systematic part beyond the noise
    assert (g["full_relative_deviation"] < 0.05).all()
    assert tables["soonest"]["reached"].tolist() == [True, False]
    assert "not reached in the ladder" in cost.render(cost.summarise(tables))


def test_run_paths_parse_back():
    path = run_path("results", "haff", 1000, 0.95, 3)
    assert path == "results/runs/haff/n~1000/alpha~0.95/seed~3.nc"
    assert parse_run_path(path) == ("haff", 1000, 0.95, 3)
    assert parse_run_path(path.replace("runs", "logs/simulate").replace(".nc", ".log")) == ("haff", 1000, 0.95, 3)


def test_digests_follow_exactly_the_sources_of_each_step(package_copy):
    root = package_copy

    def digests():
        return step_digests(("clusters", "velocity", "haff"))

    before = digests()
    path = root / "studies" / "clusters.py"
    path.write_text(path.read_text().replace('f"Figure 6: ', 'f"Figure six: '))
    changed = {k for k, v in digests().items() if v != before[k]}
    assert changed == {("clusters", "render")}
    (root / "analysis" / "clusters.py").write_text((root / "analysis" / "clusters.py").read_text() + "\n# a change\n")
    changed = {k for k, v in digests().items() if v != before[k]}
    assert changed == {("clusters", "render"), ("clusters", "compute")}
    (root / "studies" / "runs.py").write_text((root / "studies" / "runs.py").read_text() + "\n# a change\n")
    changed = {k for k, v in digests().items() if v != before[k]}
    assert ("velocity", "compute") in changed and ("haff", "compute") not in changed
    # a study imported by another for its compute brings its compute part only, not its plotting
    before = {s: gs.digest(s, "compute") for s in ("cost", "calibration")}
    (root / "plots" / "figures.py").write_text((root / "plots" / "figures.py").read_text() + "\n# a change\n")
    gs.digest.cache_clear()
    assert {s: gs.digest(s, "compute") for s in ("cost", "calibration")} == before
    path = root / "studies" / "haff.py"
    path.write_text(path.read_text().replace("def render(s):", "def render(s):  # a change"))
    gs.digest.cache_clear()
    assert {s: gs.digest(s, "compute") for s in ("cost", "calibration")} == before
    gs.digest.cache_clear()


def test_the_engine_digest_covers_every_module_a_run_imports():
    # a run's file depends on every package module simulate() imports: a module
    # split out of the run layer must join the engine digest, or editing it
    # would rerun no simulation (imports followed by the studies' digest code,
    # relative and absolute alike)
    from granular_gas.workflow import ENGINE_FILES

    def imports(path):
        return gs._imports(path, (gs.ROOT / path).read_text())

    covered = {p.relative_to(gs.ROOT).as_posix() for pattern in ENGINE_FILES for p in gs.ROOT.glob(pattern)}
    seen, todo = set(), ["__init__.py", "simulation.py"]
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo += imports(path)
    assert {"driver.py", "state.py", "impl/layout.py", "impl/engine.py", "output.py", "runfile.py"} <= seen
    assert seen <= covered, sorted(seen - covered)


def test_seed_streams_are_reproducible_independent_and_shared_by_name():
    from granular_gas.workflow import stream_seed

    a = stream_seed("haff", 1000, 0.9, 0)
    assert a == stream_seed("haff", 1000, 0.9, 0) and 0 <= a < 2**63
    others = {stream_seed("haff", 1000, 0.8, 0), stream_seed("haff", 3000, 0.9, 0), stream_seed("haff", 1000, 0.9, 1), stream_seed("cluster", 1000, 0.9, 0)}
    assert a not in others and len(others) == 4


def test_a_stalled_clock_marks_a_collapse_in_the_series():
    # a homogeneous gas cools, and its clock advances as 1/sqrt(T); from tau = 30 the clock stops
    tau = np.linspace(0, 60, 121)
    ln_T = -0.05 * tau
    omega0 = 2.0 / 3.0  # n/L = 1, uniform start on [-1, 1]
    dt = np.diff(tau) / omega0 * np.exp(-0.5 * ln_T[:-1])
    dt[tau[1:] > 30] *= 1e-4
    t = np.concatenate([[0.0], np.cumsum(dt)])
    healthy = run(0, n=1000, tau=tau, ln_T=ln_T, t=np.maximum(t, 1e-300))
    t2 = np.concatenate([[0.0], np.cumsum(np.diff(tau) / omega0 * np.exp(-0.5 * ln_T[:-1]))])
    fine = run(1, n=1000, tau=tau, ln_T=ln_T, t=np.maximum(t2, 1e-300))
    s = temperature_series([healthy, fine])
    assert s["collapsed"].values.tolist() == [1, 0]
    assert abs(float(s["collapse_tau"].values[0]) - 30.0) <= 1.0 and np.isnan(s["collapse_tau"].values[1])
    assert np.isnan(s["engine_collapse_tau"].values).all()


def test_regularisation_variants_are_paired_seed_by_seed():
    from granular_gas.studies import regularization

    tau = np.linspace(0, 10, 11)

    def runs(shift, seeds=(10, 11, 12)):
        # the same seed-to-seed scatter (0.3 per seed) in every variant, and a shift of 0.05 between them
        return [run(s, n=100, tau=tau, ln_T=-(1.0 + 0.3 * (s - 11) + shift) * tau / 10, t=np.maximum(tau, 1e-300),
                    regularization="tc", t_c=1e-8) for s in seeds]

    data = {"variants": [("cluster", "tc", 1e-8, runs(0.0)), ("cluster", "tc", 1e-6, runs(0.05))]}
    tables = regularization.compute(data, scenes={"cluster": {}}, references={"cluster": ["tc", 1e-8]})
    p = tables["paired"].iloc[0]
    assert p["parameter"] == 1e-6 and p["pairs"] == 3
    assert p["delta_final_ln_T_rel"] == pytest.approx(-0.05) and p["delta_final_ln_T_rel_se"] == pytest.approx(0.0, abs=1e-12)
    assert p["delta_ln_T_rel_equal_t"] == pytest.approx(-0.05)
    # unpaired, the same shift hides inside the scatter between seeds
    c = tables["convergence"].set_index("parameter")
    assert c.loc[1e-6, "final_ln_T_rel_se"] == pytest.approx(0.3 / math.sqrt(3))
    text = regularization.render(regularization.summarise(tables))
    assert "Δ ln T, equal τ" in text and "| t_c = 1e-06 | 3 | -0.050 ± 0.000 |" in text  # variant, pairs, difference


def test_a_scene_setting_with_more_seeds_is_shown_over_its_variants_seeds():
    """The reference's own ensemble may be larger: its row and curve use the seeds its variants have,
    so that no difference between variants is one of seeds; the paired rows are unchanged."""
    from granular_gas.studies import regularization

    tau = np.linspace(0, 10, 11)

    def runs(seeds):
        # ln T falls faster for a larger seed: the extra seeds 13-15 would pull the mean down
        return [run(s, n=100, tau=tau, ln_T=-(1.0 + 0.3 * (s - 11)) * tau / 10, t=np.maximum(tau, 1e-300),
                    regularization="tc", t_c=1e-8) for s in seeds]

    data = {"variants": [("cluster", "tc", 1e-8, runs(range(10, 16))), ("cluster", "tc", 1e-6, runs((10, 11, 12)))]}
    tables = regularization.compute(data, scenes={"cluster": {}}, references={"cluster": ["tc", 1e-8]})
    c = tables["convergence"].set_index("parameter")
    assert c.loc[1e-8, "seeds"] == 3 and c.loc[1e-8, "final_ln_T_rel"] == pytest.approx(-1.0)  # seeds 10-12: -(0.7+1+1.3)/3
    curves = tables["curves"]
    ref, var = (curves[curves["parameter"] == v]["ln_T_rel"].values for v in (1e-8, 1e-6))
    assert np.allclose(ref, var)
    assert tables["paired"].iloc[0]["pairs"] == 3


def test_a_variant_whose_run_collapsed_before_its_snapshot_leaves_that_seed_out():
    from granular_gas.analysis.convergence import variant_row

    tau = np.linspace(0, 10, 11)
    n = 100
    gaps = np.ones(n)
    gaps[10:30] = 1e-6  # one cluster of 21 grains
    x = np.cumsum(gaps)
    snap = dict(x=(("snapshot_tau", "grain"), x[None, :]), v=(("snapshot_tau", "grain"), np.zeros((1, n))),
                gap=(("snapshot_tau", "pair"), gaps[None, :-1]), snapshot_tau_coord=("snapshot_tau", [10.0]))
    ok = run(0, n=n, tau=tau, ln_T=-tau / 10, t=np.maximum(tau, 1e-300), **snap)
    # stopped by a collapse at tau = 5: no snapshot, no cluster observables
    stopped = run(1, n=n, tau=tau[:6], ln_T=-tau[:6] / 10, t=np.maximum(tau[:6], 1e-300), collapse_tau=5.0, collapse_t=5.0)
    row, sizes = variant_row("cutoff", 1e-8, [stopped, ok])
    assert row["seeds"] == 2 and row["collapsed"] == 1 and row["reached_tau_end"] == 1
    assert row["clusters"] == 1.0 and math.isnan(row["clusters_se"]) and row["cluster_fraction"] == pytest.approx(0.21)
    assert sizes == [21]


def test_one_seed_reports_no_error_bar():
    from granular_gas.analysis.convergence import mean_se

    m, se = mean_se([-4.42])
    assert m == -4.42 and math.isnan(se)


CALIBRATION_RUNS = {"boundary": "walls", "init": "uniform", "length_per_grain": 1.0, "grains_per_point": 600, "min_seeds": 2,
                    "haff_times": 3, "regularization": "none", "record": {"temperature": {"points": 121}}, "seed_stream": "haff"}


def test_calibration_scene_replicates_published_points_on_fresh_seeds():
    from granular_gas.analysis.errors import model_from_row, model_sd_one
    from granular_gas.studies import calibration
    from granular_gas.workflow import run_parameters, seeds_for, stream_seed

    points = [[100, 0.8], [200, 0.9], [300, 0.95]]
    tables = calibration.compute({}, ensemble="haff", runs=CALIBRATION_RUNS, points=points, replicates=6, haff_times=1.5,
                                 depth=(0.0, 1.0), collapse_margin=0.9, min_points=5)
    t, numbers, model = tables["calibration"], tables["numbers"], tables["model"]
    for n, alpha in points:
        S = len(seeds_for(CALIBRATION_RUNS, n))  # the published point's seed count: 6, 3, 2
        mine = numbers[(numbers["n"] == n) & (numbers["alpha"] == alpha)]
        assert len(mine) == 6 and (mine["runs"] == S).all() and mine["two_gamma"].nunique() == 6
        row = t[(t["n"] == n) & (t["alpha"] == alpha)].iloc[0]
        # the scatter is that of full windows (the quoted se is a full window's); every window beside
        full = mine[(mine["status"] == "ok") & (mine["window_end_reason"] == "depth")]
        assert row["replicates"] == len(full) and row["replicates_all_windows"] == (mine["status"] == "ok").sum()
        assert row["sd"] == pytest.approx(full["two_gamma"].std(ddof=1), rel=1e-9)
        np.testing.assert_allclose(row["sd"], mine["two_gamma"].std(ddof=1), rtol=1e-12)
        np.testing.assert_allclose(row["ratio"], row["se_quoted"] / row["sd"], rtol=1e-12)
        assert abs(row["mean"] / (1 - alpha**2) - 0.9) < 0.05  # k_alpha near kinetic theory's 0.9 (uniform start)
        # the replicate runs: the published grid cut at 1.5 Haff times, on seeds no published run and no other replicate has
        S_, kwargs = calibration.point_runs(CALIBRATION_RUNS, calibration.stream_name("haff"), n, alpha, 1.5)
        published_grid = run_parameters(CALIBRATION_RUNS, n, alpha, 0)["record_tau"]
        grid = kwargs(0, 0)["record_tau"]
        assert S_ == S and grid == published_grid[: len(grid)] and grid[-1] <= 1.5 / (1 - alpha**2) * (1 + 1e-12) < published_grid[len(grid)]
        seeds = {kwargs(r, s)["seed"] for r in range(6) for s in range(S)}
        assert len(seeds) == 6 * S
        assert not seeds & {stream_seed("haff", n, alpha, i) for i in range(10 * 6 * S)}
    # the model the haff study quotes is the one fitted here: n has 3 values and alpha 3, so both exponents are free
    m = model_from_row(model)
    assert m["fixed"] == "none" and m["replicates"] == 6
    np.testing.assert_allclose(t["se_quoted"], model_sd_one(m, t["n"].values, t["alpha"].values)[0] / np.sqrt(t["seeds"]), rtol=1e-12)
    s = calibration.summarise(tables)
    text = calibration.render(s)
    assert "6 independent replicates" in text and text.count("| n = ") == 3
    # the haff study quotes exactly these errors
    series = haff_series([100, 200, 300], [0.8, 0.9, 0.95], noise=1e-3)
    fits = haff.compute({"series": series, "calibration": model}, depth=(0.0, 1.0), collapse_margin=0.9, min_points=5,
                        figure_n=100)
    f, vm = fits["fits"], fits["variance_model"].iloc[0]
    np.testing.assert_allclose(f["two_gamma_se"], model_sd_one(m, f["n"].values, f["alpha"].values)[0] / np.sqrt(f["seeds"]), rtol=1e-12)
    assert bool(vm["calibrated"]) and np.isfinite(vm["own_sd_ratio"])
    assert "fitted to the scatter of 2γ over 6 independent replicates at each of 3 points of the `haff` ensemble" in haff.render(haff.summarise(fits))


def test_haff_tables_and_states_a_planted_small_n_effect():
    def tables(excess):
        series = [temperature_series(haff_runs(n, a, range(3), k=K_UNIFORM + excess * 1000 / n, noise=1e-4, rng=np.random.default_rng(n)))
                  for n in (1000, 3000, 10000, 100000) for a in (0.8, 0.9)]
        return haff.compute({"series": series}, depth=(0.0, 1.0), collapse_margin=0.9, min_points=5, figure_n=1000)

    t = tables(0.004)
    small = t["k_small_n"].set_index(t["k_small_n"]["alpha"].astype(str))
    assert small.loc["pooled", "d"] == pytest.approx(0.004, abs=5 * small.loc["pooled", "d_se_scaled"] + 1e-5)
    vs = t["k_vs_largest"]
    one = vs[(vs["alpha"].astype(str) == "0.9") & (vs["n"] == 1000)].iloc[0]
    assert one["diff"] == pytest.approx(0.004 * (1 - 1000 / 100000), abs=5 * one["diff_se"] + 1e-5) and one["n_max"] == 100000
    text = haff.render(haff.summarise(t))
    assert "k_α is larger at n = 1,000 than as n → ∞ by 0.004" in text and "| pooled (one d) |" in text
    text = haff.render(haff.summarise(tables(0.0)))
    assert "no finite-n effect resolved" in text and "Is k_α different at small n?" in text


def test_calibration_options_refuse_what_the_scene_cannot_replicate():
    from granular_gas.studies import calibration

    def config(**cal):
        return {"calibration": {"ensemble": "haff", "replicates": 10, "haff_times": 1.5, "points": [[1000, 0.9]], **cal},
                "haff_fit": {"ensemble": "haff", "depth": [0.0, 1.0], "collapse_margin": 0.9, "min_points": 5},
                "ensembles": {"haff": {**CALIBRATION_RUNS, "n": [1000, 3000], "alpha": [0.8, 0.9]}}}

    o = calibration.rule_options(config())
    assert o["points"] == [[1000, 0.9]] and "n" not in o["runs"] and "alpha" not in o["runs"]
    with pytest.raises(ValueError, match=r"calibration.ensemble = 'nope' must name an ensemble"):
        calibration.rule_options(config(ensemble="nope"))
    with pytest.raises(ValueError, match=r"calibration.points\[1\] = \[1000, 0.95\] is not a point"):
        calibration.rule_options(config(points=[[1000, 0.9], [1000, 0.95]]))
    with pytest.raises(ValueError, match=r"calibration.haff_times = 1.0 must be at least 1.2"):
        calibration.rule_options(config(haff_times=1.0))
    with pytest.raises(ValueError, match=r"at most ensembles.haff.haff_times = 3"):
        calibration.rule_options(config(haff_times=4.0))


def test_haff_with_one_n_has_no_growth_and_still_plots(tmp_path):
    from granular_gas.studies.tables import read_csv, write_csv

    series = haff_series([1000], [0.8, 0.9], noise=1e-3)
    tables = haff.compute({"series": series}, depth=(0.0, 1.0), collapse_margin=0.9, min_points=5, figure_n=1000)
    assert tables["k_growth"].empty and "slope" in tables["k_growth"].columns
    # through the files, as the workflow passes them
    for name, t in tables.items():
        write_csv(t, tmp_path / f"{name}.csv")
    back = {name: read_csv(tmp_path / f"{name}.csv") for name in tables}
    s = haff.summarise(back)
    assert s["growth"] == [] and s["pooled_growth"] is None and "Does k grow" not in haff.render(s)
    outputs = {key: [tmp_path / f"{key}.png"] for key in ("fig2", "fig3", "fig4", "fig5")}
    haff.plot(back, outputs, {})
    assert all(p[0].stat().st_size > 1000 for p in outputs.values())


def test_resolution_scene_measures_each_regularisation():
    from granular_gas.studies import resolution

    case = {"n": 200, "length": 2000.0, "alpha": 0.9, "boundary": "walls", "init": "uniform"}
    tables = resolution.compute({}, case=case, tau_end=300, snapshots=[150, 300], t_c=[1e-8], delta=[1e-4], seeds=1, stream="test")
    t = tables["resolution"]
    assert t[["model", "parameter"]].values.tolist() == [["tc", 1e-8], ["cutoff", 1e-4]]
    # clusters resolved: (almost) no collision takes zero floating-point time, and every run reaches its end
    assert (t["zero_time_fraction"] < 1e-3).all() and (t["status"] == "tau_end").all()
    assert (t["min_gap_rel"] > 0).all() and (t["collisions_per_t"] > 0).all()
    text = resolution.render(resolution.summarise(tables))
    assert "t_c = 1e-08" in text and "δ = 0.0001" in text


def test_a_series_takes_the_stalled_clock_from_the_runs_own_attributes():
    tau = np.linspace(0, 20, 41)
    r = run(0, n=1000, tau=tau, ln_T=-0.05 * tau, t=np.maximum(tau, 1e-300))
    r.attrs.update(slow_collapse_detected=1, slow_collapse_tau=12.5, slow_collapse_t=7.0)
    s = temperature_series([r])
    assert float(s["slow_collapse_tau"].values[0]) == 12.5 and float(s["collapse_tau"].values[0]) == 12.5
    r.attrs.update(slow_collapse_detected=0)
    assert np.isnan(temperature_series([r])["collapse_tau"].values[0])


def test_study_sources_are_cut_as_ast_cuts_them():
    # the digests' source segments, from lines split once, are ast.get_source_segment's
    import io

    for name in gs.STUDIES:
        text = (gs.ROOT / "studies" / f"{name}.py").read_text()
        lines = io.StringIO(text).readlines()
        for node in ast.parse(text).body:
            assert gs._segment(lines, node) == (ast.get_source_segment(text, node) or ""), (name, node.lineno)


@pytest.mark.parametrize("form", [
    "from granular_gas.analysis.distributions import seed_states, tail_excess",
    "import granular_gas.analysis.distributions as _d\nseed_states, tail_excess = _d.seed_states, _d.tail_excess",
    "from ..analysis import distributions as _d\nseed_states, tail_excess = _d.seed_states, _d.tail_excess",
])
def test_a_digest_follows_absolute_and_package_imports(package_copy, form):
    # the stale-velocity case: imported absolutely (or as a module of a
    # package), an edited estimator must still change the study's digest, or
    # its tables are not rebuilt
    root = package_copy
    study = root / "studies" / "velocity.py"
    relative = "from ..analysis.distributions import seed_states, tail_excess"
    assert relative in study.read_text()  # the import this test rewrites is the study's own
    study.write_text(study.read_text().replace(relative, form))
    gs.digest.cache_clear()
    before = gs.digest("velocity", "compute")
    estimator = root / "analysis" / "distributions.py"
    estimator.write_text(estimator.read_text().replace("def tail_excess(", "def tail_excess(  # a change\n   "))
    gs.digest.cache_clear()
    assert gs.digest("velocity", "compute") != before
    gs.digest.cache_clear()


def test_the_default_regularisation_study_pairs_at_least_eight_seeds_per_variant():
    # a variant is paired with its scene's runs seed by seed: the pairs are the fewer of the two seed counts
    import granular_gas.config as gc
    from granular_gas.workflow import seeds_for
    from test_config import load

    out = gc.expand(load())
    study = out["regularization_study"]
    assert study["seeds"] >= 8
    from granular_gas.plan import regularization_variants

    for scene, model, value, name in regularization_variants(out):
        ens, own = out["ensembles"][name], out["ensembles"][scene]
        n = ens["n"][0]
        assert min(len(seeds_for(ens, n)), len(seeds_for(own, n))) >= 8, name
