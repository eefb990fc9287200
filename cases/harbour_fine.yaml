# Production variant of cases/harbour.yaml (read its header: same transect, same sea state, same structure):
# vertical quay wall in h = 4.2 m on a 1/40 foreshore, Rc = 1.5 m, apron and drainage weir; JONSWAP Hm0 = 2.5 m,
# Tp = 9 s from 12 m depth.  Differences: near field d0 = 0.15 m (10 240 fluid particles, 11 906 in the solve;
# 14-17 particles per Hm0 instead of 7-8), 900 s of near-field record (~100 waves after the ramp, against 8), dt capped at
# 4e-3 s, paddle 4 rows = 0.6 m thick with 6.5 m of room either way; far field dx = 0.5 m, 800 wave components,
# 990 s.  Not run in CI.
#
# Checked (run to the stroke, near field 0.02 s): far field 62 600 steps in 88 s of wall time (loaded box); the
# drift-corrected stroke spans -5.07 ... +5.34 m (it did not fit a 5 m room: the pipeline refused it with the
# missing length, hence 6.5 m).  Far field over the nest window (t = 70 ... 970 s): toe Hm0 = 2.71 m,
# T_m-1,0 = 9.97 s, Tp = 9.0 s (section: Hm0 2.77 m, T_m-1,0 10.9 s -- long-wave energy grows over the 900 s).
# Expected q (coupling.formulas, h = 4.2 m, tan(theta) = 1/40, Rc = 1.5 m): EurOtop 2018 eq 7.7 (impulsive,
# h^2/(Hm0 L_m-1,0) = 0.042) 0.28 m3/s/m, Goda 2009 0.16 m3/s/m.  The near field has NOT been run: no simulated q.
#   flume-nest run cases/harbour_fine.yaml --out DIR && flume-nest report DIR --freeboard 1.5
# Expected cost: ~15x the default's steps (225 000 at dt ~ 4e-3 s) on 4x the particles, i.e. ~60x the default's
# 358 s of CPU: about 6 CPU hours, 3-6 h of wall time on 2 idle cores (estimate, not measured).
# Volume make-up on (2026-12-23, as in cases/harbour.yaml): over 900 s at q ~ 0.1 m3/s/m the paddle owes ~17 m of
# drift, far beyond its room (3.0 m of flat bed: 16 m3/m), so it saturates after the first ~160 s and the level
# then sinks again, by ~1.5 m at the end over the 48 m (74 m3/m), against Rc = 1.5 m: a 900 s record needs the
# overtopped water returned some other way (the drained water recycled into an inflow seaward, as cases/weir.yaml
# recycles its nappe); not built, so this case's q would fall over the record.  The paddle's forward corrections stop at the flat bed, here 3.0 m (the staircase's first step
# at d0 = 0.15 m), before the 6.5 m room.
name: harbour_fine
description: Production resolution (d0 = 0.15 m, ~100 waves) of the prototype harbour seawall transect, 12 m offshore, 1/40 foreshore, vertical seawall at h = 4.2 m with Rc = 1.5 m, apron and drainage weir; JONSWAP Hm0 = 2.5 m, Tp = 9 s
far_field:
  duration_s: 990.0
  x_min_m: 0.0
  x_max_m: 700.0
  dx_m: 0.5
  cfl: 0.4
  equations: nwogu
  bathymetry: [[0.0, 12.0], [300.0, 12.0], [612.0, 4.2], [700.0, 4.2]]
  wavemaker: {type: jonswap, x_m: 150.0, hs_m: 2.5, tp_s: 9.0, gamma: 3.3, f_max_hz: 0.2, n_components: 800, seed: 1, ramp_s: 18.0}
  sponges:
    left: {width_m: 100.0}
    right: {width_m: 88.0}
  breaking: {type: kennedy}
  gauges:
    - {name: offshore, x_m: 250.0}
    - {name: paddle, x_m: 564.0}
    - {name: toe, x_m: 612.0}
  sections:
    - {name: paddle, x_m: 564.0}
nest:
  section: paddle
  wavemaker: flexible
  t_start_s: 70.0
  ramp_s: 9.0
  absorption: true
near_field:
  duration_s: 900.0
  particle_spacing_m: 0.15
  domain: {x_min_m: -7.5, x_max_m: 64.0, z_min_m: 0.0, z_max_m: 25.0}
  fluid_regions:
    - polygon_m: [[0.0, 0.0], [48.0, 1.2], [48.0, 5.4], [0.0, 5.4]]
  walls:
    - polygon_m: [[-8.5, -1.5], [48.0, -1.5], [48.0, 1.2], [0.0, 0.0], [-8.5, 0.0]]
    - box_m: [48.0, 51.0, -1.5, 6.9]
    - box_m: [51.0, 63.0, -1.5, 6.6]
  wavemaker:
    region: {box_m: [-0.6, 0.0, 0.0, 10.8]}
    still_water_level_m: 5.4
    max_back_m: 6.5
    max_forward_m: 6.5
    volume_make_up: q_crest   # the sea replaces the overtopped water (mps/wavemaker.py)
  outflows:
    - name: drainage_weir
      region: {box_m: [63.0, 66.0, -2.0, 26.0]}
    - name: above_domain
      region: {box_m: [-9.0, 66.0, 25.0, 30.0]}
  probes:
    - {kind: overtopping, name: q_crest, x_m: 48.0, crest_z_m: 6.825}
    - {kind: overtopping, name: q_apron_end, x_m: 63.0, crest_z_m: 6.525}
    - {kind: wall_force, name: F_wall, x_m: 48.0, z_min_m: 1.2, z_max_m: 6.9}   # N/m on the seawall face
    - {kind: gauge, name: g_paddle, x_m: 5.0, still_water_level_m: 5.4}
    - {kind: gauge, name: g_mid, x_m: 24.0, still_water_level_m: 5.4}
    - {kind: gauge, name: g_wall, x_m: 47.0, still_water_level_m: 5.4}
    - {kind: count, name: n_fluid}
  numerics: {dt_max_s: 0.004}
  probe_interval_s: 0.05
  snapshot_interval_s: 30.0
output: {}
