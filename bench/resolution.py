"""Resolution inside clusters: zero-time collisions and gaps of the figure-6 case.

    python bench/resolution.py                 # the full table (a few minutes)
    python bench/resolution.py --seeds 1       # one seed
    python bench/resolution.py --long-only     # only the long t_c = 1e-4 run

Case (the paper's figure 6): n = 1000, L = 10^4, alpha = 0.9, walls, uniform
start, to tau = 2000, regularised by the TC model (t_c) or the velocity
cutoff (delta).  Per run:

* zero-time %: collisions that took zero floating-point time (the clock
  advanced by at most 2**-52 of itself, zero or one ulp, since a grain's
  last event), in % of all events;
* min gap: the smallest non-zero gap of the snapshots at tau = 250, 500, ...,
  2000, in units of L/n (a gap is exactly zero right after its collision);
* coll/t: events per unit physical time; t/CPU s: physical time reached per
  CPU second (the kernel's thread included);
* status: how the run ended.

Then the long run: t_c = 1e-4 to t_end = 2e4 (no tau limit).  Run it with
either source tree on PYTHONPATH to compare engines.
"""

import argparse
import time

import numpy as np

import granular_gas as gg

CASE = dict(n=1000, length=1e4, alpha=0.9, boundary="walls", init="uniform")
TAU_END = 2000.0
SNAP = tuple(np.arange(250.0, TAU_END + 1, 250.0))
T_C = (1e-10, 1e-8, 1e-6, 1e-4, 1e-2)
DELTA = (1e-8, 1e-6, 1e-4, 1e-2)


def measure(seed, wall_time, **kw):
    t0 = time.process_time()
    ds = gg.simulate(seed=seed, wall_time=wall_time, **CASE, **kw)
    cpu = time.process_time() - t0
    a = ds.attrs
    events = a["events"]
    gmin = np.nan
    if "gap" in ds:
        g = ds.gap.values
        g = g[g > 0]
        gmin = float(g.min()) / (CASE["length"] / CASE["n"]) if g.size else 0.0
    return {
        "zero_pct": 100.0 * a["zero_time_collisions"] / max(events, 1),
        "gap_min": gmin,
        "rate": events / a["final_t"] if a["final_t"] > 0 else np.nan,
        "t_per_cpu": a["final_t"] / cpu if cpu > 0 else np.nan,
        "status": a["status"],
        "tau": a["final_tau"],
        "t": a["final_t"],
        "events": events,
        "cpu": cpu,
    }


def row(label, seed, r):
    print(
        f"| {label} | {seed} | {r['zero_pct']:.3f} | {r['gap_min']:.2e} | {r['rate']:.3g} | {r['t_per_cpu']:.3g} | "
        f"{r['tau']:.0f} | {r['t']:.5g} | {r['events']} | {r['status']} |",
        flush=True,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--wall-time", type=float, default=600.0, help="budget per run, seconds")
    ap.add_argument("--long-only", action="store_true")
    ap.add_argument("--long-t-end", type=float, default=2e4)
    args = ap.parse_args()
    gg.warm_up()
    print(f"granular_gas from {gg.__file__}")
    print(f"case: {CASE}, tau_end = {TAU_END}")
    header = "| model | seed | zero-time % | min gap / (L/n) | coll / t | t / CPU s | tau | t | events | status |"
    if not args.long_only:
        print()
        print(header)
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        for t_c in T_C:
            for seed in args.seeds:
                row(f"tc {t_c:g}", seed, measure(seed, args.wall_time, tau_end=TAU_END, snapshot_tau=SNAP, regularization="tc", t_c=t_c))
        for delta in DELTA:
            for seed in args.seeds:
                row(f"cutoff {delta:g}", seed, measure(seed, args.wall_time, tau_end=TAU_END, snapshot_tau=SNAP, regularization="cutoff", delta=delta))
    print()
    print(f"long run: t_c = 1e-4 to t_end = {args.long_t_end:g}")
    print(header)
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for seed in args.seeds:
        row("tc 1e-4", seed, measure(seed, args.wall_time, t_end=args.long_t_end, regularization="tc", t_c=1e-4))


if __name__ == "__main__":
    main()
