# Thin: the work is granular_gas.jobs.publish.
from granular_gas import jobs

jobs.publish(snakemake.input.figures, snakemake.input.summary, snakemake.params.gallery, snakemake.params.readme, snakemake.output.flag, snakemake.log[0])
