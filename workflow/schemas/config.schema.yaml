$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the sloshing-validation workflow
type: object
additionalProperties: false
required: [campaign, campaigns]
definitions:
  series: {type: array, items: {type: string}, description: "three or more runs, distinct (checked in common.smk, one line)"}
  run:
    type: object
    additionalProperties: false
    required: [solver, scene, dim, resolution_m]
    properties:
      solver: {enum: [openfoam, sph]}
      scene: {type: string, pattern: "^[A-Za-z0-9_.-]+$", description: "name in data/scenes/"}
      dim: {enum: [2, 3]}
      resolution_m: {type: number, exclusiveMinimum: 0, maximum: 0.05, description: "cell size (openfoam) or particle spacing dp (sph), m"}
      end_time_s: {type: number, exclusiveMinimum: 0}
      settle_s: {type: number, minimum: 0}
      options: {type: object, description: "solver options (sph: RunConfig fields; openfoam: solver, ...)"}
  comparison:
    type: object
    additionalProperties: false
    required: [name, reference, candidates, window_s]
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
      reference: {type: string}
      candidates: {type: array, items: {type: string}}
      window_s: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2}
      frequency_check: {type: boolean, default: false}
      base: {type: string, description: "one candidate that the others of its solver each change in one setting: the report's one-factor-at-a-time table (sloshing.factors)"}
  campaign:
    type: object
    additionalProperties: false
    required: [description, runs, comparisons]
    properties:
      description: {type: string}
      runs:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
        additionalProperties: {$ref: "#/definitions/run"}
      comparisons: {type: array, items: {$ref: "#/definitions/comparison"}}
      mesh_convergence:
        description: "mesh series for the references' GCI error bars: {series name: [runs]} (the old list form is one series named 'mesh')"
        oneOf:
          - {$ref: "#/definitions/series"}
          - type: object
            minProperties: 1
            propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
            additionalProperties: {$ref: "#/definitions/series"}
      ensembles:
        type: object
        description: "runs of one case that differ in nothing physical (e.g. the motion table's sampling, openfoam option motion_dt_s): {name: {runs, window_s}}; the report shows their scatter beside the mesh series' band (sloshing.ensemble; checked in common.smk)"
        propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [runs, window_s]
          properties:
            runs: {type: array, items: {type: string}}
            window_s: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2}
      on_divergence:
        enum: [fail, record]
        default: fail
        description: "fail: a diverged run fails its job (no file). record: it is recorded in its status.json, its probes so far are written marked complete = 0, the job succeeds; the report carries the stability table and target stability_check (in all) fails"
      sph_batches:
        type: object
        description: "named batches of SPH runs, each run in one solver call on one GPU (rule in solvers.smk); all runs of a batch share dim, no run in two batches (checked in common.smk)"
        propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
        additionalProperties: {type: array, items: {type: string}, minItems: 1, uniqueItems: true}
properties:
  campaign: {type: string}
  campaigns:
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/definitions/campaign"}
