# A small version of every scene, for CI and for trying changes (about a minute
# and a half on 2 cores; the statistics are not meant to be meaningful):
#   snakemake --cores 2 --configfile workflow/presets/quick.yaml
# Values here replace those of config.yaml key by key (nested keys merge).
outdir: results/quick
publish: false
ensembles:
  haff:
    alpha: [0.8, 0.9, 0.95]
    n: [300, 1000]
    grains_per_point: 600
    min_seeds: 2
    haff_times: 3
    record:
      temperature: {points: 121}
  haff_gauss: {alpha: [0.8, 0.9, 0.95], n: [1000], grains_per_point: 1, min_seeds: 2, haff_times: 4}
  haff_ring: {alpha: [0.8, 0.9, 0.95], n: [1000], grains_per_point: 1, min_seeds: 2, haff_times: 4}
  haff_ring_gauss: {alpha: [0.8, 0.9, 0.95], n: [1000], grains_per_point: 1, min_seeds: 2, haff_times: 4}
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
      histogram: {points: 41}
      moments: {points: 41}
  ladder: {n: [100, 1000], min_seeds: 3}
  ladder_gauss: {n: [100, 1000], min_seeds: 3}
  chaos: {n: [10000], min_seeds: 2}
  late: {alpha: [0.7], n: [2000], min_seeds: 2, collision_times: 1000, record: {temperature: {log_points: 150, first: 0.01}, snapshot: [10, 30, 100, 300, 1000]}}
  shape: {alpha: [0.9, 0.99], n: [5000], min_seeds: 2}
figures:
  temperature: {n: 1000}
  velocity: {t_omega0: [0, 10, 30, 60]}
stiff:
  budget: {max_events: 2000000}
calibration: {replicates: 12, points: [[300, 0.8], [300, 0.95], [1000, 0.9]]}
resolution: {case: {n: 200, length: 2000.0}, tau_end: 300, snapshots: [150, 300], t_c: [1.0e-8, 1.0e-4], delta: [1.0e-4], seeds: 1}
numerics:
  ledger: {tau_end: [10, 100, 1000]}
  elastic: {t_end: [10, 100, 1000]}
regularization_study:
  scenes:
    velocity: {kurtosis_tau: [20, 40]}
  tc: [1.0e-8, 1.0e-6]
  cutoff: [1.0e-4, 1.0e-2]
  seeds: 2
error_vs_cpu:
  seeds: [2, 3]
beyond:
  late: {variants: [{regularization: cutoff, value: 3.0e-3, alpha: [0.7]}], decades: 1.0, profile_grains: 2000, sticky_points: 61}
  k_windows:
    windows: {early: [0.0, 0.25], default: [0.0, 1.0], late: [1.0, 2.5]}
