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
# h^2/(Hm0 L_m-1,0) = 0.042) 0.28 m3/s/m, Goda 2009 0.16 m3/s/m.
#   flume-nest run cases/harbour_fine.yaml --out DIR && flume-nest report DIR --freeboard 1.5 --skip 30
# The run saves a checkpoint every 10 minutes (~41 MB, DIR/checkpoint.pkl) and at a Ctrl-C: a stopped run goes on
# with `flume-nest run cases/harbour_fine.yaml --out DIR --resume` and gives what an unbroken one gives.
# Run (2026-12-23 late, this scene without the behind_paddle outflow, 2 threads, a sweep sharing the box for the
# second half): the near field ran 594.8 s of the 900 (149 924 steps, 4 523 s, 7.6 s per simulated second, 3.9e5
# particle-steps/s, 6.7 PPE iterations per step) and then stopped, as it should, with its last good state: one
# spray particle thrown over the paddle's top (10.8 m) had left through the domain's seaward edge behind it, at
# z = 18 m (spray of up to 142 m/s had been seen at t = 496 s).  The behind_paddle outflow now takes such
# particles out and the pump returns them; the scene has not been re-run with it.  The record up to 594.8 s, over
# t = 30 ... 594.8 s (58 waves; the report's toe Hm0 2.43 m, T_m-1,0 9.59 s over that window):
#   q_crest 0.119 m3/s/m (95 % 0.082 ... 0.150, 43 of 58 waves overtop) = 0.61 of EurOtop 2018 (0.197, inside its
#   90 % band 0.066 ... 0.328) and 1.08 of Goda 2009 (0.111); q_apron_end 0.116.  The default scene's eight seeds
#   pooled gave 9.3e-2 (0.56 / 0.98).
#   Water: 65.3 m3/m left over the weir, 59.0 came back through the pump (at most 7.2 m3/m in the line); the mean
#   level at the wall over four parts of the window -31 / +34 / +114 / +96 mm, at the paddle -83 / -51 / +12 /
#   -247 mm: the long waves of the far field (their energy grows over the record), no sinking trend.
#   Wall: per-wave force peaks 221 kN/m (wave part 138, 0.71 of Goda 2000's 193), largest 506 kN/m at t = 508 s
#   (2.2 of Goda: an impact); moment per wave 0.58 of Goda's, largest 2.0.
#   The absorber's correction reached -8.9 ... +4.4 m (clipped at the paddle's room in 1 615 steps).
# Re-run with the behind_paddle outflow (2026-12-24, 2 threads, sharing the box with other jobs for the first
# 25 min): it ran past the 594.8 s of the first run without a divergence (snapshots every 30 s to t = 690 s, 6-10
# s of wall per simulated second) and was then stopped by hand at ~700 s for time.  That Ctrl-C arrived inside a
# numba call and surfaced as a SystemError, which the runner did not treat as an interrupt, so probes.nc was not
# written and the record was lost; the runner now finishes the step under way and writes the outputs on Ctrl-C
# (coupling/runner.py _StopRequest).  The full 900 s with this scene: below.
# Full run (2026-12-24, this scene, 2 threads, sharing the box with tests and studies for most of it): the near field
# ran the whole 900 s without a divergence (227 605 steps, 7 708 s of wall, 8.6 s per simulated second, 3.5e5
# particle-steps/s, 6.9 PPE iterations per step).  `flume-nest report DIR --freeboard 1.5 --skip 30` over t = 30 ...
# 900 s, 87 waves (toe Hm0 2.71 m, T_m-1,0 9.97 s over the nest window):
#   q_crest 0.178 m3/s/m (95 % 0.133 ... 0.217, 69 of 87 waves overtop) = 0.64 of EurOtop 2018 (0.278, inside its
#   90 % band 0.094 ... 0.463) and 1.13 of Goda 2009 (0.158); q_apron_end 0.170.  (The first 595 s gave 0.119 at a
#   toe Hm0 of 2.43 m over its window: the far field's long waves grow over the record.)
#   Water: 148 m3/m left over the weir, 144 came back through the pump; 1.2 m3/m of spray left over the top and
#   0.25 behind the paddle (the behind_paddle outflow).  Mean level at the wall over four quarters of the window
#   -49 / +134 / +169 / +65 mm, mid-flume -115 / +44 / +55 / -45 mm; the gauge at the paddle read -114 / +36 /
#   -555 / -652 mm.  That drop was the gauge, not the water: it stood at x = 5 m, inside the paddle's 6.5 m of
#   room, and the absorber's correction (-8.9 ... +6.6 m, clipped at the room in 6 137 steps) carried the paddle
#   over it in 11 % of the samples of the last two quarters, where it read the dry floor (-5.4 m); over its wet
#   samples it read +17 / -61 mm (the report now leaves dry samples out and counts them).  It now stands at
#   x = 10 m, beyond the reach, and a gauge inside a paddle's reach is warned about when the scene loads.
#   Wall: per-wave force peaks 240 kN/m (wave part 157, 0.79 of Goda 2000's 198.5), largest 540 kN/m at t = 763.8 s
#   (2.3 of Goda: an impact); moment per wave 0.68 of Goda's, largest 2.5.
# The water that overtops: over 900 s at q ~ 0.1 m3/s/m ~90 m3/m leave over the weir, far more than the volume make-up
# (mps/wavemaker.py) can return (3.0 m of flat bed in front of the paddle at d0 = 0.15 m: 16 m3/m; the level would
# sink by ~1.5 m over the record).  So (2026-12-23 late) this case returns the drained water with a return pump
# (README "Return pump"): it comes back up through a 2.4 m opening in the bed at x = 6.9 ... 9.3 m, beyond the
# paddle's reach, with a time constant of 20 s (~2 mean periods; ~2 m3/m in the line at q = 0.1, 4 cm of level).
# And the near field starts with a 6.6 m flat shelf at the section's depth (5.4 m) before the far field's 1/40
# foreshore (everything behind it 6.6 m further on than in cases/harbour.yaml): the drift-corrected stroke reaches
# +5.34 m, and on the foreshore the bed's first step at d0 = 0.15 m would be 3 m from the paddle (a paddle driven
# over a rising bed squeezes water through it).  The shelf is not in the far field: 6.6 m of flat bed at 5.4 m
# depth, a tenth of a mean wavelength, adds ~1 s of travel.
name: harbour_fine
description: Production resolution (d0 = 0.15 m, ~100 waves) of the prototype harbour seawall transect, 12 m offshore, 1/40 foreshore, vertical seawall at h = 4.2 m with Rc = 1.5 m, apron and drainage weir; JONSWAP Hm0 = 2.5 m, Tp = 9 s
far_field:
  duration_s: 1043.0   # the stroke window's end + the drift filter's T_d (coupling.pipeline.drift_period; 990.0 s before 2026-12-25)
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
  # a 6.6 m flat shelf at the section's depth in front of the paddle (not in the far field), then the far field's
  # 1/40 foreshore: the paddle's stroke (+5.34 m) stays over a flat bed (header)
  domain: {x_min_m: -7.5, x_max_m: 70.6, z_min_m: 0.0, z_max_m: 25.0}
  fluid_regions:
    - polygon_m: [[0.0, 0.0], [6.6, 0.0], [54.6, 1.2], [54.6, 5.4], [0.0, 5.4]]
  walls:
    - polygon_m: [[-8.5, -1.5], [54.6, -1.5], [54.6, 1.2], [6.6, 0.0], [-8.5, 0.0]]
    - box_m: [54.6, 57.6, -1.5, 6.9]
    - box_m: [57.6, 69.6, -1.5, 6.6]
  wavemaker:
    region: {box_m: [-0.6, 0.0, 0.0, 10.8]}
    still_water_level_m: 5.4
    max_back_m: 6.5
    max_forward_m: 6.5
  inflows:   # return pump: the drained water comes back up through the shelf, beyond the paddle's reach
    - {name: return_line, region: {box_m: [6.9, 9.3, -1.5, 0.0]}, direction: "+z",
       return_from: [drainage_weir, above_domain, behind_paddle], return_time_s: 20.0}
  outflows:
    - name: behind_paddle   # spray thrown over the paddle's top (header: the 2026-12-23 run lost one so at 594.8 s)
      region: {box_m: [-9.0, -7.2, -2.0, 26.0]}
    - name: drainage_weir
      region: {box_m: [69.6, 72.6, -2.0, 26.0]}
    - name: above_domain
      region: {box_m: [-9.0, 72.6, 25.0, 30.0]}
  probes:
    - {kind: overtopping, name: q_crest, x_m: 54.6, crest_z_m: 6.825}
    - {kind: overtopping, name: q_apron_end, x_m: 69.6, crest_z_m: 6.525}
    - {kind: wall_force, name: F_wall, x_m: 54.6, z_min_m: 1.2, z_max_m: 6.9}   # N/m on the seawall face
    - {kind: wall_moment, name: M_wall, x_m: 54.6, z_min_m: 1.2, z_max_m: 6.9}   # N m/m about the wall's heel
    - {kind: paddle, name: X_paddle}   # the paddle at the still-water level, corrections included
    - {kind: gauge, name: g_paddle, x_m: 10.0, still_water_level_m: 5.4}   # beyond the paddle's 6.5 m of room (header)
    - {kind: gauge, name: g_mid, x_m: 30.6, still_water_level_m: 5.4}
    - {kind: gauge, name: g_wall, x_m: 53.6, still_water_level_m: 5.4}
    - {kind: count, name: n_fluid}
  numerics: {dt_max_s: 0.004}
  probe_interval_s: 0.05
  snapshot_interval_s: 30.0
output: {}
