# Thin: the work is granular_gas.jobs.stiff.
from granular_gas import jobs

jobs.stiff(snakemake.params.cases, snakemake.output[0], snakemake.log[0])
