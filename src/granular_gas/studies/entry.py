"""The one entry point of the workflow's rules: ``run_rule(input, output, params, log)``.

A rule names its step (``params.step``) and, for a study step, its study
(``params.study``); everything else it passes is the step's own arguments.
Outputs are written under a temporary name and renamed.

Rules call this from a ``run:`` block, and the workflow's profile runs those
in threads of Snakemake's own process (``use-threads``): a job then costs a
function call instead of a new interpreter that imports numba, xarray and
matplotlib and loads the kernels again (about a second of CPU per job, which
was most of the quick preset's time).  Threads share one process, so:

* the kernels release the GIL (``nogil``), so simulations run in parallel;
* HDF5 (netCDF) and matplotlib are not thread-safe: every step that reads or
  writes netCDF or draws runs under one lock (``SERIAL``); an engine step
  holds it only around its file writes, never while its kernels run;
* each job's log lines go to its own log file (a handler per thread);
* CPU times are per thread (``time.thread_time``).

On a cluster each job runs in a process of its own, as before.
"""

from __future__ import annotations

import json
import logging
import shutil
import signal
import threading
import time
from contextlib import contextmanager

from . import STUDIES, gallery, module
from .tables import read_csv, read_json, write_csv, write_json, write_text

log = logging.getLogger("granular_gas")


# held by every step that touches netCDF files or matplotlib (see the module docstring)
SERIAL = threading.RLock()


def run_jobs_in_threads(workflow):
    """Make the Snakemake ``workflow`` (a Snakefile's ``workflow`` object) run its
    ``run:`` jobs in threads of its own process; returns whether it could.

    The workflow's profile says ``force-use-threads`` for the command a user
    types, and Snakemake passes ``--force-use-threads`` to the process of a
    single cluster job, but not to the process that runs a cluster *group*
    job (the profile's 20 simulations per SLURM job), which reads no profile
    either: without this it starts a Snakemake per member.  Snakemake (9.x)
    offers no public setting for that process, so this sets its execution
    settings' ``use_threads`` (a field of ``snakemake.settings.types.ExecutionSettings``;
    tests/test_plan.py checks the field is still there).  Where it is not,
    jobs run in processes: correct, only slower.
    """
    settings = getattr(workflow, "execution_settings", None)
    if settings is None or not hasattr(settings, "use_threads"):
        return False
    settings.use_threads = True
    return True


def install_stop_on_interrupt():
    """Make Ctrl-C (SIGINT) also stop the jobs running in this process's threads.

    Snakemake stops scheduling on KeyboardInterrupt but waits for running
    threads; a thread cannot be interrupted, so its runs are asked to stop at
    their next chunk (``driver.INTERRUPT``, ~0.1 s).  Only in the main thread,
    and only over Python's default handler.
    """
    from ..driver import INTERRUPT

    if threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return

    def interrupt(signum, frame):
        INTERRUPT.set()
        signal.default_int_handler(signum, frame)

    signal.signal(signal.SIGINT, interrupt)


def install_stop_on_terminate():
    """Make SIGTERM (schedulers, ``timeout``, ``kill``) stop the running jobs as Ctrl-C does.

    Snakemake's scheduler installs its own SIGTERM handler when it starts,
    which waits for every running job (hours for a long run) and then
    reports failure: call this after it (the workflow's ``onstart``).  The
    runs are asked to stop at their next chunk, then Snakemake's handler
    runs.  Only in the main thread.
    """
    from ..driver import INTERRUPT

    if threading.current_thread() is not threading.main_thread():
        return
    previous = signal.getsignal(signal.SIGTERM)

    def terminate(signum, frame):
        INTERRUPT.set()
        if callable(previous):
            previous(signum, frame)
        elif previous == signal.SIG_DFL:
            signal.signal(signum, signal.SIG_DFL)
            signal.raise_signal(signum)

    signal.signal(signal.SIGTERM, terminate)


@contextmanager
def _job_log(path):
    """This thread's log lines (of this package) to the rule's log file."""
    handler = logging.FileHandler(path)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    thread = threading.get_ident()
    handler.addFilter(lambda record: record.thread == thread)
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    cpu, wall = time.thread_time(), time.perf_counter()
    try:
        yield
        # this thread's CPU only: the other jobs' threads share the process
        log.info("done in %.3f CPU-s, %.3f s wall", time.thread_time() - cpu, time.perf_counter() - wall)
    except BaseException:
        log.exception("failed")
        raise
    finally:
        log.removeHandler(handler)
        handler.close()


def _files(value):
    """A rule input as a list of paths (Snakemake gives a str or a list)."""
    return [value] if isinstance(value, str) else list(value)


def _named(namedlist):
    return {key: namedlist[key] for key in namedlist.keys()}


def figure_outputs(outputs):
    """{"fig2_png": p, "fig2_pdf": q} -> {"fig2": [p, q]}."""
    grouped = {}
    for key, path in outputs.items():
        grouped.setdefault(key.rsplit("_", 1)[0], []).append(path)
    return grouped


# -- steps ---------------------------------------------------------------------
def warm_up(smk):
    """Compile every kernel once (or load it from the cache) and leave a flag."""
    import granular_gas as gg
    from ..impl.jit import CACHE
    from ..workflow import engine_digest

    t = time.perf_counter()
    gg.warm_up()
    log.info("kernels ready in %.2f s (numba cache: %s)", time.perf_counter() - t, CACHE)
    write_text(smk.output.flag, f"granular-gas {gg.__version__} engine {engine_digest()}\n")


