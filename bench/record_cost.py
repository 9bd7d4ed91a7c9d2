"""Run a command and record what it cost, with the machine and its load, in
docs/benchmarks/costs.json (the one home of the costs the README quotes).

    python bench/record_cost.py tests -- python -m pytest
    python bench/record_cost.py default_run --cwd /path/to/fresh/clone -- snakemake --cores 2

Wall time, the CPU time of the command and all its children, the load
average (1 min) before and after, the number of CPUs and their model, the
commit.  A cost quoted without these says little on a shared machine.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import pathlib
import platform
import resource
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
RECORD = ROOT / "docs" / "benchmarks" / "costs.json"


def cpu_model():
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", help="the entry's key in costs.json (e.g. tests, default_run)")
    parser.add_argument("--cwd", default=str(ROOT), help="where the command runs (default: this checkout)")
    argv = sys.argv[1:] if argv is None else list(argv)
    if "--" not in argv or argv.index("--") == len(argv) - 1:
        parser.error("give the command after --")
    cut = argv.index("--")
    args, command = parser.parse_args(argv[:cut]), argv[cut + 1:]
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=args.cwd, capture_output=True, text=True).stdout.strip()
    load_before = os.getloadavg()[0]
    start = time.perf_counter()
    proc = subprocess.run(command, cwd=args.cwd)
    wall = time.perf_counter() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    entry = {
        "command": " ".join(command),
        "returncode": proc.returncode,
        "wall_s": round(wall, 1),
        "cpu_s": round(usage.ru_utime + usage.ru_stime, 1),
        "load_before": round(load_before, 2),
        "load_after": round(os.getloadavg()[0], 2),
        "cpus": os.cpu_count(),
        "cpu_model": cpu_model(),
        "commit": commit,
        "date": datetime.date.today().isoformat(),
    }
    record = json.loads(RECORD.read_text()) if RECORD.exists() else {}
    record[args.name] = entry
    RECORD.write_text(json.dumps(record, indent=2, sort_keys=True) + "\n")
    print(json.dumps(entry, indent=2), file=sys.stderr)
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
