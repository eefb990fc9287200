# Dam break onto a wall, Buchner (2002) / Zhou, De Kat & Buchner (1999) MARIN experiment in 2D (as in Colagrossi &
# Landrini 2003, Marrone et al. 2011): a water column H = 0.6 m high and 2H = 1.2 m long at the left wall of a
# tank 5.366 H = 3.22 m long, released at t = 0; the surge hits the right wall at t ~ 0.6 s and runs up it.
# Closed tank 2.4 m (4H) tall.  The run-up jet itself stays below ~1.1 m; the lid is there because single spray
# particles kicked by MPS pressure spikes at the impact (tens of m/s, a solver defect reported in issue 2) otherwise
# fly out of an open top and stop the run as an escape; the lid keeps them in the domain, walls are still checked.
# Reference: pressure sensor P1 on the right wall centred at y = 0.160 m above the floor, p / (rho g H) against
#   t sqrt(g/H) (tests/data/buchner_2002_dambreak_2d, experiment; impact at t sqrt(g/H) ~ 2.47, first peak
#   ~ 0.69 at 2.77).  Checked by tests/validation/test_mps_dam_break_wall.py.
# Probe F_right: horizontal force per unit width on the impacted face (N/m; mean 0.43 rho g H^2 / 2 over
#   t sqrt(g/H) in [3, 6] on 2026-12-22, read with the gradient caveat of README "Known limits").
# Resolution: coarse, d0 = H/20 = 0.03 m (800 fluid particles) so that the test runs through the impact to 1.5 s.
# Expected run time: about 15 s on one free core for 1.5 s (~1 500 steps); much more while numba threads share
#   the cores with other jobs.
name: dam_break_wall
description: Buchner (2002) dam break onto a vertical wall, H = 0.6 m, column 2H long, tank 3.22 m, sensor P1
near_field:
  duration_s: 1.5
  particle_spacing_m: 0.03
  domain: {x_min_m: 0.0, x_max_m: 3.22, z_min_m: 0.0, z_max_m: 2.4}
  fluid_regions:
    - box_m: [0.0, 1.2, 0.0, 0.6]
  walls:
    - box_m: [-0.2, 0.0, -0.2, 2.4]     # left wall (behind the column)
    - box_m: [3.22, 3.42, -0.2, 2.4]    # right wall (impacted, carries P1)
    - box_m: [-0.2, 3.42, -0.2, 0.0]    # floor
    - box_m: [-0.2, 3.42, 2.4, 2.6]     # lid (see header)
  probes:
    - {kind: pressure, name: p1, x_m: 3.22, z_m: 0.16}
    - {kind: wall_force, name: F_right, x_m: 3.22, z_min_m: 0.0, z_max_m: 2.4}   # N/m on the impacted face
    - {kind: front, name: front_x, origin_x_m: 0.0}
    - {kind: count, name: n_fluid}
  probe_interval_s: 0.002
  snapshot_interval_s: 0.05
