"""What the workflow's rules read, from the expanded config (granular_gas.plan),
and each study's compute rule made from its declarations (granular_gas.studies.compute_rule)."""

import copy

import pytest
import yaml

import granular_gas.config as gc
import granular_gas.plan as gp
import granular_gas.studies as gs
import granular_gas.workflow as gw
from conftest import ROOT, step_digests


@pytest.fixture(scope="module")
def cfg():
    """config.yaml with the quick preset merged in, expanded."""
    from snakemake.utils import update_config

    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    update_config(config, yaml.safe_load((ROOT / "workflow/presets/quick.yaml").read_text()))
    return gc.expand(config)


def test_the_files_of_an_ensemble(cfg):
    ens = cfg["ensembles"]["haff"]
    points = [(int(n), float(a)) for n in ens["n"] for a in ens["alpha"]]
    assert gp.ensemble_series(cfg, "o", "haff") == [f"o/series/haff/n~{n}/alpha~{gw.fmt(a)}.nc" for n, a in points]
    n = ens["n"][-1]
    assert gp.ensemble_series(cfg, "o", "haff", n) == [f"o/series/haff/n~{n}/alpha~{gw.fmt(a)}.nc" for a in ens["alpha"]]
    runs = gp.ensemble_runs(cfg, "o", "haff")
    assert len(runs) == len(set(runs)) == sum(len(gw.seeds_for(ens, pn)) for pn, _ in points)
    series, groups = gp.series_groups(cfg, "o", "haff")
    assert series == gp.ensemble_series(cfg, "o", "haff")
    assert groups == [gp.seed_runs(cfg, "o", "haff", pn, pa) for pn, pa in points]
    assert [p for g in groups for p in g] == runs  # the same runs, point by point
    for (pn, pa), group in zip(points, groups):
        assert all(gw.parse_run_path(p)[:3] == ("haff", pn, pa) for p in group)
    assert gp.all_runs(cfg, "o") == [p for name in cfg["ensembles"] for p in gp.ensemble_runs(cfg, "o", name)]
    with pytest.raises(KeyError, match="no ensemble 'nope'"):
        gp.ensemble_runs(cfg, "o", "nope")


def test_the_stiff_groups_hold_every_case_once(cfg):
    from granular_gas.cases import stiff_cases

    groups = gp.stiff_groups(cfg)
    cases = stiff_cases(cfg["stiff"])
    assert sorted(c[0] for g in groups.values() for c in g) == sorted(c[0] for c in cases)
    for name, members in groups.items():
        assert all(f"{c[2]}-{c[3]}" == name for c in members)
    assert gp.stiff_group_tables(cfg, "o") == [f"o/tables/stiff/{g}.csv" for g in sorted(groups)]
    assert gp.stiff_groups({**cfg, "stiff": None}) == {}


def test_regularisation_variants_name_their_ensembles(cfg):
    study = cfg["regularization_study"]
    variants = gp.regularization_variants(cfg)
    assert len(variants) == len(study["scenes"]) * (len(study["tc"]) + len(study["cutoff"]))
    for scene, model, value, name in variants:
        assert name in cfg["ensembles"]
        ens = cfg["ensembles"][name]
        assert ens["regularization"] == model and float(ens[gp.REGULARIZATION_KEY[model]]) == value
        assert (name == scene) == gp.is_own_setting(cfg["ensembles"][scene], model, value)


# -- the compute rules ---------------------------------------------------------
def test_every_study_s_rule_names_its_step_study_and_digest(cfg):
    for name in gs.STUDIES:
        rule = gs.compute_rule(name, cfg, "o")
        p = rule["params"]
        assert (p["step"], p["study"], p["code"]) == ("compute", name, gs.digest(name, "compute"))
        assert set(p) <= {"step", "study", "load", "options", "engine", "code"}
        assert all(isinstance(paths, list) and all(isinstance(x, str) for x in paths) for paths in rule["input"].values()), name


def test_the_engine_steps_carry_the_engine_digest_and_read_no_file(cfg):
    engine = {name for name in gs.STUDIES if gs.compute_rule(name, cfg, "o")["engine"]}
    assert engine == {"calibration", "resolution", "numerics"}
    for name in gs.STUDIES:
        rule = gs.compute_rule(name, cfg, "o")
        assert ("engine" in rule["params"]) == (name in engine)
        if name in engine:
            assert rule["params"]["engine"] == gw.engine_digest() and rule["input"] == {}


