# Configuration checks and every helper and input function of the rules.
import os
import re
import sys

import granular_gas.studies as gs
import granular_gas.workflow as gw
from granular_gas.params import ParameterError, RunParameters
from granular_gas.studies.entry import install_stop_on_interrupt, run_rule as run_step
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

# names that become path components: no spaces, no slashes, no leading dot
# or dash (the schema says the same; these give the clearer message)
NAME_PATTERN = r"[A-Za-z0-9_][A-Za-z0-9_.+-]*"
# outdir: relative (inside the working directory: no "..", ".", or empty
# component) unless an explicit absolute path
OUTDIR_PATTERN = r"[/]?[A-Za-z0-9_+-][A-Za-z0-9_.+-]*(/[A-Za-z0-9_+-][A-Za-z0-9_.+-]*)*"
# the most tau values of one recorded grid (each job's params hold its grids)
WORKFLOW_MAX_GRID = 100_000


def _check_names():
    """Ensemble names and outdir, before the schema (whose messages are vaguer)."""
    outdir = config.get("outdir")
    if isinstance(outdir, str) and not re.fullmatch(OUTDIR_PATTERN, outdir):
        raise WorkflowError(
            f"config: outdir must be a relative path inside the working directory (letters, digits, _ . + -, "
            f"components separated by /, none empty, '.' or '..', no trailing /) or an absolute path; got {outdir!r}"
        )
    ensembles = config.get("ensembles")
    for name in ensembles if isinstance(ensembles, dict) else ():
        if not re.fullmatch(NAME_PATTERN, str(name)):
            raise WorkflowError(
                f"config: ensemble names must match {NAME_PATTERN} (letters, digits, _ . + -, not starting with . or -; "
                f"they are folder names under runs/); got {name!r}"
            )


_check_names()
validate(config, "../schemas/config.schema.yaml")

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


# each ensemble draws its seeds from a stream of its own name unless it says otherwise
for _name, _ens in config["ensembles"].items():
    _ens.setdefault("seed_stream", _name)


def ensemble(name):
    return config["ensembles"][name]


def derive_ensemble(scene, model, value, seeds=None):
    """The name of ``scene``'s ensemble with regularisation ``model`` at ``value``.

    A variant equal to the scene's own setting is the scene itself (its runs
    are reused); any other is added to the config's ensembles, so that it is
    an ordinary ensemble of the workflow.
    """
    if scene not in config["ensembles"]:
        raise WorkflowError(f"config: {scene!r} is not an ensemble")
    base = config["ensembles"][scene]
    key = {"tc": "t_c", "cutoff": "delta"}[model]
    if base.get("regularization") == model and float(base.get(key)) == float(value):
        return scene
    name = f"{scene}-{model}-{gw.fmt(value)}"
    derived = {k: v for k, v in base.items() if k not in ("t_c", "delta", "description")}
    derived.update({"regularization": model, key: float(value), "description": f"{scene} with {key} = {value:g}"})
    if seeds is not None:
        derived.update({"min_seeds": seeds, "grains_per_point": 1})
    config["ensembles"][name] = derived
    return name


def _regularization_variants():
    """(scene, model, value, ensemble name) of the regularisation study."""
    study = config.get("regularization_study")
    if not study:
        return []
    return [
        (scene, model, float(value), derive_ensemble(scene, model, value, study["seeds"]))
        for scene in study["scenes"]
        for model in ("tc", "cutoff")
        for value in study[model]
    ]


