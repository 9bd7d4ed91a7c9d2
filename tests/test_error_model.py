"""The error model of analysis/errors.py on data of known answer.

Synthetic ensembles: per-seed ln T(tau) = ln T0 - (2 gamma + d_s) tau + e,
d_s ~ N(0, A c^3/n) with c = 1 - alpha^2 (the measured form of the
single-seed variance), e a small white noise.  The true 2 gamma, k_alpha and
their scatter are then known, so reported errors can be checked against the
scatter of independent replicates within its sampling error
(relative sd of an sd from R replicates ~ 1/sqrt(2(R - 1))).
"""

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import granular_gas as gg
from granular_gas.analysis import calibration as C
from granular_gas.analysis import errors as E
from granular_gas.analysis import kfits as K
from granular_gas.analysis import moments as M
from granular_gas.analysis import stats as St
from granular_gas.analysis.haff import fit_point, k_table

A_TRUE = 2.0


def k_true(c):
    return 0.9 - 0.03 * c


def synthetic_point(rng, n, alpha, seeds, points=121, haff_times=3.0, white=1e-4, A=A_TRUE):
    c = 1 - alpha * alpha
    tau = np.linspace(0.0, haff_times / c, points)
    slope = k_true(c) * c + rng.normal(0.0, math.sqrt(A * c**3 / n), seeds)
    ln_T = math.log(1 / 3) - slope[:, None] * tau[None, :] + rng.normal(0.0, white, (seeds, points))
    return {"n": n, "alpha": alpha, "tau": tau, "ln_T_seed": ln_T, "collapse_tau": np.full(seeds, np.nan)}


def synthetic_ensemble(rng, ns=(300, 1000, 3000), alphas=(0.7, 0.8, 0.9, 0.95), seeds=3, **kw):
    return E.point_table([synthetic_point(rng, n, a, seeds, **kw) for n in ns for a in alphas])


# -- pieces -----------------------------------------------------------------------


def test_the_log_variance_moments_and_the_chi2_quantile_are_exact():
    # E[ln s^2 / sigma^2] = digamma(d/2) - ln(d/2), var = trigamma(d/2): exact values at d = 1, 2
    euler = 0.5772156649015329
    assert St.log_variance_bias(2) == pytest.approx(-euler, abs=1e-12)
    assert St.log_variance_bias(1) == pytest.approx(-euler - math.log(2), abs=1e-12)
    assert St.log_variance_var(2) == pytest.approx(math.pi**2 / 6, abs=1e-12)
    assert St.log_variance_var(1) == pytest.approx(math.pi**2 / 2, abs=1e-12)
    # chi^2 95 % points: exact for 2 dof (-2 ln 0.05), tables to their printed digits beyond
    assert St.chi2_quantile95(2) == pytest.approx(-2 * math.log(0.05), abs=1e-12)
    for dof, table in ((1, 3.841459), (3, 7.814728), (4, 9.487729), (30, 43.772972)):
        assert St.chi2_quantile95(dof) == pytest.approx(table, abs=5e-7), dof


def test_log_variance_bias_and_spread():
    # ln of a 2-dof sample variance: mean ln sigma^2 - 0.577, sd pi/sqrt(6)
    rng = np.random.default_rng(3)
    s2 = rng.normal(0, 2.0, (200_000, 3)).var(axis=1, ddof=1)
    ln = np.log(s2 / 4.0)
    assert ln.mean() == pytest.approx(St.log_variance_bias(2), abs=0.01)
    assert ln.var() == pytest.approx(St.log_variance_var(2), rel=0.02)


def test_wls_matches_polyfit():
    rng = np.random.default_rng(0)
    x = np.linspace(0, 1, 20)
    se = rng.uniform(0.5, 2.0, x.size)
    y = 1.0 + 2.0 * x + rng.normal(0, se)
    f = St.wls(np.column_stack([np.ones_like(x), x]), y, se)
    b, a = np.polyfit(x, y, 1, w=1 / se)
    assert f["beta"] == pytest.approx([a, b], rel=1e-10)
    assert f["dof"] == 18
    assert f["chi2"] == pytest.approx(np.sum(((y - a - b * x) / se) ** 2))


