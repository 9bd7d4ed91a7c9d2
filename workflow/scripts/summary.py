# Thin: the work is granular_gas.jobs.summary.
from granular_gas import jobs

tables = {key: snakemake.input[key] for key in snakemake.input.keys() if key != "benchmarks"}
jobs.summary(tables, snakemake.input.benchmarks, snakemake.output[0], snakemake.log[0])
