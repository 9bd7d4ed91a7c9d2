# Thin: the work is granular_gas.jobs.series.
from granular_gas import jobs

jobs.series(snakemake.input, snakemake.output[0], snakemake.log[0])
