# Sloshing in a swaying tank (DESIGN.md "Cases": free-surface dynamics, frequency), after Faltinsen, Rognebakke,
# Lukovsky & Timokha (2000, JFM 407, Fig. 7): a tank 1.73 m long with water 0.6 m deep swayed horizontally as
# X(t) = 0.032 cos(2 pi t / 1.3 s) from rest (near_field.tank_motion; the near field is computed in the tank's frame).
# The forcing period is 0.78 of the first mode's (1.668 s in linear theory), so the elevation at the wall beats:
# up to ~0.14 m in the 10 s of the record.
# Setup: d0 = 0.01 m (h/d0 = 60, 10 380 fluid particles), default numerics; gauge 0.05 m from the left wall.
# Reference: tests/data/sloshing/pysph_faltinsen2000_h0.6_T1.3_elevation.csv (digitised by PySPH; its PROVENANCE);
#   tests/validation/test_mps_sloshing.py compares the gauge with it (at d0 = 0.02 m in CI).
# Expected run time: ~3-4 min on 2 cores (10 000 steps of dt_max = 1 ms; 216 s on a shared box, 2026-12-24).
# Measured (2026-12-24; the test's docstring has the table): the gauge has the record's phase (correlation 0.968 at
#   zero lag, best lag -0.010 s; 0.968 / +0.015 s at d0 = 0.02 m) but is too high: standard deviation 1.37 x the
#   record's (1.22 at 0.02 m), crests 1.2-1.5 x (0.21 against 0.14 m at t = 2.6 s).  Linear theory is 1.26 x the
#   record; at a quarter of the sway the near field follows it (correlation 0.983, standard deviation 1.04 x).
#   flume-nest run cases/sloshing_faltinsen.yaml --out DIR   (probes.nc: eta_left, eta_right)
name: sloshing_faltinsen
description: Faltinsen et al. (2000) sloshing tank, L = 1.73 m, h = 0.6 m, sway 0.032 m at T = 1.3 s, 10 s
near_field:
  duration_s: 10.0
  particle_spacing_m: 0.01
  domain: {x_min_m: 0.0, x_max_m: 1.73, z_min_m: 0.0, z_max_m: 1.15}
  fluid_regions:
    - box_m: [0.0, 1.73, 0.0, 0.6]
  walls:
    - box_m: [-0.05, 0.0, -0.05, 1.15]    # left wall
    - box_m: [1.73, 1.78, -0.05, 1.15]    # right wall
    - box_m: [-0.05, 1.78, -0.05, 0.0]    # floor
  tank_motion: {amplitude_m: 0.032, period_s: 1.3, phase_deg: 90.0}
  probes:
    - {kind: gauge, name: eta_left, x_m: 0.05, still_water_level_m: 0.6}
    - {kind: gauge, name: eta_right, x_m: 1.68, still_water_level_m: 0.6}
    - {kind: count, name: n_fluid}
  probe_interval_s: 0.01
