# Thin: the work is granular_gas.jobs.warm_up.
from granular_gas import jobs

jobs.warm_up(snakemake.output.flag, snakemake.log[0])
