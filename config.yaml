# The default study: every figure of the paper, with n far beyond it.
# Each key is documented (meaning, default) in src/granular_gas/config.schema.yaml,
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
    grains_per_point: 12000        # seeds per (n, alpha) = max(min_seeds, ceil(this / n))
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
    min_seeds: 8                   # as many as the regularisation study's variants: 8 pairs each
    tau_end: 2000
    regularization: tc
    # t_c in physical time (units L/n / v_max = 10 here); collisions of a grain
    # closer than this to its previous one are elastic (Luding & McNamara 1998).
    # The paired regularisation study (tables/regularization_paired.csv, same
    # initial states; its numbers are in the README's results block) compares
    # t_c from 1e-10 to 1e-2: ln T at equal tau and the cluster fraction grow
    # with t_c, so the clusters of figure 6 belong to the TC model at this t_c.
    t_c: 1.0e-8
    record:
      temperature: {points: 201}
      snapshot: [2000]
  ladder:
    description: 2 gamma at alpha = 0.9 over a ladder of n and seeds (error against CPU time)
    boundary: walls
    init: uniform
    length_per_grain: 1.0
    alpha: [0.9]
    n: [1000, 10000, 100000, 1000000]
    grains_per_point: 1
    min_seeds: 8
    haff_times: 1.5                # the fit window is the first e-fold (1/k Haff times)
    record:
      temperature: {points: 121}
  ladder_gauss:
    description: as ladder, from a Gaussian start
    boundary: walls
    init: gaussian
    length_per_grain: 1.0
    alpha: [0.9]
    n: [1000, 10000, 100000, 1000000]
    grains_per_point: 1
    min_seeds: 8
    haff_times: 1.5
    record:
      temperature: {points: 121}
  haff_gauss:
    description: As haff, from a Gaussian start with the same T0 (k against n, by fit window)
    boundary: walls
    init: gaussian
    length_per_grain: 1.0
    alpha: [0.6, 0.7, 0.8, 0.9, 0.95, 0.98]
    n: [10000, 100000]             # k does not depend on n (figure 5): two suffice here
    grains_per_point: 1
    min_seeds: 3
    haff_times: 5
    record:
      temperature: {points: 201}
  haff_ring:
    description: As haff, on a ring
    boundary: periodic
    init: uniform
    length_per_grain: 1.0
    alpha: [0.6, 0.7, 0.8, 0.9, 0.95, 0.98]
    n: [10000, 100000]             # k does not depend on n (figure 5): two suffice here
    grains_per_point: 1
    min_seeds: 3
    haff_times: 5
    record:
      temperature: {points: 201}
  haff_ring_gauss:
    description: As haff, on a ring from a Gaussian start
    boundary: periodic
    init: gaussian
    length_per_grain: 1.0
    alpha: [0.6, 0.7, 0.8, 0.9, 0.95, 0.98]
    n: [10000, 100000]             # k does not depend on n (figure 5): two suffice here
    grains_per_point: 1
    min_seeds: 3
    haff_times: 5
    record:
      temperature: {points: 201}
  chaos:
    description: Molecular-chaos test on a ring (no wall losses), up to the collapse
    boundary: periodic
    init: uniform
    length_per_grain: 1.0
    alpha: [0.7, 0.9]
    n: [100000]
    grains_per_point: 1
    min_seeds: 3
    haff_times: 8
    record:
      temperature: {points: 161}
      moments: {points: 41}
  late:
    description: The late-time regime on a ring (Ben-Naim et al. 1999), to a fixed physical time, velocity cutoff
    boundary: periodic
    init: uniform
    length_per_grain: 1.0
    alpha: [0.5, 0.7, 0.9]
    # 10 seeds per alpha at n = 3*10^4 cost about what 3 at 10^5 did; about 100 clusters
    # remain at t_end (the local exponent shows where that matters); n = 10^5 is in
    # workflow/presets/checks.yaml
    n: [30000]
    grains_per_point: 1
    min_seeds: 10
    collision_times: 10000         # t_end = 10^4 / omega0: two decades past 10 Haff times at alpha = 0.9
    tau_end: 100000                # a safety cap only, far above the tau the runs reach by t_end
    # Ben-Naim et al.'s own regularisation and the cheapest here: collisions
    # slower than delta are elastic.  At t omega0 = 10^4 the rms velocity is
    # still ~2 delta; the paired variant delta = 3e-3 (workflow/presets/checks.yaml)
    # checks that the exponent does not depend on it.
    regularization: cutoff
    delta: 1.0e-2
    final_state: true              # the velocity profile and cluster masses at t_end
    record:
      temperature: {log_points: 300, first: 0.01}
      snapshot: [1, 3, 10, 30, 100, 300, 1000, 3000, 10000, 30000]   # cluster masses (only those reached by t_end)
  shape:
    description: The velocity distribution's shape at equal cooling stages for several alpha (TC past collapses)
    boundary: walls
    init: uniform
    length_per_grain: 1.0
    alpha: [0.8, 0.9, 0.95, 0.99]
    n: [30000]
    grains_per_point: 1
    min_seeds: 3
    haff_times: 4
    regularization: tc
    t_c: 1.0e-8
    record:
      histogram: {haff: [0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0]}
      moments: {haff: [0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0]}   # kurtosis from the grains
      histogram_bins: 80
      histogram_range: 4.0
  velocity:
    description: The paper's figure-7 case (alpha = 0.95, n = L = 3*10^4), TC model past its collapse
    boundary: walls
    init: uniform
    length_per_grain: 1.0
    alpha: [0.95]
    n: [30000]
    grains_per_point: 960000       # 32 seeds: the tail fraction P(|c| > 3) varies several-fold between seeds
    min_seeds: 4
    tau_end: 100
    regularization: tc
    t_c: 1.0e-8                    # as for figure 6: inside the plateau of the regularisation study
    record:
      temperature: {points: 201}
      # every tau: figure 7 reads each seed at equal physical time, between two records
      histogram: {points: 101}
      moments: {points: 101}       # kurtosis from the grains
      histogram_bins: 80
      histogram_range: 4.0

