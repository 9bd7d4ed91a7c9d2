# Thin: the work is granular_gas.jobs.figure_velocity.
from granular_gas import jobs

jobs.figure_velocity(snakemake.input.pooled, [snakemake.output.png, snakemake.output.pdf], snakemake.params.style, snakemake.log[0])
