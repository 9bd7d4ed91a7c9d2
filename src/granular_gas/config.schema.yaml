$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the granular-gas workflow.  Every key is checked before any
  job runs; a bad key or value stops the run with a message naming it.
type: object
additionalProperties: false
properties:
  outdir:
    type: string
    description: >
      Folder for every result (runs, series, tables, figures, logs): a relative path inside the
      working directory (no empty, '.' or '..' component, no trailing /) or an explicit absolute path.
    pattern: "^/?[A-Za-z0-9_+-][A-Za-z0-9_.+-]*(/[A-Za-z0-9_+-][A-Za-z0-9_.+-]*)*$"
    default: results
  publish:
    type: boolean
    description: Also refresh the committed gallery (docs/figures/*.png) and the README's block of numbers.
    default: false

  ensembles:
    type: object
    description: >
      Named families of runs that differ only in (n, alpha, seed).  A name is a folder under runs/:
      letters, digits, _ . + -, not starting with . or -.
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_][A-Za-z0-9_.+-]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [boundary, init, length_per_grain, alpha, n, grains_per_point, min_seeds]
      properties:
        description: {type: string, description: What the ensemble is for.}
        boundary: {enum: [walls, periodic], description: Reflecting walls at 0 and L, or a ring of circumference L.}
        init: {enum: [uniform, gaussian], description: "Initial velocities: uniform in [-v_max, v_max] (the paper) or Gaussian with the same T0."}
        length_per_grain: {type: number, exclusiveMinimum: 0, description: "L = n * length_per_grain (the mean gap)."}
        alpha:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: number, exclusiveMinimum: 0, maximum: 1}
          description: Grain-grain restitution coefficients, in (0, 1].
        wall_alpha: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Wall restitution (default: alpha)."}
        n:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: integer, minimum: 1}
          description: Numbers of grains.
        grains_per_point: {type: integer, minimum: 1, description: "Seeds per (n, alpha) = max(min_seeds, ceil(grains_per_point / n)), so that the statistics are alike across n."}
        min_seeds: {type: integer, minimum: 1, description: Fewest seeds per (n, alpha); at least 2 for an error bar from the scatter.}
        first_seed: {type: integer, minimum: 0, default: 0, description: Seeds are first_seed, first_seed + 1, ...}
        seed_stream: {type: string, pattern: "^[A-Za-z0-9_.+-]+$", description: "Name of the ensemble's stream of seeds (default: its own name); every (stream, n, alpha, seed index) draws independent random numbers, and ensembles sharing a stream start from the same states (paired comparisons)."}
        tau_end: {type: number, minimum: 0, description: "End of every run, in tau = 2N/n (give this or haff_times)."}
        haff_times: {type: number, exclusiveMinimum: 0, description: "End of the runs in Haff times: tau_end = haff_times / (1 - alpha^2)."}
        collision_times: {type: number, exclusiveMinimum: 0, description: "End of the runs in physical time, in initial collision times: t_end = collision_times / omega0, omega0 = (n/L) <|v_i - v_j|> at t = 0. Alone, or with tau_end (or haff_times) as a cap: whichever comes first."}
        max_events: {type: integer, minimum: 1, description: Event budget per run (a safety net; default none).}
        regularization: {enum: [none, tc, cutoff], default: none, description: "Against inelastic collapse: the TC model or a relative-velocity cutoff."}
        t_c: {type: number, exclusiveMinimum: 0, description: "TC model contact time (physical time units); only with regularization: tc."}
        delta: {type: number, exclusiveMinimum: 0, description: "Velocity cutoff (physical velocity units); only with regularization: cutoff."}
        on_collapse: {enum: [stop, continue], default: stop, description: What a run does at a detected collapse.}
        final_state: {type: boolean, default: false, description: "Also store each run's final positions and velocities (x_final, v_final)."}
        record:
          type: object
          additionalProperties: false
          description: "What each run records (nothing else is stored). A grid is {points: K} (K points on [0, tau_end]), {step: d}, or a list of tau."
          properties:
            temperature: {$ref: "#/$defs/grid"}
            snapshot: {$ref: "#/$defs/grid"}
            histogram: {$ref: "#/$defs/grid"}
            moments: {$ref: "#/$defs/grid"}
            histogram_bins: {type: integer, minimum: 1, default: 80}
            histogram_range: {type: number, exclusiveMinimum: 0, default: 4.0, description: "Histograms of v/sqrt(T) on [-range, range]."}
      oneOf:
        - required: [tau_end]
        - required: [haff_times]
        - required: [collision_times]
          not: {anyOf: [{required: [tau_end]}, {required: [haff_times]}]}
      allOf:
        - if: {properties: {regularization: {const: tc}}, required: [regularization]}
          then: {required: [t_c]}
        - if: {properties: {regularization: {const: cutoff}}, required: [regularization]}
          then: {required: [delta]}

  calibration:
    type: object
    additionalProperties: false
    required: [ensemble, replicates, haff_times, points]
    description: "The error-calibration scene: the fitted ensemble's own estimator repeated on independent replicates at published points (tables/error_calibration.csv); the variance model of the quoted errors is fitted to their scatter (tables/variance_calibration.csv)."
    properties:
      ensemble: {type: string, description: "The ensemble whose points are replicated: its seed count, record grid and run settings (the fitted one, haff_fit.ensemble, for calibrated errors)."}
      replicates: {type: integer, minimum: 3, description: "Independent replicates per point (the relative error of each ratio is about 1/sqrt(2(R-1)): 201 for 5 %)."}
      haff_times: {type: number, exclusiveMinimum: 0, description: "Length of the replicate runs in Haff times 1/(1 - alpha^2): their record grid is the fitted ensemble's, cut here (at most its haff_times, at least 1.2 * haff_fit.depth[1])."}
      points:
        type: array
        minItems: 1
        uniqueItems: true
        description: "[n, alpha] pairs, each a point of calibration.ensemble; its seed count per replicate is that point's."
        items: {type: array, minItems: 2, maxItems: 2, prefixItems: [{type: integer, minimum: 2}, {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}]}

  haff_fit:
    type: object
    additionalProperties: false
    required: [ensemble]
    properties:
      ensemble: {type: string, description: The ensemble whose T(tau) are fitted (figures 4 and 5).}
      depth:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0}
        default: [0.0, 1.0]
        description: "The fit window: where ln(T0/T) of the ensemble mean lies between these (cooling depth, in e-folds)."
      collapse_margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.9, description: "The window ends before margin * the earliest collapse onset among seeds."}
      min_points: {type: integer, minimum: 3, default: 5, description: A shorter window is reported, not fitted.}

  figures:
    type: object
    additionalProperties: false
    properties:
      temperature:
        type: object
        additionalProperties: false
        required: [ensemble, n]
        description: Figures 2 and 3 (T(tau) for every alpha of the ensemble at one n).
        properties:
          ensemble: {type: string}
          n: {type: integer, minimum: 1}
      clusters:
        type: object
        additionalProperties: false
        required: [ensemble]
        description: Figure 6 (a snapshot of gaps and velocities, clusters marked).
        properties:
          ensemble: {type: string}
          seed: {type: integer, minimum: 0, default: 0, description: The run shown.}
          gap_fraction: {type: number, exclusiveMinimum: 0, default: 0.1, description: "Cluster: at least min_grains neighbours with gaps below gap_fraction * L/n."}
          min_grains: {type: integer, minimum: 2, default: 10}
      velocity:
        type: object
        additionalProperties: false
        required: [ensemble]
        description: Figure 7 (velocity distributions at equal physical time, pooled over seeds).
        properties:
          ensemble: {type: string}
          t_omega0:
            type: array
            minItems: 1
            items: {type: number, minimum: 0}
            default: [0, 10, 30, 100, 300]
            description: "The physical times of the distributions, in initial collision times t omega0 (increasing); each seed's state at its clock stall is added."
          tail_cut: {type: number, exclusiveMinimum: 0, default: 3.0, description: "The tail fraction is P(|c| > tail_cut), c = v/sqrt(T); a bin edge of the ensemble's histograms."}
      style:
        type: object
        description: Look of the figures only (changing it reruns no simulation).
        properties:
          cmap: {type: string, default: viridis}

  stiff:
    type: object
    additionalProperties: false
    required: [base, boundaries, regularizations, variations]
    description: "The stiff and extreme cases: one run per variation x boundary x regularisation."
    properties:
      base: {type: object, description: "The case every variation changes (n, length_per_grain or length, alpha, v_max, tau_end, init, seed)."}
      budget:
        type: object
        additionalProperties: false
        description: Event and wall-clock budget of every case.
        properties:
          max_events: {type: integer, minimum: 1}
          wall_time: {type: number, exclusiveMinimum: 0}
      boundaries:
        type: array
        items: {enum: [walls, periodic]}
        minItems: 1
        uniqueItems: true
      regularizations:
        type: object
        description: "none: {}, tc: {t_c_rel}, cutoff: {delta_rel}; t_c in units of (L/n)/v_max, delta in units of v_max."
        additionalProperties: false
        properties:
          none: {type: object}
          tc: {type: object, required: [t_c_rel], properties: {t_c_rel: {type: number, exclusiveMinimum: 0}}}
          cutoff: {type: object, required: [delta_rel], properties: {delta_rel: {type: number, exclusiveMinimum: 0}}}
      variations:
        type: object
        minProperties: 1
        description: Named changes of the base case.
        additionalProperties: {type: object}

  resolution:
    type: object
    additionalProperties: false
    required: [case, tau_end, snapshots, t_c, delta, seeds]
    description: "Resolution inside clusters: the figure-6 case regularised by every t_c and delta (tables/resolution.csv)."
    properties:
      case: {type: object, description: "simulate keywords of the case (n, length, alpha, boundary, init)."}
      tau_end: {type: number, exclusiveMinimum: 0, description: End of every run in tau.}
      snapshots: {type: array, items: {type: number, minimum: 0}, uniqueItems: true, description: Snapshot tau whose gaps are inspected (increasing).}
      t_c: {type: array, items: {type: number, exclusiveMinimum: 0}, uniqueItems: true, description: TC model contact times (physical time).}
      delta: {type: array, items: {type: number, exclusiveMinimum: 0}, uniqueItems: true, description: Velocity cutoffs.}
      seeds: {type: integer, minimum: 1, description: Runs per parameter value.}

  numerics:
    type: object
    additionalProperties: false
    required: [ledger, elastic]
    description: The engine's own error against run time.
    properties:
      ledger:
        type: object
        required: [base, tau_end]
        properties:
          base: {type: object, description: Keyword arguments of simulate.}
          tau_end: {type: array, items: {type: number, minimum: 0}, minItems: 1, uniqueItems: true}
      elastic:
        type: object
        required: [base, t_end]
        properties:
          base: {type: object, description: "Keyword arguments of simulate (alpha = 1)."}
          t_end: {type: array, items: {type: number, minimum: 0}, minItems: 1, uniqueItems: true}

  regularization_study:
    type: object
    additionalProperties: false
    required: [scenes, tc, cutoff, seeds]
    description: The regularised ensembles rerun for every t_c and delta.
    properties:
      scenes:
        type: object
        description: "Ensembles to study, each with its observables: gap_fraction and min_grains (clusters), kurtosis_tau (histograms)."
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            gap_fraction: {type: number, exclusiveMinimum: 0}
            min_grains: {type: integer, minimum: 2}
            kurtosis_tau: {type: array, items: {type: number, minimum: 0}}
      tc: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, uniqueItems: true, description: "t_c values (physical time)."}
      cutoff: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, uniqueItems: true, description: "delta values (physical velocity)."}
      seeds: {type: integer, minimum: 2}

  error_vs_cpu:
    type: object
    additionalProperties: false
    required: [ensembles, seeds, targets]
    description: Statistical error against the CPU time spent.
    properties:
      ensembles:
        type: object
        description: "uniform and gaussian: ensembles of one alpha over a ladder of n."
        additionalProperties: false
        properties:
          uniform: {type: string}
          gaussian: {type: string}
      seeds: {type: array, items: {type: integer, minimum: 2}, minItems: 1, uniqueItems: true, description: Numbers of seeds in the ladder.}
      targets: {type: array, items: {type: number, exclusiveMinimum: 0}, description: "Errors for which the cheapest (n, seeds) is named."}

  beyond:
    type: object
    additionalProperties: false
    description: Physics beyond the paper.
    properties:
      k_windows:
        type: object
        additionalProperties: false
        required: [ensembles, windows]
        properties:
          ensembles: {type: array, items: {type: string}, minItems: 1, uniqueItems: true, description: "Ensembles compared (start x boundary)."}
          windows:
            type: object
            description: "Named fit windows in cooling depth ln(T0/T)."
            additionalProperties: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2}
      chaos: {type: string, description: "Ensemble of the molecular-chaos test (a ring; records temperature and moments)."}
      late:
        type: object
        additionalProperties: false
        required: [ensemble]
        description: "The late-time regime against a sticky gas (tables/late_exponent.csv): T ~ t^(-beta) fitted per seed over a window set in advance, beside ballistic aggregation at equal n, L and seeds."
        properties:
          ensemble: {type: string, description: "The ensemble (a ring, ending at collision_times, recording snapshots and its final state)."}
          variants:
            type: array
            default: []
            description: "Other regularisations of the same ensemble at some alpha, paired by seed (same seed stream): is beta independent of the regularisation?"
            items:
              type: object
              additionalProperties: false
              required: [regularization, value, alpha]
              properties:
                regularization: {enum: [tc, cutoff]}
                value: {type: number, exclusiveMinimum: 0, description: "t_c (tc) or delta (cutoff)."}
                alpha: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          decades: {type: number, exclusiveMinimum: 0, default: 2.0, description: "The fit window: the last this many decades of t before each run's end."}
          min_haff_times: {type: number, minimum: 0, default: 10.0, description: "A window starting before this many Haff times 1/(1 - alpha^2) (in t omega0) is flagged as reaching into the Haff regime."}
          gap_fraction: {type: number, exclusiveMinimum: 0, default: 0.1, description: "Cluster rule of the inelastic gas: a gap above gap_fraction * L/n separates two clusters (every grain belongs to one; mean mass = n / clusters)."}
          profile_grains: {type: integer, minimum: 10, default: 10000, description: "Grains of the final velocity profile kept in the table (the first of the ring; the figure says when that is a window)."}
          sticky_points: {type: integer, minimum: 10, default: 161, description: "Records of the sticky gas, log-spaced in t omega0 from 0.01 to the end."}
          local_decades: {type: number, exclusiveMinimum: 0, maximum: 4, default: 0.5, description: "Width in decades of t of the sliding window of the local exponent beta(t) = -d ln T / d ln t."}
      shape: {type: string, description: "Ensemble of the velocity-distribution shape (records histograms)."}

required: [outdir, ensembles, haff_fit, figures]

$defs:
  grid:
    oneOf:
      - type: object
        additionalProperties: false
        required: [points]
        properties: {points: {type: integer, minimum: 2, description: "At most 10^5 (checked before any job: every job carries its grids)."}}
      - type: object
        additionalProperties: false
        required: [step]
        properties: {step: {type: number, exclusiveMinimum: 0}}
      - type: object
        additionalProperties: false
        required: [log_points, first]
        description: "0, then log_points values evenly spaced in log tau from first to tau_end"
        properties:
          log_points: {type: integer, minimum: 2, description: At most 10^5.}
          first: {type: number, exclusiveMinimum: 0}
      - type: object
        additionalProperties: false
        required: [haff]
        description: "tau = h / (1 - alpha^2) for each h: the same cooling stage at every alpha"
        properties: {haff: {type: array, items: {type: number, minimum: 0}}}
      - type: array
        items: {type: number, minimum: 0}
