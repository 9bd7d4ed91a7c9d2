# Thin: the work is granular_gas.jobs.error_vs_cpu.
from granular_gas import jobs

jobs.error_vs_cpu(
    {"uniform": snakemake.input.uniform, "gaussian": snakemake.input.gaussian},
    {"uniform": snakemake.input.bench_uniform, "gaussian": snakemake.input.bench_gaussian},
    snakemake.input.k, snakemake.input.bench_k, snakemake.params.ladder, snakemake.params.targets,
    snakemake.output.gamma, snakemake.output.k, snakemake.output.soonest, [snakemake.output.png, snakemake.output.pdf],
    snakemake.log[0],
)
