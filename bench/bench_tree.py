"""Benchmark: the engine against the tuned numba tournament-tree engine (bench/tree.py), with peak memory and n = 10^7.

    python bench/bench_tree.py                  # the three cases, 5 alternations, n = 10^7 run
    python bench/bench_tree.py --quick          # n = 10^4 only, 3 alternations, no n = 10^7
    python bench/bench_tree.py --big-events 20000000   # n = 10^7 for a fixed event count instead of tau 20

Cases (issue 12, "Speed"): walls, L = n, uniform start (seed 0), and

    n = 10^4, alpha 0.99, tau 400;  n = 10^5, alpha 0.99, tau 40;  n = 10^6, alpha 0.9, tau 20.

Each case is a fixed number of events, ``n * tau / 2`` (collisions plus wall
hits, so a run ends just short of tau), from the same initial state for both
engines.  One fresh process per n runs the two engines alternately
(``--reps`` pairs, the order swapped every pair so that a drift of the
machine's load hits both alike); the engine's rate is its own ``events /
wall_time_s`` (no Python setup), the tree's the events over its event loop
(the tree's build is not timed either).  What counts is the ratio within a
pair: the machine is shared and its load varies from second to second.

Compile time: a fresh process with an empty ``NUMBA_CACHE_DIR`` (numba's
first cache locator, so both engines' caches go there), load time: a second
process on that cache.  Peak memory: ``ru_maxrss`` of a fresh process per n
and engine (import, warm-up, then one run from a freshly drawn state),
minus that process's own peak before the run.  The n = 10^7 engine run
reports bytes per grain as (its peak RSS - a baseline process's peak RSS) / n.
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

CASES = [(10**4, 0.99, 400.0), (10**5, 0.99, 40.0), (10**6, 0.9, 20.0)]
TARGETS = {10**4: 1.5, 10**5: 1.5, 10**6: 2.0}  # engine / tree, issue 12
BIG_N = 10**7
BIG_ALPHA = 0.9
BIG_TAU = 20.0
MEMORY_EVENTS = 10**6  # the memory processes: every array is allocated before the first event


def initial(n, seed=0):
    """The engine's own draw for (n, L = n, seed): positions first, then velocities."""
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(0.0, float(n), n)), rng.uniform(-1.0, 1.0, n)


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux


def case(n):
    for c in CASES:
        if c[0] == n:
            return c
    raise SystemExit(f"no case for n = {n}")


def engine_run(gg, x, v, n, alpha, events):
    ds = gg.simulate(x0=x, v0=v, length=float(n), alpha=alpha, max_events=events)
    a = ds.attrs
    return {
        "rate": a["events"] / a["wall_time_s"], "events": a["events"], "collisions": a["collisions"],
        "status": a["status"], "final_tau": a["final_tau"], "final_ln_T": a["final_ln_T"],
        "zero_time": a["zero_time_collisions"],
    }


def tree_run(tree, x, v, n, alpha, events):
    o = tree.simulate(x, v, float(n), alpha, events)
    return {
        "rate": o["events"] / o["run_s"], "events": o["events"], "collisions": o["collisions"],
        "final_tau": 2.0 * o["collisions"] / n, "final_ln_T": float(np.log(o["sumv2"] / n)), "setup_s": o["setup_s"],
    }


def worker(n, reps):
    """Both engines alternately on case n, in this process: print a JSON line."""
    import granular_gas as gg
    import tree

    gg.warm_up()
    tree.warm_up()
    n, alpha, tau = case(n)
    events = int(n * tau / 2)
    x, v = initial(n)
    eng, tr = [], []
    for rep in range(reps):
        order = ("engine", "tree") if rep % 2 == 0 else ("tree", "engine")
        for which in order:
            if which == "engine":
                eng.append(engine_run(gg, x, v, n, alpha, events))
            else:
                tr.append(tree_run(tree, x, v, n, alpha, events))
        print(f"    n={n:.0e} pair {rep}: engine {eng[-1]['rate'] / 1e6:.2f} M/s, tree {tr[-1]['rate'] / 1e6:.2f} M/s", file=sys.stderr, flush=True)
    ratios = [e["rate"] / t["rate"] for e, t in zip(eng, tr)]
    print(json.dumps({
        "n": n, "alpha": alpha, "tau": tau, "events": events,
        "engine_rates": [e["rate"] for e in eng], "tree_rates": [t["rate"] for t in tr], "ratios": ratios,
        "engine": eng[0], "tree": tr[0],
    }))


