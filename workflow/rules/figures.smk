# Each study's figures (PNG and PDF), from its tables only: a change of
# plotting code or style reruns these and nothing upstream.

for _study in ACTIVE:

    rule:
        name:
            f"{_study}_figures"
        input:
            **tables_of(_study),
        output:
            **figure_outputs(_study),
        log:
            f"{OUT}/logs/figures/{_study}.log",
        params:
            step="plot",
            study=_study,
            style=STYLE,
            code=gs.digest(_study, "plot"),
        localrule: True
        run:
            run_step(input, output, params, log)
