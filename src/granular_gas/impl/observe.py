"""Observables computed from a state, outside the event loop."""

import numpy as np

from .jit import jit, jit_call


@jit_call
def sorted_copy(a):
    """``a`` (1-d float64, no nan) sorted ascending, by heapsort.

    Equal to ``np.sort``'s result (only -0.0 and 0.0 may trade places).
    numba compiles np.sort's quicksort in several specialisations, which
    took longer than every other kernel but the event loop, for the two
    callers here (the queue's width estimate and :func:`pair_moments`),
    neither of them hot.
    """
    s = a.copy()
    n = s.shape[0]
    for root in range(n // 2 - 1, -1, -1):  # a max-heap ...
        _sift_down(s, root, n)
    for end in range(n - 1, 0, -1):  # ... whose maximum goes to the end, n - 1 times
        x = s[0]
        s[0] = s[end]
        s[end] = x
        _sift_down(s, 0, end)
    return s


@jit
def _sift_down(s, root, end):
    """Restore the max-heap order of ``s[root:end]`` below ``root``."""
    while True:
        child = 2 * root + 1
        if child >= end:
            return
        if child + 1 < end and s[child] < s[child + 1]:
            child += 1
        if not s[root] < s[child]:
            return
        x = s[root]
        s[root] = s[child]
        s[child] = x
        root = child


@jit
def pair_moments(c):
    """``(<|g|>, <|g|^3>)`` over all pairs ``i < j`` of ``g = c_i - c_j``; O(n log n).

    With ``c`` sorted, ``sum_{i<j} (c_j - c_i)^p`` expands into prefix sums of
    ``c``, ``c^2``, ``c^3``, so no O(n^2) loop is needed.  ``c`` should be
    centred and of order one (scaled velocities) to keep cancellation small.
    """
    n = c.shape[0]
    if n < 2:
        return 0.0, 0.0
    s = sorted_copy(c)
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    g1 = 0.0
    g3 = 0.0
    for j in range(n):
        cj = s[j]
        g1 += j * cj - s1
        g3 += j * cj * cj * cj - 3.0 * cj * cj * s1 + 3.0 * cj * s2 - s3
        s1 += cj
        s2 += cj * cj
        s3 += cj * cj * cj
    pairs = 0.5 * n * (n - 1)
    return g1 / pairs, g3 / pairs


@jit
def sum_squares(v):
    """``sum(v**2)`` in index order with Neumaier's compensation.

    Deterministic on every machine and in every threading context, unlike
    ``np.dot`` (BLAS splits a long dot product over its own threads, so the
    last bits of the sum depend on how many it had free: a run inside a
    multi-threaded Snakemake process gave other bits than the same run
    alone).  The compensation keeps it within a few ulp of the exact sum.
    """
    s = 0.0
    c = 0.0
    for i in range(v.shape[0]):
        x = v[i] * v[i]
        t = s + x
        if abs(s) >= abs(x):
            c += (s - t) + x
        else:
            c += (x - t) + s
        s = t
    if s - s != 0.0:  # inf or nan: the compensation is nan, the sum says what happened
        return s
    return s + c
