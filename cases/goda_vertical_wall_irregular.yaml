# Irregular variant of cases/goda_vertical_wall.yaml (seed §3.2, Gotoh et al. 2005; issue 4): the same flume (far
# field 0.5 m offshore, 1/30 slope, no structure, sponge from the toe at h = 0.15 m; near field from the coupling
# section 3.9 m seaward of the wall, vertical wall with its crest 2.5 cm above SWL, apron, weir outflow), driven
# by JONSWAP waves (gamma = 3.3, 0.31 ... 1.2 Hz so kh <= 3 at the source, seed 1) with the same significant
# height and peak period: Hm0 = 0.1065 m at the 0.5 m deep source (= H0 x Ks, H0 = 11.6 cm deep-water, linear
# shoaling Ks = 0.918), Tp = 1.6 s. Geometry, probes, resolution (d0 = 0.02 m) and the notes on the lattice
# freeboard (0.020 m effective) are those of the regular case; see its header.  Only the wavemaker, the durations
# (near field 80 s = 50 Tp, enough for a mean q over ~45 waves after the ramp; far field 13 + 80 s + margin) and
# the snapshot interval differ. Far field measured (no structure, far-field t = 13 ... 93 s): Hm0 = 0.105 m at the
# section, at the toe Hm0 = 0.109 m, T_m-1,0 = 1.52 s, Tp = 1.63 s.  Expected q (coupling.formulas, Rc = 0.025 m,
# h = 0.15 m, tan(theta) = 1/30): EurOtop 2018 eq 7.7 (impulsive, h^2/(Hm0 L_m-1,0) = 0.057) 3.7e-3 m3/s/m, Goda
# 2009 2.7e-3 m3/s/m.  Stroke (drift-corrected): -0.094 ... +0.160 m; the paddle has -0.35 ... +0.35 m (the room
# for the absorber's correction too: with the first +-0.25 m it was clipped in 343 steps).
# Simulated (2026-12-19; defaults of that day, no clamp of negative pressures; ``flume-nest run`` + ``flume-nest
# report DIR --freeboard 0.025 --skip 4.8``): ran through the 80 s; q_crest 2.05e-3 m3/s/m (95 % bootstrap over
# waves 1.40e-3 ... 2.73e-3; 37 of 49 waves overtop) = 0.55 of EurOtop 2018 (3.7e-3, the report's toe Hm0
# 0.110 m, T_m-1,0 1.52 s), 0.76 of Goda 2009 (2.7e-3); at the apron end 2.00e-3; 376 particles left over the
# weir; the absorber's correction stayed inside -0.156 ... +0.208 m, never clipped.  With the first +-0.25 m room
# (clipped in 343 steps) q_crest was the same, 2.05e-3 (1.43e-3 ... 2.56e-3, 40 of 49): the clipping was not why
# the irregular run sits low.  The regular case gives 1.33 of EurOtop at the same resolution; why the irregular
# run sits lower is not separated (one realisation each).
# 2026-12-22 (defaults of that day: Courant 0.4, dt_max-bound here), four far-field seeds (`flume-nest sweep
# cases/goda_vertical_wall_irregular.yaml --out DIR --vary far_field.wavemaker.seed=1,2,3,4 --workers 2`, 14-16 min
# each on one thread, then `flume-nest report DIR --freeboard 0.025 --skip 4.8`, which pools them): q_crest per seed
# 2.08e-3 / 1.98e-3 / 2.09e-3 / 2.06e-3 m3/s/m (0.45-0.56 of its EurOtop, 0.69-0.80 of its Goda; seed 1 was 2.05e-3
# on 12-19); pooled over 185 waves (136 overtopping) 2.05e-3 (95 % 1.75e-3 ... 2.40e-3) = 0.52 of EurOtop 2018
# (3.95e-3 at the pooled toe Hm0 0.110 m, T_m-1,0 1.61 s) and 0.75 of Goda 2009 (2.74e-3); q_apron_end 1.99e-3.
# The regular case sits at 1.47 of EurOtop (the formulas fed H = H1/3 = Hm0, Goda's laboratory practice): the
# gap between the two is in the waves, not in one realisation.
# 2026-12-23, the water the near field loses (README "Volume make-up"): 367 particles left over the weir in the 80 s
# (0.15 m3/m, 3.8 cm of level over the 3.9 m, twice the effective freeboard); the mean gauge level at the wall over
# t = 4.8-20 / 20-40 / 40-60 / 60-80 s is -4.4 / -10.7 / -15.9 / -23.2 mm and q_crest over the same windows 1.6 /
# 2.9 / 2.0 / 1.6e-3 m3/s/m (whole window 2.06e-3, 0.56 of EurOtop: this realisation, the paddle's forward
# corrections now stopped at the flat bed's 0.3 m, never clipped).  So part of the gap to the regular case is the
# sinking level.  The volume make-up does NOT help here, so it is off in this case: the 0.54 m of drift it would
# need is more than the 0.3 m of flat bed in front of the paddle (the 1/30 slope's first step), it saturates after
# ~35 s (level -3 / -4 mm until then, -13 mm by the end) and then takes the absorber's forward room (clipped in
# 21 584 steps): q_crest 1.56e-3 (2.3e-3 over the first 35 s).  A long irregular record needs the drained water
# returned through a seaward inflow.
# Return pump (2026-12-23 late, the case's setting since; README "Return pump"): the water the two outflows remove
# comes back up through a 0.4 m opening in the bed at x = 0.4 ... 0.8 m (beyond the paddle's 0.3 m of flat bed),
# with a time constant of 5 s (~3 Tp).  Seed 1, `flume-nest run` + the report above: mean gauge level at the wall
# over the same four windows -3.2 / -4.9 / -2.3 / -0.5 mm (against -4.4 ... -23.2 mm without); 512 particles left
# over the weir, 460 came back (at most 0.026 m3/m in the line, 6.7 mm of level); q_crest 2.87e-3 m3/s/m (95 %
# 2.11e-3 ... 3.50e-3, 43 of 49 waves) = 0.78 of EurOtop 2018 (3.7e-3, inside its 90 % band 1.25e-3 ... 6.2e-3)
# and 1.06 of Goda 2009 (2.71e-3), against 2.06e-3 (0.56 / 0.76) with the level sinking; q_apron_end 2.72e-3.
# 604 s of near field (80 000 steps, 2 100 fluid particles).  The four seeds with the pump (`flume-nest sweep
# cases/goda_vertical_wall_irregular.yaml --out DIR --vary far_field.wavemaker.seed=1,2,3,4 --workers 1`, 14-16 min
# each on one thread, then `flume-nest report DIR --freeboard 0.025 --skip 4.8`): q_crest per seed 2.87e-3 /
# 2.76e-3 / 2.95e-3 / 2.85e-3 (0.64-0.78 of its EurOtop, 0.97-1.10 of its Goda), the mean level at the wall within
# -9.4 ... -0.3 mm in every quarter; pooled over 185 waves (157 overtopping) 2.86e-3 m3/s/m (95 % 2.51e-3 ...
# 3.23e-3) = 0.72 of EurOtop 2018 (3.95e-3 at the pooled toe Hm0 0.110 m, T_m-1,0 1.61 s; inside its 90 % band
# 1.33e-3 ... 6.60e-3) and 1.04 of Goda 2009 (2.74e-3), against 2.05e-3 (0.52 / 0.75) without it; q_apron_end
# 2.79e-3.  Wall force: per-wave peaks' wave part 0.62 of Goda 2000, the largest 2.7 (an impact).
# Run time: 15-22 min end to end on 2 cores (2 numba threads) for the 80 s (22 min on 2026-12-19; 8.5 min on the
# idle box of 2026-12-23).
#   flume-nest report DIR --freeboard 0.025 --skip 4.8
#
name: goda_vertical_wall_irregular
description: Irregular (JONSWAP) variant of goda_vertical_wall, Hm0 = H0 x Ks = 0.1065 m at 0.5 m depth (H0 = 11.6 cm), Tp = 1.6 s, ~50 waves
far_field:
  duration_s: 106.0   # the stroke window's end + the drift filter's T_d (coupling.pipeline.drift_period; 96.0 s before 2026-12-25)
  x_min_m: 0.0
  x_max_m: 20.5
  dx_m: 0.025
  cfl: 0.4
  equations: nwogu
  bathymetry: [[0.0, 0.5], [8.0, 0.5], [18.5, 0.15], [20.5, 0.15]]
  wavemaker: {type: jonswap, x_m: 5.0, hs_m: 0.1065, tp_s: 1.6, gamma: 3.3, f_max_hz: 1.2, seed: 1, ramp_s: 4.8}
  sponges:
    left: {width_m: 3.0}
    right: {width_m: 2.0}
  breaking: {type: kennedy}
  gauges:
    - {name: offshore, x_m: 7.0}
    - {name: paddle, x_m: 14.6}
    - {name: toe, x_m: 18.5}
  sections:
    - {name: paddle, x_m: 14.6}
