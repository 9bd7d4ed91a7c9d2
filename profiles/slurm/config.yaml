# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --profile profiles/slurm
# The workflow profile (profiles/default) applies as well, and its keys win
# over these (scheduler, max-jobs-per-timespan, ...; the command line wins over both).
# Point it at your cluster by editing default-resources below (or pass
# --default-resources slurm_partition=P slurm_account=A on the command line).
executor: slurm
jobs: 100                      # SLURM jobs in flight at once
latency-wait: 60               # shared file systems can be slow to show outputs
restart-times: 1               # a retry doubles memory and time (see run_mem_mb, run_runtime)
printshellcmds: false
# Group jobs take the sum of their members' resources for members that can run
# in parallel, up to this many cores: 1 runs a group's simulations in series on
# one core (and local rules one at a time).  Raise it to fill bigger nodes.
cores: 1

default-resources:
  # slurm_partition: "mypartition"  # your partition (left out: the cluster's default)
  # slurm_account: "myproject" # your account, where the cluster needs one
  mem_mb: 1000
  runtime: 10                  # minutes

# Every simulation sizes its own memory and run time from its n and tau_end
# (workflow/rules/common.smk: run_mem_mb, run_runtime, measured with
# bench/bench_engine.py).  Many short runs are batched into fewer submissions:
# 20 independent simulate jobs per SLURM job, run in series inside it.
groups:
  - simulate=simulations
group-components:
  - simulations=20
