# Profile "quick": every figure from every backend in minutes on 2 cores.
# Every key is described (with its bounds and default) in workflow/schemas/config.schema.yaml;
# config/README.md explains them in prose. A key left out takes the schema's default.
profile: quick
seed: 20260101
reading: closest  # a preset of config/readings/ (config/README.md, docs/decisions.md)
backends: [analytic, event, sensor]

# The paper's constants (section 3.1), as printed. These equal the schema's defaults
# (tests/test_config.py checks it); change them here or per call with --set model.KEY=VALUE.
model:
  robot_speed_m_s: 0.16        # V_r
  robot_diameter_m: 0.055      # D_r
  robot_meeting_radius_m: 0.1  # S_r = pi 0.1^2
  radio_range_m: 0.3           # S_c = radio_area_factor * pi 0.3^2
  radio_area_factor: 1         # 1 as in section 3.1; section 4 prints 2
  interference_exponent: as_printed  # P_Interf exponent N_s*N_r - 1 (prose: N_s - 1)
  p_s_scale: 1
  p_db_scale: 1

# The arenas of section 2 (round: 10 cm rings x 22.5 degree sectors; square: our 4 x 4 grid).
arenas:
  small: {diameter_m: 1.0, rings: 5, sectors: 16, n_objects: 4, object_diameter_m: 0.07,
          object_area_m2: 0.0038, database_radius_m: 0.1}
  big: {diameter_m: 2.0, rings: 10, sectors: 16, n_objects: 10, object_diameter_m: 0.1,
        object_area_m2: 0.0078, database_radius_m: 0.15}
  square: {side_m: 0.78, grid: 4, n_objects: 4, object_side_m: 0.175,
           object_area_m2: 0.030625, database_radius_m: 0.1}

# ---- The pipeline's sweeps: every figure, fewer points and runs than the paper ----
# (the paper's protocol is config/paper.yaml; timings of both in docs/pipeline.md).
pipeline:
  split_replicas: []          # short runs: every replica of a point in one job

figures:
  sensor_duration_s: 2000     # every sensor-backend run stops here at the latest (captions say so)
  fig4:
    small_robots: [1, 2, 3, 4, 5, 6, 8, 10]
    big_robots: [1, 2, 4, 5, 6, 8, 10, 11, 15]
    runs: 40                  # the paper: 10; a mean of 5 learning times has an SE near 25 %,
                              # more than the model hierarchy's goal of 10 % (docs/hierarchy.md)
    duration_s: null          # until learned, so that no mean is censored (the paper: 1000 s)
  fig5:
    small_robots: [1, 3, 5]
    small_periods_s: [8, 24, 40, 64, 88, 120]
    big_robots: [5, 10, 15]
    big_periods_s: [28, 84, 140, 224, 308, 420]
    runs: 2
    duration_periods: 50      # the paper: 5000 P
    series_duration_periods: 10
  fig6:
    robots: [1, 2, 3, 4]
    runs: 100                # cheap runs (a learning time of a few steps): enough to judge them
  fig7:
    robots: [1, 2, 3, 4]
    periods_s: [50, 100, 200]
    changes: 10
    runs: 5
  fig8:                       # figure 7's runs at P = 100 s
    robots: [1, 2, 3, 4]
    period_s: 100
    changes: 10
    runs: 5

# ---- Beyond the paper (docs/beyond.md): calibration, boundaries, optimum, sensitivity
beyond:
  calibration: {small_robots: [1, 5], big_robots: [5, 10], square_robots: [1, 4], runs: 3,
                duration_s: 600, event_runs: 100}
  boundaries: {max_robots: 15, n_periods: 30, event_robots: [1, 5, 15], event_n_periods: 5,
               event_runs: 2, event_changes: 6, burn_in_periods: 2}
  optimum: {event_arenas: [square, small], event_runs: 200}