def test_point_fit_agrees_with_haff_fit_point():
    rng = np.random.default_rng(5)
    p = synthetic_point(rng, 1000, 0.9, 4, white=3e-3)
    r = E.point_fit(p["tau"], p["ln_T_seed"])
    ds = xr.Dataset(
        {"ln_T_seed": (("seed", "tau"), p["ln_T_seed"]), "ln_T_mean": ("tau", p["ln_T_seed"].mean(axis=0)),
         "collapse_tau": ("seed", np.full(4, np.nan)), "collapsed": ("seed", np.zeros(4, int))},
        coords={"tau": p["tau"], "seed": np.arange(4)}, attrs={"n": 1000, "alpha": 0.9})
    old = fit_point(ds)
    assert r["two_gamma"] == pytest.approx(old["two_gamma"], rel=1e-12)
    assert r["se_sample"] == pytest.approx(old["two_gamma_se"], rel=1e-9)
    assert r["window_tau_end"] == old["window_tau_end"] and r["window_points"] == old["window_points"]
    # a collapse onset ends the window at 0.9 of it; a seed that stopped early is dropped
    y = p["ln_T_seed"].copy()
    y[1, 30:] = np.nan
    r2 = E.point_fit(p["tau"], y, collapse_tau=[np.nan, 4.0, np.nan, np.nan])
    assert r2["window_end_reason"] == "collapse" and r2["window_tau_end"] < 3.6
    assert r2["seeds"] == 3 or r2["window_points"] <= 30


def test_variance_model_recovers_exponents():
    rng = np.random.default_rng(11)
    table = synthetic_ensemble(rng, ns=(300, 1000, 3000, 10000), alphas=(0.6, 0.7, 0.8, 0.9, 0.95, 0.98), seeds=8, white=0.0)
    m = E.fit_variance_model(table)
    assert abs(m["c_exponent"] - 3.0) < 3 * m["c_exponent_se"]
    assert abs(m["n_exponent"] - 1.0) < 3 * m["n_exponent_se"]
    assert abs(m["ln_A"] - math.log(A_TRUE)) < 3 * m["ln_A_se"]
    assert abs(m["chi2_per_dof"] - 1.0) < 3 * math.sqrt(2 / m["dof"])
    sd1, rel = E.model_sd_one(m, 1000, 0.9)
    assert sd1 == pytest.approx(math.sqrt(A_TRUE * 0.19**3 / 1000), rel=4 * rel)
    # fixing an exponent leaves it out of the fit
    fixed = E.fit_variance_model(table, n_exponent=1.0)
    assert fixed["n_exponent"] == 1.0 and fixed["n_exponent_se"] == 0.0


def test_k_alpha_fit_and_growth_exact():
    rows = []
    for n in (1000, 3000, 10000):
        for alpha in (0.6, 0.8, 0.9, 0.95):
            c = 1 - alpha**2
            k = k_true(c) + 0.01 * math.log10(n / 1000)
            rows.append({"n": n, "alpha": alpha, "one_minus_alpha2": c, "k_alpha": k, "k_alpha_se": 1e-3,
                         "two_gamma": k * c, "two_gamma_se": 1e-3 * c, "se_sample": 1e-3 * c})
    t = pd.DataFrame(rows)
    summary, resid = K.k_alpha_fit(t)
    assert np.allclose(summary["b"], -0.03) and np.allclose(resid["residual"], 0.0, atol=1e-12)
    assert np.allclose(summary["a"], [0.9, 0.9 + 0.01 * math.log10(3), 0.91])
    per_alpha, pooled = K.k_growth(t)
    assert np.allclose(per_alpha["slope"], 0.01) and pooled["slope"] == pytest.approx(0.01)
    assert pooled["ci95_low"] < 0.01 < pooled["ci95_high"]
    # the old k: through the origin with each point's own errors, as haff.k_table
    old = K.k_origin(t, "se_sample")
    ref = k_table(t.assign(seeds=3, two_gamma_se=t["se_sample"]))
    assert np.allclose(old["k"], ref["k"]) and np.allclose(old["k_se"], ref["k_se"])
    assert old["label"].str.startswith("old").all()


