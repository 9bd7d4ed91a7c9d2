"""The clock-stall criterion for slow inelastic collapses (granular_gas/collapse.py).

Synthetic series have a known answer: a homogeneous Haff gas has
t(tau) = (exp(g tau) - 1)/(g omega0) exactly, so its clock ratio is 1; a
stall at tau_c must be found at tau_c.  The real cases are the ones of the
issue (main's seeds): each runs in well under a second.
"""

import math

import numpy as np
import pytest

import granular_gas as gg
from granular_gas import driver
from granular_gas.simulation import dataset
from granular_gas.analysis.collapse import detect_in_run
from granular_gas.collapse import clock_ratio, detect_slow_collapse, initial_collision_frequency


def haff_series(two_gamma=0.1, omega0=2 / 3, tau_end=80.0, points=321, ln_T0=math.log(1 / 3)):
    tau = np.linspace(0.0, tau_end, points)
    g = 0.5 * two_gamma
    ln_T = ln_T0 - two_gamma * tau
    t = np.expm1(g * tau) / (g * omega0)
    return tau, ln_T, t


def stalled(tau, ln_T, t, tau_c, creep=1e-6):
    """From tau_c on: ln T frozen and the clock creeping at ``creep`` of its rate at tau_c."""
    ln_T = ln_T.copy()
    t = t.copy()
    i = int(np.searchsorted(tau, tau_c))
    rate = (t[i] - t[i - 1]) / (tau[i] - tau[i - 1])
    ln_T[i:] = ln_T[i]
    t[i:] = t[i] + creep * rate * (tau[i:] - tau[i])
    return ln_T, t


def test_omega0():
    assert initial_collision_frequency(1000, 1000.0) == pytest.approx(2 / 3)
    assert initial_collision_frequency(10, 100.0, v_max=3.0) == pytest.approx(0.2)
    assert initial_collision_frequency(1, 1.0, init="gaussian") == pytest.approx(2 / math.sqrt(3 * math.pi))
    with pytest.raises(ValueError):
        initial_collision_frequency(1, 1.0, init="cold")


def test_homogeneous_ratio_is_one():
    tau, ln_T, t = haff_series()
    table = clock_ratio(tau, ln_T, t, omega0=2 / 3)
    assert np.allclose(table["ratio"], 1.0, rtol=1e-9)
    # every window spans at least one tau
    assert np.all(table["tau_end"] - table["tau_start"] >= 1.0 - 1e-9)
    res = detect_slow_collapse(tau, ln_T, t, n=1000, length=1000.0)
    assert not res["detected"] and res["onset_tau"] is None
    assert res["max_ratio"] == pytest.approx(1.0, rel=1e-9)


def test_log_space_far_beyond_float_range():
    # T falls by e^-2000 and t passes 1e308: only ln T and ln t are finite
    tau = np.linspace(0.0, 4000.0, 801)
    two_gamma, omega0 = 1.0, 2 / 3
    ln_T = -two_gamma * tau
    with np.errstate(divide="ignore"):
        ln_t = np.log(np.expm1(np.minimum(0.5 * tau, 700.0)) / (0.5 * omega0))
    big = 0.5 * tau > 700.0
    ln_t[big] = 0.5 * tau[big] - math.log(0.5 * omega0)  # ln(e^x - 1) = x for large x
    ln_t[0] = -np.inf
    table = clock_ratio(tau, ln_T, ln_t=ln_t, omega0=omega0)
    assert np.all(np.isfinite(table["ln_ratio"]))
    assert np.allclose(table["ln_ratio"], 0.0, atol=1e-6)


@pytest.mark.parametrize("tau_c", [20.0, 47.3, 70.0])
def test_stall_found_where_it_starts(tau_c):
    tau, ln_T, t = haff_series()
    ln_T, t = stalled(tau, ln_T, t, tau_c)
    res = detect_slow_collapse(tau, ln_T, t, n=1000, length=1000.0)
    assert res["detected"]
    # the onset window is the first one that contains the stall
    assert tau_c - 1.0 - 0.25 <= res["onset_tau"] <= tau_c
    assert res["detected_tau"] <= tau_c + 0.25
    assert res["onset_t"] == pytest.approx(np.interp(res["onset_tau"], tau, t))


