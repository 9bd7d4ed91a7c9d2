# Thin: the work is granular_gas.jobs.chaos.
from granular_gas import jobs

jobs.chaos(
    snakemake.input.series, snakemake.params.groups, snakemake.output.rates, snakemake.output.prediction,
    [snakemake.output.png, snakemake.output.pdf], snakemake.log[0],
)
