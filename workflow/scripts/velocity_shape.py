# Thin: the work is granular_gas.jobs.velocity_shape.
from granular_gas import jobs

jobs.velocity_shape(snakemake.params.groups, snakemake.output.table, [snakemake.output.png, snakemake.output.pdf], snakemake.log[0])
