"""Kinetic theory: the early cooling rate under molecular chaos.

d ln T / d tau = -(1 - alpha^2) <|g|^3> / (4 T <|g|>), g = v_i - v_j, T = <v^2>.
For the uniform start <|g|^3>/<|g|> = 3.6 T (so the factor is 0.9), for a
Gaussian start 4 T (factor 1).  With alpha close to 1 the distribution keeps
its initial shape over the window, and a 1D nearly elastic gas has the
collision statistics of free particles, for which molecular chaos is exact.

Statistical tolerance: the rate is (1 - alpha^2) times the collision average
of g^2/(4T) over N = n tau / 2 collisions.  Under |g|-weighted sampling the
relative standard deviation of g^2 is 0.766 (uniform: E[g^2] = 1.2,
E[g^4] = 16/7 in units v_max = 1) and 1.0 (Gaussian), so the estimate's
relative error is about that over sqrt(N); we allow 5 of them plus 0.5% for
the drift of the distribution's shape during the window.
"""

import math

import numpy as np
import pytest

import granular_gas as gg

ALPHA = 0.999
N_GRAINS = 20_000
TAU = 4.0


@pytest.mark.parametrize("init, factor, rel_sd", [("uniform", 0.9, 0.766), ("gaussian", 1.0, 1.0)])
def test_early_cooling_rate(init, factor, rel_sd):
    grid = np.linspace(0, TAU, 9)
    ds = gg.simulate(n=N_GRAINS, length=float(N_GRAINS), alpha=ALPHA, wall_alpha=1.0, init=init, tau_end=TAU, record_tau=grid, seed=11)
    collisions = N_GRAINS * TAU / 2
    tol = 5 * rel_sd / math.sqrt(collisions) + 0.005
    slope = np.polyfit(ds.tau.values, ds.ln_T.values, 1)[0]
    predicted = -(1 - ALPHA**2) * factor
    assert abs(slope / predicted - 1) < tol, (slope, predicted, tol)
    # the engine's own collision average R = <g^2>/(4T) agrees too
    r = ds.R.values[1:]
    assert abs(r.mean() / factor - 1) < tol, (r.mean(), factor, tol)


def test_uniform_start_cools_slower_than_gaussian_at_the_same_temperature():
    kw = dict(n=N_GRAINS, length=float(N_GRAINS), alpha=0.99, tau_end=1.0, record_tau=[0, 1.0], seed=2)
    u = gg.simulate(init="uniform", **kw)
    g = gg.simulate(init="gaussian", **kw)
    assert math.isclose(u.ln_T.values[0], g.ln_T.values[0], abs_tol=0.05)  # same T0 = v_max^2/3
    du = u.ln_T.values[0] - u.ln_T.values[1]
    dg = g.ln_T.values[0] - g.ln_T.values[1]
    assert du < dg