def test_creeping_clock_and_zero_time_counts():
    tau, ln_T, t = haff_series()
    ln_T, t = stalled(tau, ln_T, t, 60.0, creep=1e-2)  # a slow, not frozen, clock: ratio 100
    zero = np.where(tau > 60.0, (tau - 60.0) * 100, 0.0).astype(int)
    res = detect_slow_collapse(tau, ln_T, t, n=1000, length=1000.0, zero_time=zero)
    assert res["detected"] and 58.5 <= res["onset_tau"] <= 60.0
    assert res["zero_time_after_onset"] == zero[-1]
    # a ten-fold slowdown is clustering-sized, not a collapse
    ln_T2, t2 = stalled(*haff_series(), 60.0, creep=0.1)
    assert not detect_slow_collapse(tau, ln_T2, t2, n=1000, length=1000.0)["detected"]


def test_noisy_clock_not_flagged():
    rng = np.random.default_rng(1)
    tau, ln_T, t = haff_series()
    dt = np.diff(t) * rng.lognormal(0.0, 0.3, t.size - 1)  # 30 % noise per record interval
    t = np.concatenate([[0.0], np.cumsum(dt)])
    ln_T = ln_T + rng.normal(0, 0.02, ln_T.size)
    res = detect_slow_collapse(tau, ln_T, t, n=1000, length=1000.0)
    assert not res["detected"]
    assert res["max_ratio"] < 2.0


def test_run_that_ends_early():
    tau, ln_T, t = haff_series()
    ln_T[200:] = np.nan
    t[200:] = np.nan
    table = clock_ratio(tau, ln_T, t, omega0=2 / 3)
    assert table["tau_end"].max() <= tau[199] + 1e-12
    assert clock_ratio(tau[:1], ln_T[:1], t[:1], omega0=1.0).empty


# -- real runs ----------------------------------------------------------------


def clock_step(n):
    """The spacing in tau of a short run's own clock samples."""
    return 2.0 * driver.ClockSeries(n).step / n


def stall_tau(tau, t, ahead=5.0, rise=0.02):
    """An independent reading of where the clock stops: the first record after
    which t grows by less than ``rise`` (relative) over the next ``ahead`` tau
    (a homogeneous gas at these alpha grows it by ~50 %)."""
    for i in range(1, tau.size):
        j = np.searchsorted(tau, tau[i] + ahead)
        if j >= tau.size:
            return None
        if (t[j] - t[i]) / t[i] < rise:
            return float(tau[i])
    return None


@pytest.mark.parametrize("seed", [0, 2])
def test_haff_slow_collapse_flagged(seed):
    # the case: haff ensemble, n = L = 1e4, alpha = 0.95, status tau_end, no engine flag
    alpha = 0.95
    tau_end = 8 / (1 - alpha**2)
    ds = gg.simulate(n=10000, length=1e4, alpha=alpha, seed=seed, tau_end=tau_end, record_tau=np.linspace(0, tau_end, 321))
    assert ds.attrs["status"] == "tau_end" and ds.attrs["collapse_detected"] == 0
    stop = stall_tau(ds["tau"].values, ds["physical_time"].values)
    assert stop is not None and 60 < stop < 80
    res = detect_in_run(ds)
    assert res["detected"]
    assert abs(res["onset_tau"] - stop) <= 5.0
    assert res["max_ratio"] > 1e3
    # and the run itself says so in its attributes, judged on its own clock
    # samples: the same onset within the two grids' spacings
    spacing = tau_end / 320 + clock_step(10000)
    assert ds.attrs["slow_collapse_detected"] == 1
    assert abs(ds.attrs["slow_collapse_tau"] - res["onset_tau"]) <= spacing


