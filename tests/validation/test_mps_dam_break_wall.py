"""Dam break onto a wall (cases/dam_break_wall.yaml, Buchner 2002 geometry, coarse d0 = H/20), run to 1.5 s.

Asserted (issue 2, "Must show"): the run goes through the impact to t = 1.5 s with no NaN (``Diverged`` would be
raised), no escaped particle, the fluid count unchanged, and dt never below 1e-5 s (``m.last_dt``); plus one loose
physical sanity bound: the mean P1 pressure over t sqrt(g/H) in [3, 6] (after the impact, water piled against
the wall above the sensor) lies between 0.2 rho g H (water reached and stayed over the sensor) and 2 rho g H
(the stagnation pressure rho U^2 / 2 of the fastest surge, U = 2 sqrt(g H), Ritter).  The experiment's time mean
there is 0.563 (the "0.63" / "0.628" of the older notes below is the plain mean of its digitised points, which
crowd at the peaks; the test prints the time mean since 2026-12-22).

Reported only (``pytest -s``): the P1 peak, raw and smoothed over a window of 0.1 in t sqrt(g/H) (a crude stand-in
for a transducer's finite response), its time, the impact time (first p > 0.05 rho g H), against Buchner's
experiment (impact 2.47, first peak 0.69 at 2.77, second peak 0.88 at 5.83, mean 0.63 over [3, 6]).  MPS
pressures at this resolution are spiky.  Measured (closed tank, working tree of 18:25 UTC): impact 2.515, first
impact raw peak 1.48 at 2.66 (smoothed 0.43), overall raw peak 4.36 at 5.93 (smoothed 2.15, the jet falling
back), mean 0.48 over [3, 6]; min dt 1.27e-4 s; max fluid speed 47 m/s (unphysical: the
flow's own speeds are < 2 sqrt(g H) = 4.9 m/s plus the run-up jet).  In exploratory runs of the same geometry
d0 = 0.025 m (closed top) stopped with a particle through the right wall at t = 1.40 s, d0 = 0.02 m and
d0 = 0.03 m (open top) with spray particles out of the top at 0.79 s and 1.47 s; with a lid, single particles
reached 38-87 m/s (reported to the lead).
Corrected-gradient default (2026-12-16: repulsion s = 2 outside the corrective matrix, eigenvalue floor 0.5):
1 806 steps, min dt 2.40e-5 s, max fluid speed 250 m/s (one spray particle at t = 1.49 s) -- worse than the
47 m/s above.  Same run with s = 1: 1 922 steps, 34.6 m/s, min dt 1.7e-4 s; s = 1.5: 53.8 m/s; s = 0: a particle
through the right wall at 0.42 s; floor 0.75: through the wall at 1.47 s (388 m/s); floor 1.0 (C_i <= D I):
7.3 m/s, clean, but it gives up most of the standing-wave gain (0.75 per period); antisymmetric 10.0 m/s, eq 13
7.7 m/s.  s = 2 / floor 0.5 stays the default because it is the only setting measured that runs
cases/dam_break.yaml and cases/harbour.yaml through (mps/README.md "How the defaults were chosen").
After 748dffa (same day: faster neighbour search, AMG threshold, the wall contact guard of
mps/kernels/wall_guard.py): 1 505 steps, min dt 6.6e-4 s, max fluid speed 9.09 m/s, fluid 800/800; P1 impact
at t sqrt(g/H) = 2.499, first-impact raw peak 1.038 at 2.750 (smoothed 0.411), mean over [3, 6] 0.380.  The
guard made no contact in this run (the same run without it is identical): the 250 m/s particle is gone with the
new round-off, i.e. it was one realisation of a rare event, not fixed.
With particle shifting and the repulsion at s = 1 (the defaults since 2026-12-18): 1 501 steps, dt never below
dt_max (min dt 1.0e-3 s), max fluid speed 5.60 m/s, fluid 800/800; P1 first-impact raw peak 0.963 at 2.653
(smoothed 0.349), overall raw peak 1.328 at 6.017 (smoothed 0.904; experiment 0.877 at 5.833), mean over [3, 6]
0.351 (experiment 0.628).  ``benchmarks/mps_standing_wave_study.py --dam-break-wall`` with shifting gave 5.11 m/s
at s = 2 and 5.60 m/s at s = 1 (one run each), against 9-61 m/s without: presumably shifting keeps apart the
close pairs that used to fling single particles (not isolated further).
With the pressure stage at r_k (numerics.pressure_stage_theta = 0, the default since 2026-12-18 evening): 1 501
steps, min dt 1.0e-3 s, max fluid speed 4.83 m/s, fluid 800/800; P1 first-impact raw peak 0.734 at 3.979 (smoothed
0.371 at 3.882), overall raw peak 1.290 at 5.871 (smoothed 0.638), mean over [3, 6] 0.364 (experiment 0.628).
Without the clamp of negative pressures (the default since 2026-12-19): 1 502 steps, min dt 9.6e-4 s, max fluid
speed 6.28 m/s, fluid 800/800; P1 first-impact raw peak 1.341 at 3.789 (smoothed 0.404 at 3.764), mean over
[3, 6] 0.342.  At Courant 0.4 (the default since 2026-12-21 night; the particle-speed bound binds in one step at 0.2, never
at 0.4): 1 501 steps, min dt 1.0e-3 s, max fluid speed 6.28 m/s, fluid 800/800; P1 first-impact raw peak 0.784 at
3.405 (smoothed 0.416 at 2.871), mean over [3, 6] 0.338 (0.346 at 0.2 on the same code); the same at 0.38 and 0.42.
Finer (2026-12-18 late, ``benchmarks/mps_standing_wave_study.py --dam-break-wall --set particle_spacing_m=D``, one
thread): H/40 (3 200 particles) first stopped at t = 1.114 s as "escaped" with a particle at x = 3.2275 m still in
front of the right wall's first row (3.2325 m: 3.22 m is off the 0.015 m lattice), a false stop of the old fixed
d0/2 bound, fixed by mps/model.py ``escape_bounds``; since: through, 1 851 steps, min dt 5.1e-4 s, max 5.83 m/s, P1
mean [3, 6] 0.350.  H/60 (7 200): through, 2 887 steps, min dt 3.0e-4 s, max 6.77 m/s, P1 mean 0.381.  The mean does
not converge towards the experiment's 0.63: at H/20 the simulated P1 rises slowly from 0.19 (t sqrt(g/H) 2.5-3) to
0.47 (5.5-6) where the experiment holds 0.53-0.58 from the impact on (a probe radius of d0 instead of r_e gives
the same), i.e. less water piles against the wall early -- the same thin, fast surge tongue that puts the front of
tests/validation/test_mps_dam_break.py ~16 % ahead of Martin & Moyce (not isolated further).
References on the same sensor (computed once from the project's shared reference-data set buchner_2002_dambreak_2d;
tests/data holds only its P1 experiment; time-weighted mean over [3, 6], trapezoidal in t; the 0.63 above is the
plain mean of the digitised experimental points, which crowd at the peaks): the
experiment 0.563 (the PySPH and JAX-SPH copies of it, at 0.12 m, 0.568 / 0.562); weakly compressible delta-SPH
(Marrone et al. 2011) 0.544 / 0.541 / 0.549 at H/dx 40 / 80 / 320; incompressible delta-SPH (De Courcy et al. 2024,
their sensor at 160 mm) 0.376.  Ours (0.33-0.38 at H/20-H/60) sits with the incompressible solver and ~35 % below
the experiment and the weakly compressible one, whose level is already converged at H/40.  What it is
not (2026-12-22 evening, ``benchmarks/mps_standing_wave_study.py --dam-break-wall``, one thread, H/20; defaults
0.333 that day): mixed_gamma 0.05 / 0.1 (a faster re-compaction of aerated water) 0.333 / 0.336; collision null
0.342; wall_guard null 0.333 (identical run); spurious free-surface flags inside the pile (a /tmp script flagged a
particle with n < beta n0 free only if n < 0.8 n0 or its neighbourhood is lopsided, |(D/n0) sum_j r_ij w_ij /
r_ij^2| d0 > 0.10 / 0.15, in the spirit of Khayyer, Gotoh & Shao's 2009 symmetric-arrangement test; the perfect
half-lattice gives 0.43 on its top row, 0.07 on the second) 0.316 / 0.354.  A snapshot at t sqrt(g/H) = 3.5-4
shows the pile against the wall 0.7-0.9 m high but loose (strips one d0 wide hold 6-20 particles where a full one
holds 23-30, many at n 0.75-0.97 n0 and p = 0), rising at ~2 m/s: the water reaches the wall as a thin tongue
and climbs it as a sheet instead of piling up.
The gradient model moves P1 and the momentum balance (``--dam-break-wall`` prints both; balance = the impulse of
the pressure on the right wall's face, first column of wall particles, over t sqrt(g/H) in [2, 6], against the
fluid's momentum change plus the left face's impulse; the faces read by mps.probes.WallForce over the domain's
height, so the lid's row is not counted -- with it, as first measured, 0.790 / 0.852 / 0.906 and 0.903 for standard
at H/40): H/20 corrected (default) 0.333 / 0.793, standard 0.382 / 0.854, antisymmetric 0.431 / 0.907; H/40 0.325 /
0.892, 0.361 / 0.904, 0.406 / 0.971; antisymmetric on the fluid
particles with a wall neighbour and corrected elsewhere (a /tmp script) H/20 0.397.  So the default's wall pressure
carries 10-20 % less than the momentum it takes out of the flow (the corrected gradient is not momentum-conserving),
and even the momentum-conserving form leaves P1 ~25 % below the experiment.
Also measured (H/20, defaults otherwise): surface_beta 0.9 / 0.8 0.367 / 0.381; the weak-compressibility term
(``pressure.weak_compressibility``, c = 20 / 50 m/s) 0.324 / 0.361 (balance 0.778 / 0.803, lid row counted); P1
read from the wall's face column alone (a /tmp script) 0.350 / 0.315 / 0.372 over a sensor half-height of d0 /
1.5 d0 / r_e (0.478 / 0.432 / 0.458 antisymmetric): none closes the gap.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import trapezoid

from coupling.scene import load_scene
from mps.kernels.kinds import FLUID
from mps.model import MPSModel

HERE = Path(__file__).resolve().parent
CASE = HERE.parents[1] / "cases" / "dam_break_wall.yaml"
EXP = HERE.parent / "data" / "buchner_2002_dambreak_2d" / "trixiparticles_buchner2002_exp_pressure_sensor_P1.csv"
DT_FLOOR = 1e-5


def _impact_and_peak(tau, p, window=0.1):
    onset = float(tau[np.argmax(p > 0.05)]) if np.any(p > 0.05) else float("nan")
    k = int(np.argmax(p))
    dtau = np.median(np.diff(tau))
    w = max(1, int(round(window / dtau)))
    ps = np.convolve(p, np.ones(w) / w, mode="same")
    ks = int(np.argmax(ps))
    return onset, (float(p[k]), float(tau[k])), (float(ps[ks]), float(tau[ks]))


@pytest.fixture(scope="module")
def run():
    scene, _ = load_scene(CASE)
    nf = scene.near_field.model_copy(update={"snapshot_interval_s": None})
    m = MPSModel(nf)
    n0 = int(np.count_nonzero(m.particles.kind == FLUID))
    min_dt = np.inf
    vmax = 0.0
    while m.t < m.t_end:
        m.step()
        min_dt = min(min_dt, m.last_dt)
        f = m.particles.kind == FLUID
        vmax = max(vmax, float(np.sqrt(m.particles.vx[f] ** 2 + m.particles.vz[f] ** 2).max()))
    H = nf.fluid_regions[0].box_m[3]
    ds = m.probes_dataset()
    tau = ds.time.values * np.sqrt(nf.fluid.gravity_m_s2 / H)
    p = ds.p1.values / (nf.fluid.density_kg_m3 * nf.fluid.gravity_m_s2 * H)
    return nf, m, n0, min_dt, vmax, tau, p


def test_runs_through_impact_to_1p5_s(run):
    nf, m, n0, min_dt, vmax, tau, p = run
    P = m.particles
    f = P.kind == FLUID
    d = nf.domain
    print(f"\ndam break onto wall, d0 = {m.d0} m: {m.step_count} steps to t = {m.t:.3f} s, min dt = {min_dt:.3e} s, "
          f"max fluid speed {vmax:.2f} m/s, fluid {np.count_nonzero(f)}/{n0}")
    assert m.t >= 1.5
    assert min_dt >= DT_FLOOR
    assert np.count_nonzero(f) == n0
    for a in (P.x, P.z, P.vx, P.vz, P.p):
        assert np.all(np.isfinite(a))
    tol = 0.5 * m.d0
    assert P.x[f].min() >= d.x_min_m - tol and P.x[f].max() <= d.x_max_m + tol
    assert P.z[f].min() >= d.z_min_m - tol and P.z[f].max() <= d.z_max_m + tol
    assert np.all(m.probes_dataset().n_fluid.values == n0)


def test_p1_against_buchner(run):
    nf, m, n0, min_dt, vmax, tau, p = run
    exp = np.loadtxt(EXP, delimiter=",", skiprows=1)
    on_s, (pk_s, tk_s), (pks_s, tks_s) = _impact_and_peak(tau, p)
    on_e, (pk_e, tk_e), _ = _impact_and_peak(exp[:, 0], exp[:, 1], window=1e-9)
    first = exp[exp[:, 0] < 4.0]
    k1 = int(np.argmax(first[:, 1]))
    win = (tau >= 3.0) & (tau <= 6.0)
    ewin = (exp[:, 0] >= 3.0) & (exp[:, 0] <= 6.0)
    # the MPS series is sampled evenly, the digitised experiment is not (its points crowd at the peaks): both as
    # time means, the experiment's by the trapezoidal rule (0.563; the plain mean of its points is 0.628)
    te, pe = exp[ewin, 0], exp[ewin, 1]
    mean_s, mean_e = float(p[win].mean()), float(trapezoid(pe, te) / (te[-1] - te[0]))
    _, (pk1, tk1), (pk1s, tk1s) = _impact_and_peak(tau[tau < 4.0], p[tau < 4.0])
    print(f"\nP1 p/(rho g H) vs t sqrt(g/H): MPS impact {on_s:.3f}, raw peak {pk_s:.3f} at {tk_s:.3f}, smoothed "
          f"(0.1) peak {pks_s:.3f} at {tks_s:.3f}; first impact (< 4): raw {pk1:.3f} at {tk1:.3f}, "
          f"smoothed {pk1s:.3f} at {tk1s:.3f}; mean over [3, 6] {mean_s:.3f}")
    print(f"Buchner experiment: impact {on_e:.3f}, first-impact peak {first[k1, 1]:.3f} at {first[k1, 0]:.3f}, "
          f"overall peak {pk_e:.3f} at {tk_e:.3f}, mean over [3, 6] {mean_e:.3f}")
    H = nf.fluid_regions[0].box_m[3]
    f_right = m.probes_dataset().F_right.values / (nf.fluid.density_kg_m3 * nf.fluid.gravity_m_s2 * H * H / 2)
    print(f"right-wall force F / (rho g H^2 / 2) (wall_force probe F_right): mean over [3, 6] {f_right[win].mean():.3f}, "
          f"peak {f_right.max():.3f} at {tau[int(np.argmax(f_right))]:.3f}")
    assert tau[-1] >= 6.0 and win.sum() > 100
    assert 0.2 <= mean_s <= 2.0


def _p1_means(run):
    """The P1 time means over t sqrt(g/H) in [3, 6]: (simulated, experiment's by the trapezoidal rule)."""
    nf, m, n0, min_dt, vmax, tau, p = run
    exp = np.loadtxt(EXP, delimiter=",", skiprows=1)
    ewin = (exp[:, 0] >= 3.0) & (exp[:, 0] <= 6.0)
    te, pe = exp[ewin, 0], exp[ewin, 1]
    return float(p[(tau >= 3.0) & (tau <= 6.0)].mean()), float(trapezoid(pe, te) / (te[-1] - te[0]))


#: P1's mean over [3, 6] at the defaults (Courant 0.4; module docstring), and a guard around it that holds every
#: setting and resolution measured since 2026-12-18 (0.333-0.381): the 0.2 ... 2 sanity bound above let anything from
#: 0.36x to 3.6x the experiment through (a test audit, 2026-12-25).  Since the pressure probe reads the fluid's
#: field by a linear fit (2026-12-25, mps/probes.Pressure) the same run reads 0.330 (one thread, -n 0)
P1_MEAN_MEASURED = 0.338
P1_GUARD = 0.08
#: the experiment's mean is matched within this share (not an issue target: the issue asks for the comparison to be
#: reported; recorded as missed, ~40 % low)
P1_TARGET = 0.20


def test_p1_mean_holds_its_measured_level(run):
    mean_s, _ = _p1_means(run)
    assert abs(mean_s - P1_MEAN_MEASURED) <= P1_GUARD


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="missed: P1's mean over t sqrt(g/H) in [3, 6] is 0.338 rho g H against the experiment's "
                          "0.563 (-40 %; at H/40 0.350, H/60 0.381: it does not converge towards it, module docstring)")
def test_p1_mean_matches_the_experiment(run):
    mean_s, mean_e = _p1_means(run)
    assert abs(mean_s / mean_e - 1.0) <= P1_TARGET
