# Simulation: one job per (ensemble, n, alpha, seed) -> a netCDF file; the
# ensemble series of every (n, alpha).
from granular_gas.studies.entry import install_stop_on_terminate


onstart:
    # after Snakemake's own SIGTERM handler, which would wait for every running job
    install_stop_on_terminate()


rule warm_up:
    # compile the kernels once, so that the parallel jobs only read numba's
    # cache and never race to write it (numba issues 4807, 10128)
    output:
        flag=f"{OUT}/logs/numba-warm-{ENGINE}.flag",
    log:
        f"{OUT}/logs/warm_up.log",
    params:
        step="warm_up",
        engine=ENGINE,
    run:
        run_step(input, output, params, log)


rule simulate:
    # between workflows: with `--cache` and SNAKEMAKE_OUTPUT_CACHE set, a run file is
    # fetched from that folder when its key matches (the run's parameters, the
    # engine's digest and the warm-up's), so a second clone simulates nothing
    cache: "omit-software"
    input:
        # ancient: the flag's age must not rerun finished simulations
        warm=ancient(rules.warm_up.output.flag),
    output:
        nc=f"{OUT}/runs/{gw.RUN_KEY}.nc",
    log:
        gw.run_log_path(OUT),
    params:
        step="simulate",
        run=run_params,
        engine=ENGINE,
    resources:
        mem_mb=run_mem_mb,
        runtime=run_runtime,
    run:
        run_step(input, output, params, log)


rule series:
    input:
        seed_runs,
    output:
        f"{OUT}/series/{gw.POINT_KEY}.nc",
    log:
        f"{OUT}/logs/series/{gw.POINT_KEY}.log",
    params:
        step="series",
        code=gw.source_digest(("analysis/ensemble.py",)),
    localrule: True
    run:
        run_step(input, output, params, log)


rule stiff_group:
    # an engine step: each job runs the stiff cases of one boundary x regularisation
    input:
        warm=ancient(rules.warm_up.output.flag),
    output:
        f"{OUT}/tables/stiff/{{group}}.csv",
    log:
        f"{OUT}/logs/stiff/{{group}}.log",
    params:
        step="stiff_group",
        cases=stiff_cases_of,
        engine=ENGINE,
        code=gs.digest("stiff", "compute"),
    run:
        run_step(input, output, params, log)
