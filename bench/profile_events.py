"""Where the event loop spends its time: a sampling profile of ``engine._events``' machine code.

    python bench/profile_events.py                      # n = 1000, 100 runs of 2e5 events
    python bench/profile_events.py --n 10000 --runs 20 --events 2e6 --top 30

numba's machine code has no symbols a profiler can see, so this script
runs a workload under ``perf record -e cpu-clock`` (a software clock: no
hardware counters needed, which virtual machines often lack) in a child
process that compiles the kernels itself (``GRANULAR_GAS_NUMBA_CACHE=0``:
cached code cannot be located), writes the address and bytes of the
event loop as linked into ``advance``, and then runs ``simulate``.  The
samples that fall into the loop are mapped onto its disassembly
(``objdump``) and printed by region (``--block`` bytes) and by
instruction.  A sample lands on the instruction that waits, usually the
one after a slow load or a division: read a hot spot together with what
comes just before it.  Needs ``perf`` and ``objdump`` on PATH.
"""

import argparse
import collections
import ctypes
import os
import re
import shutil
import subprocess
import sys
import tempfile

CODE_BYTES = 1 << 16  # the loop's code is about 14 KB


def child(n, events, runs, folder):
    import numpy as np

    import granular_gas as gg
    from granular_gas.impl import engine

    gg.warm_up()
    advance = next(iter(engine.advance.overloads.values()))
    loop = next(iter(engine._events.overloads.values()), None)
    if loop is None:
        raise SystemExit("engine._events has no compiled version of its own (is it inlined into advance?)")
    address = advance.library.get_pointer_to_function(loop.fndesc.llvm_func_name)
    with open(os.path.join(folder, "events.bin"), "wb") as fh:
        fh.write(ctypes.string_at(address, CODE_BYTES))
    with open(os.path.join(folder, "events.addr"), "w") as fh:
        fh.write(str(address))
    rng = np.random.default_rng(0)
    x, v = np.sort(rng.uniform(0, float(n), n)), rng.uniform(-1, 1, n)
    for _ in range(runs):
        gg.simulate(x0=x, v0=v, length=float(n), alpha=0.99, max_events=events)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--events", type=float, default=2e5, help="events per run (walls, L = n, alpha 0.99, uniform start)")
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--top", type=int, default=20, help="instructions to list")
    ap.add_argument("--block", type=int, default=128, help="bytes per region")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.n, int(args.events), args.runs, args.child)
    for tool in ("perf", "objdump"):
        if shutil.which(tool) is None:
            raise SystemExit(f"profile_events.py needs {tool} on PATH")
    with tempfile.TemporaryDirectory() as folder:
        data = os.path.join(folder, "perf.data")
        env = dict(os.environ, GRANULAR_GAS_NUMBA_CACHE="0")
        cmd = [sys.executable, __file__, "--child", folder, "--n", str(args.n), "--events", str(args.events), "--runs", str(args.runs)]
        subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", "10000", "-o", data, "--", *cmd], env=env, check=True)
        address = int(open(os.path.join(folder, "events.addr")).read())
        ips = subprocess.run(["perf", "script", "-i", data, "-F", "ip"], capture_output=True, text=True, check=True).stdout.split()
        dis = subprocess.run(["objdump", "-D", "-b", "binary", "-m", "i386:x86-64", os.path.join(folder, "events.bin")],
                             capture_output=True, text=True, check=True).stdout
    offsets = [int(ip, 16) - address for ip in ips]
    inside = collections.Counter(o for o in offsets if 0 <= o < CODE_BYTES)
    total = sum(inside.values())
    print(f"n = {args.n}, {args.runs} runs of {int(args.events)} events: {len(offsets)} samples, {total} in the event loop "
          f"(the rest: compiling the kernels, Python, the driver)")
    if not total:
        return
    code = []
    for line in dis.splitlines():
        m = re.match(r"\s+([0-9a-f]+):\t(?:[0-9a-f]{2} )+\s*\t(.*)", line)
        if m:
            code.append((int(m.group(1), 16), m.group(2).strip()))
    regions = collections.Counter()
    for off, count in inside.items():
        regions[off // args.block * args.block] += count
    print(f"\nregions of {args.block} bytes, share of the loop's samples:")
    for start, count in regions.most_common(12):
        print(f"  {start:#7x}  {100 * count / total:5.1f}%")
    print(f"\nthe {args.top} hottest instructions (offset, share, instruction):")
    for off, count in inside.most_common(args.top):
        text = next((t for o, t in code if o == off), "?")
        print(f"  {off:#7x}  {100 * count / total:5.2f}%  {text}")


if __name__ == "__main__":
    main()
