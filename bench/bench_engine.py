"""Benchmark: the engine against a strong tournament tree and against its own floor.

    python bench/bench_engine.py              # n = 10^3 ... 10^6 and the clustered case, 5 rounds each
    python bench/bench_engine.py --quick      # n = 10^3, 10^4 and the clustered case, 3 rounds, fewer events (about 2 min)
    python bench/bench_engine.py --all        # also bench_tree.py (memory, n = 10^7) and the references below
    python bench/bench_engine.py --json R1.json; python bench/bench_engine.py --json R2.json
    python bench/bench_engine.py --readme R1.json R2.json   # the README's speed block from those records

Per n (a fresh process each): the engine (``granular_gas.simulate``), the
tuned tournament tree (``bench/tree.py``) and the floor (``bench/floor.py``:
the engine's own event sequence of the same run, recorded by a copy of its
kernel and checked to make the same run, replayed with the engine's
per-event arithmetic and record traffic but no queue) run alternately, the
order rotated every round, from the same initial state for the same number
of events.  Rates are events over each one's event loop.  Printed per n, as
medians of the per-round ratios: engine / tree (rates), engine / floor
(time per event) and the queue's share of an engine event, 1 - floor /
engine.  The clustered case is the late scene's (a ring, alpha 0.9, the
velocity cutoff delta = 1e-2) at n = 10^5 from a state already clustered
(its run to tau 100); the tree has no ring, so there it is engine and floor.

Then a small call's cost (``simulate(n=100, length=100, tau_end=1)``, median
of 200 warm calls in a fresh process) and the kernels' compile time from an
empty cache (a fresh process with ``NUMBA_CACHE_DIR`` a new temporary
folder) and their load time from that cache (a second process).

The machine is shared and noisy: the ratios within one process are what
counts, and the load average is printed with them.

``--all`` adds ``bench/bench_tree.py`` (its memory and n = 10^7 figures) and
the old references: the paper's literal algorithm (numpy, O(n) per event)
and a pure-Python heapq engine (bench/reference.py), for a bounded number of
events, against the engine on the paper's case (alpha = 0.9, to tau = 20).
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

ALPHA = 0.9
TAU = 20.0


def initial(n, seed):
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(0, float(n), n)), rng.uniform(-1, 1, n)

# (name, n, alpha, tau): walls, L = n, uniform start (seed 0), n * tau / 2
# events from it; --quick runs a tenth of the events (at least 2e5)
SPEED_CASES = [("1e3", 10**3, 0.99, 400.0), ("1e4", 10**4, 0.99, 400.0), ("1e5", 10**5, 0.99, 40.0), ("1e6", 10**6, 0.9, 20.0)]
# the late scene's ring: first run to CLUSTER_PRE_TAU, then the measured events from that state
CLUSTER = {"n": 10**5, "alpha": 0.9, "delta": 1e-2}
CLUSTER_PRE_TAU = 100.0
CLUSTER_EVENTS = 4 * 10**6
TREE_TARGET = {10**3: 1.0, 10**4: 2.0, 10**5: 2.0, 10**6: 2.0}  # engine / tree, issue 25
FLOOR_TARGET = {10**4: 1.5}  # engine / floor
CLUSTER_FLOOR_TARGET = 1.5  # engine / floor on the clustered case
SMALL_TARGET_MS = 2.0


def _same_run(a, b):
    keys = ("collisions", "wall_hits", "final_t", "final_ln_T", "zero_time_collisions", "cutoff_elastic_collisions")
    return all(a.attrs[k] == b.attrs[k] for k in keys)


def speed_worker(name, rounds, quick):
    """Engine, tree and floor alternately on one case, in this process: print a JSON line."""
    import floor
    import tree

    import granular_gas as gg
    from granular_gas.params import RunParameters

    gg.warm_up()
    tree.warm_up()
    floor.warm_up()
    load = os.getloadavg()
    if name == "clustered":
        n = CLUSTER["n"]
        common = dict(length=float(n), alpha=CLUSTER["alpha"], boundary="periodic", regularization="cutoff", delta=CLUSTER["delta"])
        pre = gg.simulate(n=n, seed=0, tau_end=CLUSTER_PRE_TAU, final_state=True, **common)
        x, v = pre.x_final.values, pre.v_final.values
        order = np.argsort(x, kind="stable")  # folded into [0, L): sorted, as x0 must be
        x, v = x[order], v[order]
        events = CLUSTER_EVENTS // (4 if quick else 1)
        kw = dict(x0=x, v0=v, max_events=events, **common)
        alpha = CLUSTER["alpha"]
        with_tree = False
    else:
        _, n, alpha, tau = next(c for c in SPEED_CASES if c[0] == name)
        events = int(n * tau / 2)
        if quick:
            events = max(events // 10, 200_000)
        x, v = initial(n, 0)
        kw = dict(x0=x, v0=v, length=float(n), alpha=alpha, max_events=events)
        with_tree = True
    # the engine's own event sequence, from a recording copy of its kernel that must make the same run
    recorded, trace = floor.record(**kw)
    plain = gg.simulate(**kw)
    if not _same_run(recorded, plain) or len(trace) != events:
        raise SystemExit(f"{name}: the recording kernel's run differs from the engine's (or ended early)")
    arrays = floor.initial_arrays(RunParameters(**kw))
    which = ["engine", "floor"] + (["tree"] if with_tree else [])
    rates = {w: [] for w in which}
    floor_out = tree_out = None
    # short runs are repeated (the same run again) so that a measurement spans 10^6 events or more
    repeat = max(1, -(-10**6 // events))
    for r in range(rounds):
        for w in which[r % len(which):] + which[: r % len(which)]:
            seconds = 0.0
            for _ in range(repeat):
                if w == "engine":
                    seconds += gg.simulate(**kw).attrs["wall_time_s"]
                elif w == "floor":
                    dt, floor_out = floor.replay(arrays, trace)
                    seconds += dt
                else:
                    tree_out = tree.simulate(x, v, float(n), alpha, events)
                    seconds += tree_out["run_s"]
            rates[w].append(repeat * events / seconds)
        print(f"    {name} round {r}: " + ", ".join(f"{w} {rates[w][-1] / 1e6:.2f} M/s" for w in which), file=sys.stderr, flush=True)
    out = {
        "case": name, "n": n, "alpha": alpha, "events": int(plain.attrs["events"]), "repeat": repeat, "status": plain.attrs["status"],
        "final_tau": plain.attrs["final_tau"], "zero_time": int(plain.attrs["zero_time_collisions"]),
        "cutoff_elastic": int(plain.attrs["cutoff_elastic_collisions"]),
        "rates": rates, "load_start": load, "load_end": os.getloadavg(),
        "engine_over_floor": [f / e for e, f in zip(rates["engine"], rates["floor"])],
        "floor_counts": {k: int(val) for k, val in zip(("collisions", "walls", "zero_time", "cutoff", "tight", "out_of_order"), floor_out[:6])},
    }
    if with_tree:
        out["engine_over_tree"] = [e / t for e, t in zip(rates["engine"], rates["tree"])]
        out["tree_events"] = tree_out["events"]
        out["tree_final_tau"] = 2.0 * tree_out["collisions"] / n
    print(json.dumps(out))


def small_worker(calls=200):
    """Median seconds of a small warm call, in this process: print a JSON line."""
    import granular_gas as gg

    gg.warm_up()
    for _ in range(20):
        gg.simulate(n=100, length=100, tau_end=1)
    times = []
    for _ in range(calls):
        t = time.perf_counter()
        gg.simulate(n=100, length=100, tau_end=1)
        times.append(time.perf_counter() - t)
    print(json.dumps({"median_s": statistics.median(times), "min_s": min(times), "calls": calls, "load": os.getloadavg()}))


def compile_and_load():
    """Seconds to import and compile every kernel with an empty cache, then to load them from it."""
    with tempfile.TemporaryDirectory() as cache:
        # NUMBA_CACHE_DIR is numba's first cache locator: both processes use only this folder
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        env.pop("GRANULAR_GAS_NUMBA_CACHE", None)
        code = "import time; t=time.perf_counter(); import granular_gas as g; g.warm_up(); print(time.perf_counter()-t)"
        times = []
        for _ in range(2):
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
            times.append(float(out.stdout.strip().splitlines()[-1]))
        files = sum(len(f) for _, _, f in os.walk(cache))
    return {"compile_s": times[0], "load_s": times[1], "cache_files": files, "load": os.getloadavg()}


def _sub(args):
    out = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True)
    sys.stderr.write(out.stderr)
    if out.returncode != 0:
        raise SystemExit(f"{args} failed")
    return json.loads(out.stdout.strip().splitlines()[-1])


def _med(xs):
    return f"{statistics.median(xs):.2f} [{min(xs):.2f}-{max(xs):.2f}]"


def machine():
    """What the figures were measured on: CPU, cores, Python, commit, date (UTC) and the load at the start."""
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next((line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")), cpu)
    except OSError:
        pass
    root = os.path.dirname(HERE)
    git = ["git", "-C", root]
    commit = subprocess.run([*git, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip() or "unknown"
    if subprocess.run([*git, "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True).stdout.strip():
        commit += " with uncommitted changes"
    return {"cpu": cpu, "cores": os.cpu_count(), "python": sys.version.split()[0], "commit": commit,
            "date": time.strftime("%Y-%m-%d", time.gmtime()), "load": list(os.getloadavg())}


# The README's speed block: generated from recorded runs (their JSON files) by --readme, never edited
README_BEGIN = "<!-- speed:begin (generated by bench/bench_engine.py --readme from the records it names; do not edit) -->"
README_END = "<!-- speed:end -->"


def _mark(ok):
    return "✓" if ok else "✗"


def readme_block(paths, root=None):
    """The README's speed block from the recorded runs ``paths`` (JSON files of ``--json``, relative to ``root``)."""
    root = root or os.path.dirname(HERE)
    runs = []
    for path in paths:
        with open(os.path.join(root, path)) as fh:
            runs.append(json.load(fh))
    first = runs[0]["machine"]
    loads = ", ".join(f"{r['machine']['load'][0]:.1f}" for r in runs)
    lines = [README_BEGIN, "",
             textwrap.fill(f"`python bench/bench_engine.py`, {len(runs)} runs in a row on {first['cpu']} ({first['cores']} "
                           f"cores; load average {loads} at their starts), commit {first['commit']}, {first['date']}. Ratios "
                           "are medians over rounds that alternate the engine, a tuned tournament tree of the same model "
                           "(`bench/tree.py`) and the engine's floor (its own event sequence replayed without a queue, "
                           "`bench/floor.py`) in one process; one value per run:",
                           width=100, break_on_hyphens=False), "",
             "| case | engine / strong tree | target | engine / floor (time) | target | queue's share of an event |",
             "|---|---|---|---|---|---|"]

    def cells(key, case, fmt):
        vals = []
        for r in runs:
            row = next(x for x in r["rows"] if x["case"] == case)
            vals.append(statistics.median(row[key]) if row.get(key) else None)
        if all(v is None for v in vals):
            return vals, "(the tree has no ring)"
        return vals, ", ".join("-" if v is None else fmt(v) for v in vals)

    for case in [c[0] for c in SPEED_CASES] + ["clustered"]:
        if not all(any(x["case"] == case for x in r["rows"]) for r in runs):
            continue
        n = next(x for x in runs[0]["rows"] if x["case"] == case)["n"]
        tree, tree_text = cells("engine_over_tree", case, lambda v: f"{v:.2f}")
        floor, floor_text = cells("engine_over_floor", case, lambda v: f"{v:.2f}")
        share_text = ", ".join(f"{100 * (1 - 1 / v):.0f}%" for v in floor)
        clustered = case == "clustered"
        label = f"n = {n:.0e}, ring with cutoff, clustered" if clustered else f"n = {n:.0e}, walls"
        tree_target = "" if clustered or n not in TREE_TARGET else f"≥ {TREE_TARGET[n]:g} {_mark(all(v is not None and v >= TREE_TARGET[n] for v in tree))}"
        floor_limit = CLUSTER_FLOOR_TARGET if clustered else FLOOR_TARGET.get(n)
        floor_target = "" if floor_limit is None else f"≤ {floor_limit:g} {_mark(all(v <= floor_limit for v in floor))}"
        lines.append(f"| {label} | {tree_text} | {tree_target} | {floor_text} | {floor_target} | {share_text} |")
    small = [1e3 * r["small"]["median_s"] for r in runs]
    lines.append(f"| small call `simulate(n=100, length=100, tau_end=1)`, median | {', '.join(f'{v:.2f} ms' for v in small)} | "
                 f"≤ {SMALL_TARGET_MS:g} ms {_mark(all(v <= SMALL_TARGET_MS for v in small))} | | | |")
    comp = ", ".join(f"{r['compile']['compile_s']:.1f} s" for r in runs)
    load = ", ".join(f"{r['compile']['load_s']:.2f} s" for r in runs)
    lines.append(f"| kernels: compile from an empty cache; load from it | {comp}; {load} | | | | |")
    lines += ["", textwrap.fill("Records: " + ", ".join(f"`{p}`" for p in paths) + ". What the columns are: "
                                "[docs/performance.md](docs/performance.md).", width=100, break_on_hyphens=False), "", README_END]
    return "\n".join(lines)


