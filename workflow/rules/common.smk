# The rules' shared names and input functions.  The config's checks and
# expansion are granular_gas.config, the files each scene reads
# granular_gas.plan, each study's outputs and rule granular_gas.studies
# (TABLES, FIGURES, compute_rule): all unit-tested.
import sys

import granular_gas.config as gc
import granular_gas.plan as gp
import granular_gas.studies as gs
import granular_gas.workflow as gw
from granular_gas.studies.entry import install_stop_on_interrupt, run_jobs_in_threads, run_rule as run_step
from snakemake.exceptions import WorkflowError

# the checked, expanded config every rule reads (schema defaults filled in,
# seed streams named, the ensembles derived from a scene added); Snakemake's
# own `config` stays as the user gave it
try:
    CFG = gc.expand(config)
except gc.ConfigError as err:
    raise WorkflowError(str(err)) from None

run_jobs_in_threads(workflow)
install_stop_on_interrupt()

OUT = CFG["outdir"]
# Snakemake deletes the outputs of a failed job, and every output lies under
# OUT: it must not be where the project keeps its own files
_outdir_problem = gw.outdir_problem(OUT)
if _outdir_problem:
    raise WorkflowError(
        f"config: {_outdir_problem}; the workflow writes its outputs there and Snakemake deletes those of a "
        "failed job: choose a folder of its own (default results, e.g. results/NAME)"
    )
# the report's figure captions, from the study modules' CAPTIONS and this config
CAPTION_FILES = gs.write_captions(CFG, f"{OUT}/report/captions")
ENGINE = gw.engine_digest()
STYLE = CFG["figures"].get("style", {})


def _warn_deleted_runs():
    missing = gc.deleted_runs(CFG)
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
    ens = gp.ensemble(CFG, wildcards.ensemble)
    return gw.run_parameters(ens, int(wildcards.n), float(wildcards.alpha), int(wildcards.seed))


def seed_runs(wildcards):
    return gp.seed_runs(CFG, OUT, wildcards.ensemble, int(wildcards.n), float(wildcards.alpha))


def run_mem_mb(wildcards, attempt):
    return gc.run_memory_mb(run_params(wildcards)) * attempt  # doubled on a retry


def run_runtime(wildcards, attempt):
    return gc.run_minutes(run_params(wildcards)) * attempt


STIFF = gp.stiff_groups(CFG)


def stiff_cases_of(wildcards):
    return STIFF[wildcards.group]


# the first table of a study goes into the report with the study's first caption
ACTIVE = [s for s in gs.STUDIES if s in gs.TABLES]


def tables_of(study):
    """{table name: path} of a study's compute outputs."""
    return {name: gp.table_path(OUT, stem) for name, stem in gs.TABLES[study].items()}


def table_outputs(study):
    """The compute rule's outputs; the first table appears in the report."""
    out = tables_of(study)
    first = next(iter(out))
    caption = next(iter(gs.FIGURES[study].values()))[1]
    out[first] = report(out[first], caption=CAPTION_FILES[caption], category="Tables")
    return out


def figure_files(study):
    return [f"{OUT}/figures/{stem}.{ext}" for stem, _, _ in gs.FIGURES[study].values() for ext in ("png", "pdf")]


def figure_outputs(study):
    """The plot rule's outputs: key_png (in the report) and key_pdf per figure."""
    out = {}
    for key, (stem, caption, category) in gs.FIGURES[study].items():
        out[f"{key}_png"] = report(f"{OUT}/figures/{stem}.png", caption=CAPTION_FILES[caption], category=category)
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
    if CFG.get("publish"):
        targets.append(f"{OUT}/published.flag")
    return targets
