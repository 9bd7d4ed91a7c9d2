$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the granular-gas workflow.  Every key is checked before any
  job runs; a bad key or value stops the run with a message naming it.
type: object
additionalProperties: false
properties:
  outdir:
    type: string
    description: Folder for every result (runs, series, tables, figures, benchmarks).
    default: results
  publish:
    type: boolean
    description: Also refresh the committed gallery (docs/figures/*.png) and the README's block of numbers.
    default: false

  ensembles:
    type: object
    description: Named families of runs that differ only in (n, alpha, seed).
    minProperties: 1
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
        tau_end: {type: number, minimum: 0, description: "End of every run, in tau = 2N/n (give this or haff_times)."}
        haff_times: {type: number, exclusiveMinimum: 0, description: "End of the runs in Haff times: tau_end = haff_times / (1 - alpha^2)."}
        max_events: {type: integer, minimum: 1, description: Event budget per run (a safety net; default none).}
        regularization: {enum: [none, tc, cutoff], default: none, description: "Against inelastic collapse: the TC model or a relative-velocity cutoff."}
        t_c: {type: number, exclusiveMinimum: 0, description: TC model contact time (physical time units).}
        delta: {type: number, exclusiveMinimum: 0, description: Velocity cutoff (physical velocity units).}
        on_collapse: {enum: [stop, continue], default: stop, description: What a run does at a detected collapse.}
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
      allOf:
        - if: {properties: {regularization: {const: tc}}, required: [regularization]}
          then: {required: [t_c]}
        - if: {properties: {regularization: {const: cutoff}}, required: [regularization]}
          then: {required: [delta]}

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
        description: Figure 7 (velocity distributions over tau, pooled over seeds).
        properties:
          ensemble: {type: string}
      style:
        type: object
        description: Look of the figures only (changing it reruns no simulation).
        properties:
          cmap: {type: string, default: viridis}

required: [outdir, ensembles, haff_fit, figures]

$defs:
  grid:
    oneOf:
      - type: object
        additionalProperties: false
        required: [points]
        properties: {points: {type: integer, minimum: 2}}
      - type: object
        additionalProperties: false
        required: [step]
        properties: {step: {type: number, exclusiveMinimum: 0}}
      - type: array
        items: {type: number, minimum: 0}