def publish_readme(paths):
    """Splice the speed block of the records ``paths`` into the README (atomically)."""
    from granular_gas import report

    readme = os.path.join(os.path.dirname(HERE), "README.md")
    with open(readme) as fh:
        text = fh.read()
    text = report.splice(text, readme_block(paths), README_BEGIN, README_END)
    with open(readme + ".tmp", "w") as fh:
        fh.write(text)
    os.replace(readme + ".tmp", readme)


def speed_main(args):
    quick = args.quick
    rounds = args.rounds or (3 if quick else 5)
    names = ["1e3", "1e4"] if quick else [c[0] for c in SPEED_CASES]
    names += ["clustered"]
    mach = machine()
    la = mach["load"]
    print(f"machine: {mach['cpu']}, {mach['cores']} cores, load average {la[0]:.1f} {la[1]:.1f} {la[2]:.1f} at start; "
          f"python {mach['python']}; commit {mach['commit']} "
          f"(shared: the ratios within one process count, not the absolute rates)", flush=True)
    rows = []
    for name in names:
        rows.append(_sub(["--speed", name, "--rounds", str(rounds)] + (["--quick"] if quick else [])))
    small = _sub(["--small"])
    comp = compile_and_load()
    print()
    print("| case | events | engine (M/s) | tree (M/s) | floor (M/s) | engine / tree | engine / floor (time) | queue's share of an event | load |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    verdicts = []
    for r in rows:
        n = r["n"]
        rt = r["rates"]
        eot = r.get("engine_over_tree")
        eof = r["engine_over_floor"]
        share = [1.0 - 1.0 / x for x in eof]
        label = f"{n:.0e} (alpha {r['alpha']}{', ring, cutoff, clustered' if r['case'] == 'clustered' else ', walls'})"
        tree_cells = (f"{statistics.median(rt['tree']) / 1e6:.2f}", _med(eot)) if eot else ("-", "-")
        print(f"| {label} | {r['events']:.1e} | {statistics.median(rt['engine']) / 1e6:.2f} | {tree_cells[0]} | "
              f"{statistics.median(rt['floor']) / 1e6:.2f} | {tree_cells[1]} | {_med(eof)} | {100 * statistics.median(share):.0f}% | "
              f"{r['load_start'][0]:.1f}-{r['load_end'][0]:.1f} |")
        if eot and r["case"] != "clustered" and n in TREE_TARGET:
            m = statistics.median(eot)
            verdicts.append(f"engine/tree at {n:.0e} {m:.2f} {'>=' if m >= TREE_TARGET[n] else '<'} {TREE_TARGET[n]}")
        if r["case"] != "clustered" and n in FLOOR_TARGET:
            m = statistics.median(eof)
            verdicts.append(f"engine/floor at {n:.0e} {m:.2f} {'<=' if m <= FLOOR_TARGET[n] else '>'} {FLOOR_TARGET[n]}")
        if r["case"] == "clustered":
            m = statistics.median(eof)
            verdicts.append(f"engine/floor clustered {m:.2f} {'<=' if m <= CLUSTER_FLOOR_TARGET else '>'} {CLUSTER_FLOOR_TARGET}")
    print()
    for r in rows:
        fc = r["floor_counts"]
        print(f"{r['case']}: engine {r['status']} at tau {r['final_tau']:.1f} ({r['zero_time']} zero-time, {r['cutoff_elastic']} cutoff-elastic collisions); "
              f"floor replay: {fc['tight']} tight-pair events (the engine's double-double path, replayed in double), "
              f"{fc['out_of_order']} out of order" + (f"; tree tau {r['tree_final_tau']:.1f}" if "tree_final_tau" in r else ""))
    ms = 1e3 * small["median_s"]
    verdicts.append(f"small call {ms:.2f} ms {'<=' if ms <= SMALL_TARGET_MS else '>'} {SMALL_TARGET_MS} ms")
    print()
    print(f"small call simulate(n=100, length=100, tau_end=1): median {ms:.2f} ms, min {1e3 * small['min_s']:.2f} ms over {small['calls']} warm calls "
          f"(load {small['load'][0]:.1f})")
    print(f"kernels: compile from an empty cache {comp['compile_s']:.1f} s (import and warm_up, fresh process), load from that cache "
          f"{comp['load_s']:.2f} s ({comp['cache_files']} cache files; load {comp['load'][0]:.1f})")
    print("targets: " + "; ".join(verdicts))
    return {"machine": mach, "rows": rows, "small": small, "compile": comp}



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


def references_main(args):
    """bench_tree.py, then the engine against the paper's algorithm and the heapq engine."""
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
    return {"compile_s": comp, "rows": rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="n = 10^3, 10^4 and the clustered case, 3 rounds, a tenth of the events")
    ap.add_argument("--rounds", type=int, default=0, help="rounds per case (default 5, --quick 3)")
    ap.add_argument("--all", action="store_true", help="also bench_tree.py (memory, n = 10^7) and the paper/heapq references")
    ap.add_argument("--reps", type=int, default=7, help="--all: engine runs per n against the references")
    ap.add_argument("--json", help="also write the results to this file")
    ap.add_argument("--no-big", action="store_true", help="--all: bench_tree.py without its n = 10^7 run")
    ap.add_argument("--big-events", type=int, default=0, help="--all: bench_tree.py's n = 10^7 run for this many events")
    ap.add_argument("--readme", nargs="+", metavar="RECORD",
                    help="run nothing: write the README's speed block from these records (--json files, paths relative to the repository)")
    ap.add_argument("--speed", help=argparse.SUPPRESS)
    ap.add_argument("--small", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--worker", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.readme:
        return publish_readme(args.readme)
    if args.speed:
        return speed_worker(args.speed, args.rounds or 3, args.quick)
    if args.small:
        return small_worker()
    if args.worker:
        return worker(args.worker, args.reps)
    res = speed_main(args)
    if args.all:
        print()
        res["references"] = references_main(args)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1)


if __name__ == "__main__":
    main()
