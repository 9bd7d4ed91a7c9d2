"""Command line: ``granular-gas simulate ... --out run.nc`` and ``granular-gas show run.nc [--plot lnT.png]``.

Bad parameters, and an output path that cannot be written, are reported
(naming the parameter and its range) before any work and nothing is written;
the exit status is then 2.  Ctrl-C (SIGINT) and SIGTERM stop the command
without writing anything (exit status 130 and 143); during the write they
leave the old file as it was and no temporary file (see
:mod:`granular_gas.atomic`).  A failed write (disk full) exits with status 1.
``show`` exits with status 2 for a missing file, one that is not a run file,
or a plot of a file without temperature records (nothing is printed then).
"""

from __future__ import annotations

import argparse
import math
import signal
import sys

from .atomic import TargetError, check_target
from .checks import MAX_GRID_POINTS
from .params import ParameterError, RunParameters


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C."""


def _terminate(signum, frame):
    raise Terminated


def report(line):
    """Print ``line`` on stderr, ignoring a failing stderr (a full disk, a closed pipe):
    a message is never a reason to lose the run (as ``driver.report``, which imports numba)."""
    try:
        print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def parse_grid(text):
    """A tau grid: ``"0:20:0.5"`` (start:stop:step, stop included) or ``"1,2,5"``."""
    text = text.strip()
    if not text:
        return ()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise argparse.ArgumentTypeError(f"a grid is start:stop:step, got {text!r}")
        try:
            start, stop, step = (float(p) for p in parts)
        except ValueError:
            raise argparse.ArgumentTypeError(f"a grid is start:stop:step of numbers, got {text!r}") from None
        if not all(math.isfinite(v) for v in (start, stop, step)):
            raise argparse.ArgumentTypeError(f"a grid is start:stop:step of finite numbers, got {text!r}")
        if not step > 0:
            raise argparse.ArgumentTypeError(f"the step of a grid must be > 0, got {text!r}")
        count = (stop - start) / step + 1e-9
        if not 0 <= count < MAX_GRID_POINTS:
            raise argparse.ArgumentTypeError(f"a grid must have between 1 and {MAX_GRID_POINTS:,} points (stop >= start), got {text!r}")
        return tuple(float(start + i * step) for i in range(int(count) + 1))
    try:
        values = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"a grid is start:stop:step or a comma-separated list, got {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"a grid's values must be finite, got {text!r}")
    return values


def _simulate_parser(sub):
    p = sub.add_parser(
        "simulate",
        help="run one simulation and write a netCDF file",
        description="Event-driven simulation of the free cooling of a 1D granular gas. "
        "T = <v^2>, tau = 2N/n (collisions per grain).",
    )
    g = p.add_argument_group("model")
    g.add_argument("--n", type=int, help="number of grains (>= 1; required unless --restart gives the state)")
    g.add_argument("--length", type=float, default=1.0, help="line length L (> 0; default 1)")
    g.add_argument("--alpha", type=float, default=0.9, help="grain-grain restitution, in (0, 1] (default 0.9)")
    g.add_argument("--wall-alpha", type=float, help="wall restitution, in (0, 1] (default: alpha)")
    g.add_argument("--boundary", default="walls", choices=("walls", "periodic"), help="reflecting walls or a ring (default walls)")
    g = p.add_argument_group("initial state")
    g.add_argument("--v-max", type=float, default=1.0, help="initial velocity scale (default 1)")
    g.add_argument("--init", default="uniform", choices=("uniform", "gaussian"),
                   help="velocities uniform in [-v_max, v_max] or Gaussian with the same T0 = v_max^2/3 (default uniform)")
    g.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    g.add_argument("--restart", help="start from the final state (x_final, v_final) of this netCDF file (default: a random start)")
    g = p.add_argument_group("stopping")
    g.add_argument("--tau-end", type=float, help="stop at tau = 2N/n (default: none; give this or --t-end)")
    g.add_argument("--t-end", type=float, help="stop at physical time t (default: none)")
    g.add_argument("--max-events", type=int, help="stop after this many events (default: no limit)")
    g.add_argument("--wall-time", type=float, help="stop after this many seconds (default: no limit)")
    g = p.add_argument_group("inelastic collapse")
    g.add_argument("--regularization", default="none", choices=("none", "tc", "cutoff"),
                   help="against inelastic collapse: the TC model (--t-c) or a velocity cutoff (--delta) (default none)")
    g.add_argument("--t-c", type=float, help="TC model: a collision is elastic if either grain collided less than t_c ago (physical time; required with --regularization tc)")
    g.add_argument("--delta", type=float, help="velocity cutoff: relative speed below which collisions are elastic (required with --regularization cutoff)")
    g.add_argument("--on-collapse", default="stop", choices=("stop", "continue"), help="what a detected collapse does to the run (default stop)")
    g = p.add_argument_group("what to record")
    g.add_argument("--record-tau", type=parse_grid, default=(), help="tau grid of the temperature series, e.g. 0:100:0.5 or 0,1,5 (default: none)")
    g.add_argument("--snapshot-tau", type=parse_grid, default=(), help="tau of snapshots (x, v, gaps) (default: none)")
    g.add_argument("--histogram-tau", type=parse_grid, default=(), help="tau of histograms of v/sqrt(T) (default: none)")
    g.add_argument("--histogram-bins", type=int, default=80, help="bins of each histogram (default 80)")
    g.add_argument("--histogram-range", type=float, default=4.0, help="histograms of v/sqrt(T) on [-r, r] (default 4)")
    g.add_argument("--moments-tau", type=parse_grid, default=(), help="tau of <c^2>, <c^4> and the molecular-chaos pair moments (default: none)")
    g.add_argument("--final-state", action="store_true", help="store the final x and v (for --restart)")
    p.add_argument("--out", required=True, help="output netCDF file (written atomically)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p


def _show_parser(sub):
    p = sub.add_parser(
        "show",
        help="print a run file's parameters, status, collapse and metrics",
        description="Print what a run file of 'granular-gas simulate' says about its run: parameters, status, "
        "the engine's and the clock's collapse onsets, and metrics (events, tau reached, T at the end, timings).",
    )
    p.add_argument("file", help="a run file (netCDF, written by granular-gas simulate)")
    p.add_argument("--plot", metavar="OUT.png", help="also draw ln T(tau) of its temperature records into this image (png, pdf, svg, ...)")
    return p


def build_parser():
    parser = argparse.ArgumentParser(prog="granular-gas", description="Free cooling of a one-dimensional granular gas.")
    sub = parser.add_subparsers(dest="command", required=True)
    _simulate_parser(sub)
    _show_parser(sub)
    return parser


def _show(args):
    from . import show

    if args.plot is not None:
        if show.plot_format(args.plot) is None:
            report(f"granular-gas: error: plot must name an image file whose suffix matplotlib writes (.png, .pdf, .svg, ...); got {args.plot!r}")
            return 2
        try:
            check_target(args.plot, "plot")
        except TargetError as err:
            report(f"granular-gas: error: {err}")
            return 2
    try:
        ds, notes = show.load(args.file)
    except show.NotARunFile as err:
        report(f"granular-gas: error: {err}")
        return 2
    if args.plot is not None and not show.has_temperature_records(ds):
        report(f"granular-gas: error: cannot plot ln T(tau): {args.file!r} has no temperature records "
               "(it was simulated without --record-tau); nothing drawn")
        return 2
    for note in notes:
        report(f"granular-gas: note: {note}")
    try:
        print("\n".join(show.summary(ds, args.file)), flush=True)
    except BrokenPipeError:  # `granular-gas show run.nc | head`
        return 0
    if args.plot is not None:
        try:
            show.plot(ds, args.file, args.plot)
        except OSError as err:
            report(f"granular-gas: error: could not write {args.plot!r} ({err}); nothing was written")
            return 1
        report(f"granular-gas: drew ln T(tau) into {args.plot}")
    return 0


def _parameters(args):
    kw = {
        key: getattr(args, key)
        for key in (
            "n", "length", "alpha", "wall_alpha", "boundary", "v_max", "init", "seed", "tau_end", "t_end",
            "max_events", "wall_time", "regularization", "t_c", "delta", "on_collapse", "record_tau",
            "snapshot_tau", "histogram_tau", "histogram_bins", "histogram_range", "moments_tau", "final_state",
        )
    }
    if args.restart:
        from .runfile import open_run

        try:
            ds = open_run(args.restart)
        except (OSError, ValueError) as err:
            # the file may be another program's: say what is wrong, not what to do with it
            why = getattr(err, "reason", None) or getattr(err, "strerror", None) or str(err)
            raise ParameterError(f"restart must name a run file written with --final-state; {args.restart!r} is not one: {why}") from None
        if "x_final" not in ds or "v_final" not in ds:
            raise ParameterError(f"restart must name a file written with --final-state; {args.restart!r} has no x_final/v_final")
        kw["x0"] = ds["x_final"].values
        kw["v0"] = ds["v_final"].values
        kw["n"] = None
    return RunParameters(**kw)


def _simulate(args):
    try:
        params = _parameters(args)
        check_target(args.out, "out", utf8=True)
    except (ParameterError, TargetError) as err:
        report(f"granular-gas: error: {err}")
        return 2
    from .simulation import simulate
    from .runfile import write_netcdf

    ds = simulate(params=params, progress=not args.quiet)
    try:
        write_netcdf(ds, args.out)
    except OSError as err:
        report(f"granular-gas: error: could not write {args.out!r} ({err}); nothing was written, an old file is unchanged")
        return 1
    if not args.quiet:
        report(f"granular-gas: {ds.attrs['status']}: {ds.attrs['status_message']}; wrote {args.out}")
    if ds.attrs["status"] == "collapsed":
        report("granular-gas: hint: to run past it, add --regularization tc --t-c 1e-8 (or --regularization cutoff --delta 1e-4),"
               " or --on-collapse continue")
    return 0


GRID_OPTIONS = ("--record-tau", "--snapshot-tau", "--histogram-tau", "--moments-tau")


def _grid_values_attached(argv):
    """``--record-tau -0.5:1:0.5`` as ``--record-tau=-0.5:1:0.5``: argparse takes a
    value that starts with '-' and is not a plain number for an option, and would
    say "expected one argument" instead of what is wrong with the grid."""
    out = list(argv)
    for i in range(len(out) - 2, -1, -1):
        if out[i] in GRID_OPTIONS and out[i + 1][:1] == "-" and out[i + 1][1:2] in "0123456789.":
            out[i : i + 2] = [f"{out[i]}={out[i + 1]}"]
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(_grid_values_attached(argv))
    if args.command == "show":
        return _show(args)
    if args.command != "simulate":
        return 2
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return _simulate(args)
    except KeyboardInterrupt as err:
        what = "terminated (SIGTERM)" if isinstance(err, Terminated) else "interrupted"
        report(f"granular-gas: {what}; {args.out} not written (an old file is unchanged)")
        return 143 if isinstance(err, Terminated) else 130
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