def memory_worker(which, n, alpha, events):
    """One run of one engine from a fresh draw, in this fresh process: print a JSON line."""
    if which == "engine":
        import granular_gas as gg

        gg.warm_up()
    else:
        import tree

        tree.warm_up()
    before = peak_mb()
    t0 = time.perf_counter()
    out = {}
    if which == "engine":
        ds = gg.simulate(n=n, length=float(n), alpha=alpha, seed=0, max_events=events)
        out = {"rate": ds.attrs["events"] / ds.attrs["wall_time_s"], "status": ds.attrs["status"], "events": ds.attrs["events"]}
    elif which == "tree":
        x, v = initial(n)
        o = tree.simulate(x, v, float(n), alpha, events)
        out = {"rate": o["events"] / o["run_s"], "events": o["events"]}
    out.update({"which": which, "n": n, "before_mb": before, "peak_mb": peak_mb(), "seconds": time.perf_counter() - t0})
    print(json.dumps(out))


def big_worker(events):
    """The n = 10^7 engine run (tau 20, or a fixed number of events)."""
    import granular_gas as gg

    gg.warm_up()
    kw = {"max_events": events} if events else {"tau_end": BIG_TAU}
    ds = gg.simulate(n=BIG_N, length=float(BIG_N), alpha=BIG_ALPHA, seed=0, **kw)
    a = ds.attrs
    print(json.dumps({
        "rate": a["events"] / a["wall_time_s"], "events": a["events"], "status": a["status"], "final_tau": a["final_tau"],
        "wall_time_s": a["wall_time_s"], "peak_mb": peak_mb(),
    }))


def baseline_worker():
    import granular_gas as gg

    gg.warm_up()
    print(json.dumps({"peak_mb": peak_mb()}))


