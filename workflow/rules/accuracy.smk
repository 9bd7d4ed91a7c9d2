# How far to trust each number, and what it costs: stiff and extreme cases,
# the engine's numerical error, regularisation convergence, error against CPU time.


rule stiff_group:
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        f"{OUT}/tables/stiff/{{group}}.csv",
    log:
        f"{OUT}/logs/stiff/{{group}}.log",
    params:
        cases=stiff_cases_of,
        engine=ENGINE,
    conda:
        ENV
    script:
        "../scripts/stiff.py"


rule stiff_table:
    input:
        expand(f"{OUT}/tables/stiff/{{group}}.csv", group=sorted(STIFF)),
    output:
        table=report(f"{OUT}/tables/stiff_cases.csv", caption="../report/stiff_cases.rst", category="Accuracy"),
        png=report(f"{OUT}/figures/stiff_cases.png", caption="../report/stiff_cases.rst", category="Accuracy"),
        pdf=f"{OUT}/figures/stiff_cases.pdf",
    log:
        f"{OUT}/logs/stiff_table.log",
    params:
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/stiff_table.py"


rule numerics:
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        table=report(f"{OUT}/tables/numerics_error.csv", caption="../report/numerics.rst", category="Accuracy"),
    log:
        f"{OUT}/logs/numerics.log",
    params:
        spec=config["numerics"],
        engine=ENGINE,
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/numerics.py"


rule numerics_figure:
    input:
        table=rules.numerics.output.table,
    output:
        png=report(f"{OUT}/figures/numerics_error.png", caption="../report/numerics.rst", category="Accuracy"),
        pdf=f"{OUT}/figures/numerics_error.pdf",
    log:
        f"{OUT}/logs/numerics_figure.log",
    params:
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/numerics_figure.py"


rule regularization_convergence:
    input:
        **regularization_inputs(),
    output:
        table=report(f"{OUT}/tables/regularization_convergence.csv", caption="../report/regularization.rst", category="Accuracy"),
        curves=f"{OUT}/tables/regularization_curves.csv",
        png=report(f"{OUT}/figures/regularization_convergence.png", caption="../report/regularization.rst", category="Accuracy"),
        pdf=f"{OUT}/figures/regularization_convergence.pdf",
    log:
        f"{OUT}/logs/regularization.log",
    params:
        variants=regularization_variants(),
        scenes=config["regularization_study"]["scenes"],
        analysis=ANALYSIS,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/regularization.py"


rule error_vs_cpu:
    input:
        uniform=ensemble_series(config["error_vs_cpu"]["ensembles"]["uniform"]),
        gaussian=ensemble_series(config["error_vs_cpu"]["ensembles"]["gaussian"]),
        k=ensemble_series(config["error_vs_cpu"]["k_ensemble"]),
        bench_uniform=benchmarks([config["error_vs_cpu"]["ensembles"]["uniform"]]),
        bench_gaussian=benchmarks([config["error_vs_cpu"]["ensembles"]["gaussian"]]),
        bench_k=benchmarks([config["error_vs_cpu"]["k_ensemble"]]),
    output:
        gamma=report(f"{OUT}/tables/gamma_error_vs_cpu.csv", caption="../report/error_vs_cpu.rst", category="Accuracy"),
        k=f"{OUT}/tables/k_error_vs_cpu.csv",
        soonest=report(f"{OUT}/tables/soonest.csv", caption="../report/error_vs_cpu.rst", category="Accuracy"),
        png=report(f"{OUT}/figures/error_vs_cpu.png", caption="../report/error_vs_cpu.rst", category="Accuracy"),
        pdf=f"{OUT}/figures/error_vs_cpu.pdf",
    log:
        f"{OUT}/logs/error_vs_cpu.log",
    params:
        ladder=config["error_vs_cpu"]["seeds"],
        targets=config["error_vs_cpu"]["targets"],
        analysis=ANALYSIS,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/error_vs_cpu.py"