def _late_variants():
    """(regularization, value, ensemble name) of the late-time scene: its ensemble
    first, then each variant, derived from it (same seed stream: paired by
    seed) and restricted to the variant's alpha."""
    spec = config.get("beyond", {}).get("late")
    if not spec:
        return []
    ens = ensemble(spec["ensemble"])
    model = ens.get("regularization", "none")
    own = {"tc": ens.get("t_c"), "cutoff": ens.get("delta")}.get(model)
    out = [(model, float(own) if own is not None else float("nan"), spec["ensemble"])]
    for i, v in enumerate(spec.get("variants", [])):
        lacking = [a for a in v["alpha"] if float(a) not in {float(x) for x in ens["alpha"]}]
        if lacking:
            raise WorkflowError(
                f"config: beyond.late.variants[{i}].alpha {lacking} is not among ensembles.{spec['ensemble']}.alpha "
                f"{ens['alpha']}: a variant is paired by seed with the scene's own runs at its alpha"
            )
        name = derive_ensemble(spec["ensemble"], v["regularization"], v["value"])
        if name == spec["ensemble"]:
            raise WorkflowError(
                f"config: beyond.late.variants[{i}] ({v['regularization']} {v['value']}) is the scene's own "
                f"setting: a variant must differ from ensembles.{spec['ensemble']}"
            )
        config["ensembles"][name]["alpha"] = [float(a) for a in v["alpha"]]
        out.append((v["regularization"], float(v["value"]), name))
    return out


REG_VARIANTS = _regularization_variants()
LATE_VARIANTS = _late_variants()
BEYOND = config.get("beyond", {})


def _check_config():
    """What the schema cannot say: cross-references, and every run's parameters."""
    names = set(config["ensembles"])
    refs = {
        "haff_fit.ensemble": config["haff_fit"]["ensemble"],
        "figures.temperature.ensemble": config["figures"]["temperature"]["ensemble"],
        "figures.clusters.ensemble": config["figures"]["clusters"]["ensemble"],
        "figures.velocity.ensemble": config["figures"]["velocity"]["ensemble"],
    }
    for key, name in refs.items():
        if name not in names:
            raise WorkflowError(f"config: {key} must name an ensemble ({', '.join(sorted(names))}); got {name!r}")
    t = config["figures"]["temperature"]
    if t["n"] not in ensemble(t["ensemble"])["n"]:
        raise WorkflowError(f"config: figures.temperature.n must be one of ensembles.{t['ensemble']}.n {ensemble(t['ensemble'])['n']}; got {t['n']}")
    c = config["figures"]["clusters"]
    ens = ensemble(c["ensemble"])
    if "snapshot" not in ens.get("record", {}):
        raise WorkflowError(f"config: ensembles.{c['ensemble']}.record.snapshot must be set for figure 6")
    if c["seed"] not in gw.seeds_for(ens, ens["n"][0]):
        raise WorkflowError(f"config: figures.clusters.seed must be one of the ensemble's seeds; got {c['seed']}")
    if "histogram" not in ensemble(config["figures"]["velocity"]["ensemble"]).get("record", {}):
        raise WorkflowError("config: the figure-7 ensemble must record histograms (record.histogram)")
    if "temperature" not in ensemble(config["haff_fit"]["ensemble"]).get("record", {}):
        raise WorkflowError("config: the Haff-fit ensemble must record the temperature (record.temperature)")
    for name, ens in config["ensembles"].items():
        # a setting of another regularisation would be silently ignored
        for key, model in (("t_c", "tc"), ("delta", "cutoff")):
            if ens.get(key) is not None and ens.get("regularization", "none") != model:
                raise WorkflowError(
                    f"config: ensembles.{name}.{key} must be left out unless regularization: {model} "
                    f"(it is {ens.get('regularization', 'none')!r}, so {key} would be ignored); got {ens[key]!r}"
                )
        _check_grids(name, ens)
    # every run's parameters, through the engine's own validation, before any job
    for name, ens in config["ensembles"].items():
        for n, alpha in gw.points(ens):
            try:
                if ens.get("haff_times") is not None and alpha == 1.0:
                    raise ParameterError("alpha must be < 1 with haff_times (give tau_end instead)")
                RunParameters(**gw.run_parameters(ens, n, alpha, 0))
            except ParameterError as err:
                raise WorkflowError(f"config: ensembles.{name} (n={n}, alpha={alpha}): {err}")


def _check_grids(name, ens):
    """Recorded grids small enough to plan (before any list of them is built)."""
    ends = [gw.tau_end(ens, a) for a in ens["alpha"] if ens.get("tau_end") is not None or a < 1]
    end = max(ends, default=0.0)
    for kind, spec in (ens.get("record") or {}).items():
        if kind in ("histogram_bins", "histogram_range") or spec is None:
            continue
        if isinstance(spec, dict):
            count = spec.get("points") or spec.get("log_points") or len(spec.get("haff", ()))
            if "step" in spec:
                count = end / float(spec["step"]) + 1
        else:
            count = len(spec)
        if count > WORKFLOW_MAX_GRID:
            raise WorkflowError(
                f"config: ensembles.{name}.record.{kind} must have at most {WORKFLOW_MAX_GRID:,} points "
                f"(every job carries its grids; more makes planning slow); got {count:,.0f}"
            )


