"""The sticky gas: ballistic aggregation of point grains on a ring.

Grains of unit mass fly freely; neighbours that meet stick, forming a
cluster with the summed mass and momentum (restitution 0).  Ben-Naim,
Krapivsky, Leyvraz & Redner, PRL 83, 4069 (1999): in 1D the temperature
falls as ``T ~ t^(-2/3)`` and the mean cluster mass grows as ``t^(2/3)``.

>>> from granular_gas.sticky import simulate_sticky
>>> ds = simulate_sticky(n=10_000, length=10_000.0, seed=1, t_end=100.0, record_t=[1, 10, 100])
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .provenance import __version__
from .impl import sticky as kernels


def simulate_sticky(n=None, length=1.0, seed=0, t_end=1.0, record_t=(), boundary="periodic", x0=None, v0=None, v_max=1.0,
                    snapshot_t=()):
    """Ballistic aggregation on a ring of length ``length``; return an ``xarray.Dataset``.

    Positions uniform on the ring (sorted), velocities uniform in
    ``[-v_max, v_max]`` from ``numpy.random.default_rng(seed)`` (positions
    first), or an explicit state ``x0``, ``v0``.  The run is done in the
    centre-of-mass frame (the removed mean velocity is the attribute
    ``com_velocity_removed``), so that ``T`` measures the random motion.
    Recorded at the physical times ``record_t`` (within ``[0, t_end]``; the
    coordinate ``physical_time``):

    * ``T``: the mass-weighted mean square velocity per unit mass of all
      grains, ``sum_c m_c v_c^2 / n`` (``T = <v^2>`` as in the main engine);
    * ``clusters``: the number of clusters; ``mean_mass``: ``n / clusters``;
    * ``mass`` and ``momentum``: totals (``n`` and 0 up to round-off).

    At the physical times ``snapshot_t`` (within ``[0, t_end]``), ``v_grain``
    (dims ``snapshot_t``, ``grain``): every grain's velocity, that of its
    cluster, in order around the ring (up to a rotation: the cluster across
    the seam comes last), for estimators that need the grains themselves.

    Only ``boundary='periodic'`` is implemented.
    """
    if boundary != "periodic":
        raise ValueError(f"boundary must be 'periodic' (the only one implemented); got {boundary!r}")
    if x0 is not None:
        x = np.array(x0, dtype=float)
        v = np.array(v0, dtype=float)
    else:
        if n is None or int(n) != n or n < 1:
            raise ValueError(f"n must be an integer >= 1; got {n!r}")
        rng = np.random.default_rng(seed)
        x = np.sort(rng.uniform(0.0, length, int(n)))
        v = rng.uniform(-v_max, v_max, int(n))
    n = x.size
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v)) and math.isfinite(length) and length > 0):
        raise ValueError("positions, velocities and length must be finite (length > 0)")
    if np.any(np.diff(x) < 0) or np.any(x < 0) or np.any(x >= length):
        raise ValueError("x0 must be sorted and inside [0, length)")
    record_t = np.atleast_1d(np.asarray(record_t, dtype=float))
    if record_t.size and (np.any(np.diff(record_t) <= 0) or record_t[0] < 0 or record_t[-1] > t_end):
        raise ValueError("record_t must increase strictly within [0, t_end]")
    snapshot_t = np.atleast_1d(np.asarray(snapshot_t, dtype=float))
    if snapshot_t.size and (np.any(np.diff(snapshot_t) <= 0) or snapshot_t[0] < 0 or snapshot_t[-1] > t_end):
        raise ValueError("snapshot_t must increase strictly within [0, t_end]")
    com = float(np.mean(v))
    v = v - com

    m = np.ones(n)
    tl = np.zeros(n)
    h = np.empty(n)
    h[:-1] = np.diff(x)
    h[-1] = x[0] + length - x[-1]  # across the seam
    idx = np.arange(n, dtype=np.int64)
    nxt = np.roll(idx, -1)
    prv = np.roll(idx, 1)
    ver = np.zeros(n, dtype=np.int64)
    cap = 3 * n + 2
    ht = np.empty(cap)
    hk = np.empty(cap, dtype=np.int64)
    hv = np.empty(cap, dtype=np.int64)
    sf = np.zeros(kernels.S_NFLOAT)
    si = np.zeros(kernels.S_NINT, dtype=np.int64)
    si[kernels.S_CLUSTERS] = n
    if n > 1:
        kernels.schedule_all(m, v, tl, h, nxt, ver, ht, hk, hv, sf, si)

    rows, grains = [], []
    # (time, 0: a record / 1: a snapshot / 2: the end), in time order (a record before a snapshot at one time)
    stops = sorted([(float(t), 0) for t in record_t] + [(float(t), 1) for t in snapshot_t] + [(float(t_end), 2)])
    for t_stop, kind in stops:
        kernels.advance(m, v, tl, h, nxt, prv, ver, ht, hk, hv, sf, si, t_stop)
        if kind == 1:
            live = m > 0.0  # a cluster keeps the index of its leftmost grain: index order is ring order
            grains.append(np.repeat(v[live], m[live].astype(np.int64)))
            continue
        mass, mom, e, a = kernels.moments(m, v)
        rows.append((e / n, int(si[kernels.S_CLUSTERS]), mass, mom, a))
    final = rows.pop()

    def var(data, long_name, dtype=float):
        return ("physical_time", np.asarray(data, dtype=dtype), {"long_name": long_name, "units": "1"})

    ds = xr.Dataset(
        {
            "T": var([r[0] for r in rows], "temperature sum_c m_c v_c^2 / n (mass-weighted mean v^2 per unit mass)"),
            "clusters": var([r[1] for r in rows], "number of clusters", np.int64),
            "mean_mass": var([n / r[1] for r in rows], "mean cluster mass n / clusters (grain mass 1)"),
            "mass": var([r[2] for r in rows], "total mass (n up to round-off)"),
            "momentum": var([r[3] for r in rows], "total momentum in the centre-of-mass frame (0 up to round-off)"),
            "abs_momentum": var([r[4] for r in rows], "sum_c m_c |v_c| (the scale of the momentum's round-off)"),
        },
        # not "t": netCDF names are case-insensitive to CF, and "T" is the temperature
        coords={"physical_time": ("physical_time", record_t, {"long_name": "physical time t since the start", "units": "1"})},
    )
    if snapshot_t.size:
        ds = ds.assign_coords(snapshot_t=("snapshot_t", snapshot_t, {"long_name": "physical time of the grain snapshot", "units": "1"}))
        ds["v_grain"] = (("snapshot_t", "grain"), np.asarray(grains), {"long_name": "velocity of each grain (its cluster's), around the ring", "units": "1"})
    ds.attrs.update({
        "Conventions": "CF-1.10",
        "title": "Ballistic aggregation (sticky gas) on a ring",
        "source": f"granular-gas {__version__}",
        "history": "granular_gas.sticky.simulate_sticky with the parameters in these attributes",
        "n": n, "length": float(length), "seed": int(seed), "t_end": float(t_end), "v_max": float(v_max),
        "boundary": boundary, "com_velocity_removed": com,
        "merges": int(si[kernels.S_MERGES]), "final_clusters": final[1], "final_T": final[0], "final_t": float(sf[kernels.S_T]),
        "reference": "Ben-Naim, Krapivsky, Leyvraz & Redner, PRL 83, 4069 (1999): T ~ t^(-2/3)",
    })
    return ds