haff_fit:
  ensemble: haff
  depth: [0.0, 1.0]                # fit where ln(T0/T) of the ensemble mean lies in this range
  collapse_margin: 0.9             # and tau < margin * (earliest collapse onset among seeds)

figures:
  temperature: {ensemble: haff, n: 10000}     # figures 2 and 3
  clusters: {ensemble: cluster, seed: 0, gap_fraction: 0.1, min_grains: 10}
  # figure 7 at these physical times t omega0 (initial collision times; the
  # clock stalls at about 390-420 in this case), and at each seed's stall
  velocity: {ensemble: velocity, t_omega0: [0, 5, 10, 20, 40, 70, 100, 150, 200, 250, 300]}
  style: {cmap: viridis}

# -- how far to trust each number, and what it costs ---------------------------
calibration:
  # the fitted ensemble's own estimator (its seed count, record grid and fit
  # window) at published points spread over n and alpha, on independent
  # replicates (seed stream calibration/<ensemble>, shared with no run): the
  # scatter of 2 gamma over them is what each quoted se must be (relative
  # error of each ratio ~ 1/sqrt(2(R - 1)): R is chosen so that a point whose
  # true ratio is 1 seldom falls outside the accepted range by chance, a
  # three-sigma margin; at two sigma one of nine points often did).  The variance
  # model is fitted to that scatter and the haff study quotes its errors from
  # it.  The costly points (n = 10^5 at alpha = 0.98, n = 10^6) are added by
  # workflow/presets/checks.yaml.
  ensemble: haff                   # the published ensemble (haff_fit.ensemble) whose points are replicated
  replicates: 440
  haff_times: 1.5                  # the replicate runs end here, past the fit window (the first e-fold: 1/k Haff times)
  points: [[1000, 0.6], [1000, 0.9], [1000, 0.98], [3000, 0.8], [10000, 0.6], [10000, 0.9], [10000, 0.98], [100000, 0.6], [100000, 0.9]]

