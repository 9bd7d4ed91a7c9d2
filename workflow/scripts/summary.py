# Thin: the work is granular_gas.jobs.summary.
from granular_gas import jobs

jobs.summary(snakemake.input.k, snakemake.input.fits, snakemake.input.clusters, snakemake.input.velocity, snakemake.input.benchmarks, snakemake.output[0], snakemake.log[0])
