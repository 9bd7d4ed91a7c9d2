"""From the workflow's config to runs: which (n, alpha, seed) an ensemble holds,
the parameters of each run, and where its file lives.

An *ensemble* is a named family of runs sharing everything but (n, alpha,
seed).  Scenes (figures, tables) name the ensemble they read, so two scenes
that need the same runs (figures 2 and 3, say) share the files.  The run
file's path holds exactly the varying values, ``runs/{ensemble}/n~{n}/
alpha~{alpha}/seed~{seed}.nc``, in the style of Snakemake's Paramspace.
"""

from __future__ import annotations

import functools
import hashlib
import math
import pathlib

import numpy as np

# the source files a run's file depends on (for Snakemake's params): the
# kernels, the run layer from parameters to the written file, and the
# slow-collapse judgement recorded in it; each study's steps carry digests of
# their own sources (granular_gas.studies.digest)
ENGINE_FILES = (
    "impl/*.py", "__init__.py", "provenance.py", "checks.py", "params.py", "state.py", "observations.py",
    "driver.py", "result.py", "output.py", "runfile.py", "atomic.py", "simulation.py", "collapse.py",
)


@functools.lru_cache(maxsize=None)
def source_digest(patterns):
    """A hash of the package's source files matching ``patterns``.

    Snakemake reruns a job when its params change, but it cannot see modules
    that a rule's script imports; the rules therefore carry this digest as a
    parameter: a change of the engine reruns the simulations, a change of the
    plotting code only the figures.
    """
    root = pathlib.Path(__file__).parent
    h = hashlib.sha256()
    for pattern in patterns:
        for path in sorted(root.glob(pattern)):
            h.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def engine_digest():
    return source_digest(ENGINE_FILES)


def fmt(value):
    """The canonical text of a wildcard value (``0.9``, ``1000``)."""
    if isinstance(value, (int, np.integer)) or (isinstance(value, float) and value.is_integer() and abs(value) >= 1):
        return str(int(value))
    return repr(float(value))


def seeds_for(ens, n):
    """Seeds of one (n, alpha) point: enough for ``grains_per_point`` grains in all."""
    count = max(int(ens["min_seeds"]), math.ceil(int(ens["grains_per_point"]) / int(n)))
    return list(range(int(ens.get("first_seed", 0)), int(ens.get("first_seed", 0)) + count))


def points(ens):
    """Every (n, alpha) of an ensemble, in config order."""
    return [(int(n), float(a)) for n in ens["n"] for a in ens["alpha"]]


def runs(ens):
    """Every (n, alpha, seed) of an ensemble."""
    return [(n, a, s) for n, a in points(ens) for s in seeds_for(ens, n)]


def tau_end(ens, alpha):
    """End of the runs: a fixed tau, or a number of Haff times 1/(1 - alpha^2);
    None if the runs end at a physical time only (``collision_times``)."""
    if ens.get("tau_end") is not None:
        return float(ens["tau_end"])
    if ens.get("haff_times") is None and ens.get("collision_times") is not None:
        return None
    if alpha == 1.0:
        raise ValueError("haff_times needs alpha < 1; give tau_end for alpha = 1")
    return float(ens["haff_times"]) / (1.0 - alpha * alpha)


def _grid(spec, end, alpha):
    """A tau grid: {points: K}, {step: d}, {log_points: K, first: t1} (0, then K
    points spaced evenly in log tau from t1 to tau_end), {haff: [h...]}
    (tau = h / (1 - alpha^2)), or a list."""
    if spec is None:
        return []
    if isinstance(spec, dict) and end is None and ("points" in spec or "log_points" in spec or "step" in spec):
        raise ValueError("a grid of points up to tau_end needs tau_end (give it as a cap with collision_times)")
    if isinstance(spec, dict):
        if "points" in spec:
            return np.linspace(0.0, end, int(spec["points"])).tolist()
        if "log_points" in spec:
            return [0.0] + np.geomspace(float(spec["first"]), end, int(spec["log_points"])).tolist()
        if "haff" in spec:
            return [float(h) / (1.0 - alpha * alpha) for h in spec["haff"]]
        step = float(spec["step"])
        return np.arange(0.0, end + 0.5 * step, step).tolist()
    return [float(t) for t in spec]  # beyond tau_end: RunParameters says so


def stream_seed(stream, n, alpha, seed):
    """The random seed of run ``seed`` of the point (n, alpha) of a seed stream.

    Every (stream, n, alpha, seed index) has its own stream of random numbers
    (numpy's SeedSequence, with entropy from a hash of the run's key), so the
    points of one fit are independent, yet every run is reproducible.
    Ensembles derived from a scene (its regularisation variants) share its
    stream: their runs start from the same states, and comparisons are paired.
    """
    key = f"{stream}/n~{fmt(n)}/alpha~{fmt(alpha)}/seed~{int(seed)}".encode()
    entropy = int.from_bytes(hashlib.sha256(key).digest()[:16], "little")
    return int(np.random.SeedSequence(entropy).generate_state(1, np.uint64)[0] >> np.uint64(1))


def omega0(ens, n):
    """The initial collision frequency (n/L) <|v_i - v_j|> of an ensemble's runs
    (v_max = 1): 2/3 for the uniform start, 2/sqrt(3 pi) for the Gaussian.  The
    same as :func:`granular_gas.analysis.physics.initial_collision_frequency`
    (a test says so), not imported from there so that the studies importing
    this module do not depend on the analysis code."""
    g = 2.0 / 3.0 if ens["init"] == "uniform" else 2.0 / math.sqrt(3.0 * math.pi)
    return g / float(ens["length_per_grain"])