stiff:
  # one case per variation x boundary x regularisation, each a single run that
  # must end by its budget with a readable status (tables/stiff_cases.csv); an
  # event budget only: a wall-clock one would make the table depend on the load
  base: {n: 1000, length_per_grain: 1.0, alpha: 0.9, v_max: 1.0, tau_end: 100}
  budget: {max_events: 20000000}
  boundaries: [walls, periodic]
  regularizations:
    none: {}
    tc: {t_c_rel: 1.0e-6}          # t_c in units of the initial mean free time (L/n)/v_max
    cutoff: {delta_rel: 1.0e-6}    # delta in units of v_max
  variations:
    "base (n = 1000, alpha = 0.9)": {}
    "alpha = 1": {alpha: 1.0}
    "alpha = 0.999999": {alpha: 0.999999}
    "alpha = 0.5": {alpha: 0.5}
    "alpha = 0.1": {alpha: 0.1}
    "alpha = 0.05": {alpha: 0.05}
    "alpha = 0.01": {alpha: 0.01}
    "n = 1": {n: 1}
    "n = 2": {n: 2}
    "n = 3": {n: 3}
    "n = 10^6": {n: 1000000, tau_end: 5}
    "dense: L = 1e-9 n": {length_per_grain: 1.0e-9}
    "dilute: L = 1e12": {length: 1.0e12}
    "v_max = 1e-200": {v_max: 1.0e-200}
    "v_max = 1e150": {v_max: 1.0e150}
    "n = 20 to tau = 10^4": {n: 20, tau_end: 10000}
    "n = 1000 to tau = 10^4": {tau_end: 10000}

resolution:
  # the figure-6 case regularised by every t_c and delta: zero-time collisions,
  # smallest gaps, collisions per unit time (tables/resolution.csv)
  case: {n: 1000, length: 10000.0, alpha: 0.9, boundary: walls, init: uniform}
  tau_end: 2000
  snapshots: [250, 500, 750, 1000, 1250, 1500, 1750, 2000]
  t_c: [1.0e-10, 1.0e-8, 1.0e-6, 1.0e-4, 1.0e-2]
  delta: [1.0e-8, 1.0e-6, 1.0e-4, 1.0e-2]
  seeds: 2

numerics:
  # alpha = 0.9 with 20 grains (too few to collapse): the energy ledger as T falls
  ledger: {base: {n: 20, length: 20.0, alpha: 0.9, seed: 1}, tau_end: [10, 100, 1000, 10000, 100000]}
  # alpha = 1 between walls: positions against the exact (ghost-particle) solution
  elastic: {base: {n: 1000, length: 1000.0, alpha: 1.0, seed: 1}, t_end: [10, 100, 1000, 10000, 100000]}

regularization_study:
  # the figure-6 and figure-7 ensembles rerun with each t_c (TC) and delta (cutoff)
  scenes:
    cluster: {gap_fraction: 0.1, min_grains: 10}
    velocity: {kurtosis_tau: [40, 100]}
  tc: [1.0e-10, 1.0e-8, 1.0e-6, 1.0e-4, 1.0e-2]
  cutoff: [1.0e-8, 1.0e-6, 1.0e-4, 1.0e-2]
  seeds: 8                         # per variant, paired with the scene's own first 8 seeds

error_vs_cpu:
  ensembles: {uniform: ladder, gaussian: ladder_gauss}   # 2 gamma at one alpha
  seeds: [2, 4, 8]
  targets: [0.01, 0.003, 0.001]

# -- physics beyond the paper ---------------------------------------------------
beyond:
  k_windows:
    ensembles: [haff, haff_gauss, haff_ring, haff_ring_gauss]
    windows:                      # cooling depth ln(T0/T) of the ensemble mean
      early: [0.0, 0.25]
      default: [0.0, 1.0]
      late: [1.0, 3.0]
  chaos: chaos
  late:
    ensemble: late
    # paired variants (same seed stream): the delta = 3e-3 check costs about as much
    # as the scene's own runs, so it lives in workflow/presets/checks.yaml
    variants: []
    decades: 2.0                   # fit T ~ t^-beta over the last two decades of t before t_end
    min_haff_times: 10.0           # ... which must start after 10 Haff times (else flagged)
    gap_fraction: 0.1              # clusters: separated by gaps > 0.1 L/n
    profile_grains: 10000
    sticky_points: 161
  shape: shape
