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
  reading:
    type: string
    default: closest
    description: >
      The reading of the paper's open rules: a preset in config/readings/ (literal, spot,
      verbatim, ...) that sets every interpretive switch (swarmmap.readings.SWITCHES). Keys
      this file sets win over the preset's; --set wins over both. The CLI's --reading NAME
      sets this key.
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
      sweep:
        type: object
        additionalProperties: false
        default: {}
        description: >
          The law of the robots' sweep (section 2.3's memory-based exploration), as the analytic
          simulated variant reads it when event.exploration is walk: a robot's time until it
          first enters a zone, and the time between its entries of one zone. Each is given
          relative to the zone's mean revisit time (1 / its crossing probability per step), so
          one law serves every zone. The event backend's walk does not read these keys: its
          sweep follows from event.walk_follow and event.walk_back. The calibration measures
          them from the sensor robots, every time in units of its ring's mean revisit time
          (rates.yaml's sweep, with the share of first entries its runs left censored;
          docs/hierarchy.md). All null (the default): no law given, and the simulated variant
          refuses event.exploration walk.
        properties:
          first_entry: {type: ["number", "null"], exclusiveMinimum: 0, maximum: 10, default: null, description: "Mean time from a robot's start until it first enters a zone (its start zone excluded), over the zone's mean revisit time (independent crossings: 1)."}
          first_entry_cv: {type: ["number", "null"], minimum: 0.1, maximum: 10, default: null, description: "Coefficient of variation of that first-entry time (independent crossings: 1). At least 0.1: a law of CV c has about 1 / c^2 phases."}
          revisit_cv: {type: ["number", "null"], minimum: 0.1, maximum: 10, default: null, description: "Coefficient of variation of the time between a robot's entries of one zone (independent crossings: 1; the sensor robots with their memory: 0.66-0.88). At least 0.1: a law of CV c has about 1 / c^2 phases."}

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

  event:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The event backend (docs/event-backend.md): a simpy simulation in model steps.
      Its rates are model's (P_s, P_r, P_db, P_c, with their scales and calibrated overrides).
    properties:
      global_forgetting:
        type: string
        enum: [broadcast, none]
        default: broadcast
        description: >
          How the database forgets under global communication, which the paper leaves open.
          broadcast: a robot whose crossing without detection turns one of its entries with
          w > 1 to 1 (rule 2) broadcasts (z, 1, t), heard (rule 3) and jammed like a sighting;
          none: only sightings are broadcast (section 5's text) and the database never forgets.
      ring_weights:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Share of a robot's zone crossings that falls in each ring of an arena (normalised;
          split evenly among the ring's zones), e.g. measured by the sensor backend; null takes
          each ring's share of the arena's area (uniform coverage, section 3.1).
        properties:
          small: {type: ["array", "null"], items: {type: number, exclusiveMinimum: 0}, default: null, description: "5 ring weights of the small arena (ring 0 at the centre), or null."}
          big: {type: ["array", "null"], items: {type: number, exclusiveMinimum: 0}, default: null, description: "10 ring weights of the big arena (ring 0 at the centre), or null."}
          square: {type: ["array", "null"], items: {type: number, exclusiveMinimum: 0}, default: null, description: "ceil(grid/2) weights of the square arena's shells (0 at the centre), or null."}
      crossings_per_step:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 1.0
        description: >
          Zone crossings per robot and step, summed over the zones (the model's rate is each
          zone's area over A, which sums to 1); e.g. measured by the sensor backend. The chance
          of seeing a crossed zone's object, P_s * A / (crossings_per_step * S_zone), keeps
          the sighting rate at P_s.
      see_given_crossing:
        type: ["number", "null"]
        minimum: 0
        maximum: 1
        default: null
        description: >
          Probability that a robot crossing an occupied zone passes over its patch, for rule 2
          only (a crossing that misses it forgets the zone); null: P_s * A /
          (crossings_per_step * S_zone), the geometric S_s / S_zone at the model's rates. The
          sighting rate stays P_s. Measured by the calibration (docs/hierarchy.md); not with
          event.plain.
      jamming_window_s:
        type: ["number", "null"]
        exclusiveMinimum: 0
        maximum: 100000
        default: null
        description: >
          How close in time two broadcasts must be to jam each other [s]; null: within one
          model step, as equation (2) counts them (its (1 - P_s)^(N_s (n-1))). A shorter window
          cuts each step into step_s / window windows, each broadcasting robot's messages of a
          step fall in one drawn uniformly, and only broadcasts of one window collide (the
          sensor backend's window is its control cycle, sensor.control_dt_s); a window of a
          step or more is one step. Measured by the calibration (docs/hierarchy.md).
      forgetting:
        type: string
        enum: [zone, spot]
        default: zone
        description: >
          Where rule 2 fires (section 2.3, "if the robot crosses a location given by theta, rho
          such that w > 0 but does not detect an object, then w = 1"). zone: the location is
          the zone, so any crossing of a zone with w > 0 without a sighting forgets it, an
          occupied zone crossed beside its patch included (the literal reading). spot: the
          location is the patch-sized spot at the zone's centre, where its object would lie;
          rule 2 fires when a robot passes over the empty spot of a zone with w > 0, at the
          rate it would see an object there, and a crossing that misses the patch of an
          occupied zone never forgets (docs/event-backend.md, "Forgetting granularity").
      plain:
        type: boolean
        default: false
        description: >
          Schedule every zone crossing as its own event instead of drawing the ones without
          detection lazily: the slow reference of the lazy scheme, same distribution of every
          output (tests/test_events_lazy.py).
      exploration:
        type: string
        enum: [independent, walk]
        default: independent
        description: >
          How a robot's zone crossings are drawn. independent: each zone on its own clock, at
          its crossing probability per step (section 3's independent trials; the lazy scheme).
          walk: each robot is in one zone and moves to a neighbouring zone at
          event.crossings_per_step per step: back to the zone it came from with probability
          event.walk_back, else (when the neighbours' counts differ) to a least crossed one
          with probability event.walk_follow, as the memory-based exploration of section 2.3
          aims, or to one of the others (ties and choices drawn uniformly). An entered
          occupied zone is seen with probability event.see_given_crossing (null: P_s *
          A / (event.crossings_per_step * S_zone)); rule 2 fires as event.forgetting says.
          Not with --ideal or event.plain; docs/event-backend.md, "The exploration walk".
      walk_follow:
        type: ["number", "null"]
        minimum: 0
        maximum: 1
        default: 1.0
        description: >
          With event.exploration walk: the chance that a move with a choice (neighbours
          crossed unequally often) enters a least crossed one (1: always, section 2.3's rule
          read literally; null: every neighbour alike, a walk without memory). Measured by the calibration: the share of the sensor robots' zone
          changes with a choice that enter a least crossed neighbour (docs/hierarchy.md).
      walk_back:
        type: ["number", "null"]
        minimum: 0
        maximum: 1
        default: null
        description: >
          With event.exploration walk: the chance that a move goes back to the zone the robot
          came from; the other moves choose among the other neighbours. null: the zone it came
          from is an option like any other. Measured by the calibration: the share of the
          sensor robots' zone changes that go back (docs/hierarchy.md).
      start_visit:
        type: boolean
        default: true
        description: >
          With event.exploration walk: a robot's start zone is a visit like an entry. Over an
          object the robot sees it in the first step with an entry's chance
          (event.see_given_crossing, or P_s * A / (event.crossings_per_step * S_zone)), and
          records it in the right zone (its odometry starts exact), as a sensor robot placed in
          an occupied zone passes over its patch before it leaves (the sensor counts that visit
          in P(see | crossing)). false: a robot's first chance to see comes with its first
          entry.
      wrong_zone:
        type: number
        minimum: 0
        maximum: 1
        default: 0
        description: >
          Chance that a sighting is recorded in a neighbour of the object's zone (drawn
          uniformly) instead of its own, as a robot whose position estimate is off records it
          in its estimated zone (rule 1 writes an incorrect entry, and the object stays
          unknown to it). 0, the default: every sighting in the right zone (section 3's
          model). Needs every crossing scheduled (event.exploration walk or event.plain), not
          --ideal. Measured by the calibration: the sensor robots' share of sightings made in
          a wrong estimated zone (docs/hierarchy.md).
      spot_miss:
        type: number
        minimum: 0
        maximum: 1
        default: 0
        description: >
          With event.forgetting spot: chance that a visit of an occupied zone that does not see
          its object forgets it (rule 2), as a robot whose position estimate passes over the
          spot while the robot misses the patch. 0, the default: only free zones are forgotten
          (section 3's model). Needs every crossing scheduled (event.exploration walk or
          event.plain), not --ideal. Measured by the calibration: the sensor robots' rule-2
          triggers of occupied zones per visit that did not see the object, capped at 1
          (docs/hierarchy.md).
      position_error_by_time:
        type: ["object", "null"]
        default: null
        additionalProperties: false
        properties:
          edges_s:
            type: array
            minItems: 1
            items: {type: number, minimum: 0}
            default: [0]
            description: The bins' starts [s], 0 first, then increasing; the last bin is open.
          wrong_zone:
            type: array
            minItems: 1
            items: {type: number, minimum: 0, maximum: 1}
            default: [0]
            description: >
              Per bin, the chance that a sighting is recorded in a neighbour zone (one share:
              every bin alike).
          spot_miss:
            type: array
            minItems: 1
            items: {type: number, minimum: 0, maximum: 1}
            default: [0]
            description: >
              Per bin, the chance that an unseen visit of an occupied zone forgets it
              (event.forgetting spot; one share: every bin alike).
        description: >
          A robot's position error by the time since the run's start, in place of
          event.wrong_zone and event.spot_miss: the bins' starts in seconds (edges_s: 0 first,
          then increasing; the last bin open) and, per bin, the chance that a sighting is
          recorded in a neighbour zone (wrong_zone) and that an unseen visit of an occupied
          zone forgets it (spot_miss; event.forgetting spot), each drawn with the share of the
          bin its step's middle falls in. A sensor robot's odometry starts exact and drifts, so
          both grow over a run's first minutes; the calibration measures them per bin
          (beyond.calibration.position_error_by_time). null, the default: the constant
          shares, which must be 0 when the schedule is set. Same refusals as
          event.wrong_zone and event.spot_miss (docs/hierarchy.md, "The position error
          grows").
  sensor:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The sensor backend: a pymunk simulation of Khepera-like robots standing in for
      the paper's Webots runs (sections 2.1-2.3). docs/sensor-backend.md explains every choice.
    properties:
      control_dt_s:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.05
        description: "Control cycle [s]: sensors read, controller run, radio resolved once per cycle (section 2.3, figure 5: 1 processing cycle is 0.05 s)."
      substeps:
        type: integer
        minimum: 1
        maximum: 50
        default: 2
        description: Fixed pymunk physics substeps per control cycle.
      solver_iterations:
        type: integer
        minimum: 1
        maximum: 100
        default: 10
        description: pymunk's constraint solver iterations per substep.
      collision_slop_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 0.0005
        description: "Allowed overlap of colliding shapes [m] (pymunk's default 0.1 is 10 cm in metre units)."
      wall_segments:
        type: integer
        minimum: 16
        maximum: 4096
        default: 256
        description: Straight segments of the round arena's wall in the physics (the IR model uses the exact circle).
      robot_mass_kg:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.08
        description: "Mass of a robot [kg] (a Khepera weighs about 80 g)."
      wheel_base_m:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.053
        description: "Distance between the two wheels [m] (Khepera: 53 mm)."
      drive_max_force_n:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 2.0
        description: "Largest force the wheels exert to follow the commanded velocity [N] (the kinematic control body's PivotJoint)."
      slip_noise:
        type: number
        minimum: 0
        maximum: 1
        default: 0.1
        description: "Wheel slip: each wheel's actual speed is its commanded speed times (1 + slip_noise * N(0, 1)), drawn every cycle; the wheel counters see the commanded speed."
      robot_contact:
        type: boolean
        x-ablation: true
        description: >
          An ablation of the workers' contact with one another, present (true) by default:
          false lets them pass through each other, unseen by each other's IR sensors (no
          avoidance of one another, no IR meetings; walls, the database and the radio as
          before). docs/hierarchy.md uses it to show what a team gains from its robots
          spreading out.
      ir_range_m:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.05
        description: "Range of the IR proximity sensors from the robot's body [m]; a reading is 1 - distance/range, clipped to [0, 1]."
      ir_noise:
        type: number
        minimum: 0
        maximum: 1
        default: 0.02
        description: "Standard deviation of the additive Gaussian noise on every IR reading (readings clipped to [0, 1])."
      ir_angles_deg:
        type: array
        items: {type: number, minimum: -180, maximum: 180}
        minItems: 8
        maxItems: 8
        default: [90, 45, 12, -12, -45, -90, -150, 150]
        description: "Directions of the 8 obstacle IR sensors relative to the heading [degrees, counter-clockwise]: six in front, two at the back (section 2.2)."
      wall_ir_angle_deg:
        type: number
        minimum: -180
        maximum: 180
        default: 0
        description: "Direction of the 9th IR sensor, which sees walls only (section 2.1) [degrees]."
      ground_error:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.0
        description: Probability per cycle that the ground sensor reads patch for bare floor or the reverse.
      compass_resolution_deg:
        type: number
        minimum: 0
        maximum: 90
        default: 5
        description: "The compass's precision [degrees]: its reading is quantised to this step (section 2.1); 0 is exact."
      compass_noise_deg:
        type: number
        minimum: 0
        maximum: 90
        default: 0
        description: "Standard deviation of Gaussian noise on the compass before quantisation [degrees]."
      positioning:
        type: string
        enum: [auto, odometry, kps]
        default: auto
        description: >
          How a robot knows its position: odometry (wheel counters and compass, reset on meeting
          the database or hitting a wall, section 2.1), kps (a positioning system with
          kps_noise_m precision, section 2.2), or auto: kps in the square arena, odometry in the
          round ones.
      kps_noise_m:
        type: number
        minimum: 0
        maximum: 1
        default: 0.005
        description: "Standard deviation of the positioning system's error on each coordinate [m] (section 2.2: 5 mm)."
      wall_reset:
        type: string
        enum: [full, radial, none]
        default: full
        description: >
          Odometry reset on hitting a wall (9th IR above wall_reset_ir): full sets the estimate to
          the true position (section 2.1), radial only corrects the distance to the centre, none
          never resets on walls.
      database_reset:
        type: boolean
        default: true
        description: Odometry reset to the true position on meeting the database robot (section 2.1); false never resets there.
      wall_reset_ir:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.5
        description: Reading of the 9th (walls-only) IR sensor above which the robot knows it is at a wall.
      meeting_ir:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
        description: >
          A meeting (of two workers, or of a worker and the database) starts when an obstacle
          IR ray of one of them reads the other at or above this value (section 2.3: robots
          detect each other by IR).
      meeting_release_m:
        type: number
        minimum: 0
        maximum: 1
        default: 0.02
        description: >
          A meeting ends when the two centres are farther apart than two robot radii plus
          ir_range_m plus this margin [m]; the pair can meet again only after that.
      avoidance:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Obstacle avoidance, a one-layer linear network from the 8 IR readings to the two wheel
          speeds (section 2.3): speed = top speed * clip(bias + weights . readings, -1, 1).
        properties:
          bias:
            type: array
            items: {type: number, minimum: -1, maximum: 1}
            minItems: 2
            maxItems: 2
            default: [1.0, 1.0]
            description: Left and right wheel speed with no obstacle, as fractions of the top speed.
          left:
            type: array
            items: {type: number, minimum: -10, maximum: 10}
            minItems: 8
            maxItems: 8
            default: [0.4, 1.0, 1.6, -2.0, -1.4, -0.6, 0.4, -0.4]
            description: Weights from the 8 IR readings (ir_angles_deg order) to the left wheel.
          right:
            type: array
            items: {type: number, minimum: -10, maximum: 10}
            minItems: 8
            maxItems: 8
            default: [-0.6, -1.4, -3.0, 1.6, 1.0, 0.4, -0.4, 0.4]
            description: Weights from the 8 IR readings to the right wheel; the asymmetry of the two front weights settles head-on approaches (turn right).
          escape_after_s:
            type: number
            minimum: 0
            maximum: 1000
            default: 1.0
            description: >
              A robot whose commanded forward speed stays below escape_speed for this long (a
              linear network's fixed point, e.g. facing a corner or a crowd) turns on the spot by
              an angle drawn uniformly in [pi/2, pi], either way [s]; 0 disables it. Not in the
              paper: its controller gives no way out of such traps.
          escape_speed:
            type: number
            minimum: 0
            maximum: 1
            default: 0.2
            description: Forward speed, as a fraction of the top speed, below which a robot counts as stuck.
      exploration:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Memory-based exploration (section 2.3): each robot counts its crossings of every zone
          and, when its estimated zone changes, turns towards the least crossed neighbour zone by
          a random angle.
        properties:
          enabled:
            type: boolean
            default: true
            description: False leaves obstacle avoidance alone in charge of the motion (an ablation).
          memory:
            type: boolean
            x-ablation: true
            description: >
              An ablation of the exploration's memory, absent (true) by default: false turns
              towards a neighbour zone drawn uniformly at random instead of the least crossed
              one, keeping the turns and their angles (docs/hierarchy.md).
          turn:
            type: string
            enum: [aim, side]
            default: aim
            description: >
              aim: turn towards the chosen zone's centre by a uniform fraction of the angle to
              it (an angle in [0, pi]); side: turn to the side (left or right) of the chosen zone
              by an angle drawn uniformly in [0, pi] whatever the angle to it, the most literal
              reading, which turns so much that learning takes ~3x longer (docs/sensor-backend.md).
          turn_speed:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 1.0
            description: Wheel speed while turning on the spot, as a fraction of the top speed.
      global_forgetting:
        type: string
        enum: [broadcast, none]
        default: broadcast
        description: >
          How the database forgets under global communication (the paper is silent), as
          event.global_forgetting: broadcast, a worker whose rule 2 turns an entry with w > 1
          to 1 broadcasts (zone, 1, t), heard (rule 3) and jammed like a sighting; none, only
          sightings are broadcast and the database never forgets.
      forgetting:
        type: string
        enum: [zone, spot]
        default: zone
        description: >
          Where rule 2 fires (section 2.3, "crosses a location given by theta, rho ... but does
          not detect an object"), as event.forgetting. zone: a worker leaving its estimated
          zone without its ground sensor having read a patch in that visit forgets it (the
          literal reading). spot: a worker forgets a zone when its estimated position passes
          over the patch-sized spot at the zone's centre, where the object would lie, and the
          ground sensor read bare floor throughout the pass and the zone visit so far
          (docs/sensor-backend.md, "Forgetting granularity").
  beyond:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Beyond the paper (docs/beyond.md): the primitive rates measured by the sensor
      backend fed back to the other backends, the region of (N_r, P) where learning succeeds,
      the best team size under global communication, and the learning time's elasticities.
    properties:
      calibration:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Static sensor runs of a fixed length that measure P_s, P_r, P_db, P_c and the zone-ring
          shares per arena (small and big under local communication, square under global);
          figures 4 and 6 are rerun with them by the analytic and event backends (variant
          calibrated). Skipped, with one line, without pymunk or without the sensor backend.
        properties:
          small_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 5]
            description: Team sizes of the measurement runs in this arena (rates are pooled over them).
          big_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [5, 10]
            description: Team sizes of the measurement runs in this arena (rates are pooled over them).
          square_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 4]
            description: Team sizes of the measurement runs in this arena (rates are pooled over them).
          runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 4
            description: Measurement runs (replicas) per team size.
          event_runs:
            type: ["integer", "null"]
            minimum: 1
            maximum: 100000
            default: null
            description: >
              Replicas of every calibrated event point of the learning-time panels (figures 4
              and 6), which the model hierarchy compares with the other levels; null: the
              figure's own runs. Event runs are cheap, and a mean of a few runs cannot judge a
              20 % goal (a learning time's CV is about 0.5).
          duration_s:
            type: number
            exclusiveMinimum: 0
            maximum: 10000000
            default: 1000
            description: "Length of every measurement run [s] (a fixed length: runs that stop when learned would bias the rates)."
          confidence:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.95
            description: Confidence level of the rates' intervals (Clopper-Pearson, and the t interval over runs).
          ring_weights:
            type: boolean
            default: true
            description: >
              Also give the event backend the measured share of zone crossings per ring
              (event.ring_weights), with P_s rescaled so that the mean sighting rate over the
              zones objects occupy stays the measured one; false: the four rates only.
          crossings_per_step:
            type: boolean
            default: true
            description: >
              Also give the event backend the measured zone crossings per robot and step
              (event.crossings_per_step); false: its geometric one crossing per step.
          crossings_from:
            type: string
            enum: [crossings, forgetting]
            default: forgetting
            description: >
              What sets event.crossings_per_step (when crossings_per_step is true): crossings,
              the sensor robots' true zone crossings per step; forgetting, the crossings per
              step that give the event backend's free zones the measured forgetting rate of a
              free zone (rule 2 fires on leaving an estimated zone, which odometry makes more
              frequent than true crossings; docs/hierarchy.md).
          see_given_crossing:
            type: boolean
            default: true
            description: >
              Also give the event backend event.see_given_crossing = 1 - (measured forgetting
              rate of an occupied zone) / (that of a free zone); false: its geometric
              S_s / S_zone.
          jamming_window:
            type: boolean
            default: true
            description: >
              Also give the event backend the measured jamming window (event.jamming_window_s,
              global communication); false: one model step.
          exploration:
            type: string
            enum: [independent, walk, walk_shares]
            default: walk
            description: >
              How the calibrated event backend crosses zones: independent, its per-zone clocks;
              walk, the exploration walk (event.exploration) by section 2.3's rule (always a
              least crossed neighbour), seeing an entered object with the measured P(see |
              crossing); walk_shares, the walk with the measured one-step shares of going back
              and of entering a least crossed neighbour (event.walk_back, event.walk_follow).
              docs/hierarchy.md measures the three against the sensor backend.
          position_error:
            type: boolean
            default: true
            description: >
              With the exploration walk, also give the event backend the two measured effects
              of the sensor robots' position error: the share of sightings recorded in a wrong
              zone (event.wrong_zone) and, when the event backend forgets by spot, rule 2's
              triggers of occupied zones per unseen visit as the chance that such a visit
              forgets (event.spot_miss, capped at 1); false: neither (a robot that always knows
              its zone).
          position_error_by_time:
            type: boolean
            default: true
            description: >
              With position_error, give the two effects by the time since the run's start, as
              measured per bin of it (event.position_error_by_time): a robot's odometry starts
              exact and drifts, so the calibration's long runs measure more error than a short
              learning run has. A bin the measurement runs did not reach takes the share of the
              bin before it. false: one share each over the whole runs (event.wrong_zone,
              event.spot_miss).
          analytic_variants:
            type: array
            items: {type: string, enum: [as_printed, consistent]}
            uniqueItems: true
            default: [as_printed, consistent]
            description: "Analytic variants rerun with the measured rates (labelled calibrated and consistent_calibrated), among those figures 4 and 6 draw."
      boundaries:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Where learning succeeds: the (N_r, P) at which the database keeps, on average, at
          least min_correct N_s current locations known and at most max_wrong N_s wrong ones;
          from the analytic dynamic model on a fine grid, and from the event backend on a
          coarser one, for every arena and communication mode listed.
        properties:
          min_correct:
            type: number
            minimum: 0
            maximum: 1
            default: 0.8
            description: Least mean fraction of the N_s current locations the database knows.
          max_wrong:
            type: number
            minimum: 0
            maximum: 1
            default: 0.2
            description: Largest mean number of wrong locations the database holds, as a fraction of N_s.
          arenas:
            type: array
            items: {type: string, enum: [small, big, square]}
            minItems: 1
            uniqueItems: true
            default: [small, big, square]
            description: Arenas mapped (one column of panels each).
          comms:
            type: array
            items: {type: string, enum: [local, global]}
            minItems: 1
            uniqueItems: true
            default: [local, global]
            description: Communication modes mapped (one row of panels each).
          variant:
            type: string
            enum: [as_printed, consistent]
            default: consistent
            description: Analytic variant of the heatmap (the consistent one models the process the event backend simulates).
          max_robots:
            type: integer
            minimum: 1
            maximum: 1000
            default: 15
            description: The analytic grid's robot counts are 1..max_robots.
          periods_s:
            type: object
            additionalProperties: false
            default: {}
            description: "Range [P_min, P_max] of the periods [s] per arena; the grids are log-spaced in it."
            properties:
              small:
                type: array
                items: {type: number, exclusiveMinimum: 0, maximum: 10000000}
                minItems: 2
                maxItems: 2
                default: [8, 2000]
                description: "[P_min, P_max] in seconds."
              big:
                type: array
                items: {type: number, exclusiveMinimum: 0, maximum: 10000000}
                minItems: 2
                maxItems: 2
                default: [28, 6000]
                description: "[P_min, P_max] in seconds."
              square:
                type: array
                items: {type: number, exclusiveMinimum: 0, maximum: 10000000}
                minItems: 2
                maxItems: 2
                default: [20, 3000]
                description: "[P_min, P_max] in seconds."
          n_periods:
            type: integer
            minimum: 2
            maximum: 1000
            default: 40
            description: Periods of the analytic grid (log-spaced).
          event_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 3, 6, 10, 15]
            description: Robot counts of the event backend's coarse grid.
          event_n_periods:
            type: integer
            minimum: 2
            maximum: 1000
            default: 6
            description: Periods of the event grid (log-spaced in the same range).
          event_runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 3
            description: Event runs per point of the coarse grid.
          event_changes:
            type: number
            exclusiveMinimum: 0
            maximum: 100000
            default: 10
            description: Length of each event run, in periods P.
          burn_in_periods:
            type: number
            minimum: 0
            maximum: 1000
            default: 2
            description: The event runs' means are taken after this many periods (the model's are stationary); below event_changes.
      optimum:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Under global communication equation (2) makes large teams slower: the team size that
          minimises the mean learning time, from the analytic model, and the event backend's
          learning times there and on either side with one-sided tests.
        properties:
          arenas:
            type: array
            items: {type: string, enum: [small, big, square]}
            minItems: 1
            uniqueItems: true
            default: [square, small, big]
            description: Arenas whose optimum is sought (global communication).
          variants:
            type: array
            items: {type: string, enum: [as_printed, consistent]}
            minItems: 1
            uniqueItems: true
            default: [as_printed, consistent]
            description: Analytic variants searched (as printed, equation (2); consistent, its exact chain).
          max_robots:
            type: integer
            minimum: 2
            maximum: 1000
            default: 200
            description: Largest team size searched and drawn (the search refuses an optimum at this edge).
          event_arenas:
            type: array
            items: {type: string, enum: [small, big, square]}
            uniqueItems: true
            default: [square, small]
            description: Arenas whose optimum is checked in the event backend.
          event_runs:
            type: integer
            minimum: 2
            maximum: 100000
            default: 200
            description: Event runs per team size tested.
          event_scan:
            type: integer
            minimum: 0
            maximum: 100
            default: 6
            description: Also run the event backend at this many team sizes log-spaced from 1 to 2 n* (its own fastest team size); 0 or 1, none.
          min_effect:
            type: number
            exclusiveMinimum: 0
            maximum: 10
            default: 0.25
            description: >
              The far neighbours tested are the nearest team sizes on each side at which the
              model's mean learning time exceeds the optimum's by this fraction (so that the test
              has power); the immediate neighbours n* - 1 and n* + 1 are tested too.
          alpha:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.05
            description: Significance level of the one-sided tests (Mann-Whitney U and Welch's t, neighbour slower than the optimum).
      sensitivity:
        type: object
        additionalProperties: false
        default: {}
        description: >
          Elasticities d ln T / d ln x of the analytic mean learning time: arena area, object
          area S_s, radio range, database radius and robot count, by central differences in log
          space (robot count: over n - 1 and n + 1, forward from n = 1).
        properties:
          arenas:
            type: array
            items: {type: string, enum: [small, big, square]}
            minItems: 1
            uniqueItems: true
            default: [small, big, square]
            description: Arenas of the table.
          comms:
            type: array
            items: {type: string, enum: [local, global]}
            minItems: 1
            uniqueItems: true
            default: [local, global]
            description: Communication modes of the table.
          robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 4, 10]
            description: Team sizes at which the elasticities are taken.
          variants:
            type: array
            items: {type: string, enum: [as_printed, consistent]}
            minItems: 1
            uniqueItems: true
            default: [as_printed, consistent]
            description: Analytic variants of the table.
          log_step:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.05
            description: "Half-width h of the central difference in ln x: x e^-h and x e^h."
  figures:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The pipeline's sweeps, one entry per paper figure (sections 4 and 5). The defaults are the
      paper's protocol; config/config.yaml (quick) and config/smoke.yaml shrink them. Each
      figure's backends are its own list intersected with the top-level `backends`.
    properties:
      sensor_duration_s:
        type: ["number", "null"]
        exclusiveMinimum: 0
        maximum: 100000000
        default: null
        description: >
          Cap on the length of every sensor-backend run [s]; null: the same length as the other
          backends. The paper profile sets it (5000 P of sensor-level simulation per point would
          take days here); the figure captions state the cap.
      fig4:
        type: object
        additionalProperties: false
        default: {}
        description: "Figure 4 (section 4.1): mean learning time T vs robots, small and big round arenas, local communication, static objects."
        properties:
          backends: &figure_backends
            type: array
            items: {type: string, enum: [analytic, event, sensor]}
            uniqueItems: true
            default: [analytic, event, sensor]
            description: Backends drawn in this figure (intersected with the top-level backends).
          analytic_variants: &analytic_variants
            type: array
            items: {type: string, enum: [as_printed, consistent, simulated]}
            uniqueItems: true
            default: [as_printed, consistent]
            description: "Variants of the analytic model drawn: the equations as printed, and/or made self-consistent (docs/model.md)."
          ideal: &figure_ideal
            type: boolean
            default: true
            description: Also run the event backend under --ideal (the model's assumptions), to separate the equations' error from the learning algorithm's noise.
          small_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
            description: "N_r in the small arena (left panel); the paper: 1..10."
          big_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
            description: "N_r in the big arena (right panel); the paper: 1..15."
          runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 10
            description: Simulated runs (replicas) per point; the paper ran 10.
          duration_s:
            type: ["number", "null"]
            exclusiveMinimum: 0
            maximum: 100000000
            default: 1000
            description: >
              Length of each static run [s]; a run that has not learned by then counts as
              censored (table column n_censored). null: run until the database has learned
              every location (under run.static_cap_s). The paper ran 1000 s.
      fig5:
        type: object
        additionalProperties: false
        default: {}
        description: "Figure 5 (section 4.2): top, mean correct/incorrect locations over a run vs the update rate P/5; bottom, the database's known locations along one run. Round arenas, local communication."
        properties:
          backends: *figure_backends
          analytic_variants: *analytic_variants
          small_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 3, 5]
            description: "N_r curves in the small arena (top left); the paper: 1, 3, 5."
          small_periods_s:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
            minItems: 1
            uniqueItems: true
            default: [8, 16, 24, 32, 40, 48, 56, 64, 72, 80, 88, 96, 104, 112, 120]
            description: "Periods P [s] in the small arena; the paper: 8..120 step 8."
          big_robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [5, 10, 15]
            description: "N_r curves in the big arena (top right); the paper: 5, 10, 15."
          big_periods_s:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
            minItems: 1
            uniqueItems: true
            default: [28, 56, 84, 112, 140, 168, 196, 224, 252, 280, 308, 336, 364, 392, 420]
            description: "Periods P [s] in the big arena; the paper: 28..420 step 28."
          runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 3
            description: Simulated runs per point of the top panels; the paper ran 3.
          duration_periods:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 5000
            description: Length of each top-panel run, in periods P (the paper ran 5000 P).
          series_small_robots:
            type: integer
            minimum: 1
            maximum: 1000
            default: 5
            description: N_r of the run drawn along time in the small arena (bottom left); the paper 5.
          series_small_period_s:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 40
            description: "P [s] of the run drawn along time in the small arena; the paper 40."
          series_big_robots:
            type: integer
            minimum: 1
            maximum: 1000
            default: 10
            description: N_r of the run drawn along time in the big arena (bottom right); the paper 10.
          series_big_period_s:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 140
            description: "P [s] of the run drawn along time in the big arena; the paper 140."
          series_duration_periods:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 10
            description: Length of the bottom panels' runs, in periods P (the paper does not say).
          series_runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 1
            description: Runs per bottom-panel point; replica 0 is drawn, as the paper draws one run.
      fig6:
        type: object
        additionalProperties: false
        default: {}
        description: "Figure 6 (section 5.1): mean learning time T vs robots, square arena, global communication, static objects."
        properties:
          backends: *figure_backends
          analytic_variants: *analytic_variants
          ideal: *figure_ideal
          robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 2, 3, 4]
            description: "N_r; the paper: 1..4."
          runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 10
            description: Simulated runs per point; the paper ran 10.
          duration_s:
            type: ["number", "null"]
            exclusiveMinimum: 0
            maximum: 100000000
            default: null
            description: Length of each static run [s] (null, the default, runs until learned under run.static_cap_s; the paper gives no length).
          p_s_fit:
            type: ["number", "null"]
            exclusiveMinimum: 0
            maximum: 100
            default: 1.2
            description: >
              Also draw the as-printed analytic curve with model.p_s_scale set to this (the
              paper's +20 % fit of P_s, section 5.1); null leaves it out.
      fig7:
        type: object
        additionalProperties: false
        default: {}
        description: "Figure 7 (section 5.2): mean correct/incorrect locations over a run vs P, for each N_r; square arena, global communication."
        properties:
          backends: *figure_backends
          analytic_variants: *analytic_variants
          robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 2, 3, 4]
            description: "N_r curves; the paper: 1..4."
          periods_s:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
            minItems: 1
            uniqueItems: true
            default: [50, 100, 200]
            description: "Periods P [s]; the paper: 50, 100, 200."
          changes:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 10
            description: Length of each run, in periods P (the paper's runs lasted 10 changes).
          runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 10
            description: Simulated runs per point (the paper made one physical run per point; more runs give error bars).
      fig8:
        type: object
        additionalProperties: false
        default: {}
        description: "Figure 8 (section 5.2): correct locations along a run, one panel per N_r, P = 100 s, square arena, global communication."
        properties:
          backends: *figure_backends
          analytic_variants: *analytic_variants
          robots:
            type: array
            items: {type: integer, minimum: 1, maximum: 1000}
            minItems: 1
            uniqueItems: true
            default: [1, 2, 3, 4]
            description: "N_r, one panel each; the paper: 1..4."
          period_s:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 100
            description: "P [s]; the paper: 100."
          changes:
            type: number
            exclusiveMinimum: 0
            maximum: 1000000
            default: 10
            description: Length of each run, in periods P.
          runs:
            type: integer
            minimum: 1
            maximum: 10000
            default: 10
            description: Simulated runs per panel; replica 0 is drawn, every replica enters the fluctuation claim.

  pipeline:
    type: object
    additionalProperties: false
    default: {}
    description: How the pipeline cuts the sweeps into jobs.
    properties:
      split_replicas:
        type: array
        items: {type: string, enum: [event, sensor]}
        uniqueItems: true
        default: [sensor]
        description: >
          Backends whose replicas run one per job (long runs: parallel and resumable one by one);
          the other backends run every replica of a point in one job (short runs).
      max_samples:
        type: integer
        minimum: 10
        maximum: 10000000
        default: 2000
        description: >
          Runs that only enter a mean over the run (figures 5 top and 7) record at most this many
          regular samples: their sample interval is raised to duration / max_samples when that
          exceeds run.sample_dt_s (the means are exact whatever the interval).

  comparison:
    type: object
    additionalProperties: false
    default: {}
    description: Thresholds of the backend comparison and of the paper-claims scorecard (docs/pipeline.md defines each test).
    properties:
      alpha:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.05
        description: Significance level at which comparison.md flags two backends' values as different.
      monotone_rho:
        type: number
        minimum: 0
        maximum: 1
        default: 0.8
        description: "A quantity 'falls' (or 'rises') with x when Spearman's rho(x, quantity) <= -monotone_rho (>= +monotone_rho) and its last value is below (above) its first."
      saturation_ratio:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.5
        description: "The learning time 'saturates' when its mean drop per added robot over the upper half of the robot range is at most this fraction of the drop per robot over the lower half."
      burn_in_periods:
        type: number
        minimum: 0
        maximum: 1000
        default: 1
        description: Fluctuations along a run are measured after this many periods (the first learning is not a fluctuation).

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
