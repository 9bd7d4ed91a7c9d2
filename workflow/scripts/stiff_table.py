# Thin: the work is granular_gas.jobs.stiff_table.
from granular_gas import jobs

jobs.stiff_table(snakemake.input, snakemake.output.table, [snakemake.output.png, snakemake.output.pdf], snakemake.log[0])
