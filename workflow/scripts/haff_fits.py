# Thin: the work is granular_gas.jobs.haff_fits.
from granular_gas import jobs

jobs.haff_fits(snakemake.input, snakemake.output[0], snakemake.params.depth, snakemake.params.collapse_margin, snakemake.params.min_points, snakemake.log[0])
