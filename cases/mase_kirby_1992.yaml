# Mase & Kirby (1992) run 2: irregular waves (spectral peak 1 Hz, Hm0 = 6.6 cm in 47 cm of water) shoaling and
# breaking on a 1:20 plane beach, twelve wave gauges from h = 47 cm to 2.5 cm (tests/data/mase_kirby_1992,
# PROVENANCE.txt there; FUNWAVE-TVD's benchmark car_mase_kirby).  The far field alone: what carries an irregular sea
# over a foreshore to a structure's toe (as in cases/harbour.yaml, whose far field breaks on a 1/40 foreshore).
# Frame as FUNWAVE-TVD's: flat bed h = 0.47 m, the 1:20 slope from x = 10 m, still-water shoreline at x = 19.4 m;
# the gauges at their depths (x = 10 + (0.47 - h)/0.05; the 47 cm gauge at x = 9.96 m).
# Wavemaker: the 47 cm gauge's record itself (cases/mase_kirby_1992/eta_h47cm.csv, 750 s at 20 Hz), its Fourier
# components 0.2 ... 2.0 Hz (98 % of the variance; kh = 0.6 ... 7.6 at 47 cm, so the top of the band lies past
# Nwogu's kh <= 3, with a warning) through the Wei-Kirby-Sun source at x = 5 m, each component's phase advanced
# by the model's k times the 4.96 m to the gauge (record_x_m), so the model's 47 cm gauge reproduces the record
# wave by wave; the record holds the beach's reflection too, which is generated as incident (as in FUNWAVE-TVD's
# set-up, whose source sits at the gauge).  The record repeats
# after 750 s; the first 40 s are the ramp and the travel to the gauges.
# Breaking: Kennedy et al. (2000) eddy viscosity (the harbour's choice); `breaking: {type: tonelli_petti}` is the
# alternative.  Scores (tests/validation/test_bous_mase_kirby.py): Hm0 = 4 sqrt(m0), skewness and asymmetry per
# gauge over the same window of the lab record (aligned by cross-correlation).
# Run time: ~2 min on one core (39 000 steps of 1 310 cells).
name: mase_kirby_1992
description: Mase & Kirby (1992) run 2, irregular waves (fp = 1 Hz, Hm0 = 6.6 cm) breaking on a 1:20 beach, Nwogu equations, Kennedy breaking
far_field:
  duration_s: 790.0
  x_min_m: -2.0
  x_max_m: 20.2
  dx_m: 0.02
  cfl: 0.4
  equations: nwogu
  bathymetry: [[-2.0, 0.47], [10.0, 0.47], [20.2, -0.04]]
  wavemaker: {type: time_series, x_m: 5.0, record_x_m: 9.96, eta_file: mase_kirby_1992/eta_h47cm.csv, f_min_hz: 0.2, f_max_hz: 2.0, ramp_s: 10.0}
  sponges:
    left: {width_m: 4.0}
  breaking: {type: kennedy}
  wet_dry: {min_depth_m: 0.001}
  gauges:
    - {name: h470, x_m: 9.96}
    - {name: h350, x_m: 12.4}
    - {name: h300, x_m: 13.4}
    - {name: h250, x_m: 14.4}
    - {name: h200, x_m: 15.4}
    - {name: h175, x_m: 15.9}
    - {name: h150, x_m: 16.4}
    - {name: h125, x_m: 16.9}
    - {name: h100, x_m: 17.4}
    - {name: h075, x_m: 17.9}
    - {name: h050, x_m: 18.4}
    - {name: h025, x_m: 18.9}
  gauge_interval_s: 0.05
  output_interval_s: 10.0
output: {}