nest:
  section: paddle
  wavemaker: flexible
  t_start_s: 13.0
  ramp_s: 1.6
  absorption: true
near_field:
  duration_s: 80.0
  particle_spacing_m: 0.02
  domain: {x_min_m: -0.45, x_max_m: 4.5, z_min_m: 0.0, z_max_m: 1.5}
  fluid_regions:
    - polygon_m: [[0.0, 0.0], [3.9, 0.13], [3.9, 0.28], [0.0, 0.28]]
  walls:
    - polygon_m: [[-0.55, -0.2], [3.9, -0.2], [3.9, 0.13], [0.0, 0.0], [-0.55, 0.0]]
    - box_m: [3.9, 4.3, -0.2, 0.305]
  wavemaker:
    region: {box_m: [-0.08, 0.0, 0.0, 0.6]}
    still_water_level_m: 0.28
    max_back_m: 0.35
    max_forward_m: 0.35
  inflows:   # return pump: the water the outflows removed comes back up through the bed, beyond the paddle's reach
    - {name: return_line, region: {box_m: [0.4, 0.8, -0.2, 0.02]}, direction: "+z",
       return_from: [behind_apron, above_domain], return_time_s: 5.0}
  outflows:
    - name: behind_apron
      region: {box_m: [4.3, 4.8, -0.3, 1.6]}
    - name: above_domain
      region: {box_m: [-0.5, 4.8, 1.5, 3.0]}
  probes:
    - {kind: overtopping, name: q_crest, x_m: 3.9, crest_z_m: 0.29}
    - {kind: overtopping, name: q_apron_end, x_m: 4.3, crest_z_m: 0.29}
    - {kind: wall_force, name: F_wall, x_m: 3.9, z_min_m: 0.12, z_max_m: 0.305}   # N/m on the seawall face
    - {kind: paddle, name: X_paddle}   # the paddle at the still-water level, corrections included
    - {kind: gauge, name: g_paddle, x_m: 0.4, still_water_level_m: 0.28}   # beyond the paddle's 0.35 m of room
    - {kind: gauge, name: g_1L, x_m: 1.9, still_water_level_m: 0.28}
    - {kind: gauge, name: g_half_L, x_m: 2.95, still_water_level_m: 0.28}
    - {kind: gauge, name: g_wall, x_m: 3.85, still_water_level_m: 0.28}
    - {kind: count, name: n_fluid}
  probe_interval_s: 0.01
  snapshot_interval_s: 1.0
output: {}
