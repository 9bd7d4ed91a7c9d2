# Each study's compute: inputs -> its tables (CSV).  Analysis of the run files,
# except the engine steps (calibration, late_sticky, resolution, numerics),
# which run their own simulations in memory.  Tables and figures of a study are
# named in granular_gas.studies (TABLES, FIGURES).


rule haff:
    input:
        series=ensemble_series(config["haff_fit"]["ensemble"]),
        figure_series=ensemble_series(config["figures"]["temperature"]["ensemble"], config["figures"]["temperature"]["n"]),
    output:
        **table_outputs("haff"),
    log:
        f"{OUT}/logs/haff.log",
    params:
        step="compute",
        study="haff",
        options=dict(
            depth=config["haff_fit"]["depth"],
            collapse_margin=config["haff_fit"]["collapse_margin"],
            min_points=config["haff_fit"]["min_points"],
            figure_n=config["figures"]["temperature"]["n"],
        ),
        code=gs.digest("haff", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule calibration:
    # an engine step: it runs its own replicate ensembles (kept in memory only)
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        **table_outputs("calibration"),
    log:
        f"{OUT}/logs/calibration.log",
    params:
        step="compute",
        study="calibration",
        options=dict(
            **config["calibration"],
            depth=config["haff_fit"]["depth"],
            collapse_margin=config["haff_fit"]["collapse_margin"],
            min_points=config["haff_fit"]["min_points"],
        ),
        engine=ENGINE,
        code=gs.digest("calibration", "compute"),
    run:
        run_step(input, output, params, log)


rule clusters:
    input:
        runs=ensemble_runs(config["figures"]["clusters"]["ensemble"]),
    output:
        **table_outputs("clusters"),
    log:
        f"{OUT}/logs/clusters.log",
    params:
        step="compute",
        study="clusters",
        options=dict(
            gap_fraction=config["figures"]["clusters"]["gap_fraction"],
            min_grains=config["figures"]["clusters"]["min_grains"],
            seed=gc.figure_seed(config),
        ),
        code=gs.digest("clusters", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule velocity:
    input:
        runs=ensemble_runs(config["figures"]["velocity"]["ensemble"]),
    output:
        **table_outputs("velocity"),
    log:
        f"{OUT}/logs/velocity.log",
    params:
        step="compute",
        study="velocity",
        options=dict(t_omega0=config["figures"]["velocity"]["t_omega0"], tail_cut=config["figures"]["velocity"]["tail_cut"]),
        code=gs.digest("velocity", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule k_windows:
    input:
        **{name: ensemble_series(name) for name in BEYOND["k_windows"]["ensembles"]},
    output:
        **table_outputs("k_windows"),
    log:
        f"{OUT}/logs/k_windows.log",
    params:
        step="compute",
        study="k_windows",
        options=dict(
            windows=BEYOND["k_windows"]["windows"],
            collapse_margin=config["haff_fit"]["collapse_margin"],
            min_points=config["haff_fit"]["min_points"],
        ),
        code=gs.digest("k_windows", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule chaos:
    input:
        series=series_groups(BEYOND["chaos"])[0],
        runs=ensemble_runs(BEYOND["chaos"]),
    output:
        **table_outputs("chaos"),
    log:
        f"{OUT}/logs/chaos.log",
    params:
        step="compute",
        study="chaos",
        load=dict(groups=series_groups(BEYOND["chaos"])[1]),
        code=gs.digest("chaos", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule late_sticky:
    # an engine step: the sticky gas (ballistic aggregation) from the states of the late scene's runs
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        f"{OUT}/tables/late_sticky_runs.csv",
    log:
        f"{OUT}/logs/late_sticky.log",
    params:
        step="late_sticky",
        options=gs.module("late").sticky_options(config),  # from the late runs' own states (paired)
        engine=ENGINE,
        code=gs.digest("late", "compute"),
    run:
        run_step(input, output, params, log)


rule late:
    input:
        runs=[p for _, _, name in LATE_VARIANTS for p in ensemble_runs(name)],
        sticky=rules.late_sticky.output[0],
    output:
        **table_outputs("late"),
    log:
        f"{OUT}/logs/late.log",
    params:
        step="compute",
        study="late",
        load=dict(groups=[(model, value, runs) for model, value, _, runs in late_groups()]),
        options=dict(
            decades=BEYOND["late"]["decades"],
            min_haff_times=BEYOND["late"]["min_haff_times"],
            gap_fraction=BEYOND["late"]["gap_fraction"],
            profile_grains=BEYOND["late"]["profile_grains"],
            local_decades=BEYOND["late"]["local_decades"],
        ),
        code=gs.digest("late", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule shape:
    input:
        runs=ensemble_runs(BEYOND["shape"]),
    output:
        **table_outputs("shape"),
    log:
        f"{OUT}/logs/shape.log",
    params:
        step="compute",
        study="shape",
        load=dict(groups=series_groups(BEYOND["shape"])[1]),
        code=gs.digest("shape", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule regularization:
    input:
        **regularization_inputs(),
    output:
        **table_outputs("regularization"),
    log:
        f"{OUT}/logs/regularization.log",
    params:
        step="compute",
        study="regularization",
        options=dict(scenes=config["regularization_study"]["scenes"], references=gc.regularization_references(config)),
        code=gs.digest("regularization", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule stiff:
    input:
        groups=expand(f"{OUT}/tables/stiff/{{group}}.csv", group=sorted(STIFF)),
    output:
        **table_outputs("stiff"),
    log:
        f"{OUT}/logs/stiff.log",
    params:
        step="compute",
        study="stiff",
        code=gs.digest("stiff", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)


rule resolution:
    # an engine step: the figure-6 case for every t_c and delta (runs kept in memory only)
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        **table_outputs("resolution"),
    log:
        f"{OUT}/logs/resolution.log",
    params:
        step="compute",
        study="resolution",
        options=config["resolution"],
        engine=ENGINE,
        code=gs.digest("resolution", "compute"),
    run:
        run_step(input, output, params, log)


rule numerics:
    # an engine step: it runs its own cases
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        **table_outputs("numerics"),
    log:
        f"{OUT}/logs/numerics.log",
    params:
        step="compute",
        study="numerics",
        options=dict(ledger=config["numerics"]["ledger"], elastic=config["numerics"]["elastic"]),
        engine=ENGINE,
        code=gs.digest("numerics", "compute"),
    run:
        run_step(input, output, params, log)


rule cost:
    input:
        **{f"series_{start}": ensemble_series(name) for start, name in config["error_vs_cpu"]["ensembles"].items()},
    output:
        **table_outputs("cost"),
    log:
        f"{OUT}/logs/cost.log",
    params:
        step="compute",
        study="cost",
        options=dict(
            ladder=config["error_vs_cpu"]["seeds"],
            targets=config["error_vs_cpu"]["targets"],
            depth=config["haff_fit"]["depth"],
            collapse_margin=config["haff_fit"]["collapse_margin"],
            min_points=config["haff_fit"]["min_points"],
        ),
        code=gs.digest("cost", "compute"),
    localrule: True
    run:
        run_step(input, output, params, log)