# -- calibration on synthetic replicates ------------------------------------------------


def replicate_numbers(R, seeds, seed0):
    rng = np.random.default_rng(seed0)
    out = []
    for r in range(R):
        nums = C.estimator_numbers(synthetic_ensemble(rng, seeds=seeds))
        nums.insert(0, "replicate", r)
        out.append(nums)
    return pd.concat(out, ignore_index=True)


def test_calibration_on_synthetic_replicates():
    R = 40
    numbers = replicate_numbers(R, seeds=3, seed0=2024)
    cal = C.calibration_table(numbers).set_index("quantity")
    tol = 1 / math.sqrt(2 * (R - 1))  # relative sampling error of one ratio
    assert cal.loc["2gamma n=1000 alpha=0.9", "ratio_se"] == pytest.approx(
        cal.loc["2gamma n=1000 alpha=0.9", "ratio"] * tol, rel=0.3)
    for kind in ("two_gamma", "k_alpha", "a", "b", "k_origin_model", "slope_log10n"):
        row = cal.loc[f"all {kind}"]
        assert abs(row["ratio"] - 1) < 3 * row["ratio_se"], kind
        assert 0.75 < row["ratio"] < 1.33, kind
    assert 0.75 < cal.loc["dk/dlog10n pooled", "ratio"] < 1.33
    # every single 2 gamma within 3 of its own sampling errors
    single = cal[cal["kind"] == "two_gamma"].drop(index="all two_gamma")
    assert (single["z"].abs() < 3.5).all()
    # and the old, noise-weighted k reports too small an error (measured: 0.6)
    assert cal.loc["all k_origin_old", "ratio"] < 0.85
    # the estimates themselves: k_alpha unbiased, k does not grow with n
    assert abs(cal.loc["dk/dlog10n pooled", "mean"]) < 3 * cal.loc["dk/dlog10n pooled", "sd"] / math.sqrt(R)
    ka = cal.loc["k_alpha n=3000 alpha=0.9"]
    assert abs(ka["mean"] - k_true(0.19)) < 3 * ka["sd"] / math.sqrt(R)


def test_growth_ci_coverage():
    numbers = replicate_numbers(60, seeds=4, seed0=7)
    pooled = numbers[numbers["kind"] == "pooled_slope"]
    covered = (pooled["value"].abs() <= St.Z95 * pooled["se"]).mean()
    # 95 % nominal; binomial sd over 60 replicates is 0.028
    assert covered > 0.86


def test_calibration_real_runs_small():
    """The estimator on real runs: 20 replicates of n = 300 and 1000, alpha 0.8
    and 0.95, 3 seeds each, every seed distinct (about 2 s)."""
    R, seeds = 20, 3
    out = []
    for r in range(R):
        pts = []
        for i, (n, alpha) in enumerate([(300, 0.8), (300, 0.95), (1000, 0.8), (1000, 0.95)]):
            tau_end = 3 / (1 - alpha**2)
            grid = np.linspace(0, tau_end, 121)
            y = np.full((seeds, grid.size), np.nan)
            for s in range(seeds):
                ds = gg.simulate(n=n, length=float(n), alpha=alpha, seed=777_000 + (r * 4 + i) * seeds + s,
                                 tau_end=tau_end, record_tau=grid)
                y[s, : ds.sizes["tau"]] = ds["ln_T"].values
            pts.append({"n": n, "alpha": alpha, "tau": grid, "ln_T_seed": y})
        nums = C.estimator_numbers(E.point_table(pts))
        nums.insert(0, "replicate", r)
        out.append(nums)
    cal = C.calibration_table(pd.concat(out)).set_index("quantity")
    row = cal.loc["all two_gamma"]
    assert abs(row["ratio"] - 1) < 3 * row["ratio_se"]
    assert 0.7 < row["ratio"] < 1.4


