"""Observables computed from a state, outside the event loop."""

import numpy as np

from .jit import jit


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
    s = np.sort(c)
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