def test_a_rule_passes_exactly_the_config_values_its_study_uses(cfg):
    haff = gs.compute_rule("haff", cfg, "o")
    fit = cfg["haff_fit"]
    assert haff["params"]["options"] == dict(depth=fit["depth"], collapse_margin=fit["collapse_margin"], min_points=fit["min_points"],
                                             figure_n=cfg["figures"]["temperature"]["n"])
    assert haff["input"]["series"] == gp.ensemble_series(cfg, "o", fit["ensemble"])
    # a study that takes no options passes none (an empty dict would be a param of its own)
    stiff = gs.compute_rule("stiff", cfg, "o")["params"]
    assert "options" not in stiff and "load" not in stiff
    # a config value changes the params of exactly the studies that read it
    before = {name: gs.compute_rule(name, cfg, "o")["params"] for name in gs.STUDIES}
    for key, readers in ((("beyond", "late", "decades"), {"late"}), (("haff_fit", "min_points"), {"haff", "calibration", "k_windows", "cost"}),
                         (("figures", "clusters", "gap_fraction"), {"clusters"})):
        changed_cfg = copy.deepcopy(cfg)
        node = changed_cfg
        for part in key[:-1]:
            node = node[part]
        node[key[-1]] = node[key[-1]] + 1
        after = {name: gs.compute_rule(name, changed_cfg, "o")["params"] for name in gs.STUDIES}
        assert {name for name in gs.STUDIES if after[name] != before[name]} == readers, key


def test_the_late_rule_reads_every_variant_and_the_sticky_table(cfg):
    rule = gs.compute_rule("late", cfg, "o")
    names = [name for _, _, name in gp.late_variants(cfg)]
    assert rule["input"]["runs"] == [p for name in names for p in gp.ensemble_runs(cfg, "o", name)]
    assert rule["input"]["sticky"] == ["o/tables/late_sticky_runs.csv"]
    groups = rule["params"]["load"]["groups"]
    assert [(m, v) for m, v, _ in groups][1:] == [(m, v) for m, v, _ in gp.late_variants(cfg)][1:]
    assert [p for _, _, points in groups for point in points for p in point] == rule["input"]["runs"]


def test_a_declaration_belongs_to_no_step_s_digest(package_copy):
    # a rule's inputs and options are its params already: editing how a study
    # declares them must not rerun its steps, nor must the studies' registry
    root = package_copy

    def digests():
        return step_digests(("haff", "calibration", "clusters"))

    before = digests()
    path = root / "studies" / "haff.py"
    path.write_text(path.read_text().replace("def rule_options(cfg):", "def rule_options(cfg):  # a change") + "\nENGINE_STEP = False\n")
    (root / "studies" / "__init__.py").write_text((root / "studies" / "__init__.py").read_text() + "\n# a change\n")
    assert digests() == before
    path.write_text(path.read_text().replace("def compute(data,", "def compute(data,  # a change\n           "))
    changed = {k for k, v in digests().items() if v != before[k]}
    # calibration imports haff's estimator (its other steps may share that import: they rerun after its compute anyway)
    assert {k for k in changed if k[0] != "calibration"} == {("haff", "compute")} and ("calibration", "compute") in changed
    gs.digest.cache_clear()


# -- cluster group jobs in threads -------------------------------------------------
def test_jobs_run_in_threads_through_snakemake_s_execution_settings():
    from snakemake.settings.types import ExecutionSettings

    from granular_gas.studies.entry import run_jobs_in_threads

    class Workflow:
        execution_settings = ExecutionSettings()

    assert Workflow.execution_settings.use_threads is False  # Snakemake's own default, which a group job's process keeps
    assert run_jobs_in_threads(Workflow()) is True
    assert Workflow.execution_settings.use_threads is True
    assert run_jobs_in_threads(object()) is False  # another Snakemake's internals: jobs run in processes


def test_the_regularisation_rule_passes_its_variants_as_records(cfg):
    rule = gs.compute_rule("regularization", cfg, "o")
    variants = rule["params"]["load"]["variants"]
    assert [(v["scene"], v["model"], v["value"], v["ensemble"]) for v in variants] == gp.regularization_variants(cfg)
    assert sorted(rule["input"]) == sorted(f"runs_{v['ensemble']}" for v in variants)  # one input per variant
    for v in variants:
        assert rule["input"][f"runs_{v['ensemble']}"] == gp.ensemble_runs(cfg, "o", v["ensemble"])
