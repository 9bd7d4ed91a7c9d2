# Thin: the work is granular_gas.jobs.k_regression.
from granular_gas import jobs

jobs.k_regression(snakemake.input.fits, snakemake.output[0], snakemake.log[0])
