"""What the driver records of a state: gaps, positions, snapshots, velocity
histograms and moments, the grains of a collapse, the state for a restart.

Functions of plain arrays (the kernel's ``rec`` and ``pk``, velocities) and
scalars; the driver decides when to call them.  Positions are never state
(see ``impl/engine.py``): they are cumulative sums of the gaps, formed here.
"""

from __future__ import annotations

import math

import numpy as np

from .impl import engine
from .impl.observe import pair_moments, sum_squares


def gaps(t_int, rec, xref, cold, pk):
    """Every slot's gap at internal time ``t_int`` (slot 0: the left wall or the seam), >= 0.

    Round-off can leave a gap a few ulps below zero; clipping restores the
    order the dynamics guarantees.
    """
    out = np.empty(rec.shape[0])
    engine.gaps_at(t_int, rec, xref, cold, pk, out)
    return np.maximum(out, 0.0)


def mean(a):
    """``np.mean(a)``, also where the sum of ``a`` overflows (n positions of order L near the float range).

    The fallback sums ``a`` scaled by a power of two, which is exact, so it
    gives the same mean wherever the plain sum is finite.
    """
    with np.errstate(over="ignore"):
        m = float(np.mean(a))
    if math.isfinite(m) or not np.all(np.isfinite(a)):
        return m
    return float(np.mean(np.ldexp(a, -40))) * 2.0**40


def unwrapped_positions(h, n, length, ring, x_cm):
    """Positions of the n grains in index order from the gaps ``h`` (on a ring, not folded).

    A cumulative sum of the gaps: from the wall at 0 (clipped to ``length``:
    the gaps' sum can differ from it by round-off), or on a ring about the
    centre of mass ``x_cm``.
    """
    if ring:
        y = np.concatenate(([0.0], np.cumsum(h[1:n])))
        return y - mean(y) + x_cm
    return np.minimum(np.cumsum(h[:n]), length)


def fold(x, length, ring):
    """Positions on a ring folded into [0, L); with walls unchanged."""
    if not ring:
        return x
    y = np.mod(x, length)
    # a position just below 0 folds to L - 1e-16 L, which may round to L itself: that is 0
    y[y >= length] = 0.0
    return y


def snapshot(h, xu, n, length, ring):
    """``(x, gap)`` of a snapshot: folded positions and the n - 1 (ring: n) gaps between neighbours.

    The gaps are the state itself, not differences of positions; on a ring
    the last is the gap across the seam.
    """
    gap = h[1:n]
    if ring:
        gap = np.append(gap, h[0])
    return fold(xu, length, ring), gap


def restart_state(x, v, ring):
    """Final positions and velocities as a valid ``x0``, ``v0``: on a ring the
    list starts at the grain nearest 0, so that positions increase.

    Grains in contact may overlap by round-off (a gap of -1e-16 of L closes
    at once): such a grain is put at its left neighbour's position, so that
    the positions never decrease (unchanged where they do not)."""
    if ring:
        first = int(np.argmin(x))
        x, v = np.roll(x, -first), np.roll(v, -first)
    return np.maximum.accumulate(x), v


def scaled_velocities(v):
    """``v / sqrt(T)`` with the exact current temperature (zeros if every grain is at rest)."""
    t = sum_squares(v) / v.shape[0]
    if t <= 0:
        return np.zeros(v.shape[0])
    return v / math.sqrt(t)


def histogram_edges(histogram_range, bins):
    return np.linspace(-histogram_range, histogram_range, bins + 1)


def histogram(c, edges):
    """``(counts per bin, grains below the first bin, grains above the last)``."""
    counts, _ = np.histogram(c, bins=edges)
    return counts, int(np.sum(c < edges[0])), int(np.sum(c > edges[-1]))


def moments(c):
    """``(<c^2>, <c^4>, <|c_i - c_j|>, <|c_i - c_j|^3>)`` of scaled velocities (pairs i < j)."""
    g1, g3 = pair_moments(c)
    return float(np.mean(c**2)), float(np.mean(c**4)), g1, g3


def chaos_rate(g1, g3):
    """The molecular-chaos prediction of -d ln T/d tau / (1 - alpha^2): <|g|^3>/(4 T <|g|>)."""
    return g3 / (4.0 * np.where(g1 > 0, g1, 1.0))


def collapse_cluster(h, xu, grain, n, length):
    """``(first, last, position)``: the contiguous grains around ``grain`` that sit at one point."""
    tol = 1e-12 * length / n
    lo = grain
    while lo > 0 and h[lo] <= tol:  # slot lo: the pair (lo - 1, lo)
        lo -= 1
    hi = grain
    while hi < n - 1 and h[hi + 1] <= tol:
        hi += 1
    return lo, hi, float(xu[grain])
