# The numbers quoted in the README and captions, and the committed gallery.


rule summary:
    input:
        k=rules.k_regression.output[0],
        fits=rules.haff_fits.output[0],
        clusters=rules.clusters.output[0],
        velocity=rules.velocity.output[0],
        stiff=rules.stiff_table.output.table,
        numerics=rules.numerics.output.table,
        soonest=rules.error_vs_cpu.output.soonest,
        k_windows=rules.k_windows.output.table,
        late=rules.physical_time.output.exponents,
        chaos=rules.chaos.output.rates,
        chaos_prediction=rules.chaos.output.prediction,
        shape=rules.velocity_shape.output.table,
        regularization=rules.regularization_convergence.output.table,
        benchmarks=benchmarks(),
    output:
        report(f"{OUT}/summary.json", caption="../report/summary.rst", category="Tables"),
    log:
        f"{OUT}/logs/summary.log",
    params:
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/summary.py"


rule publish:
    # refreshes docs/figures/*.png and the README's results block (publish: true)
    input:
        figures=[f"{OUT}/figures/{f}.png" for f in FIGURES + ACCURACY_FIGURES + BEYOND_FIGURES],
        summary=rules.summary.output[0],
    output:
        flag=f"{OUT}/published.flag",
    log:
        f"{OUT}/logs/publish.log",
    params:
        gallery="docs/figures",
        readme="README.md",
    conda:
        ENV
    script:
        "../scripts/publish.py"
