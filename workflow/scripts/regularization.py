# Thin: the work is granular_gas.jobs.regularization.
from granular_gas import jobs

jobs.regularization(
    snakemake.params.variants, snakemake.params.scenes, snakemake.output.table, snakemake.output.curves,
    [snakemake.output.png, snakemake.output.pdf], snakemake.log[0],
)
