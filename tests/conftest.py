import numpy as np
import pytest

import granular_gas as gg


@pytest.fixture(scope="session", autouse=True)
def _compile_once():
    """Compile the kernels once per session, so no test pays the JIT alone."""
    gg.warm_up()


def three_grain_collisions(alpha, v=(1, 0, -1), left_first=True, limit=100_000):
    """Exact collision count and final velocities of three grains in open space.

    Rational arithmetic, independent of the engine.  With point grains in 1D
    the order of collisions is forced: once a pair has collided it recedes,
    so the middle grain meets its left and right neighbour in turn until the
    pair whose turn it is no longer approaches.  Returns ``(None, v)`` if the
    sequence passes ``limit`` collisions (a collapse, or too close to one).
    """
    from fractions import Fraction

    a = Fraction(alpha)
    va, vb, vc = (Fraction(x) for x in v)

    def collide(u, w):
        c = (u + w) / 2
        h = a * (u - w) / 2
        return c - h, c + h

    left = left_first
    for count in range(limit + 1):
        if left:
            if not va > vb:
                return count, (va, vb, vc)
            va, vb = collide(va, vb)
        else:
            if not vb > vc:
                return count, (va, vb, vc)
            vb, vc = collide(vb, vc)
        left = not left
    return None, (va, vb, vc)


def assert_decoded_equal(a, b, ignore_attrs=("history", "wall_time_s", "collisions_per_second")):
    """Datasets equal in decoded content (netCDF files are not byte-reproducible)."""
    import xarray as xr

    a = a.copy()
    b = b.copy()
    for key in ignore_attrs:
        a.attrs.pop(key, None)
        b.attrs.pop(key, None)
    xr.testing.assert_identical(a, b)