# -- calibration at published points: replicate scatter, the fitted model, the ratios ----------


def test_scatter_error_is_that_of_an_sd_and_covers():
    rng = np.random.default_rng(41)
    R = 60
    # normal values: the relative error of an sd is 1/sqrt(2(R-1)); and the interval sd +- 2 se covers sigma ~95 %
    for draw, heavier in ((lambda: rng.normal(0.0, 2.0, R), False), (lambda: rng.laplace(0.0, 2.0 / math.sqrt(2), R), True)):
        covered, normal_covered, rel = [], [], []
        for _ in range(600):
            s = C.scatter(draw())
            covered.append(abs(s["sd"] - 2.0) <= 2 * s["sd_rel_se"] * s["sd"])
            normal_covered.append(abs(s["sd"] - 2.0) <= 2 * s["sd"] / math.sqrt(2 * (R - 1)))
            rel.append(s["sd_rel_se"])
        # heavy tails: the sample kurtosis of 60 values is itself low on average, so the cover is a little short,
        # but far better than the normal-theory error's
        assert (0.85 if heavier else 0.90) < np.mean(covered) < 0.985, (heavier, np.mean(covered))
        if heavier:
            assert np.mean(normal_covered) < np.mean(covered) - 0.08
        normal = 1 / math.sqrt(2 * (R - 1))
        if heavier:  # Laplace: kurtosis 6, relative error ~ sqrt(5/(4R)), 1.4 times the normal one
            assert np.median(rel) > 1.25 * normal
        else:
            assert np.median(rel) == pytest.approx(normal, rel=0.1)
    assert math.isnan(C.scatter([1.0, 2.0])["sd"])


def synthetic_replicates(rng, points, R, A=A_TRUE, p=3.0, q=1.0, factor=None):
    """R replicate estimates per (n, alpha, S): each the mean of S seeds' slopes with
    per-seed sd sqrt(A c^p n^-q) (times factor[(n, alpha)] where given)."""
    rows = []
    for n, alpha, S in points:
        c = 1 - alpha * alpha
        sd1 = math.sqrt(A * c**p / n) * (factor or {}).get((n, alpha), 1.0)
        slopes = k_true(c) * c + rng.normal(0.0, sd1, (R, S))
        for r in range(R):
            rows.append({"n": n, "alpha": alpha, "seeds": S, "replicate": r, "two_gamma": slopes[r].mean(),
                         "se_sample": slopes[r].std(ddof=1) / math.sqrt(S)})
    return pd.DataFrame(rows)


PUBLISHED = [(1000, 0.6, 12), (1000, 0.9, 12), (1000, 0.98, 12), (3000, 0.8, 4), (10000, 0.6, 3), (10000, 0.9, 3),
             (10000, 0.98, 3), (100000, 0.6, 3), (100000, 0.9, 3)]


