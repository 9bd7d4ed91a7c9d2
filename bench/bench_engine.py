"""Benchmark: the engine against its three baselines.

    python bench/bench_engine.py              # the tree (bench_tree.py), then n = 10^2 ... 10^6 against the references
    python bench/bench_engine.py --quick      # the tree at n = 10^4 only, then n = 10^2 ... 10^4
    python bench/bench_engine.py --no-tree    # only the references below

First the strong baseline: ``bench/bench_tree.py`` (a plain numba
tournament-tree engine, the issue's three cases interleaved in one process,
median engine/tree ratio with its spread, compile and load times, peak
memory, and the n = 10^7 run; ``--no-big`` and ``--big-events`` are passed
on to it).  Then the references below.

Case (the paper's): alpha = 0.9, L = n, walls, uniform start, to tau = 20 (seeds 0, 1, ...).
Each n runs in a fresh process, so its peak memory (max RSS, minus the
process's RSS before the run) is its own; the engine's rate is the median of
``--reps`` runs with different seeds, after the kernels are loaded.  Compile
time is measured once with an empty numba cache, load time with a warm one.

The baselines run in the same session on the same machine (shared and noisy:
compare the ratios, not the absolute rates): the paper's literal algorithm
(numpy, O(n) per event) and a pure-Python heapq engine with lazy positions,
both from bench/reference.py, for a bounded number of events.
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

ALPHA = 0.9
TAU = 20.0


def initial(n, seed):
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(0, float(n), n)), rng.uniform(-1, 1, n)


def worker(n, reps):
    """One n in this process: print a JSON line."""
    t0 = time.perf_counter()
    import granular_gas as gg

    gg.warm_up()
    load = time.perf_counter() - t0
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    rates, walls, events, statuses = [], [], [], []
    for rep in range(reps):
        t = time.perf_counter()
        ds = gg.simulate(n=n, length=float(n), alpha=ALPHA, tau_end=TAU, seed=rep)
        walls.append(time.perf_counter() - t)
        rates.append(ds.attrs["collisions_per_second"])
        events.append(ds.attrs["events"])
        statuses.append(ds.attrs["status"])
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({
        "n": n, "rate_median": statistics.median(rates), "rates": rates, "events": events, "statuses": statuses,
        "seconds_per_run": statistics.median(walls), "load_s": load,
        "peak_rss_mb": rss1 / 1024, "run_rss_mb": max(rss1 - rss0, 0) / 1024,
    }))


def compile_time():
    """Seconds to compile every kernel with an empty cache (fresh process)."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        code = "import time; t=time.perf_counter(); import granular_gas as g; g.warm_up(); print(time.perf_counter()-t)"
        # NUMBA_CACHE_DIR is only used where the package's own folder is not
        # writable; turning the cache off measures the full compile either way
        env["GRANULAR_GAS_NUMBA_CACHE"] = "0"
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        return float(out.stdout.strip().splitlines()[-1])


def baseline(name, n, max_events):
    import reference

    x, v = initial(n, 0)
    func = getattr(reference, name)
    t = time.perf_counter()
    coll, walls, _ = func(x, v, float(n), ALPHA, max_events)
    dt = time.perf_counter() - t
    return (coll + walls) / dt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="n up to 10^4 only")
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--worker", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--json", help="also write the results to this file")
    ap.add_argument("--no-tree", action="store_true", help="skip the tournament-tree comparison (bench_tree.py)")
    ap.add_argument("--no-big", action="store_true", help="bench_tree.py: skip its n = 10^7 run")
    ap.add_argument("--big-events", type=int, default=0, help="bench_tree.py: n = 10^7 for this many events")
    args = ap.parse_args()
    if args.worker:
        worker(args.worker, args.reps)
        return
    if not args.no_tree:
        tree_args = [sys.executable, os.path.join(HERE, "bench_tree.py")]
        tree_args += ["--quick"] if args.quick else []
        tree_args += ["--no-big"] if args.no_big else []
        tree_args += ["--big-events", str(args.big_events)] if args.big_events else []
        # the tree comparison's own results next to this script's: NAME.json -> NAME-tree.json
        tree_args += ["--json", os.path.splitext(args.json)[0] + "-tree.json"] if args.json else []
        print("== against the tournament tree (bench/bench_tree.py)", flush=True)
        subprocess.run(tree_args, check=True)
        print()
        print("== against the paper's algorithm and a pure-Python heapq engine", flush=True)
    sizes = [10**2, 10**3, 10**4] if args.quick else [10**2, 10**3, 10**4, 10**5, 10**6]
    print(f"machine: {os.cpu_count()} cores; python {sys.version.split()[0]}; case alpha={ALPHA}, L=n, walls, tau={TAU}")
    comp = compile_time()
    rows = []
    for n in sizes:
        out = subprocess.run([sys.executable, __file__, "--worker", str(n), "--reps", str(args.reps)], capture_output=True, text=True, check=True)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        # the baselines: a bounded number of events (their cost per event does not depend on how many)
        r["paper_rate"] = baseline("paper_numpy", n, max(50, min(20_000, 2_000_000 // n)))
        r["heapq_rate"] = baseline("heapq_python", n, min(200_000, n * 10))
        rows.append(r)
        print(f"  n={n:>8}: {r['rate_median'] / 1e6:7.2f} M collisions/s ({r['seconds_per_run']:.3f} s/run, {r['statuses'][0]})", flush=True)
    print()
    print(f"compile (empty cache): {comp:.1f} s; load from cache: {rows[0]['load_s']:.2f} s")
    print()
    print("| n | engine (M collisions/s) | ns per collision | paper's algorithm, numpy (k/s) | heapq, pure Python (k/s) | engine / paper | engine / heapq | run memory (MB) |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['n']:.0e} | {r['rate_median'] / 1e6:.2f} | {1e9 / r['rate_median']:.0f} | {r['paper_rate'] / 1e3:.1f} | "
            f"{r['heapq_rate'] / 1e3:.0f} | {r['rate_median'] / r['paper_rate']:.0f} | {r['rate_median'] / r['heapq_rate']:.0f} | {r['run_rss_mb']:.0f} |"
        )
    targets = {10**4: 14e6, 10**6: 6e6}
    for n, target in targets.items():
        for r in rows:
            if r["n"] == n:
                print(f"target at n = {n:.0e}: {target / 1e6:.0f} M/s; measured {r['rate_median'] / 1e6:.2f} M/s ({r['rate_median'] / target:.2f} of it)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"compile_s": comp, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
