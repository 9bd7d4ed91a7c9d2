"""Moments of the scaled velocities c = v/sqrt(T) per seed, and the kurtosis over
seeds with its error (from the grains themselves, not from clipped histograms)."""

from __future__ import annotations

import math

import numpy as np


# -- (f) velocity moments with errors from per-seed moments ----------------------------------


def seed_moments(velocities, orders=(2, 4, 6)):
    """Per-seed moments <c^k> of c = v/sqrt(<v^2>) (each seed scaled by its own
    temperature, so <c^2> = 1); an array (seeds, len(orders)).

    ``velocities``: a list of 1-D arrays (one per seed; lengths may differ).
    """
    out = []
    for v in velocities:
        v = np.asarray(v, float)
        c = v / math.sqrt(np.mean(v * v))
        out.append([np.mean(c**k) for k in orders])
    return np.asarray(out)


def moment_summary(m2, m4, m6=None):
    """Moments and kurtosis over seeds with standard errors; a dict.

    ``m2``, ``m4`` (and optionally ``m6``): per-seed moments <c^2>, <c^4>
    (<c^6>), arrays (S,) or (S, K) for K times.  The kurtosis is the ratio of
    the seed means, <c^4>/<c^2>^2, with its delta-method error from the
    per-seed covariance of (m2, m4); ``kurtosis_seed_mean`` (the mean of the
    per-seed ratios) and its se are given as a cross-check.  Keys: seeds, m2,
    m2_se, m4, m4_se, (m6, m6_se), kurtosis, kurtosis_se,
    kurtosis_seed_mean, kurtosis_seed_mean_se (arrays of shape (K,) or floats).
    """
    m2 = np.asarray(m2, float)
    m4 = np.asarray(m4, float)
    S = m2.shape[0]
    if S < 2:
        raise ValueError("moment_summary needs at least two seeds for an error")
    a, b = m2.mean(axis=0), m4.mean(axis=0)
    va, vb = m2.var(axis=0, ddof=1), m4.var(axis=0, ddof=1)
    cab = ((m2 - a) * (m4 - b)).sum(axis=0) / (S - 1)
    K = b / a**2
    # K = b/a^2: dK/db = 1/a^2, dK/da = -2 b/a^3
    varK = (vb / a**4 + 4 * b * b * va / a**6 - 4 * b * cab / a**5) / S
    ks = m4 / m2**2
    out = {"seeds": int(S), "m2": a, "m2_se": np.sqrt(va / S), "m4": b, "m4_se": np.sqrt(vb / S),
           "kurtosis": K, "kurtosis_se": np.sqrt(np.maximum(varK, 0.0)),
           "kurtosis_seed_mean": ks.mean(axis=0), "kurtosis_seed_mean_se": ks.std(axis=0, ddof=1) / math.sqrt(S)}
    if m6 is not None:
        m6 = np.asarray(m6, float)
        out["m6"] = m6.mean(axis=0)
        out["m6_se"] = m6.std(axis=0, ddof=1) / math.sqrt(S)
    if np.ndim(K) == 0:
        out = {k: (float(v) if isinstance(v, np.ndarray) or isinstance(v, np.floating) else v) for k, v in out.items()}
    return out