def test_scatter_model_recovers_the_planted_model_and_ratios_near_one():
    rng = np.random.default_rng(12)
    pts = C.point_scatter(synthetic_replicates(rng, PUBLISHED, R=220))
    assert (pts["replicates"] == 220).all() and pts["seeds"].tolist() == [S for _, _, S in PUBLISHED]
    m = E.fit_scatter_model(pts)
    assert abs(m["ln_A"] - math.log(A_TRUE)) < 3 * m["ln_A_se"]
    assert abs(m["c_exponent"] - 3.0) < 3 * m["c_exponent_se"] and m["c_exponent_se"] < 0.05
    assert abs(m["n_exponent"] - 1.0) < 3 * m["n_exponent_se"] and m["n_exponent_se"] < 0.03
    assert m["chi2_per_dof"] < 2.5
    t = C.calibration_ratios(pts, m)
    # ratio se = ratio * relative error of the scatter (~1/sqrt(2 * 219) = 4.8 %)
    np.testing.assert_allclose(t["ratio_se"] / t["ratio"], t["sd_rel_se"])
    assert (t["sd_rel_se"] < 0.06).all()
    assert (np.abs(t["ratio"] - 1) < 3.5 * t["ratio_se"]).all() and (np.abs(t["ratio_loo"] - 1) < 0.25).all()
    # the per-replicate own-seed se with 3 seeds is biased low (E[s] = 0.886 sigma for 3 values)
    three = t[t["seeds"] == 3]
    assert three["ratio_own_seeds"].mean() == pytest.approx(0.886, abs=0.05)


def test_a_quoted_model_too_large_shows_its_ratio():
    # the audit's case: the true scatter is 0.845 of what the quoted model says; the ratio says 1/0.845
    rng = np.random.default_rng(13)
    pts = C.point_scatter(synthetic_replicates(rng, PUBLISHED, R=220, A=A_TRUE * 0.845**2))
    quoted = {"ln_A": math.log(A_TRUE), "c_exponent": 3.0, "n_exponent": 1.0, "cov": np.zeros((3, 3)).tolist()}
    t = C.calibration_ratios(pts, quoted)
    w = 1 / t["ratio_se"] ** 2
    mean = float(np.sum(w * t["ratio"]) / np.sum(w))
    assert mean == pytest.approx(1 / 0.845, abs=3 / math.sqrt(np.sum(w)))
    assert not ((t["ratio"] > 0.9) & (t["ratio"] < 1.1)).any() or mean > 1.1


def test_leave_one_out_sees_a_point_the_model_does_not_fit():
    rng = np.random.default_rng(14)
    bad = (10000, 0.98)
    pts = C.point_scatter(synthetic_replicates(rng, PUBLISHED, R=220, factor={bad: 1.4}))
    m = E.fit_scatter_model(pts)
    t = C.calibration_ratios(pts, m).set_index(["n", "alpha"])
    # fitted, the outlier pulls the model towards it; predicted from the others, it is 1/1.4 off
    assert t.loc[bad, "ratio_loo"] == pytest.approx(1 / 1.4, abs=0.12)
    assert t.loc[bad, "ratio_loo"] < t.loc[bad, "ratio"] < 1.0
    assert m["chi2_per_dof"] > 2.0


def test_a_variance_model_survives_its_table_row():
    rng = np.random.default_rng(15)
    m = E.fit_scatter_model(C.point_scatter(synthetic_replicates(rng, PUBLISHED[:5], R=30)), n_exponent=1.0)
    back = E.model_from_row(pd.DataFrame([E.model_row(m)]))
    for n, alpha in ((1000, 0.9), (10**6, 0.7)):
        assert E.model_sd_one(back, n, alpha) == pytest.approx(E.model_sd_one(m, n, alpha), rel=1e-12)
    assert back["n_exponent"] == 1.0 and back["n_exponent_se"] == 0.0


# -- k_alpha(n): a 1/n term and each n against the largest ---------------------------------------


def small_n_table(d, se=3e-4, noise=None, ns=(1000, 3000, 10000, 30000, 100000), alphas=(0.6, 0.9, 0.98)):
    rows = []
    for n in ns:
        for alpha in alphas:
            c = 1 - alpha**2
            k = k_true(c) + d * 1000 / n + (noise.normal(0, se) if noise is not None else 0.0)
            rows.append({"n": n, "alpha": alpha, "one_minus_alpha2": c, "k_alpha": k, "k_alpha_se": se})
    return pd.DataFrame(rows)


