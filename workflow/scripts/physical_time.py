# Thin: the work is granular_gas.jobs.physical_time.
from granular_gas import jobs

jobs.physical_time(
    snakemake.params.variants, snakemake.params.decades, snakemake.output.curves,
    snakemake.output.exponents, [snakemake.output.png, snakemake.output.pdf], snakemake.log[0],
)