def sub(args, env=None):
    out = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.stderr.write(out.stderr)
        raise SystemExit(f"{args} failed")
    sys.stderr.write(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def compile_and_load():
    """Seconds to compile every kernel with an empty cache, and to load them from it."""
    code = {
        "engine": "import granular_gas as g; g.warm_up()",
        "tree": f"import sys; sys.path.insert(0, {HERE!r}); import tree; tree.warm_up()",
    }
    res = {}
    for name, body in code.items():
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            env.pop("GRANULAR_GAS_NUMBA_CACHE", None)
            prog = f"import time; t = time.perf_counter(); {body}; print(time.perf_counter() - t)"
            times = []
            for _ in range(2):  # empty cache, then the cache the first wrote
                out = subprocess.run([sys.executable, "-c", prog], env=env, capture_output=True, text=True, check=True)
                times.append(float(out.stdout.strip().splitlines()[-1]))
            files = sum(len(f) for _, _, f in os.walk(cache))
            res[name] = {"compile_s": times[0], "load_s": times[1], "cache_files": files}
    return res


def fmt_range(xs):
    return f"{statistics.median(xs):.2f} [{min(xs):.2f}-{max(xs):.2f}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="n = 10^4 only, 3 pairs, no n = 10^7 run")
    ap.add_argument("--reps", type=int, default=5, help="engine/tree pairs per n")
    ap.add_argument("--big-events", type=int, default=0, help="n = 10^7: this many events instead of tau 20")
    ap.add_argument("--no-big", action="store_true", help="skip the n = 10^7 run")
    ap.add_argument("--json", help="also write the results to this file")
    ap.add_argument("--worker", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--memory", nargs=2, help=argparse.SUPPRESS)
    ap.add_argument("--big", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--baseline", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(args.worker, args.reps)
    if args.memory:
        n, alpha, tau = case(int(args.memory[1]))
        return memory_worker(args.memory[0], n, alpha, min(int(n * tau / 2), MEMORY_EVENTS))
    if args.big:
        return big_worker(args.big_events)
    if args.baseline:
        return baseline_worker()

    cases = CASES[:1] if args.quick else CASES
    reps = 3 if args.quick else args.reps
    load = os.getloadavg()
    print(f"machine: {os.cpu_count()} cores, load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f} at start (shared: "
          f"absolute rates are noisy, the ratios within one process are what counts); python {sys.version.split()[0]}")
    cl = compile_and_load()
    rows = []
    for n, alpha, tau in cases:
        r = sub(["--worker", str(n), "--reps", str(reps)])
        r["mem"] = {w: sub(["--memory", w, str(n)]) for w in ("engine", "tree")}
        rows.append(r)
    big = base = None
    if not (args.quick or args.no_big):
        base = sub(["--baseline"])
        big = sub(["--big", "--big-events", str(args.big_events)])

    print()
    for name in ("engine", "tree"):
        c = cl[name]
        print(f"{name}: compile (empty cache) {c['compile_s']:.1f} s, load from cache {c['load_s']:.2f} s ({c['cache_files']} cache files)")
    print()
    print("| n | alpha | tau | events per run | engine (M events/s) | tree (M events/s) | engine / tree, median [min-max] | target | "
          "engine peak (MB, B/grain) | tree peak (MB, B/grain) |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        n = r["n"]
        mem = []
        for w in ("engine", "tree"):
            m = r["mem"][w]
            d = max(m["peak_mb"] - m["before_mb"], 0.0)
            mem.append(f"{d:.0f} ({d * 2**20 / n:.0f})")
        print(
            f"| {n:.0e} | {r['alpha']} | {r['tau']:.0f} | {r['events']:.1e} | {statistics.median(r['engine_rates']) / 1e6:.2f} | "
            f"{statistics.median(r['tree_rates']) / 1e6:.2f} | {fmt_range(r['ratios'])} | {TARGETS[n]:.1f} | {mem[0]} | {mem[1]} |"
        )
    verdict = [f"n = {r['n']:.0e}: {statistics.median(r['ratios']):.2f} "
               f"{'>=' if statistics.median(r['ratios']) >= TARGETS[r['n']] else '<'} {TARGETS[r['n']]}" for r in rows]
    print("targets (median engine / tree): " + "; ".join(verdict))
    print()
    for r in rows:
        e, t = r["engine"], r["tree"]
        print(f"n={r['n']:.0e} first pair: engine {e['status']}, tau {e['final_tau']:.2f}, ln T {e['final_ln_T']:.2f}, "
              f"zero-time collisions {e['zero_time']}; tree tau {t['final_tau']:.2f}, ln T {t['final_ln_T']:.2f}, build {t['setup_s']:.2f} s")
    if big is not None:
        per = (big["peak_mb"] - base["peak_mb"]) * 2**20 / BIG_N
        print()
        print(f"n=1e7 engine (alpha {BIG_ALPHA}, {'tau 20' if not args.big_events else f'{args.big_events:.1e} events'}): "
              f"{big['rate'] / 1e6:.2f} M events/s over {big['events']:.2e} events ({big['wall_time_s']:.1f} s, {big['status']}, "
              f"tau {big['final_tau']:.2f}); peak RSS {big['peak_mb']:.0f} MB - baseline {base['peak_mb']:.0f} MB = {per:.0f} B/grain (target <= 64)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"compile": cl, "rows": rows, "big": big, "baseline": base}, fh, indent=1)


if __name__ == "__main__":
    main()
