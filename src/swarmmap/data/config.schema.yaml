$schema: "https://json-schema.org/draft/2020-12/schema"
title: swarmmap configuration
description: >
  One profile of swarmmap: the paper's constants (section 3.1, 3.2), the arenas (section 2),
  the backends' options and the pipeline's sweeps. Every key has a default, so an empty file
  is a valid config. The Python side turns the validated mapping into frozen dataclasses.
type: object
additionalProperties: false
properties:
  profile:
    type: string
    pattern: "^[a-z0-9_-]+$"
    default: quick
    description: Name of the profile; results go to results/<profile>/.
  seed:
    type: integer
    minimum: 0
    maximum: 18446744073709551615
    default: 20260101
    description: Root seed; every run's streams are spawned from it with numpy.random.SeedSequence.
  backends:
    type: array
    items: {type: string, enum: [analytic, event, sensor]}
    uniqueItems: true
    minItems: 1
    default: [analytic, event, sensor]
    description: Backends the pipeline runs; sensor is skipped with a message when pymunk is absent.

  model:
    type: object
    additionalProperties: false
    default: {}
    description: The robots' constants and the primitive probabilities of section 3.1.
    properties:
      robot_speed_m_s:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.16
        description: V_r, the robots' top speed [m/s] (section 3.1).
      robot_diameter_m:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.055
        description: D_r, the Khepera's diameter [m] (section 2.1).
      robot_meeting_radius_m:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
        description: Radius of S_r = pi r^2, the surface within which two robots meet [m] (section 3.1).
      radio_range_m:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.3
        description: Radius of local radio range; S_c = radio_area_factor * pi r^2 [m] (section 3.1).
      radio_area_factor:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 1
        description: >
          S_c = factor * pi * radio_range_m^2. Section 3.1 prints pi*0.3^2 (factor 1, the default);
          section 4 prints 2*pi*0.3^2 (factor 2).
      interference_exponent:
        type: string
        enum: [as_printed, prose]
        default: as_printed
        description: >
          Exponent of P_Interf = (1 - P_Hear)^k: as_printed k = N_s*N_r - 1 (the formula);
          prose k = N_s - 1 (the sentence before it).
      p_s_scale:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1
        description: Multiplier on P_s = S_s/A (the paper's figure 6 fit is 1.2, section 5.1).
      p_db_scale:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1
        description: Multiplier on P_db = S_d/A (section 4.1 enlarged S_d to match measured P_db).
      rates:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Per-step probabilities that replace the geometric ones (null keeps S/A); this is how
          rates measured by the sensor backend reach the other backends. Scales still apply.
        properties:
          p_s: {type: ["number", "null"], exclusiveMinimum: 0, maximum: 1, default: null, description: Probability per step of passing over a given object.}
          p_r: {type: ["number", "null"], exclusiveMinimum: 0, maximum: 1, default: null, description: Probability per step of meeting a given robot.}
          p_db: {type: ["number", "null"], exclusiveMinimum: 0, maximum: 1, default: null, description: Probability per step of meeting the database robot.}
          p_c: {type: ["number", "null"], exclusiveMinimum: 0, maximum: 1, default: null, description: Probability per step of being in radio range of a given broadcaster.}

  arenas:
    type: object
    additionalProperties: false
    default: {}
    description: The three arenas of section 2 with their zone grids and objects.
    properties:
      small:
        type: object
        additionalProperties: false
        default: {}
        description: Round arena of 1 m diameter, 5 x 16 polar zones, 4 objects (section 2.1).
        properties:
          shape: {type: string, const: round, default: round, description: Arena shape.}
          diameter_m: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1.0, description: "Arena diameter [m]."}
          rings: {type: integer, minimum: 1, maximum: 100, default: 5, description: Number of 10 cm rings of the polar zone grid.}
          sectors: {type: integer, minimum: 1, maximum: 360, default: 16, description: Number of angular sectors (22.5 degrees for 16).}
          n_objects: {type: integer, minimum: 0, maximum: 1000, default: 4, description: N_s, the number of objects.}
          object_diameter_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.07, description: "Diameter of a round floor patch [m]."}
          object_area_m2: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.0038, description: "S_s as printed in section 3.1 [m^2]."}
          database_radius_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: "Radius of S_d = pi r^2, the database robot's detection surface [m] (section 3.1)."}
      big:
        type: object
        additionalProperties: false
        default: {}
        description: Round arena of 2 m diameter, 10 x 16 polar zones, 10 objects (section 2.1).
        properties:
          shape: {type: string, const: round, default: round, description: Arena shape.}
          diameter_m: {type: number, exclusiveMinimum: 0, maximum: 100, default: 2.0, description: "Arena diameter [m]."}
          rings: {type: integer, minimum: 1, maximum: 100, default: 10, description: Number of 10 cm rings of the polar zone grid.}
          sectors: {type: integer, minimum: 1, maximum: 360, default: 16, description: Number of angular sectors (22.5 degrees for 16).}
          n_objects: {type: integer, minimum: 0, maximum: 1000, default: 10, description: N_s, the number of objects.}
          object_diameter_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: "Diameter of a round floor patch [m]."}
          object_area_m2: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.0078, description: "S_s as printed in section 3.1 [m^2]."}
          database_radius_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.15, description: "Radius of S_d = pi r^2, the database robot's detection surface [m] (section 3.1)."}
      square:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Square arena of 0.78 m, 4 objects (section 2.2). The paper gives no zone grid; the
          default 4 x 4 grid has 0.195 m cells, each holding one 0.175 m square patch.
        properties:
          shape: {type: string, const: square, default: square, description: Arena shape.}
          side_m: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.78, description: "Side of the square arena [m]."}
          grid: {type: integer, minimum: 1, maximum: 100, default: 4, description: Zones per side of the square zone grid.}
          n_objects: {type: integer, minimum: 0, maximum: 1000, default: 4, description: N_s, the number of objects.}
          object_side_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.175, description: "Side of a square floor patch [m]."}
          object_area_m2: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.030625, description: "S_s = 0.35*0.35/4 as printed in section 3.2 [m^2]."}
          database_radius_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: "Radius of S_d; used only under local communication (the paper's square set-up is global, the database an off-arena station)."}

  # <<event section: issue 3 inserts the `event:` property here>>
  # <<sensor section: issue 4 inserts the `sensor:` property here>>
  # <<pipeline sections: issue 5/6 insert `figures:`, `comparison:`, `calibration:`... here>>

  run:
    type: object
    additionalProperties: false
    default: {}
    description: What every simulated run records, whatever its backend.
    properties:
      sample_dt_s:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 1.0
        description: Interval of the regular samples of the database's correct/incorrect counts [s].
      static_cap_s:
        type: number
        exclusiveMinimum: 0
        maximum: 10000000
        default: 100000
        description: In a static run with no duration, stop here if the database has not learned every location [s].
