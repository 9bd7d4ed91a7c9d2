"""The workflow's plan, from the expanded config: which ensembles each scene
reads and where their files live, as pure functions.

Every function takes the expanded config (:func:`granular_gas.config.expand`)
and, where it returns paths, the output folder; paths come in the order the
rules list them.  The study modules' declarations (``rule_inputs``,
``rule_options``) and the workflow's input functions are built from these;
the paths of single runs and (n, alpha) points are :mod:`granular_gas.workflow`'s.
"""

from __future__ import annotations

from . import workflow as gw


def ensemble(cfg, name):
    """The ensemble ``name`` of the expanded config (a derived one included)."""
    try:
        return cfg["ensembles"][name]
    except KeyError:
        raise KeyError(f"no ensemble {name!r}; the ensembles are {', '.join(sorted(cfg['ensembles']))}") from None


def seed_runs(cfg, out, name, n, alpha):
    """The run files of every seed of one (n, alpha) point of ensemble ``name``."""
    return [gw.run_path(out, name, n, alpha, s) for s in gw.seeds_for(ensemble(cfg, name), n)]


def ensemble_series(cfg, out, name, n=None):
    """The series files of every (n, alpha) of ensemble ``name`` (only those at ``n`` if given)."""
    return [gw.series_path(out, name, pn, pa) for pn, pa in gw.points(ensemble(cfg, name)) if n is None or pn == n]


def ensemble_runs(cfg, out, name):
    """The run files of every (n, alpha, seed) of ensemble ``name``."""
    return [gw.run_path(out, name, n, a, s) for n, a, s in gw.runs(ensemble(cfg, name))]


def series_groups(cfg, out, name):
    """(series files, per-point lists of run files) of every (n, alpha) of ensemble ``name``, in the same order."""
    pts = gw.points(ensemble(cfg, name))
    return [gw.series_path(out, name, n, a) for n, a in pts], [seed_runs(cfg, out, name, n, a) for n, a in pts]


def all_runs(cfg, out):
    """The run files of every ensemble."""
    return [p for name in cfg["ensembles"] for p in ensemble_runs(cfg, out, name)]


def table_path(out, stem):
    """A study's table ``tables/<stem>.csv``."""
    return f"{out}/tables/{stem}.csv"


def stiff_groups(cfg):
    """{"<boundary>-<regularization>": [case, ...]} of the stiff scene, one job per group ({} without one)."""
    if not cfg.get("stiff"):
        return {}
    from .cases import stiff_cases

    groups = {}
    for case in stiff_cases(cfg["stiff"]):
        groups.setdefault(f"{case[2]}-{case[3]}", []).append(case)
    return groups


def stiff_group_tables(cfg, out):
    """The tables of the stiff scene's groups, in name order."""
    return [table_path(out, f"stiff/{group}") for group in sorted(stiff_groups(cfg))]


# -- ensembles derived from a scene ---------------------------------------------
# the config key of each regularisation's parameter
REGULARIZATION_KEY = {"tc": "t_c", "cutoff": "delta"}


def derived_name(scene, model, value):
    """The name of ensemble ``scene`` regularised by ``model`` at ``value``: ``velocity-tc-1e-06``."""
    return f"{scene}-{model}-{gw.fmt(value)}"


def is_own_setting(base, model, value):
    """Whether regularisation ``model`` at ``value`` is the ensemble ``base``'s own (its runs are the variant's)."""
    return base.get("regularization") == model and float(base.get(REGULARIZATION_KEY[model])) == float(value)


def regularization_variants(cfg):
    """[(scene, model, value, ensemble name)] of the regularisation study; the
    scene's own setting is the scene's ensemble itself."""
    study = cfg.get("regularization_study")
    if not study:
        return []
    return [
        (scene, model, float(value), scene if is_own_setting(ensemble(cfg, scene), model, value) else derived_name(scene, model, value))
        for scene in study["scenes"]
        for model in ("tc", "cutoff")
        for value in study[model]
    ]


def late_variants(cfg):
    """[(regularization, value, ensemble name)] of the late-time scene: its own
    ensemble first (value NaN without regularisation), then each variant."""
    spec = cfg.get("beyond", {}).get("late")
    if not spec:
        return []
    ens = ensemble(cfg, spec["ensemble"])
    model = ens.get("regularization", "none")
    own = ens.get(REGULARIZATION_KEY.get(model, ""))
    out = [(model, float(own) if own is not None else float("nan"), spec["ensemble"])]
    for v in spec.get("variants", []):
        out.append((v["regularization"], float(v["value"]), derived_name(spec["ensemble"], v["regularization"], v["value"])))
    return out


def regularization_references(cfg):
    """{scene: [model, value]}: each scene's own regularisation, the reference of the paired comparison."""
    out = {}
    for scene in cfg.get("regularization_study", {}).get("scenes", {}):
        ens = ensemble(cfg, scene)
        model = ens["regularization"]
        if model in REGULARIZATION_KEY:
            out[scene] = [model, float(ens[REGULARIZATION_KEY[model]])]
    return out


def figure_seed(cfg):
    """The random seed of figure 6's run (the config names it by its index among the ensemble's seeds)."""
    c = cfg["figures"]["clusters"]
    ens = ensemble(cfg, c["ensemble"])
    return gw.run_parameters(ens, ens["n"][0], ens["alpha"][0], c["seed"])["seed"]
