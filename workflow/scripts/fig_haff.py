# Thin: the work is granular_gas.jobs.figure_haff.
from granular_gas import jobs

jobs.figure_haff(snakemake.input.fits, snakemake.input.k, [snakemake.output.png, snakemake.output.pdf], snakemake.params.style, snakemake.log[0])