def simulate(smk):
    """One run of :func:`granular_gas.simulate`, written to its netCDF file."""
    import granular_gas as gg

    params = dict(smk.params.run)
    log.info("parameters: %s", json.dumps(params, sort_keys=True))
    ds = gg.simulate(**params)  # no lock: the kernels run in parallel
    a = ds.attrs
    log.info("status %s (%s); tau %.6g, collisions %d, %.3g collisions/s", a["status"], a["status_message"], a["final_tau"], a["collisions"], a["collisions_per_second"])
    if a["collapse_detected"]:
        log.info("collapse at tau %.6g (t %.6g): grains %d..%d", a["collapse_tau"], a["collapse_t"], a["collapse_first_grain"], a["collapse_last_grain"])
    with SERIAL:
        gg.write_netcdf(ds, smk.output.nc)


def series(smk):
    """Ensemble statistics over the seeds of one (n, alpha)."""
    from ..analysis.ensemble import temperature_series
    from ..output import write_netcdf

    ds = temperature_series(_files(smk.input))
    log.info("%d seeds, %d collapsed", ds.sizes["seed"], int(ds["collapsed"].sum()))
    write_netcdf(ds, smk.output[0])


def stiff_group(smk):
    from . import stiff

    write_csv(stiff.run_group(smk.params.cases), smk.output[0])


def late_sticky(smk):
    from . import late

    write_csv(late.run_sticky(**smk.params.options), smk.output[0])


def compute(smk):
    mod = module(smk.params.study)
    inputs = {key: _files(value) for key, value in _named(smk.input).items()}
    data = mod.load(inputs, **smk.params.get("load", {}))
    tables = mod.compute(data, **smk.params.get("options", {}))
    for name, path in _named(smk.output).items():
        write_csv(tables[name], path)


def plot(smk):
    mod = module(smk.params.study)
    tables = {key: read_csv(path) for key, path in _named(smk.input).items()}
    mod.plot(tables, figure_outputs(_named(smk.output)), smk.params.get("style", {}))


def summarise(smk):
    mod = module(smk.params.study)
    tables = {key: read_csv(path) for key, path in _named(smk.input).items()}
    write_json(mod.summarise(tables), smk.output[0])


def merge(smk):
    """summary.json: every study's summary under its name."""
    write_json({name: read_json(path) for name, path in _summaries(smk.input)}, smk.output[0])


def render(smk):
    """The README's table of headline numbers and the full results page, from the studies' summaries."""
    from ..report import readme_block, results_page

    summaries = {name: read_json(path) for name, path in _summaries(smk.input)}
    write_text(smk.output.block, readme_block(summaries) + "\n")
    write_text(smk.output.page, results_page(summaries))


def timings(smk):
    """Engine CPU and wall seconds of the simulations, from each run's own clocks (machine-dependent: not published)."""
    from ..output import open_run

    cpu = wall = 0.0
    paths = _files(smk.input)
    for path in paths:
        attrs = open_run(path).attrs
        cpu += float(attrs["cpu_time_s"])
        wall += float(attrs["wall_time_s"])
    write_json({"simulate_engine_cpu_seconds": cpu, "simulate_engine_wall_seconds": wall, "simulate_jobs": len(paths)}, smk.output[0])


def publish(smk):
    """Copy the PNGs into the committed gallery, splice the block and the gallery table into the README and write the results page.

    The gallery is no output of the rule (Snakemake would delete it when the
    job fails): every file is prepared first, under a temporary name, and
    renamed only when all of them are complete, so a failure changes nothing.
    """
    import contextlib
    import os

    from ..atomic import atomic_path
    from ..report import GALLERY_BEGIN, GALLERY_END, gallery_block, splice

    with open(smk.input.block) as fh:
        block = fh.read().rstrip("\n")
    with open(smk.params.readme) as fh:
        text = splice(fh.read(), block)  # before any file is touched: fails on a README without its markers
    text = splice(text, gallery_block(gallery()), GALLERY_BEGIN, GALLERY_END)
    os.makedirs(smk.params.gallery, exist_ok=True)
    with contextlib.ExitStack() as stack:
        for src in _files(smk.input.figures):
            tmp = stack.enter_context(atomic_path(os.path.join(smk.params.gallery, os.path.basename(src))))
            shutil.copyfile(src, tmp)
        tmp = stack.enter_context(atomic_path(smk.params.readme))
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
        tmp = stack.enter_context(atomic_path(smk.params.results))
        shutil.copyfile(smk.input.page, tmp)
    write_text(smk.output.flag, "published\n")


def _summaries(inputs):
    """(study, path) of the summary inputs, in README order."""
    paths = {p.rsplit("/", 1)[-1].removesuffix(".json"): p for p in _files(inputs)}
    return [(name, paths[name]) for name in STUDIES if name in paths]


STEPS = {f.__name__: f for f in (warm_up, simulate, series, stiff_group, late_sticky, compute, plot, summarise, merge, render, timings, publish)}


def _serial(smk):
    """Whether the step must hold SERIAL throughout (see the module docstring).

    Engine steps are the rules that carry the engine digest (``params.engine``,
    which also reruns them when the engine changes): they run kernels, touch
    neither netCDF nor matplotlib except ``simulate``'s write, which locks itself.
    """
    return "engine" not in smk.params.keys()


def run(smk):
    """Run the step a rule names (``params.step``), logging to the rule's log."""
    with _job_log(smk.log[0]):
        if _serial(smk):
            with SERIAL:
                STEPS[smk.params.step](smk)
        else:
            STEPS[smk.params.step](smk)


class _Job:
    """What a ``run:`` block has, under the names a ``script:`` gets (``snakemake.input`` ...)."""

    def __init__(self, input, output, params, log):
        self.input, self.output, self.params, self.log = input, output, params, log


def run_rule(input, output, params, log):
    """The call of every rule's ``run:`` block: ``run_rule(input, output, params, log)``."""
    run(_Job(input, output, params, log))
