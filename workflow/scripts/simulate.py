# Thin: the work is granular_gas.jobs.simulate.
from granular_gas import jobs

jobs.simulate(snakemake.params.run, snakemake.output.nc, snakemake.log[0])
