"""Determinism, exact renormalisation, and runs far below the float range."""

import math

import numpy as np
import pytest

import granular_gas as gg
import granular_gas.driver as driver
from conftest import assert_decoded_equal


def test_same_inputs_give_identical_output():
    kw = dict(n=300, length=300.0, alpha=0.85, tau_end=20, record_tau=np.arange(0, 21.0), snapshot_tau=[20], histogram_tau=[10], seed=7)
    assert_decoded_equal(gg.simulate(**kw), gg.simulate(**kw))


def test_different_seeds_differ():
    kw = dict(n=300, length=300.0, alpha=0.85, tau_end=5, record_tau=[5])
    assert gg.simulate(seed=1, **kw).ln_T.values[-1] != gg.simulate(seed=2, **kw).ln_T.values[-1]


def test_renormalisation_is_bit_transparent(monkeypatch):
    # 20 grains cool without collapse; by tau = 400 T has fallen by e^-70,
    # which an unrenormalised run still represents
    kw = dict(n=20, length=20.0, alpha=0.9, tau_end=400, record_tau=np.arange(0, 401.0, 20), snapshot_tau=[200, 400], seed=4)
    with_renorm = gg.simulate(**kw)
    assert with_renorm.attrs["renormalisations"] >= 10
    monkeypatch.setattr(driver, "RENORM_BELOW", -np.inf)
    without = gg.simulate(**kw)
    assert without.attrs["renormalisations"] == 0
    # scaling by powers of two is exact: the same trajectory, bit for bit
    assert with_renorm.attrs["collisions"] == without.attrs["collisions"]
    assert with_renorm.attrs["wall_hits"] == without.attrs["wall_hits"]
    np.testing.assert_array_equal(with_renorm.x.values, without.x.values)
    np.testing.assert_array_equal(with_renorm.v.values, without.v.values)
    np.testing.assert_array_equal(with_renorm.physical_time.values, without.physical_time.values)
    # the reported ln T is exact: it matches the snapshots' velocities
    for k, tau in enumerate(with_renorm.snapshot_tau.values):
        exact = math.log(np.mean(with_renorm.v.values[k] ** 2))
        assert math.isclose(float(with_renorm.ln_T.sel(tau=tau)), exact, rel_tol=1e-10)
    # (without renormalisation the running energy sum loses all precision once
    # T falls below ~1e-16 T0, which is why the engine renormalises)


def test_temperature_far_below_the_float_range_stays_exact():
    # alpha = 0.9 to tau = 10^4: T falls by about exp(-1700) (Haff: exp(-1900));
    # 20 grains are too few to collapse, so the gas keeps cooling that long
    ds = gg.simulate(n=20, length=20.0, alpha=0.9, tau_end=1e4, record_tau=[0, 5e3, 1e4], seed=1)
    assert ds.attrs["status"] == "tau_end"
    ln_temp = ds.ln_T.values
    assert np.all(np.isfinite(ln_temp))
    assert ln_temp[-1] < 2 * math.log(np.finfo(float).tiny)  # even sqrt(T) is below the float range
    assert np.all(np.diff(ln_temp) < 0)
    assert ds.attrs["energy_ledger_epoch_error_max"] < 1e-12
    # physical time grows like T^(-1/2): beyond the float range, ln t is exact
    assert np.all(np.diff(ds.ln_physical_time.values[1:]) > 0) and ds.ln_physical_time.values[-1] > 709
    assert np.isinf(ds.physical_time.values[-1])


@pytest.mark.parametrize("v_max", [1e-200, 1e150])
def test_extreme_velocity_scales_give_the_same_dynamics(v_max):
    # the dynamics depend on v_max only through the time unit
    kw = dict(n=100, length=100.0, alpha=0.9, tau_end=10, record_tau=[0, 10], seed=3)
    ref = gg.simulate(v_max=1.0, **kw)
    ds = gg.simulate(v_max=v_max, **kw)
    np.testing.assert_allclose(ds.ln_T.values - 2 * math.log(v_max), ref.ln_T.values, rtol=1e-12)
    np.testing.assert_allclose(ds.physical_time.values * v_max, ref.physical_time.values, rtol=1e-12)
