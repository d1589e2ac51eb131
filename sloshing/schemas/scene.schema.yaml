$schema: "https://json-schema.org/draft/2020-12/schema"
title: Sloshing scene
description: >
  One sloshing case: a tank (inline or the name of data/tanks/<name>.yaml), the fill,
  the fluids, the prescribed tank motion, and the run's settle time and duration.
  Lengths in m, times in s, angles in degrees. Numbers must be finite (.inf and .nan are
  refused); floats follow YAML 1.2, so 5e-3 is a number.
type: object
additionalProperties: false
required: [tank, fill_depth_m, motion, settle_s, duration_s]
definitions:
  chamfer:
    type: object
    additionalProperties: false
    required: [dx_m, dz_m]
    properties:
      dx_m: {type: number, minimum: 0, description: "horizontal leg of the chamfer (m)"}
      dz_m: {type: number, minimum: 0, description: "vertical leg of the chamfer (m)"}
  fluid:
    type: object
    additionalProperties: false
    required: [density_kg_m3, kinematic_viscosity_m2_s]
    properties:
      density_kg_m3: {type: number, exclusiveMinimum: 0}
      kinematic_viscosity_m2_s: {type: number, exclusiveMinimum: 0}
  gauge:
    type: object
    additionalProperties: false
    required: [name, x_m, z_m]
    properties:
      name: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
      x_m: {type: number}
      y_m: {type: number, default: 0.0}
      z_m: {type: number}
      note: {type: string}
      interior:
        type: boolean
        default: false
        description: >-
          true: a point inside the water region (at least 1 mm from every wall), sampled where it is by both
          solvers (SPH: no wall offset; interFoam: the cell holding it); false: a wall gauge (on the section's wall)
  wave_probe:
    type: object
    additionalProperties: false
    required: [name, x_m]
    properties:
      name: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
      x_m: {type: number, description: "tank-frame x of the vertical measuring line, from the centre line (m)"}
      note: {type: string}
  wave_probes:
    type: array
    description: >
      Wave probes: vertical lines (tank frame, moving with the tank) along which the
      free-surface elevation above the calm level is recorded (probe variable elevation_m).
    items: {$ref: "#/definitions/wave_probe"}
  tank:
    type: object
    additionalProperties: false
    required: [width_m, height_m, length_m, bottom_chamfer, top_chamfer, roll_axis_z_m, gauges]
    properties:
      name: {type: string}
      description: {type: string}
      width_m: {type: number, exclusiveMinimum: 0, description: "x extent, direction of motion (m)"}
      height_m: {type: number, exclusiveMinimum: 0}
      length_m: {type: number, exclusiveMinimum: 0, description: "y extent, 3D only (m)"}
      bottom_chamfer: {$ref: "#/definitions/chamfer"}
      top_chamfer: {$ref: "#/definitions/chamfer"}
      roll_axis_z_m: {type: number, description: "height of the roll axis above the tank bottom (m), at x = 0"}
      gauges: {type: array, minItems: 1, items: {$ref: "#/definitions/gauge"}}
      wave_probes: {$ref: "#/definitions/wave_probes"}
properties:
  name: {type: string}
  description: {type: string}
  tank:
    oneOf:
      - {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
      - {$ref: "#/definitions/tank"}
  fill_depth_m: {type: number, exclusiveMinimum: 0}
  gravity_m_s2: {type: number, exclusiveMinimum: 0, default: 9.81}
  water:
    $ref: "#/definitions/fluid"
  air:
    $ref: "#/definitions/fluid"
  roll_axis_z_m: {type: number, description: "overrides the tank's roll-axis height (m)"}
  gauges:
    type: array
    description: "overrides the tank's gauges"
    minItems: 1
    items: {$ref: "#/definitions/gauge"}
  wave_probes:
    $ref: "#/definitions/wave_probes"
    description: "overrides the tank's wave probes ([] for none)"
  motion:
    type: object
    additionalProperties: false
    required: [kind]
    properties:
      kind: {enum: [rest, sway, heave, roll, table]}
      frequency_hz: {type: number, exclusiveMinimum: 0}
      amplitude_m: {type: number, minimum: 0, description: "sway/heave amplitude (m)"}
      amplitude_deg: {type: number, minimum: 0, maximum: 45, description: "roll amplitude (deg)"}
      ramp_s: {type: number, minimum: 0, default: 10.0, description: "linear amplitude ramp (paper Fig. 3)"}
      table:
        type: string
        description: >
          CSV with columns time_s, x_m, z_m, theta_deg (or theta_rad), relative to the scene file:
          at least 2 data rows, every value a finite number, time strictly increasing from 0.
          The table must cover the whole run, 0 .. settle_s + duration_s (or a solver's
          --end-time): a run past the table's last row is refused (sloshing.motion), never
          extrapolated or held. Rates and accelerations are second-order differences.
    allOf:
      - if: {properties: {kind: {enum: [sway, heave]}}}
        then: {required: [frequency_hz, amplitude_m]}
      - if: {properties: {kind: {const: roll}}}
        then: {required: [frequency_hz, amplitude_deg]}
      - if: {properties: {kind: {const: table}}}
        then: {required: [table]}
  settle_s: {type: number, minimum: 0, description: "time at rest before the motion starts (paper §4: 5 s)"}
  duration_s: {type: number, minimum: 0, description: "duration of the motion after settling (s)"}
  snapshots_s:
    type: array
    items: {type: number, minimum: 0}
    uniqueItems: true
    description: >-
      instants (s, the run's time axis: settle included) at which the solvers record the free surface
      (probe contract: snapshot_*); the paper's Figs. 8 and 11 are at 11.0, 11.2, 11.4 s of motion
