# The default study plus the convergence checks too costly to run by default:
#   snakemake --cores 2 --configfile workflow/presets/checks.yaml
# Same outdir as the default: only the checks' own runs are added (and the
# studies that read them rerun); a later default run drops their rows again.
# Values here replace those of config.yaml key by key (nested keys merge,
# lists are replaced).  For the default study only: quick.yaml has its own
# small delta check.  Several files go after one --configfile (a repeated
# --configfile keeps only the last); there the later file wins, and after
# quick.yaml this preset is refused (its alpha is not in quick's late scene).
publish: false                     # the README's block comes from the default run
calibration:
  # the default's calibration points and the costly ones (n = 10^5 at
  # alpha = 0.98, n = 10^6 at alpha = 0.6): about 2e9 more collisions; the
  # calibration reruns as a whole (and the haff study with it)
  points: [[1000, 0.6], [1000, 0.9], [1000, 0.98], [3000, 0.8], [10000, 0.6], [10000, 0.9], [10000, 0.98], [100000, 0.6], [100000, 0.9],
           [100000, 0.98], [1000000, 0.6]]
ensembles:
  late:
    # the late regime at the published n as well (10 seeds per alpha at n = 10^5 and
    # their sticky gas, the costliest part of this preset): rows of tables/late_exponent.csv per n
    n: [30000, 100000]
beyond:
  late:
    # the late-time exponent at a smaller velocity cutoff, paired by seed
    # with the scene's runs (same seed stream): 10 runs per n to
    # t omega0 = 10^4, adding the row "cutoff 0.003" to
    # tables/late_exponent.csv (paired_diff: beta(0.003) - beta(0.01))
    variants:
      - {regularization: cutoff, value: 3.0e-3, alpha: [0.9]}
