# Every helper and input function of the rules; the config's checks and
# expansion are granular_gas.config (unit-tested), the studies' files
# granular_gas.studies (TABLES, FIGURES).
import os
import sys

import granular_gas.config as gc
import granular_gas.studies as gs
import granular_gas.workflow as gw
from granular_gas.studies.entry import install_stop_on_interrupt, run_rule as run_step
from snakemake.exceptions import WorkflowError

# config becomes its checked, expanded form: schema defaults filled in, seed
# streams named, the ensembles derived from a scene added
try:
    config.update(gc.expand(config))
except gc.ConfigError as err:
    raise WorkflowError(str(err)) from None

# Jobs run in threads of this process (see profiles/default/config.yaml and
# granular_gas/studies/entry.py).  The profile sets that for the command a user
# types; Snakemake does not pass it to the process that runs a cluster group
# job, which would otherwise start a Snakemake per member: say it here too.
try:
    workflow.execution_settings.use_threads = True
except AttributeError:  # another Snakemake's internals: jobs run in processes, correct but slower
    pass
install_stop_on_interrupt()

OUT = config["outdir"]
ENGINE = gw.engine_digest()
STYLE = config["figures"].get("style", {})


def ensemble(name):
    return config["ensembles"][name]


REG_VARIANTS = gc.regularization_variants(config)
LATE_VARIANTS = gc.late_variants(config)
BEYOND = config.get("beyond", {})


def _warn_deleted_runs():
    missing = gc.deleted_runs(config)
    if missing:
        shown = " ".join(f"'{m}'" for m in missing[:20]) + (" ..." if len(missing) > 20 else "")
        print(
            f"granular-gas: {len(missing)} run file(s) were built before but are missing now (deleted?): {shown}\n"
            "granular-gas: Snakemake rebuilds them only when something that reads them must rerun; to rebuild "
            f"them now: snakemake --cores all {shown}",
            file=sys.stderr,
        )
    return missing


DELETED_RUNS = _warn_deleted_runs()


wildcard_constraints:
    n=r"\d+",
    alpha=r"[0-9.e+-]+",
    seed=r"\d+",
    ensemble=gc.name_pattern(),
    study="|".join(gs.STUDIES),


def run_params(wildcards):
    return gw.run_parameters(ensemble(wildcards.ensemble), int(wildcards.n), float(wildcards.alpha), int(wildcards.seed))


def seed_runs(wildcards):
    ens = ensemble(wildcards.ensemble)
    n, alpha = int(wildcards.n), float(wildcards.alpha)
    return [gw.run_path(OUT, wildcards.ensemble, n, alpha, s) for s in gw.seeds_for(ens, n)]


def ensemble_series(name, n=None):
    ens = ensemble(name)
    return [gw.series_path(OUT, name, pn, pa) for pn, pa in gw.points(ens) if n is None or pn == n]


def ensemble_runs(name):
    return [gw.run_path(OUT, name, n, a, s) for n, a, s in gw.runs(ensemble(name))]


def run_mem_mb(wildcards, attempt):
    return gc.run_memory_mb(run_params(wildcards)) * attempt  # doubled on a retry


def run_runtime(wildcards, attempt):
    return gc.run_minutes(run_params(wildcards)) * attempt


def series_groups(name):
    """Series and per-seed run files of every (n, alpha) of an ensemble."""
    ens = ensemble(name)
    pts = gw.points(ens)
    return [gw.series_path(OUT, name, n, a) for n, a in pts], [
        [gw.run_path(OUT, name, n, a, s) for s in gw.seeds_for(ens, n)] for n, a in pts
    ]


def all_runs():
    return [gw.run_path(OUT, name, n, a, s) for name in config["ensembles"] for n, a, s in gw.runs(ensemble(name))]


def stiff_groups():
    """The stiff cases, one job per boundary and regularisation."""
    from granular_gas.analysis.cases import stiff_cases

    groups = {}
    for case in stiff_cases(config["stiff"]):
        groups.setdefault(f"{case[2]}-{case[3]}", []).append(case)
    return groups


STIFF = stiff_groups() if config.get("stiff") else {}


def stiff_cases_of(wildcards):
    return STIFF[wildcards.group]


def late_groups():
    """[(regularization, value, series paths, per-point run paths)] of the late-time scene."""
    return [(model, value, *series_groups(name)) for model, value, name in LATE_VARIANTS]


def regularization_inputs():
    return {f"{scene}/{model}/{value}": ensemble_runs(name) for scene, model, value, name in REG_VARIANTS}


def regularization_variants():
    """The study's variants with their run files, for the rule's params."""
    return [(scene, model, value, ensemble_runs(name)) for scene, model, value, name in REG_VARIANTS]


# the first table of a study goes into the report with the study's first caption
ACTIVE = [s for s in gs.STUDIES if s in gs.TABLES]


def tables_of(study):
    """{table name: path} of a study's compute outputs."""
    return {name: f"{OUT}/tables/{stem}.csv" for name, stem in gs.TABLES[study].items()}


def table_outputs(study):
    """The compute rule's outputs; the first table appears in the report."""
    out = tables_of(study)
    first = next(iter(out))
    caption = next(iter(gs.FIGURES[study].values()))[1]
    out[first] = report(out[first], caption=f"../report/{caption}", category="Tables")
    return out


def figure_files(study):
    return [f"{OUT}/figures/{stem}.{ext}" for stem, _, _ in gs.FIGURES[study].values() for ext in ("png", "pdf")]


def figure_outputs(study):
    """The plot rule's outputs: key_png (in the report) and key_pdf per figure."""
    out = {}
    for key, (stem, caption, category) in gs.FIGURES[study].items():
        out[f"{key}_png"] = report(f"{OUT}/figures/{stem}.png", caption=f"../report/{caption}", category=category)
        out[f"{key}_pdf"] = f"{OUT}/figures/{stem}.pdf"
    return out


def study_tables(wildcards):
    return tables_of(wildcards.study)


def summarise_digest(wildcards):
    return gs.digest(wildcards.study, "summarise")


RENDER_DIGEST = "".join(gs.digest(s, "render") for s in ACTIVE)
SUMMARIES = [f"{OUT}/summaries/{s}.json" for s in ACTIVE]
GALLERY = [f for s in ACTIVE for f in figure_files(s) if f.endswith(".png")]


def all_targets(wildcards):
    targets = [f for s in ACTIVE for f in figure_files(s)]
    targets += [f"{OUT}/summary.json", f"{OUT}/readme_block.md", f"{OUT}/timings.json"]
    if config.get("publish"):
        targets.append(f"{OUT}/published.flag")
    return targets
