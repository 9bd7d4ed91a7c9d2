# Thin: the work is granular_gas.jobs.figure_clusters.
from granular_gas import jobs

jobs.figure_clusters(snakemake.input.run, snakemake.input.clusters, snakemake.params.seed, [snakemake.output.png, snakemake.output.pdf], snakemake.params.style, snakemake.log[0])
