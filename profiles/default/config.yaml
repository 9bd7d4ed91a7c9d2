# Snakemake reads this profile for every run of this workflow (override with
# --workflow-profile none).  A job's "reason" can list hundreds of input files
# (a figure that reads every run); leaving reasons out keeps the log readable
# (the per-job logs under results/logs/ say what each job did).
quiet: [reason]