def test_small_n_model_recovers_a_planted_one_over_n_term_exactly():
    per, pooled = K.k_small_n(small_n_table(0.002))
    np.testing.assert_allclose(per["d"], 0.002, atol=1e-12)
    np.testing.assert_allclose(per["k_inf"], k_true(1 - per["alpha"] ** 2), atol=1e-12)
    assert pooled["d"] == pytest.approx(0.002, abs=1e-12) and pooled["chi2_per_dof"] == pytest.approx(0.0, abs=1e-12)
    assert per["n_ref"].eq(1000).all() and not per["rejected"].any()
    vs = K.k_vs_largest(small_n_table(0.002)).query("alpha == 'pooled'").set_index("n")
    assert vs.loc[1000, "diff"] == pytest.approx(0.002 * (1 - 1000 / 100000), abs=1e-12)
    assert vs.loc[1000, "diff_se"] == pytest.approx(3e-4 * math.sqrt(2) / math.sqrt(3))


def test_small_n_model_on_noise_covers_and_sees_the_effect():
    rng = np.random.default_rng(16)
    found, zs = [], []
    for _ in range(200):
        per, pooled = K.k_small_n(small_n_table(0.002, noise=rng))
        found.append(pooled["z"] > 2)
        zs.append((pooled["d"] - 0.002) / pooled["d_se"])
    assert 0.85 < np.mean(np.abs(zs) < 1.96) < 0.99   # its error covers the truth ~95 %
    assert np.mean(found) > 0.8                         # an effect of ~5 se is seen
    # no effect planted: seen (falsely) in about 2.5 % of the cases only
    false = [K.k_small_n(small_n_table(0.0, noise=rng))[1]["z"] > 2 for _ in range(200)]
    assert np.mean(false) < 0.08
    # a straight line in log10 n would call a 1/n step one decade wide a slope: the 1/n model fits it
    per, pooled = K.k_small_n(small_n_table(0.002, se=1e-5))
    growth, _ = K.k_growth(small_n_table(0.002, se=1e-5))
    assert (growth["chi2_per_dof"] > 10).all() and pooled["chi2_per_dof"] < 1e-6


# -- velocity moments -------------------------------------------------------------------


def test_moment_summary_kurtosis_and_its_error():
    rng = np.random.default_rng(9)
    for draw, kurt in ((lambda size: rng.normal(size=size), 3.0), (lambda size: rng.uniform(-1, 1, size), 1.8)):
        m = M.seed_moments([draw(20000) for _ in range(8)])
        assert np.allclose(m[:, 0], 1.0)
        s = M.moment_summary(m[:, 0], m[:, 1], m[:, 2])
        assert abs(s["kurtosis"] - kurt) < 4 * s["kurtosis_se"]
        assert s["kurtosis"] == pytest.approx(s["kurtosis_seed_mean"], rel=1e-12)  # <c^2> = 1 per seed
    # calibration of kurtosis_se: raw moments of v (not scaled), 300 sets of 5 seeds
    ks, ses = [], []
    for _ in range(300):
        v = rng.normal(0, 1, (5, 2000))
        s = M.moment_summary((v**2).mean(axis=1), (v**4).mean(axis=1))
        ks.append(s["kurtosis"])
        ses.append(s["kurtosis_se"])
    ratio = np.mean(ses) / np.std(ks, ddof=1)
    assert 0.8 < ratio < 1.1  # expected ~0.94 (mean of an sd with 4 dof), sampling error 0.04
    # over several times at once
    m2 = rng.normal(1, 0.01, (6, 3))
    m4 = rng.normal(3, 0.1, (6, 3))
    s = M.moment_summary(m2, m4)
    assert s["kurtosis"].shape == (3,) and np.all(s["kurtosis_se"] > 0)
    with pytest.raises(ValueError):
        M.moment_summary([1.0], [3.0])
