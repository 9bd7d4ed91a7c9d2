"""The workflow's configuration: checked and expanded before any job, as pure functions.

:func:`expand` takes the config as Snakemake read it (``config.yaml`` and any
``--configfile``/``--config``) and returns the config every rule reads:
checked against the schema (``config.schema.yaml`` beside this file, the one
home of every key's meaning, default and pattern), defaults filled in, each
ensemble's seed stream named, the ensembles derived from a scene (its
regularisation variants) added, and every run's parameters put through the
engine's own validation.  A bad value raises :class:`ConfigError` naming the
config key and what it must be.
"""

from __future__ import annotations

import copy
import functools
import pathlib
import re

from . import workflow as gw
from .plan import REGULARIZATION_KEY, derived_name, is_own_setting
from .params import ParameterError, RunParameters

SCHEMA_PATH = pathlib.Path(__file__).with_name("config.schema.yaml")
# the most tau values of one recorded grid (each job's params hold its grids)
MAX_GRID = 100_000
# the most seeds of one (n, alpha) point: planning lists every run
MAX_SEEDS = 10_000


class ConfigError(ValueError):
    """A config value the workflow cannot run; the message names its key."""


@functools.lru_cache(maxsize=1)
def schema():
    import yaml

    # libyaml's parser where installed: the pure-Python one takes about a second for the schema
    return yaml.load(SCHEMA_PATH.read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def _pattern(text):
    return text.removeprefix("^").removesuffix("$")


def name_pattern():
    """What an ensemble name may be (a folder under runs/), from the schema."""
    return _pattern(schema()["properties"]["ensembles"]["propertyNames"]["pattern"])


def outdir_pattern():
    return _pattern(schema()["properties"]["outdir"]["pattern"])


def _key(path):
    """``ensembles.haff.alpha[1]`` from a jsonschema error path."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def _check_names(config):
    """Ensemble names and outdir, before the schema (whose messages are vaguer)."""
    outdir = config.get("outdir")
    if isinstance(outdir, str) and not re.fullmatch(outdir_pattern(), outdir):
        raise ConfigError(
            f"config: outdir must be a relative path inside the working directory (letters, digits, _ . + -, "
            f"components separated by /, none empty, '.' or '..', no trailing /) or an absolute path; got {outdir!r}"
        )
    ensembles = config.get("ensembles")
    for name in ensembles if isinstance(ensembles, dict) else ():
        if not re.fullmatch(name_pattern(), str(name)):
            raise ConfigError(
                f"config: ensemble names must match {name_pattern()} (letters, digits, _ . + -, not starting with . "
                f"or -; they are folder names under runs/); got {name!r}"
            )


def validate(config):
    """Check ``config`` against the schema, filling in its defaults (in place).

    The same as Snakemake's ``validate(config, schema)`` (jsonschema's
    Draft 2020-12 with defaults set from each ``properties``), with the
    message naming the config key.
    """
    from jsonschema import Draft202012Validator, validators
    from jsonschema.exceptions import best_match

    properties = Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, props, instance, subschema):
        if isinstance(instance, dict):
            for name, sub in props.items():
                if "default" in sub:
                    instance.setdefault(name, copy.deepcopy(sub["default"]))
        yield from properties(validator, props, instance, subschema)

    Validator = validators.extend(Draft202012Validator, {"properties": set_defaults})
    error = best_match(Validator(schema()).iter_errors(config))
    if error is not None:
        raise ConfigError(f"config: {_key(error.absolute_path)}: {error.message}")
    return config


# -- ensembles derived from a scene ---------------------------------------------
def _derive(config, scene, model, value, seeds=None):
    """(name, ensemble) of ``scene`` with regularisation ``model`` at ``value``.

    A variant equal to the scene's own setting is the scene itself (its runs
    are reused; the ensemble returned is None).  Its seed stream is the
    scene's: the variant's runs start from the same states (paired).
    """
    if scene not in config["ensembles"]:
        raise ConfigError(f"config: {scene!r} is not an ensemble")
    base = config["ensembles"][scene]
    key = REGULARIZATION_KEY[model]
    if is_own_setting(base, model, value):
        return scene, None
    derived = {k: v for k, v in base.items() if k not in ("t_c", "delta", "description")}
    derived.update({"regularization": model, key: float(value), "description": f"{scene} with {key} = {value:g}"})
    if seeds is not None:
        derived.update({"min_seeds": seeds, "grains_per_point": 1})
    return derived_name(scene, model, value), derived


def _derived_ensembles(config):
    """{name: ensemble} of every ensemble derived from a scene, in the order the workflow lists them."""
    out = {}
    study = config.get("regularization_study")
    for scene in (study or {}).get("scenes", []):
        for model in ("tc", "cutoff"):
            for value in study[model]:
                name, ens = _derive(config, scene, model, value, study["seeds"])
                if ens is not None:
                    out[name] = ens
    spec = config.get("beyond", {}).get("late")
    if spec:
        scene = spec["ensemble"]
        if scene not in config["ensembles"]:
            raise ConfigError(f"config: beyond.late.ensemble must name an ensemble; got {scene!r}")
        ens = config["ensembles"][scene]
        for i, v in enumerate(spec.get("variants", [])):
            lacking = [a for a in v["alpha"] if float(a) not in {float(x) for x in ens["alpha"]}]
            if lacking:
                raise ConfigError(
                    f"config: beyond.late.variants[{i}].alpha {lacking} is not among ensembles.{scene}.alpha "
                    f"{ens['alpha']}: a variant is paired by seed with the scene's own runs at its alpha"
                )
            name, derived = _derive(config, scene, v["regularization"], v["value"])
            if derived is None:
                raise ConfigError(
                    f"config: beyond.late.variants[{i}] ({v['regularization']} {v['value']}) is the scene's own "
                    f"setting: a variant must differ from ensembles.{scene}"
                )
            out[name] = {**derived, "alpha": [float(a) for a in v["alpha"]]}
    return out


# -- what the schema cannot say ---------------------------------------------------
def _check_references(config):
    names = set(config["ensembles"])

    def ens(key, name):
        if name not in names:
            raise ConfigError(f"config: {key} must name an ensemble ({', '.join(sorted(names))}); got {name!r}")
        return config["ensembles"][name]

    beyond = config.get("beyond", {})
    for key in ("chaos", "shape"):
        if beyond.get(key) is not None:
            ens(f"beyond.{key}", beyond[key])
    for i, name in enumerate(beyond.get("k_windows", {}).get("ensembles", [])):
        ens(f"beyond.k_windows.ensembles[{i}]", name)
    for key, name in config.get("error_vs_cpu", {}).get("ensembles", {}).items():
        ens(f"error_vs_cpu.ensembles.{key}", name)
    fig = config["figures"]
    haff = ens("haff_fit.ensemble", config["haff_fit"]["ensemble"])
    t = fig["temperature"]
    temperature = ens("figures.temperature.ensemble", t["ensemble"])
    c = fig["clusters"]
    clusters = ens("figures.clusters.ensemble", c["ensemble"])
    velocity = ens("figures.velocity.ensemble", fig["velocity"]["ensemble"])
    if t["n"] not in temperature["n"]:
        raise ConfigError(f"config: figures.temperature.n must be one of ensembles.{t['ensemble']}.n {temperature['n']}; got {t['n']}")
    if "snapshot" not in clusters.get("record", {}):
        raise ConfigError(f"config: ensembles.{c['ensemble']}.record.snapshot must be set for figure 6")
    if c["seed"] not in gw.seeds_for(clusters, clusters["n"][0]):
        raise ConfigError(f"config: figures.clusters.seed must be one of the ensemble's seeds; got {c['seed']}")
    if "histogram" not in velocity.get("record", {}):
        raise ConfigError("config: the figure-7 ensemble must record histograms (record.histogram)")
    if "temperature" not in haff.get("record", {}):
        raise ConfigError("config: the Haff-fit ensemble must record the temperature (record.temperature)")


def _check_ensemble(name, ens):
    # a setting of another regularisation would be silently ignored
    for key, model in (("t_c", "tc"), ("delta", "cutoff")):
        if ens.get(key) is not None and ens.get("regularization", "none") != model:
            raise ConfigError(
                f"config: ensembles.{name}.{key} must be left out unless regularization: {model} "
                f"(it is {ens.get('regularization', 'none')!r}, so {key} would be ignored); got {ens[key]!r}"
            )
    for n in ens["n"]:
        count = max(int(ens["min_seeds"]), -(-int(ens["grains_per_point"]) // int(n)))  # as gw.seeds_for
        if count > MAX_SEEDS:
            raise ConfigError(
                f"config: ensembles.{name} must have at most {MAX_SEEDS:,} seeds per (n, alpha) point "
                f"(min_seeds, or grains_per_point / n); got {count:,} at n = {n}"
            )
    _check_grids(name, ens)
    # every run's parameters, through the engine's own validation
    for n, alpha in gw.points(ens):
        try:
            if ens.get("haff_times") is not None and alpha == 1.0:
                raise ParameterError("alpha must be < 1 with haff_times (give tau_end instead)")
            RunParameters(**gw.run_parameters(ens, n, alpha, 0))
        except (ParameterError, ValueError) as err:
            raise ConfigError(f"config: ensembles.{name} (n={n}, alpha={alpha}): {err}") from None


def _check_grids(name, ens):
    """Recorded grids small enough to plan (before any list of them is built)."""
    ends = [gw.tau_end(ens, a) for a in ens["alpha"] if ens.get("tau_end") is not None or a < 1]
    end = max((e for e in ends if e is not None), default=0.0)
    for kind, spec in (ens.get("record") or {}).items():
        if kind in ("histogram_bins", "histogram_range") or spec is None:
            continue
        if isinstance(spec, dict):
            count = spec.get("points") or spec.get("log_points") or len(spec.get("haff", ()))
            if "step" in spec:
                count = end / float(spec["step"]) + 1
        else:
            count = len(spec)
        if count > MAX_GRID:
            raise ConfigError(
                f"config: ensembles.{name}.record.{kind} must have at most {MAX_GRID:,} points "
                f"(every job carries its grids; more makes planning slow); got {count:,.0f}"
            )


def _run_check(key, **kw):
    """``kw`` through the engine's own validation, the error naming the config key."""
    try:
        RunParameters(**kw)
    except (ParameterError, TypeError, ValueError) as err:
        raise ConfigError(f"config: {key}: {err}") from None


