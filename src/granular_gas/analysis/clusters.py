"""Clusters in a snapshot: long runs of neighbours much closer than average.

Rule: a cluster is a maximal run of at least ``min_grains`` consecutive
grains whose gaps to their neighbours are all below ``gap_fraction`` times
the mean gap L/n.  (The paper identifies clusters by eye as "slow grains with
small gaps"; this makes that reading reproducible.)
"""

from __future__ import annotations

import numpy as np
import pandas as pd

GAP_FRACTION = 0.1
MIN_GRAINS = 10


def find_clusters(x, v, gap, mean_gap, gap_fraction=GAP_FRACTION, min_grains=MIN_GRAINS):
    """A table of clusters: first and last grain, size, centre, extent, mean and spread of v."""
    close = np.asarray(gap) < gap_fraction * mean_gap  # gap[i] links grains i and i+1
    rows = []
    i = 0
    m = close.size
    while i < m:
        if not close[i]:
            i += 1
            continue
        j = i
        while j < m and close[j]:
            j += 1
        first, last = i, j  # grains first..last are linked
        size = last - first + 1
        if size >= min_grains:
            vv = np.asarray(v[first : last + 1])
            rows.append({
                "first_grain": first, "last_grain": last, "grains": size,
                "x_first": float(x[first]), "x_last": float(x[last]),
                "v_mean": float(vv.mean()), "v_sd": float(vv.std()),
            })
        i = j
    return pd.DataFrame(rows, columns=["first_grain", "last_grain", "grains", "x_first", "x_last", "v_mean", "v_sd"])
