# Profile "quick": every figure from every backend in minutes on 2 cores.
# Every key is described (with its bounds and default) in workflow/schemas/config.schema.yaml;
# config/README.md explains them in prose. A key left out takes the schema's default.
profile: quick
seed: 20260101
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