def _check_engine_scenes(config):
    """The scenes that run the engine themselves: every run they will make, checked now."""
    depth = config["haff_fit"]["depth"]
    if not depth[0] < depth[1]:
        raise ConfigError(f"config: haff_fit.depth must be [lower, upper] with lower < upper (cooling depths ln(T0/T)); got {depth}")
    cmap = config["figures"].get("style", {}).get("cmap")
    if cmap is not None:
        import matplotlib

        if cmap not in matplotlib.colormaps:
            raise ConfigError(f"config: figures.style.cmap must be a matplotlib colormap (e.g. viridis, plasma, cividis); got {cmap!r}")
    res = config.get("resolution")
    if res:
        snaps = [float(s) for s in res["snapshots"]]
        if snaps != sorted(snaps) or (snaps and not (0 < snaps[0] and snaps[-1] <= float(res["tau_end"]))):
            raise ConfigError(f"config: resolution.snapshots must increase within (0, tau_end = {res['tau_end']}]; got {res['snapshots']}")
        for model, key in (("tc", "t_c"), ("cutoff", "delta")):
            for value in res[key][:1]:
                _run_check(f"resolution ({key} = {value})", **res["case"], tau_end=float(res["tau_end"]), snapshot_tau=snaps,
                           regularization=model, **{key: float(value)})
    num = config.get("numerics")
    if num:
        for tau in num["ledger"]["tau_end"]:
            _run_check(f"numerics.ledger (tau_end = {tau})", **{**num["ledger"]["base"], "tau_end": float(tau)})
        for t in num["elastic"]["t_end"]:
            _run_check(f"numerics.elastic (t_end = {t})", **{**num["elastic"]["base"], "t_end": float(t)})
    if config.get("stiff"):
        from .cases import stiff_cases

        try:
            cases = stiff_cases(config["stiff"])
        except (KeyError, TypeError, ValueError) as err:
            raise ConfigError(f"config: stiff: a case could not be made from base and variations ({type(err).__name__}: {err})") from None
        for name, _, _, _, kw in cases:
            _run_check(f"stiff ({name})", **kw)


