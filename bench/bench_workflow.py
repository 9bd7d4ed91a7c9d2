"""Benchmark: CPU seconds of the whole workflow, from scratch, against a baseline checkout.

    python bench/bench_workflow.py                         # quick preset, this checkout only
    python bench/bench_workflow.py --baseline 36361f6      # and an older commit, interleaved
    python bench/bench_workflow.py --preset full --rounds 1

Each round runs ``snakemake --cores 2`` into a fresh output folder (nothing
reused but numba's on-disk cache, which a warm-up run fills first) and reads
the CPU time of Snakemake and every process it waited for from the kernel's
accounting (``RUSAGE_CHILDREN``, as ``/usr/bin/time`` does).  It also sums the
engine seconds the runs record themselves (``timings.json``), so that the
workflow's own cost (everything but the simulations) shows apart.

A baseline commit is checked out into a temporary worktree and run the same
way, alternating with this checkout (A B A B ...); the ratio is taken per
round.  The machine is shared and noisy: quote the median ratio.
"""

import argparse
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUDGET = {"quick": 60.0, "full": 600.0}  # CPU seconds (issue: the workflow's CPU budgets)


def run_once(checkout, preset, outdir, label):
    """One from-scratch run of the workflow in ``checkout``: (cpu seconds, wall seconds, engine seconds).

    Snakemake's "N of M steps" lines are echoed as they come (a run takes
    minutes, and silence looks like a hang); the rest of its log is dropped."""
    shutil.rmtree(outdir, ignore_errors=True)
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "--config", f"outdir={outdir}", "publish=False"]
    if preset == "quick":
        cmd[5:5] = ["--configfile", "workflow/presets/quick.yaml"]
    env = dict(os.environ, PYTHONPATH=os.path.join(checkout, "src"))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    print(f"{label}: snakemake ({preset} preset) in {checkout} ...", flush=True)
    with subprocess.Popen(cmd, cwd=checkout, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) as proc:
        tail = []
        for line in proc.stderr:
            tail = (tail + [line])[-20:]
            if " steps (" in line:
                print(f"  {label}: {line.strip()}", flush=True)
    if proc.returncode:
        sys.stderr.write("".join(tail))
        raise subprocess.CalledProcessError(proc.returncode, cmd)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(os.path.join(outdir, "timings.json")) as fh:
        timings = json.load(fh)
    engine = timings.get("simulate_engine_cpu_seconds", float("nan"))  # older checkouts: not recorded
    return cpu, wall, engine


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", choices=("quick", "full"), default="quick", help="workflow/presets/quick.yaml or config.yaml (default: quick)")
    ap.add_argument("--baseline", metavar="COMMIT", help="also run this commit, alternating with this checkout")
    ap.add_argument("--rounds", type=int, default=2, help="timed runs of each checkout (default: 2)")
    args = ap.parse_args()

    # a cost is only meaningful with its machine and load: say both first
    print(f"{platform.node()}: {os.cpu_count()} CPUs, {platform.processor() or platform.machine()}, "
          f"load average {', '.join(f'{x:.2f}' for x in os.getloadavg())}", flush=True)
    scratch = tempfile.mkdtemp(prefix="gg-bench-workflow-")
    checkouts = {"this": ROOT}
    try:
        if args.baseline:
            base = os.path.join(scratch, "baseline")
            subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", base, args.baseline], check=True, capture_output=True)
            checkouts["baseline"] = base
        for name, checkout in checkouts.items():  # fill numba's cache (not timed)
            run_once(checkout, "quick", os.path.join(scratch, f"warm-{name}"), f"warm-up {name} (not timed)")
        rows = {name: [] for name in checkouts}
        for r in range(args.rounds):
            for name, checkout in checkouts.items():
                cpu, wall, engine = run_once(checkout, args.preset, os.path.join(scratch, f"{name}-{r}"), f"round {r} {name}")
                rows[name].append((cpu, wall, engine))
                print(f"round {r} {name:8s}: {cpu:8.1f} CPU-s  {wall:7.1f} s wall  {engine:7.1f} s in the engine  "
                      f"{cpu - engine:7.1f} CPU-s besides", flush=True)
        print(f"load average now {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
        print(f"\n{args.preset} preset, median of {args.rounds} (budget {BUDGET[args.preset]:.0f} CPU-s):")
        for name, values in rows.items():
            cpu, wall, engine = (statistics.median(v[i] for v in values) for i in range(3))
            print(f"  {name:8s}: {cpu:8.1f} CPU-s  {wall:7.1f} s wall  {engine:7.1f} s engine  budget ratio {cpu / BUDGET[args.preset]:.2f}")
        if "baseline" in rows:
            ratios = [a[0] / b[0] for a, b in zip(rows["this"], rows["baseline"])]
            print(f"  this / baseline CPU: median {statistics.median(ratios):.3f} (per round: {', '.join(f'{x:.3f}' for x in ratios)})")
    finally:
        if "baseline" in checkouts:
            subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", checkouts["baseline"]], capture_output=True)
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
