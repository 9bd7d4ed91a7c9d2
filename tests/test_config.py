"""The workflow's config, checked and expanded as a pure function (granular_gas.config).

Each bad value is refused by ``expand`` with a message naming its key; the
workflow calls the same function before it plans a job (one end-to-end check
of that wiring is in test_workflow.py).
"""

import copy
import pathlib

import pytest
import yaml

import granular_gas.config as gc
import granular_gas.plan as gp
import granular_gas.workflow as gw
from conftest import ROOT


def load(*presets):
    """config.yaml with the presets merged in as Snakemake merges --configfile's."""
    from snakemake.utils import update_config

    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    for name in presets:
        update_config(config, yaml.safe_load((ROOT / "workflow" / "presets" / f"{name}.yaml").read_text()))
    return config


@pytest.fixture(scope="module")
def quick():
    return load("quick")


def refused(config, change):
    config = copy.deepcopy(config)
    change(config)
    with pytest.raises(gc.ConfigError) as err:
        gc.expand(config)
    return str(err.value)


def _full_ensemble(config, **change):
    return {**config["ensembles"]["haff_gauss"], "n": [100], "alpha": [0.9], **change}


BAD = [
    ("space in a name", lambda c: c["ensembles"].__setitem__("my ens", _full_ensemble(c)), ["ensemble names must match", "'my ens'"]),
    ("path in a name", lambda c: c["ensembles"].__setitem__("../x", _full_ensemble(c)), ["ensemble names must match", "'../x'"]),
    ("empty outdir", lambda c: c.__setitem__("outdir", ""), ["outdir must be a relative path", "got ''"]),
    ("outdir outside", lambda c: c.__setitem__("outdir", "../elsewhere"), ["outdir must be a relative path", "'../elsewhere'"]),
    ("t_c ignored", lambda c: c["ensembles"]["haff"].__setitem__("t_c", 1e-8), ["ensembles.haff.t_c must be left out unless regularization: tc", "1e-08"]),
    ("huge n", lambda c: c["ensembles"]["haff"].__setitem__("n", [300, 1000, 2_000_000_000]), ["ensembles.haff (n=2000000000", "n must be at most", "GRANULAR_GAS_MEMORY_LIMIT"]),
    ("huge tau_end", lambda c: c["ensembles"]["cluster"].__setitem__("tau_end", 1e15), ["ensembles.cluster", "tau_end must be a finite number >= 0 and at most", "2^53"]),
    ("many points", lambda c: c["ensembles"]["haff"]["record"].__setitem__("temperature", {"points": 3_000_000}), [f"ensembles.haff.record.temperature must have at most {gc.MAX_GRID:,} points", "3,000,000"]),
    ("alpha above 1", lambda c: c["ensembles"]["haff"].__setitem__("alpha", [0.5, 1.5]), ["config: ensembles.haff.alpha[1]", "1.5"]),
    ("unknown key", lambda c: c.__setitem__("colour", "red"), ["config: (top level)", "'colour'"]),
    ("unknown ensemble key", lambda c: c["ensembles"]["haff"].__setitem__("alfa", [0.9]), ["config: ensembles.haff", "'alfa'"]),
    ("figure n not run", lambda c: c["figures"]["temperature"].__setitem__("n", 12345), ["figures.temperature.n must be one of", "12345"]),
    ("no such ensemble", lambda c: c["haff_fit"].__setitem__("ensemble", "nope"), ["haff_fit.ensemble must name an ensemble", "'nope'"]),
    ("seeds without a cap", lambda c: c["ensembles"]["haff"].__setitem__("min_seeds", 10_000_000), [f"ensembles.haff must have at most {gc.MAX_SEEDS:,} seeds", "10,000,000"]),
    # every key is checked before any job (issue 24, items 7 and 14)
    ("duplicate seeds", lambda c: c["error_vs_cpu"].__setitem__("seeds", [2, 2, 3]), ["config: error_vs_cpu.seeds", "non-unique"]),
    ("snapshots out of order", lambda c: c["resolution"].__setitem__("snapshots", [300, 150]), ["resolution.snapshots must increase", "[300, 150]"]),
    ("a snapshot after the end", lambda c: c["resolution"].__setitem__("snapshots", [c["resolution"]["tau_end"] * 2]), ["resolution.snapshots must increase within (0, tau_end"]),
    ("a ledger base the engine refuses", lambda c: c["numerics"]["ledger"]["base"].__setitem__("n", -5), ["config: numerics.ledger (tau_end", "n must be"]),
    ("an empty fit window", lambda c: c["haff_fit"].__setitem__("depth", [1.0, 0.0]), ["haff_fit.depth must be [lower, upper]", "[1.0, 0.0]"]),
    ("no such colormap", lambda c: c["figures"].setdefault("style", {}).__setitem__("cmap", "no_such_cmap"), ["figures.style.cmap must be a matplotlib colormap", "'no_such_cmap'"]),
    ("chaos names no ensemble", lambda c: c["beyond"].__setitem__("chaos", "nope"), ["beyond.chaos must name an ensemble", "'nope'"]),
    ("a stiff base that is no number", lambda c: c["stiff"]["base"].__setitem__("n", "many"), ["config: stiff", "many"]),
    ("late variant at an alpha the scene lacks",
     lambda c: c["beyond"]["late"].__setitem__("variants", [{"regularization": "cutoff", "value": 0.003, "alpha": [0.8]}]),
     ["beyond.late.variants[0].alpha [0.8] is not among ensembles.late.alpha"]),
    ("late variant equal to the scene",
     lambda c: c["beyond"]["late"].__setitem__("variants", [{"regularization": c["ensembles"]["late"]["regularization"],
                                                            "value": c["ensembles"]["late"]["delta"], "alpha": c["ensembles"]["late"]["alpha"][:1]}]),
     ["beyond.late.variants[0]", "is the scene's own setting"]),
]


