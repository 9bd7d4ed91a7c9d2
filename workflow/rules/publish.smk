# The numbers quoted in the README: each study's summary, their merge, the
# README block (the studies' renders), and the committed gallery.

rule summarise:
    input:
        unpack(study_tables),
    output:
        f"{OUT}/summaries/{{study}}.json",
    log:
        f"{OUT}/logs/summaries/{{study}}.log",
    params:
        step="summarise",
        study="{study}",
        code=summarise_digest,
    localrule: True
    run:
        run_step(input, output, params, log)


rule summary:
    input:
        SUMMARIES,
    output:
        report(f"{OUT}/summary.json", caption="../report/summary.rst", category="Tables"),
    log:
        f"{OUT}/logs/summary.log",
    params:
        step="merge",
    localrule: True
    run:
        run_step(input, output, params, log)


rule readme_block:
    input:
        SUMMARIES,
    output:
        block=f"{OUT}/readme_block.md",
        page=f"{OUT}/results.md",
    log:
        f"{OUT}/logs/readme_block.log",
    params:
        step="render",
        code=RENDER_DIGEST,
    localrule: True
    run:
        run_step(input, output, params, log)


rule timings:
    # machine-dependent, so kept out of the published block
    input:
        gp.all_runs(CFG, OUT),
    output:
        f"{OUT}/timings.json",
    log:
        f"{OUT}/logs/timings.log",
    params:
        step="timings",
    localrule: True
    run:
        run_step(input, output, params, log)


rule publish:
    # refreshes docs/figures/*.png, the README's results block and docs/results.md (publish: true).
    # Only the flag is an output: Snakemake would delete the committed gallery
    # if this job failed; the step writes the gallery and README atomically.
    input:
        figures=GALLERY,
        block=rules.readme_block.output.block,
        page=rules.readme_block.output.page,
    output:
        flag=f"{OUT}/published.flag",
    log:
        f"{OUT}/logs/publish.log",
    params:
        step="publish",
        gallery="docs/figures",
        readme="README.md",
        results="docs/results.md",
    localrule: True
    run:
        run_step(input, output, params, log)
