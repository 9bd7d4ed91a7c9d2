# Thin: the work is granular_gas.jobs.figure_k.
from granular_gas import jobs

jobs.figure_k(snakemake.input.k, [snakemake.output.png, snakemake.output.pdf], snakemake.params.style, snakemake.log[0])
