# Thin: the work is granular_gas.jobs.figure_temperature (figures 2 and 3).
from granular_gas import jobs

jobs.figure_temperature(
    snakemake.input.series,
    snakemake.input.get("fits"),
    [snakemake.output.png, snakemake.output.pdf],
    snakemake.rule == "fig3_log_temperature",
    snakemake.params.style,
    snakemake.log[0],
)