def _warn_deleted_runs():
    """Run files built before (their log is there) but deleted since.

    Snakemake does not rebuild a deleted intermediate file while what was
    computed from it is up to date ("Nothing to be done"); name them and the
    command that rebuilds them.
    """
    missing = [
        gw.run_path(OUT, name, n, a, s)
        for name, ens in config["ensembles"].items()
        for n, a, s in gw.runs(ens)
        if not os.path.exists(gw.run_path(OUT, name, n, a, s))
        and os.path.exists(gw.run_log_path(OUT, name, n, a, s))
    ]
    if missing:
        shown = " ".join(f"'{m}'" for m in missing[:20]) + (" ..." if len(missing) > 20 else "")
        print(
            f"granular-gas: {len(missing)} run file(s) were built before but are missing now (deleted?): {shown}\n"
            "granular-gas: Snakemake rebuilds them only when something that reads them must rerun; to rebuild "
            f"them now: snakemake --cores all {shown}",
            file=sys.stderr,
        )
    return missing


_check_config()
DELETED_RUNS = _warn_deleted_runs()


wildcard_constraints:
    n=r"\d+",
    alpha=r"[0-9.e+-]+",
    seed=r"\d+",
    ensemble=r"[A-Za-z0-9_.+-]+",
    study="|".join(gs.STUDIES),


def figure_seed():
    """The random seed of figure 6's run (the config names it by its index among the ensemble's seeds)."""
    c = config["figures"]["clusters"]
    ens = ensemble(c["ensemble"])
    return gw.run_parameters(ens, ens["n"][0], ens["alpha"][0], c["seed"])["seed"]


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
    """Memory of one run: the interpreter plus about 200 bytes per grain
    (bench/bench_engine.py measures ~105 MB at n = 10^6), doubled on a retry."""
    return int(400 + 2e-4 * run_params(wildcards)["n"]) * attempt


def run_runtime(wildcards, attempt):
    """Minutes for one run: at least 5, and 4 times the collisions at 10^7/s."""
    p = run_params(wildcards)
    tau = p["tau_end"] if p["tau_end"] is not None else 1e4  # runs to a physical time: a guess
    return int(5 + 4 * p["n"] * tau / 2 / 1e7 / 60) * attempt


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


def late_sticky_options():
    """The sticky gas at the late ensemble's n, L, seed count and end time (its own seed stream)."""
    spec = BEYOND["late"]
    ens = ensemble(spec["ensemble"])
    points = []
    for n in ens["n"]:
        seeds = [gw.stream_seed(f"{ens['seed_stream']}-sticky", n, 0.0, s) for s in gw.seeds_for(ens, n)]
        points.append(dict(n=int(n), length=float(ens["length_per_grain"]) * n, seeds=seeds, omega0=gw.omega0(ens, n),
                           collision_times=float(ens["collision_times"])))
    return dict(points=points, record_points=int(spec.get("sticky_points", 161)))


def regularization_inputs():
    return {f"{scene}/{model}/{value}": ensemble_runs(name) for scene, model, value, name in REG_VARIANTS}


def regularization_references():
    """{scene: [model, value]}: each scene's own regularisation, the reference of the paired comparison."""
    out = {}
    for scene in config.get("regularization_study", {}).get("scenes", {}):
        ens = ensemble(scene)
        model = ens.get("regularization", "none")
        if model in ("tc", "cutoff"):
            out[scene] = [model, float(ens["t_c" if model == "tc" else "delta"])]
    return out


def regularization_variants():
    """The study's variants with their run files, for the rule's params."""
    return [(scene, model, value, ensemble_runs(name)) for scene, model, value, name in REG_VARIANTS]


