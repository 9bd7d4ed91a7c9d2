# Thin: the work is granular_gas.jobs.clusters.
from granular_gas import jobs

jobs.clusters(snakemake.input.runs, snakemake.output[0], snakemake.params.gap_fraction, snakemake.params.min_grains, snakemake.log[0])
