# The default study: every figure of the paper, with n far beyond it.
# Each key is documented (meaning, default) in workflow/schemas/config.schema.yaml,
# which is checked before any job runs.  Lighter variant: workflow/presets/quick.yaml.

outdir: results
# also refresh the committed gallery (docs/figures) and the README's numbers
publish: true

# An ensemble is a family of runs differing only in (n, alpha, seed).
ensembles:
  haff:
    description: Free cooling from the paper's uniform start, T(tau) only (figures 2-5)
    boundary: walls
    init: uniform
    length_per_grain: 1.0          # L = n (density 1; point grains: only L/n sets the time unit)
    alpha: [0.6, 0.7, 0.8, 0.9, 0.95, 0.98]
    n: [1000, 3000, 10000, 30000, 100000, 300000, 1000000]
    grains_per_point: 24000        # seeds per (n, alpha) = max(min_seeds, ceil(this / n))
    min_seeds: 3
    haff_times: 8                  # tau_end = haff_times / (1 - alpha^2); runs stop earlier at a collapse
    regularization: none           # no collapse inside the fit window, so none is needed
    record:
      temperature: {points: 321}
  cluster:
    description: The paper's figure-6 case, run past its collapse with the TC model
    boundary: walls
    init: uniform
    length_per_grain: 10.0         # n = 1000, L = 10^4
    alpha: [0.9]
    n: [1000]
    grains_per_point: 1000
    min_seeds: 4
    tau_end: 2000
    regularization: tc
    # t_c in physical time (units L/n / v_max = 10 here); collisions of a grain
    # closer than this to its previous one are elastic (Luding & McNamara 1998)
    t_c: 1.0e-6
    record:
      temperature: {points: 201}
      snapshot: [2000]
  velocity:
    description: The paper's figure-7 case (alpha = 0.95, n = L = 3*10^4), TC model past its collapse
    boundary: walls
    init: uniform
    length_per_grain: 1.0
    alpha: [0.95]
    n: [30000]
    grains_per_point: 240000
    min_seeds: 4
    tau_end: 100
    regularization: tc
    t_c: 1.0e-6
    record:
      temperature: {points: 201}
      histogram: [0, 2, 5, 10, 15, 20, 30, 40, 50, 60, 80, 100]
      histogram_bins: 80
      histogram_range: 4.0

haff_fit:
  ensemble: haff
  depth: [0.0, 1.0]                # fit where ln(T0/T) of the ensemble mean lies in this range
  collapse_margin: 0.9             # and tau < margin * (earliest collapse onset among seeds)

figures:
  temperature: {ensemble: haff, n: 10000}     # figures 2 and 3
  clusters: {ensemble: cluster, seed: 0, gap_fraction: 0.1, min_grains: 10}
  velocity: {ensemble: velocity}
  style: {cmap: viridis}
