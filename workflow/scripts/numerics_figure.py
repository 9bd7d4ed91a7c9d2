# Thin: the work is granular_gas.jobs.numerics_figure.
from granular_gas import jobs

jobs.numerics_figure(snakemake.input.table, [snakemake.output.png, snakemake.output.pdf], snakemake.log[0])
