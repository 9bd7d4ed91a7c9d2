# Each study's compute: its inputs -> its tables (CSV), one rule per study,
# made from the study module's declarations (granular_gas.studies.compute_rule:
# rule_inputs, rule_load, rule_options, ENGINE_STEP).  An engine step runs its
# own simulations in memory: it waits for the compiled kernels, carries the
# engine's digest and may go to a cluster node; the others read run files.
#
# The loop's body is indented by two so that the run block's text (which
# Snakemake's code trigger records and compares, indentation included) is the
# same as a rule written at the top level.

for _study in ACTIVE:
  _compute = gs.compute_rule(_study, CFG, OUT)

  rule:
    name:
      _study
    input:
      **_compute["input"],
      **({"warm": ancient(rules.warm_up.output.flag)} if _compute["engine"] else {}),
    output:
      **table_outputs(_study),
    log:
      f"{OUT}/logs/{_study}.log",
    params:
      **_compute["params"],
    localrule: not _compute["engine"]
    run:
        run_step(input, output, params, log)


rule late_sticky:
    # an engine step: the sticky gas (ballistic aggregation) from the late scene's own states (paired)
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        gp.table_path(OUT, "late_sticky_runs"),
    log:
        f"{OUT}/logs/late_sticky.log",
    params:
        step="late_sticky",
        options=gs.module("late").sticky_options(CFG),
        engine=ENGINE,
        code=gs.digest("late", "compute"),
    run:
        run_step(input, output, params, log)
