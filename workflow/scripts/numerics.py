# Thin: the work is granular_gas.jobs.numerics.
from granular_gas import jobs

jobs.numerics(snakemake.params.spec, snakemake.output.table, snakemake.log[0])
