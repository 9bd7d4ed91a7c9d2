# Physics beyond the paper: why k < 1, molecular chaos, physical-time cooling,
# and the shape of the velocity distribution.

rule k_windows:
    input:
        **{name: ensemble_series(name) for name in BEYOND["k_windows"]["ensembles"]},
    output:
        table=report(f"{OUT}/tables/k_windows.csv", caption="../report/k_windows.rst", category="Beyond the paper"),
        png=report(f"{OUT}/figures/k_windows.png", caption="../report/k_windows.rst", category="Beyond the paper"),
        pdf=f"{OUT}/figures/k_windows.pdf",
    log:
        f"{OUT}/logs/k_windows.log",
    params:
        windows=BEYOND["k_windows"]["windows"],
        collapse_margin=config["haff_fit"]["collapse_margin"],
        min_points=config["haff_fit"]["min_points"],
        analysis=ANALYSIS,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/k_windows.py"


rule chaos:
    input:
        series=series_groups(BEYOND["chaos"])[0],
        runs=ensemble_runs(BEYOND["chaos"]),
    output:
        rates=report(f"{OUT}/tables/chaos_rates.csv", caption="../report/chaos.rst", category="Beyond the paper"),
        prediction=f"{OUT}/tables/chaos_prediction.csv",
        png=report(f"{OUT}/figures/molecular_chaos.png", caption="../report/chaos.rst", category="Beyond the paper"),
        pdf=f"{OUT}/figures/molecular_chaos.pdf",
    log:
        f"{OUT}/logs/chaos.log",
    params:
        groups=series_groups(BEYOND["chaos"])[1],
        analysis=ANALYSIS,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/chaos.py"


rule physical_time:
    input:
        series=[p for _, name in PHYSICAL_VARIANTS for p in series_groups(name)[0]],
        runs=[p for _, name in PHYSICAL_VARIANTS for p in ensemble_runs(name)],
    output:
        curves=f"{OUT}/tables/physical_time_curves.csv",
        exponents=report(f"{OUT}/tables/late_exponent.csv", caption="../report/physical_time.rst", category="Beyond the paper"),
        png=report(f"{OUT}/figures/physical_time.png", caption="../report/physical_time.rst", category="Beyond the paper"),
        pdf=f"{OUT}/figures/physical_time.pdf",
    log:
        f"{OUT}/logs/physical_time.log",
    params:
        variants=[(t_c, series_groups(name)) for t_c, name in PHYSICAL_VARIANTS],
        decades=BEYOND.get("late_decades", 1.0),
        analysis=ANALYSIS,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/physical_time.py"


rule velocity_shape:
    input:
        runs=ensemble_runs(BEYOND["shape"]),
    output:
        table=report(f"{OUT}/tables/velocity_shape.csv", caption="../report/velocity_shape.rst", category="Beyond the paper"),
        png=report(f"{OUT}/figures/velocity_shape.png", caption="../report/velocity_shape.rst", category="Beyond the paper"),
        pdf=f"{OUT}/figures/velocity_shape.pdf",
    log:
        f"{OUT}/logs/velocity_shape.log",
    params:
        groups=series_groups(BEYOND["shape"])[1],
        analysis=ANALYSIS,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/velocity_shape.py"