def t_end(ens, n):
    """The physical end time ``collision_times / omega0``, or None."""
    if ens.get("collision_times") is None:
        return None
    return float(ens["collision_times"]) / omega0(ens, n)


def run_parameters(ens, n, alpha, seed):
    """Keyword arguments of :func:`granular_gas.simulate` for run ``seed`` (an index) of ``ens``.

    ``ens["seed_stream"]`` names the ensemble's stream of seeds (see :func:`stream_seed`).
    """
    n = int(n)
    alpha = float(alpha)
    end = tau_end(ens, alpha)
    rec = ens.get("record", {}) or {}
    kw = dict(
        n=n,
        length=float(ens["length_per_grain"]) * n,
        alpha=alpha,
        boundary=ens["boundary"],
        init=ens["init"],
        seed=stream_seed(ens["seed_stream"], n, alpha, seed),
        tau_end=end,
        regularization=ens.get("regularization", "none"),
        on_collapse=ens.get("on_collapse", "stop"),
        record_tau=_grid(rec.get("temperature"), end, alpha),
        snapshot_tau=_grid(rec.get("snapshot"), end, alpha),
        histogram_tau=_grid(rec.get("histogram"), end, alpha),
        moments_tau=_grid(rec.get("moments"), end, alpha),
    )
    if ens.get("collision_times") is not None:
        kw["t_end"] = t_end(ens, n)
    if ens.get("final_state"):
        kw["final_state"] = True
    if ens.get("wall_alpha") is not None:
        kw["wall_alpha"] = float(ens["wall_alpha"])
    if kw["regularization"] == "tc":
        kw["t_c"] = float(ens["t_c"])
    elif kw["regularization"] == "cutoff":
        kw["delta"] = float(ens["delta"])
    if "histogram_bins" in rec:
        kw["histogram_bins"] = int(rec["histogram_bins"])
    if "histogram_range" in rec:
        kw["histogram_range"] = float(rec["histogram_range"])
    if ens.get("max_events") is not None:
        kw["max_events"] = int(ens["max_events"])
    return kw


# The one definition of the paths of runs and of (n, alpha) points; they are
# also the rules' wildcard patterns.
RUN_KEY = "{ensemble}/n~{n}/alpha~{alpha}/seed~{seed}"
POINT_KEY = "{ensemble}/n~{n}/alpha~{alpha}"


def run_key(ensemble, n, alpha, seed):
    """The part of a run's path that names it: ``haff/n~1000/alpha~0.9/seed~3``."""
    return RUN_KEY.format(ensemble=ensemble, n=fmt(n), alpha=fmt(alpha), seed=int(seed))


def parse_run_path(path):
    """(ensemble, n, alpha, seed) from any path ending in a run key (a run or its log)."""
    parts = pathlib.PurePath(path).parts
    seed = parts[-1].split("~", 1)[1].split(".", 1)[0]
    return parts[-4], int(parts[-3].split("~", 1)[1]), float(parts[-2].split("~", 1)[1]), int(seed)


def run_path(outdir, ensemble, n, alpha, seed):
    return f"{outdir}/runs/{run_key(ensemble, n, alpha, seed)}.nc"


def run_log_path(outdir, ensemble=None, n=None, alpha=None, seed=None):
    """The log of a run's job (the rule's pattern when no run is named)."""
    key = RUN_KEY if ensemble is None else run_key(ensemble, n, alpha, seed)
    return f"{outdir}/logs/simulate/{key}.log"


def series_path(outdir, ensemble, n, alpha):
    return f"{outdir}/series/{POINT_KEY.format(ensemble=ensemble, n=fmt(n), alpha=fmt(alpha))}.nc"


# folders of the project that hold its sources, never outputs (refused as an
# outdir also where git cannot say which files are tracked)
SOURCE_DIRS = (".git", ".ci", "bench", "docs", "profiles", "src", "tests", "workflow")


def outdir_problem(outdir, root="."):
    """Why ``outdir`` would put the project's own files at risk, or None.

    Snakemake deletes a failed job's outputs, and every output lies under
    ``outdir``: it must hold no tracked file (``.gitkeep`` aside) and be no
    source folder, nor the project itself or one of its parents.
    """
    import os
    import subprocess

    root = os.path.realpath(root)
    target = os.path.realpath(os.path.join(root, outdir))  # a symbolic link can lead into the project
    rel = os.path.relpath(target, root)
    if rel == os.curdir or rel.split(os.sep)[0] == os.pardir and os.path.commonpath([root, target]) == target:
        return f"outdir {outdir!r} is the project folder or one of its parents, which hold its tracked files"
    if rel.split(os.sep)[0] == os.pardir:
        return None  # outside the project
    if rel.split(os.sep)[0] in SOURCE_DIRS:
        return f"outdir {outdir!r} lies in the project's source folder {rel.split(os.sep)[0]!r} (tracked files)"
    try:
        listed = subprocess.run(["git", "ls-files", "-z", "--", rel], cwd=root, capture_output=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None  # no git: the source folders above are the check
    tracked = [p for p in listed.stdout.decode(errors="replace").split("\0") if p and os.path.basename(p) != ".gitkeep"]
    if listed.returncode == 0 and tracked:
        shown = ", ".join(tracked[:3]) + (f" and {len(tracked) - 3} more" if len(tracked) > 3 else "")
        return f"outdir {outdir!r} holds tracked files of the project ({shown})"
    return None