def test_velocity_case_with_tc_flagged():
    # the figure-7 case: n = L = 3e4, alpha = 0.95, TC model, clock stalls near tau = 60
    ds = gg.simulate(n=30000, length=3e4, alpha=0.95, seed=0, regularization="tc", t_c=1e-8, tau_end=100,
                     record_tau=np.linspace(0, 100, 201))
    stop = stall_tau(ds["tau"].values, ds["physical_time"].values)
    assert stop is not None and 55 < stop < 65
    res = detect_in_run(ds)
    assert res["detected"] and abs(res["onset_tau"] - stop) <= 5.0


@pytest.mark.parametrize("alpha,tau_end", [(1.0, 50.0), (0.99, 50.0)])
@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_healthy_runs_not_flagged(alpha, tau_end, boundary):
    ds = gg.simulate(n=3000, length=3000.0, alpha=alpha, seed=0, boundary=boundary, tau_end=tau_end,
                     record_tau=np.linspace(0, tau_end, 321))
    res = detect_in_run(ds)
    assert not res["detected"]
    assert res["max_ratio"] < 1.3
    assert ds.attrs["slow_collapse_detected"] == 0 and "slow_collapse_tau" not in ds.attrs


@pytest.mark.parametrize("init", ["uniform", "gaussian"])
@pytest.mark.parametrize("alpha", [0.6, 0.8, 0.95])
def test_haff_fit_window_not_flagged(init, alpha):
    """Inside the first e-fold of cooling the clock ratio stays within 15 % of 1
    (measured: 0.85-1.15 over 108 haff runs, n = 1e3-1e4, alpha 0.6-0.98)."""
    tau_end = 8 / (1 - alpha**2)
    ds = gg.simulate(n=1000, length=1000.0, alpha=alpha, seed=1, init=init, tau_end=tau_end,
                     record_tau=np.linspace(0, tau_end, 321))
    ln_T = ds["ln_T"].values
    window_end = ds["tau"].values[np.argmax(ln_T[0] - ln_T > 1.0)]
    res = detect_in_run(ds)
    assert not res["detected"] or res["onset_tau"] > window_end
    table = clock_ratio(ds["tau"].values, ln_T, ln_t=ds["ln_physical_time"].values, omega0=res["omega0"])
    inside = table[table["tau_end"] <= window_end]
    assert len(inside) > 5
    assert inside["ratio"].between(0.8, 1.2).all()


# -- every run judged, records or not ------------------------------------------

FIGURE6 = dict(n=1000, length=1e4, alpha=0.9, tau_end=200, seed=1)  # no regularisation


def test_figure6_case_without_records_is_judged_by_its_clock():
    # no record grid: the judgement runs on the run's own clock samples
    # (measured: onset tau = 42.0, t = 2.0e3; the clock stops by tau ~ 45)
    run = driver.Run(gg.RunParameters(**FIGURE6))
    ds = dataset(run.execute())
    assert "tau" not in ds.coords
    assert ds.attrs["status"] == "tau_end" and ds.attrs["collapse_detected"] == 0
    assert ds.attrs["slow_collapse_detected"] == 1
    assert 30 < ds.attrs["slow_collapse_tau"] < 60
    # against an independent reading of the stall on the same clock samples
    clock = run.clock.series()
    stop = stall_tau(clock["tau"], np.exp(clock["ln_t"]))
    assert stop is not None and abs(ds.attrs["slow_collapse_tau"] - stop) <= 5.0
    assert ds.attrs["slow_collapse_t"] == pytest.approx(math.exp(np.interp(ds.attrs["slow_collapse_tau"], clock["tau"], clock["ln_t"])), rel=1e-12)