@pytest.mark.parametrize("what, change, words", BAD, ids=[b[0] for b in BAD])
def test_a_bad_value_is_refused_with_its_key(quick, what, change, words):
    text = refused(quick, change)
    for word in words:
        assert word in text, text


def test_a_user_ensemble_named_like_a_derived_one_is_refused(quick):
    # it would have been replaced by the derived ensemble without a word
    (scene, model, value, name), *_ = [v for v in gp.regularization_variants(quick) if v[3] != v[0]]
    text = refused(quick, lambda c: c["ensembles"].__setitem__(name, {**c["ensembles"][scene], "n": [777]}))
    assert f"ensembles.{name} has the name of an ensemble the workflow derives" in text, text


def test_expand_leaves_its_input_alone_and_is_idempotent(quick):
    before = copy.deepcopy(quick)
    once = gc.expand(quick)
    assert quick == before
    assert gc.expand(once) == once


def test_expand_fills_the_schema_defaults(quick):
    out = gc.expand(quick)
    props = gc.schema()["properties"]["ensembles"]["additionalProperties"]["properties"]
    for name, ens in quick["ensembles"].items():
        for key in ("first_seed", "regularization", "on_collapse", "final_state"):
            expected = ens.get(key, props[key]["default"])
            assert out["ensembles"][name][key] == expected, (name, key)
        assert out["ensembles"][name]["seed_stream"] == ens.get("seed_stream", name)
    assert out["haff_fit"]["collapse_margin"] == quick["haff_fit"].get("collapse_margin", gc.schema()["properties"]["haff_fit"]["properties"]["collapse_margin"]["default"])


def test_derived_ensembles_share_the_scene_s_seed_stream(quick):
    out = gc.expand(quick)
    study = quick["regularization_study"]
    variants = gp.regularization_variants(out)
    assert len(variants) == len(study["scenes"]) * (len(study["tc"]) + len(study["cutoff"]))
    for scene, model, value, name in variants:
        ens = out["ensembles"][name]
        if name == scene:  # the scene's own setting: its runs are reused
            assert out["ensembles"][scene]["regularization"] == model
            continue
        assert ens["regularization"] == model and ens[gp.REGULARIZATION_KEY[model]] == value
        assert ens["seed_stream"] == out["ensembles"][scene]["seed_stream"] == scene
        assert ens["min_seeds"] == study["seeds"] and ens["n"] == out["ensembles"][scene]["n"]
        # paired: run k of the variant starts from the state of run k of the scene
        n, alpha = gw.points(ens)[0]
        assert gw.run_parameters(ens, n, alpha, 1)["seed"] == gw.run_parameters(out["ensembles"][scene], n, alpha, 1)["seed"]


