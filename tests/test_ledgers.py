"""Conservation and bookkeeping: energy ledger, momentum on a ring, alpha = 1."""

import math

import numpy as np
import pytest

import granular_gas as gg


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_energy_ledger_closes_to_round_off(boundary):
    # 20 grains are too few to collapse at alpha = 0.9 (about 37 are needed),
    # so T falls by hundreds of orders of magnitude: many renormalisations
    ds = gg.simulate(n=20, length=20.0, alpha=0.9, tau_end=3000, boundary=boundary, seed=1)
    assert ds.attrs["status"] == "tau_end"
    assert ds.attrs["renormalisations"] >= 50
    # the sum of per-collision losses equals T0 - T (units of T0) ...
    assert ds.attrs["energy_ledger_error"] < 1e-12
    # ... and within every renormalisation epoch, relative to its own energy
    assert ds.attrs["energy_ledger_epoch_error_max"] < 1e-12
    assert ds.attrs["energy_sum_drift_max"] < 1e-12


def test_momentum_is_conserved_on_a_ring():
    rng = np.random.default_rng(5)
    n = 20
    x = np.sort(rng.uniform(0, 20.0, n))
    v = rng.uniform(-1, 1, n)
    v -= v.mean()
    ds = gg.simulate(x0=x, v0=v, length=20.0, alpha=0.9, boundary="periodic", tau_end=2000, final_state=True)
    assert ds.attrs["renormalisations"] >= 30
    # round-off drift relative to sum |v| at every renormalisation, before removal
    assert ds.attrs["momentum_drift_max"] < 1e-12
    vf = ds.v_final.values
    assert abs(vf.sum()) / np.abs(vf).sum() < 1e-12


def test_ring_runs_in_the_centre_of_mass_frame():
    ds = gg.simulate(n=100, length=100.0, alpha=0.9, boundary="periodic", tau_end=1, seed=3, final_state=True)
    rng = np.random.default_rng(3)
    rng.uniform(0, 100.0, 100)
    v = rng.uniform(-1, 1, 100)
    assert math.isclose(ds.attrs["com_velocity_removed"], v.mean(), rel_tol=1e-15)


def test_alpha_one_conserves_energy_exactly():
    rng = np.random.default_rng(9)
    x = np.sort(rng.uniform(0, 300.0, 300))
    v = rng.uniform(-1, 1, 300)
    ds = gg.simulate(x0=x, v0=v, length=300.0, alpha=1.0, tau_end=50, record_tau=[0, 25, 50], final_state=True)
    assert ds.attrs["wall_hits"] > 0
    # elastic collisions of equal masses exchange velocities and elastic walls
    # flip signs: the speeds are the same numbers, bit for bit
    np.testing.assert_array_equal(np.sort(np.abs(ds.v_final.values)), np.sort(np.abs(v)))
    assert ds.ln_T.values[0] == ds.ln_T.values[-1]
    assert ds.attrs["energy_ledger_error"] < 1e-15  # only the summation order differs


def test_wall_losses_follow_wall_alpha():
    # elastic grains, inelastic walls: all loss is at the walls
    ds = gg.simulate(n=50, length=50.0, alpha=1.0, wall_alpha=0.5, tau_end=200, record_tau=[0, 200])
    assert ds.ln_T.values[-1] < ds.ln_T.values[0]
    assert ds.attrs["energy_ledger_error"] < 1e-12


@pytest.mark.parametrize(
    "kw",
    [dict(n=2, alpha=0.1, boundary="walls", seed=15), dict(n=4, alpha=0.1, boundary="walls", seed=29),
     dict(n=4, alpha=0.1, boundary="periodic", seed=29), dict(n=10, alpha=0.5, boundary="periodic", seed=75)],
)
def test_a_run_that_comes_to_rest_closes_every_epoch_of_its_ledger(kw):
    # the renormalisation that finds every grain at rest closes the last
    # epoch; the run's end must not close it again from the epoch's old start,
    # which reported an epoch error of exactly 1 (all of its energy
    # unaccounted for).  Such runs come to rest by the merges past a continued
    # collapse, whose velocity (the pair's mean on a grid 2**-52 of the
    # zero-time run's first closing speed) leaves real epoch errors, small
    # against the initial energy (the run's ledger)
    a = gg.simulate(length=float(kw["n"]), on_collapse="continue", max_events=200_000, **kw).attrs
    assert a["status"] == "no_more_collisions" and a["final_ln_T"] == -math.inf
    assert a["energy_ledger_epoch_error_max"] < 0.9
    assert a["energy_ledger_error"] < 1e-12
