# Snakemake reads this profile for every run of this workflow (override with
# --workflow-profile none).  A job's "reason" can list hundreds of input files
# (a figure that reads every run); leaving reasons out keeps the log readable
# (the per-job logs under results/logs/ say what each job did).
quiet: [reason]
# Every rule is a `run:` block calling granular_gas.studies.entry.run_rule:
# with threads, a job is a function call in Snakemake's own process instead of
# a new interpreter (about a second of CPU per job for imports and kernel
# loading; the quick preset's 142 jobs spent most of their time there).  The
# kernels release the GIL, so simulations still run in parallel (entry.py
# says what is serialised and why).
force-use-threads: true
# Jobs are chosen greedily: the default ILP scheduler solves a linear program
# (pulp + CBC) at every "Select jobs", about 590 times in the default study,
# which with --cores 2 buys nothing and cost more CPU than all but the largest scenes.
scheduler: greedy
# Snakemake's job rate limiter (default 100 jobs per 1 s) schedules a 1-s timer
# at every pass of its scheduling loop, and each timer's pass schedules
# another: by the end of the default study hundreds of timers wake the loop
# every second (85,000 timer threads in one run, most of Snakemake's own CPU).
# A 5-s span makes that five times rarer (the limit: 1000 jobs per 5 s, 200 a
# second on average); the price is up to 5 s at the end, where Snakemake
# waits for its last timers.  Measured on the default study from scratch:
# Snakemake's own CPU (outside the jobs) 76 CPU-s with 1 s, 27 with 5 s.
# These keys override a user profile's (--profile profiles/slurm too); give
# --scheduler or --max-jobs-per-timespan on the command line to change them.
max-jobs-per-timespan: 1000/5s