def test_the_checks_preset_adds_its_late_variants_at_their_alpha():
    base, checks = gc.expand(load()), gc.expand(load("checks"))
    added = sorted(set(checks["ensembles"]) - set(base["ensembles"]))
    spec = yaml.safe_load((ROOT / "workflow/presets/checks.yaml").read_text())["beyond"]["late"]["variants"]
    assert added == sorted(gp.derived_name("late", v["regularization"], v["value"]) for v in spec)
    for v in spec:
        assert checks["ensembles"][gp.derived_name("late", v["regularization"], v["value"])]["alpha"] == [float(a) for a in v["alpha"]]
    # the late variants listed after the scene's own ensemble
    assert [name for _, _, name in gp.late_variants(checks)] == ["late", *added]


def test_an_absolute_outdir_is_allowed(quick, tmp_path):
    config = copy.deepcopy(quick)
    config["outdir"] = str(tmp_path / "abs")
    out = gc.expand(config)
    assert gw.run_path(out["outdir"], "haff", 300, 0.9, 0).startswith(f"{tmp_path}/abs/runs/haff/")


@pytest.mark.parametrize("presets", [(), ("quick",), ("checks",)])
def test_the_shipped_configs_expand(presets):
    gc.expand(load(*presets))


def test_the_patterns_are_the_schema_s():
    import re

    assert re.fullmatch(gc.name_pattern(), "haff-tc-1e-06") and not re.fullmatch(gc.name_pattern(), ".hidden")
    assert re.fullmatch(gc.outdir_pattern(), "results/quick") and not re.fullmatch(gc.outdir_pattern(), "a/../b")


def test_what_the_rules_pass_on(quick, tmp_path):
    out = gc.expand({**quick, "outdir": str(tmp_path / "out")})
    # figure 6's run is one of its ensemble's runs
    c = out["figures"]["clusters"]
    ens = out["ensembles"][c["ensemble"]]
    assert gp.figure_seed(out) in {gw.run_parameters(ens, ens["n"][0], ens["alpha"][0], s)["seed"] for s in gw.seeds_for(ens, ens["n"][0])}
    # the sticky gas: one point per (n, alpha) of the late ensemble, from the same seeds as its runs (paired)
    from granular_gas.studies import late as late_study

    late = out["ensembles"][out["beyond"]["late"]["ensemble"]]
    sticky = late_study.sticky_options(out)
    assert [(p["n"], p["alpha"]) for p in sticky["points"]] == [(n, a) for n in late["n"] for a in late["alpha"]]
    assert all(p["seeds"] == [gw.run_parameters(late, p["n"], p["alpha"], s)["seed"] for s in gw.seeds_for(late, p["n"])]
               for p in sticky["points"])
    assert sticky["record_points"] == out["beyond"]["late"]["sticky_points"]  # the schema's default unless set
    # each scene's own regularisation is the paired comparison's reference
    for scene, (model, value) in gp.regularization_references(out).items():
        assert out["ensembles"][scene]["regularization"] == model and out["ensembles"][scene][gp.REGULARIZATION_KEY[model]] == value
    # a run whose log exists but whose file is gone is named; one never built is not
    built, never = [gw.run_path(out["outdir"], "haff", 300, a, 0) for a in (0.8, 0.9)]
    log = pathlib.Path(gw.run_log_path(out["outdir"], "haff", 300, 0.8, 0))
    log.parent.mkdir(parents=True)
    log.write_text("done")
    missing = gc.deleted_runs(out)
    assert built in missing and never not in missing


def test_scheduler_requests_grow_with_the_run():
    from granular_gas.checks import estimated_memory

    small, big = dict(n=1000, tau_end=10.0), dict(n=10**6, tau_end=10.0, snapshot_tau=[1.0, 2.0])
    assert gc.run_memory_mb(big) >= estimated_memory(10**6, 2) / 1e6 > gc.run_memory_mb(small)
    assert gc.run_minutes(small) == 5 and gc.run_minutes(dict(n=10**7, tau_end=1e4)) > 5


@pytest.mark.parametrize("presets", [(), ("quick",), ("checks",)])
def test_the_shipped_configs_set_no_wall_clock_budget(presets):
    # a run stopped by the clock on a loaded machine would change the published tables
    # (a stiff case ended 'wall_time' in one quick run and 'event_budget' in another)
    out = gc.expand(load(*presets))
    assert "wall_time" not in out["stiff"].get("budget", {})