# -- the studies: where each one's tables and figures live ---------------------
# table name -> file (tables/<file>.csv); the study's compute returns these names
TABLES = {
    "haff": {
        "fits": "haff_fits", "k_model": "k_model", "k_residuals": "k_model_residuals", "k_growth": "k_growth",
        "k_old": "k_vs_n", "variance_model": "variance_model", "curves": "temperature_curves", "onsets": "collapse_onsets",
    },
    "calibration": {"calibration": "error_calibration", "numbers": "error_calibration_replicates"},
    "clusters": {"clusters": "clusters", "snapshot": "cluster_snapshot", "runs": "cluster_runs"},
    "velocity": {"distributions": "velocity_distributions", "moments": "velocity_moments", "runs": "velocity_runs"},
    "k_windows": {"k": "k_windows"},
    "chaos": {"rates": "chaos_rates", "prediction": "chaos_prediction", "onsets": "chaos_onsets"},
    "late": {"exponents": "late_exponent", "curves": "late_curves", "clusters": "late_clusters", "profile": "late_profile"},
    "shape": {"shape": "velocity_shape", "distributions": "velocity_shape_distributions"},
    "regularization": {
        "convergence": "regularization_convergence", "paired": "regularization_paired",
        "curves": "regularization_curves", "sizes": "regularization_cluster_sizes",
    },
    "resolution": {"resolution": "resolution"},
    "stiff": {"cases": "stiff_cases"},
    "numerics": {"error": "numerics_error"},
    "cost": {"gamma": "gamma_error_vs_cost", "soonest": "soonest"},
}
# figure key (the study's plot) -> (file under figures/, caption, report category)
FIGURES = {
    "haff": {
        "fig2": ("fig2_temperature", "fig2.rst", "Figures"),
        "fig3": ("fig3_log_temperature", "fig3.rst", "Figures"),
        "fig4": ("fig4_haff_fit", "fig4.rst", "Figures"),
        "fig5": ("fig5_k_vs_n", "fig5.rst", "Figures"),
    },
    "calibration": {"error_calibration": ("error_calibration", "calibration.rst", "Accuracy")},
    "clusters": {"fig6": ("fig6_clusters", "fig6.rst", "Figures")},
    "velocity": {"fig7": ("fig7_velocity_distributions", "fig7.rst", "Figures")},
    "k_windows": {"k_windows": ("k_windows", "k_windows.rst", "Beyond the paper")},
    "chaos": {"molecular_chaos": ("molecular_chaos", "chaos.rst", "Beyond the paper")},
    "late": {"late_regime": ("late_regime", "late_regime.rst", "Beyond the paper")},
    "shape": {"velocity_shape": ("velocity_shape", "velocity_shape.rst", "Beyond the paper")},
    "regularization": {"regularization_convergence": ("regularization_convergence", "regularization.rst", "Accuracy")},
    "resolution": {"resolution": ("resolution", "resolution.rst", "Accuracy")},
    "stiff": {"stiff_cases": ("stiff_cases", "stiff_cases.rst", "Accuracy")},
    "numerics": {"numerics_error": ("numerics_error", "numerics.rst", "Accuracy")},
    "cost": {"error_vs_cost": ("error_vs_cost", "error_vs_cpu.rst", "Accuracy")},
}
# the first table of a study goes into the report with the study's first caption
ACTIVE = [s for s in gs.STUDIES if s in TABLES]


def tables_of(study):
    """{table name: path} of a study's compute outputs."""
    return {name: f"{OUT}/tables/{stem}.csv" for name, stem in TABLES[study].items()}


def table_outputs(study):
    """The compute rule's outputs; the first table appears in the report."""
    out = tables_of(study)
    first = next(iter(out))
    caption = next(iter(FIGURES[study].values()))[1]
    out[first] = report(out[first], caption=f"../report/{caption}", category="Tables")
    return out


def figure_files(study):
    return [f"{OUT}/figures/{stem}.{ext}" for stem, _, _ in FIGURES[study].values() for ext in ("png", "pdf")]


def figure_outputs(study):
    """The plot rule's outputs: key_png (in the report) and key_pdf per figure."""
    out = {}
    for key, (stem, caption, category) in FIGURES[study].items():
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
