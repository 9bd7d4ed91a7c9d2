# Simulation: one job per (ensemble, n, alpha, seed) -> a netCDF file.


rule warm_up:
    # compile the kernels once, so that the parallel jobs only read numba's
    # cache and never race to write it (numba issues 4807, 10128)
    output:
        flag=f"{OUT}/logs/numba-warm-{ENGINE}.flag",
    log:
        f"{OUT}/logs/warm_up.log",
    params:
        engine=ENGINE,
    conda:
        ENV
    script:
        "../scripts/warm_up.py"


rule simulate:
    input:
        # ancient: the flag's age must not rerun finished simulations
        warm=ancient(rules.warm_up.output.flag),
    output:
        nc=f"{OUT}/runs/{{ensemble}}/n~{{n}}/alpha~{{alpha}}/seed~{{seed}}.nc",
    log:
        f"{OUT}/logs/simulate/{{ensemble}}/n~{{n}}/alpha~{{alpha}}/seed~{{seed}}.log",
    benchmark:
        f"{OUT}/benchmarks/simulate/{{ensemble}}/n~{{n}}/alpha~{{alpha}}/seed~{{seed}}.tsv"
    params:
        run=run_params,
        engine=ENGINE,
    resources:
        mem_mb=run_mem_mb,
        runtime=run_runtime,
    conda:
        ENV
    script:
        "../scripts/simulate.py"


rule series:
    input:
        seed_runs,
    output:
        f"{OUT}/series/{{ensemble}}/n~{{n}}/alpha~{{alpha}}.nc",
    log:
        f"{OUT}/logs/series/{{ensemble}}/n~{{n}}/alpha~{{alpha}}.log",
    params:
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/series.py"
