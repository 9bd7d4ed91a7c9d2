# Thin: the work is granular_gas.jobs.k_windows.
from granular_gas import jobs

jobs.k_windows(
    {name: list(snakemake.input[name]) for name in snakemake.input.keys()}, snakemake.params.windows,
    snakemake.params.collapse_margin, snakemake.params.min_points, snakemake.output.table,
    [snakemake.output.png, snakemake.output.pdf], snakemake.log[0],
)
