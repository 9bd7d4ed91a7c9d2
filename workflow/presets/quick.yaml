# A small version of every scene, for CI and for trying changes:
#   snakemake --cores 2 --configfile workflow/presets/quick.yaml
# Values here replace those of config.yaml key by key.
outdir: results/quick
publish: false
ensembles:
  haff:
    alpha: [0.7, 0.8, 0.9, 0.95]
    n: [300, 1000, 3000]
    grains_per_point: 1000
    min_seeds: 2
    haff_times: 3
    record:
      temperature: {points: 121}
  cluster:
    n: [200]
    grains_per_point: 200
    min_seeds: 2
    tau_end: 300
    record:
      snapshot: [300]
  velocity:
    n: [3000]
    grains_per_point: 3000
    min_seeds: 2
    tau_end: 40
    record:
      histogram: [0, 5, 10, 20, 40]
figures:
  temperature: {n: 1000}
