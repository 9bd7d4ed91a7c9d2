# Thin: the work is granular_gas.jobs.velocity.
from granular_gas import jobs

jobs.velocity(snakemake.input.runs, snakemake.output[0], snakemake.log[0])