def test_judgement_with_and_without_records_agrees():
    bare = gg.simulate(**FIGURE6)
    grid = np.arange(0.0, 200.01, 0.5)
    recorded = gg.simulate(**FIGURE6, record_tau=grid)
    # the run's verdict does not depend on what it records
    for key in ("slow_collapse_detected", "slow_collapse_tau", "slow_collapse_t", "slow_collapse_criterion"):
        assert bare.attrs[key] == recorded.attrs[key], key
    # and the records, judged by the same criterion, give the same onset
    # within the two grids' spacings
    res = detect_in_run(recorded)
    assert res["detected"]
    assert abs(res["onset_tau"] - bare.attrs["slow_collapse_tau"]) <= 0.5 + clock_step(1000)


def test_clock_samples_leave_every_record_unchanged(monkeypatch):
    # taking the clock samples (in the kernel, or at a stop where its buffer is
    # full) must leave the run alone: every recorded array equal bit for bit
    # to a run sampled (almost) never
    kw = dict(n=3000, length=3000.0, alpha=0.8, tau_end=40, seed=3, regularization="tc", t_c=1e-6,
              record_tau=np.linspace(0, 40, 81), histogram_tau=[5, 20, 40], moments_tau=[1, 10, 30], snapshot_tau=[7.3])
    sampled = gg.simulate(**kw)
    monkeypatch.setattr(driver, "CLOCK_DTAU", 1e9)
    sparse = gg.simulate(**kw)
    assert set(sampled.variables) == set(sparse.variables) and len(sampled.variables) > 10
    for name in sampled.variables:
        assert sampled[name].values.tobytes() == sparse[name].values.tobytes(), name
    for key in ("collisions", "events", "final_ln_T", "final_ln_t", "zero_time_collisions", "renormalisations"):
        assert sampled.attrs[key] == sparse.attrs[key], key


def test_the_clock_series_is_bounded_and_even():
    # a long small-n run: at most CLOCK_SAMPLES samples (+ the end), evenly
    # spaced after the doublings, the last one the run's end
    run = driver.Run(gg.RunParameters(n=100, length=100.0, alpha=0.99, tau_end=20000, seed=0))
    result = run.execute()
    c = result.clock
    assert c["tau"].size <= driver.CLOCK_SAMPLES + 1
    step = c["step_tau"]
    assert step > 2.0 * driver.CLOCK_MIN_COLLISIONS / 100  # it has doubled
    k = c["tau"][:-1] / step
    assert np.allclose(k, np.arange(k.size), rtol=0, atol=1e-9)
    assert c["tau"][-1] == result.final_tau and c["ln_t"][-1] == result.final_ln_t
    assert np.all(np.diff(c["zero_time"]) >= 0)


@pytest.mark.parametrize("kw", [
    dict(n=1000, length=1000.0, alpha=0.9, tau_end=0.5, seed=0),  # shorter than one window
    dict(n=1, length=1.0, alpha=0.9, tau_end=10, seed=0),  # tau cannot advance
])
def test_a_run_too_short_to_judge_says_so(kw):
    ds = gg.simulate(**kw)
    assert ds.attrs["slow_collapse_detected"] == 0
    assert ds.attrs["slow_collapse_criterion"].startswith("not judged: ")
    assert "slow_collapse_tau" not in ds.attrs and "slow_collapse_t" not in ds.attrs


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_an_elastic_gas_is_judged_not_collapsing(boundary):
    # alpha = 1: T is constant and the clock runs at omega0 (ratio 1 within noise)
    ds = gg.simulate(n=3000, length=3000.0, alpha=1.0, tau_end=50, seed=0, boundary=boundary)
    assert ds.attrs["slow_collapse_detected"] == 0
    assert ds.attrs["slow_collapse_criterion"].startswith("clock ratio dt_hom/dt over 1 tau > 30")
    assert "slow_collapse_tau" not in ds.attrs
    # the clock itself: t(tau_end) = tau_end / omega0 within the clock's noise
    assert ds.attrs["final_t"] * initial_collision_frequency(3000, 3000.0) / 50 == pytest.approx(1.0, abs=0.05)