def expand(config):
    """The checked, expanded config (a new dict; ``config`` is left alone).

    Raises :class:`ConfigError` for the first bad value, before any job.
    """
    config = copy.deepcopy(dict(config))
    _check_names(config)
    validate(config)
    # each ensemble draws its seeds from a stream of its own name unless it says otherwise
    for name, ens in config["ensembles"].items():
        ens.setdefault("seed_stream", name)
    derived = _derived_ensembles(config)
    # a user ensemble of a derived name would be silently replaced (one that
    # equals the derived one is that ensemble: expanding twice is harmless)
    clash = sorted(name for name in set(derived) & set(config["ensembles"]) if config["ensembles"][name] != derived[name])
    if clash:
        raise ConfigError(
            f"config: ensembles.{clash[0]} has the name of an ensemble the workflow derives from a scene "
            f"(<scene>-<tc|cutoff>-<value>, for regularization_study or beyond.late.variants): choose another name"
        )
    config["ensembles"].update(derived)
    _check_references(config)
    for name, ens in config["ensembles"].items():
        _check_ensemble(name, ens)
    _check_engine_scenes(config)
    return config


# -- what the rules pass on, from the expanded config -------------------------------
def deleted_runs(config):
    """Run files built before (their job's log is there) but missing now.

    Snakemake does not rebuild a deleted intermediate file while what was
    computed from it is up to date ("Nothing to be done"): the workflow names
    them and the command that rebuilds them.
    """
    import os

    out = config["outdir"]
    return [
        gw.run_path(out, name, n, a, s)
        for name, ens in config["ensembles"].items()
        for n, a, s in gw.runs(ens)
        if not os.path.exists(gw.run_path(out, name, n, a, s)) and os.path.exists(gw.run_log_path(out, name, n, a, s))
    ]


def run_memory_mb(params):
    """Memory to ask a scheduler for one run: the engine's own estimate with half again as margin."""
    from .checks import estimated_memory

    return int(1.5 * estimated_memory(int(params["n"]), len(params.get("snapshot_tau") or ())) / 1e6)


def run_minutes(params, events_per_second=1e7):
    """Minutes to ask a scheduler for one run: at least 5, and 4 times the collisions at 10^7/s."""
    tau = params["tau_end"] if params["tau_end"] is not None else 1e4  # runs to a physical time: a guess
    return int(5 + 4 * params["n"] * tau / 2 / events_per_second / 60)
