"""Sloshing in a swaying tank (cases/sloshing_faltinsen.yaml; DESIGN.md "Cases": sloshing, free-surface dynamics and
frequency): Faltinsen, Rognebakke, Lukovsky & Timokha (2000, JFM 407, Fig. 7), tank 1.73 m long, water 0.6 m deep,
swayed as X(t) = 0.032 cos(2 pi t / 1.3 s) from rest (``near_field.tank_motion``; the near field runs in the tank's
frame), surface elevation 0.05 m from the left wall over 10 s against the record digitised by PySPH
(tests/data/sloshing, PROVENANCE.txt).  The forcing period is 0.78 of the first mode's (1.668 s), so the record
beats; the largest crests reach 0.14 m (0.23 h).

Two references:

* the record, judged on its phase (frequency content: the correlation of the two series at zero lag, and the lag
  that maximises it) and on its height (the ratio of standard deviations);
* at a quarter of the sway amplitude (8 mm, crests ~0.04 m), the linear modal solution of the same forced tank
  (``linear_elevation``: potential flow in the tank's frame, odd modes k_n = n pi / L forced by -X'' x, from rest;
  no fitting), judged the same way.  It checks the forcing term itself and the free-surface dynamics in the regime
  where the theory is exact.

Targets (ours, set for this case; the issue has none): correlation at zero lag >= 0.95 and |best lag| <= 0.05 s (4 %
of the forcing period); height: standard deviation within 15 % of the
record's; linear regime: correlation >= 0.95, standard deviation within 10 % of the theory's.

Measured (2026-12-24, ``python -m pytest -s -m long tests/validation/test_mps_sloshing.py`` and the default run;
surface gauge, dt_max 1 ms):

    d0 [m]  sway   against            r(0)   best lag   std ratio   crests / record (five > 0.05 m)
    0.02    32 mm  record             0.968  +0.015 s   1.22        0.88 1.27 1.12 1.09 1.06
    0.01    32 mm  record             0.968  -0.010 s   1.37        1.19 1.48 1.40 1.33 1.47
    --      32 mm  linear theory      0.961  -0.015 s   1.26        1.08 1.11 1.15 1.02 0.99   (the theory itself)
    0.01     8 mm  linear theory      0.983  -0.025 s   1.04        (NRMS 0.19; 0.12 over the first 5 s)
    0.02     8 mm  linear theory      0.963  +0.010 s   0.88        (NRMS 0.84: amplitude 2 d0, the gauge settles 1 d0 low)

So the near field has the record's phase at both resolutions (better than linear theory, whose crests lead the
record's first one by 0.1 s: the record's start is ~0.1 s late against any start from rest, probably the rig's), and
follows linear theory at small amplitude; but at the record's amplitude its elevation is 1.22-1.37 x the record's in
standard deviation and its crests 1.2-1.5 x -- the height target is missed (strict xfail below).  Linear theory
itself is 1.26 x the record in standard deviation (its troughs are as deep as its crests are high, -0.15 m against
the record's -0.09 m); the near field's crests rise above the linear ones (0.21 against 0.16 m at t = 2.6 s) and its
troughs stay shallower (-0.12 m), which is what second order does to a standing wave (a rough estimate, k A^2 / 4
(3 coth^3 kh - coth kh) ~ 0.05 m at A = 0.15 m, kh = 1.09: crests 0.21, troughs -0.10).  The record's crests stay at
the linear height (0.14 m).  Why the record is lower than both is not known here: the digitised figure's scale, or
damping and a softer start in the rig, are candidates; nothing in the near field was tuned to it.

dt: at dt_max 2 ms (d0 = 0.02 m) the run is worse (r(0) 0.939; the surface gauge's mean sits 2.6 cm below the column
gauge's: the water near the wall packs closer, the mixed source's density term acting per step), so the case keeps
the default 1 ms.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from coupling.scene import load_scene
from mps.kernels.kinds import FLUID
from mps.model import MPSModel

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "sloshing_faltinsen.yaml"
RECORD = ROOT / "tests" / "data" / "sloshing" / "pysph_faltinsen2000_h0.6_T1.3_elevation.csv"
GAUGE = "eta_left"
CORRELATION_MIN, LAG_MAX_S = 0.95, 0.05
HEIGHT_TOLERANCE = 0.15      # std ratio against the record
LINEAR_TOLERANCE = 0.10      # std ratio against linear theory, at a quarter of the sway
MEASURED_STD_RATIO = {0.02: 1.22, 0.01: 1.37}


def linear_elevation(t, x, length, depth, amplitude, period, g=9.81, n_modes=200):
    """Linear free-surface elevation at x (from the left wall) of a tank swayed as X = a cos(sigma t) from rest.

    In the tank's frame the potential phi feels the body force -X'' x (x from the tank's centre); with
    eta = sum_n eta_n(t) cos(k_n x), k_n = n pi / L, the free-surface conditions give per mode
        eta_n'' + w_n^2 eta_n = -k_n tanh(k_n h) c_n X''(t),   w_n^2 = g k_n tanh(k_n h),
    c_n = -4 L / (n pi)^2 for odd n (0 for even n) the cosine coefficients of x - L/2; from rest, with
    X'' = -a sigma^2 cos(sigma t),
        eta_n = F_n (cos(sigma t) - cos(w_n t)) / (w_n^2 - sigma^2),   F_n = k_n tanh(k_n h) c_n a sigma^2."""
    n = np.arange(1, 2 * n_modes, 2, dtype=float)
    k = n * np.pi / length
    kt = k * np.tanh(k * depth)
    w = np.sqrt(g * kt)
    s = 2.0 * np.pi / period
    F = kt * (-4.0 * length / (n * np.pi) ** 2) * amplitude * s**2
    t = np.asarray(t, float)[:, None]
    return ((F / (w**2 - s**2)) * (np.cos(s * t) - np.cos(w * t)) * np.cos(k * x)).sum(axis=1)


def compare(t_ref, e_ref, t_sim, e_sim):
    """(correlation at zero lag, the lag [s] in -0.3 ... 0.3 s that maximises it, std ratio sim / reference) with
    the simulation interpolated to the reference's times (sim(t + lag) against ref(t))."""
    lags = np.arange(-0.3, 0.3 + 1e-9, 0.005)
    r = np.array([np.corrcoef(np.interp(t_ref + L, t_sim, e_sim), e_ref)[0, 1] for L in lags])
    e = np.interp(t_ref, t_sim, e_sim)
    return float(r[np.argmin(np.abs(lags))]), float(lags[np.argmax(r)]), float(e.std() / e_ref.std())


def _run(d0: float, amplitude: float | None = None):
    scene, _ = load_scene(CASE)
    nf = scene.near_field
    motion = nf.tank_motion if amplitude is None else nf.tank_motion.model_copy(update={"amplitude_m": amplitude})
    nf = nf.model_copy(update={"particle_spacing_m": d0, "tank_motion": motion})
    m = MPSModel(nf)
    n0 = int(np.count_nonzero(m.particles.kind == FLUID))
    while m.t < m.t_end - 1e-9:
        m.step()
    return nf, m, n0


def _record():
    a = np.loadtxt(RECORD, delimiter=",", skiprows=1)
    return a[:, 0], a[:, 1]


_RUNS: dict = {}


def _cached(d0, amplitude=None):
    key = (d0, amplitude)
    if key not in _RUNS:
        _RUNS[key] = _run(d0, amplitude)
    return _RUNS[key]


def _against_record(d0):
    nf, m, n0 = _cached(d0)
    ds = m.probes_dataset()
    t_ref, e_ref = _record()
    r0, lag, ratio = compare(t_ref, e_ref, ds.time.values, ds[GAUGE].values)
    print(f"\nsloshing d0 = {d0} m against the record: r(0) {r0:.3f}, best lag {lag:+.3f} s, std ratio {ratio:.3f} "
          f"({m.step_count} steps)")
    return nf, m, n0, r0, lag, ratio


_CI = pytest.param(0.02, id="d0_0.02")
_LONG = pytest.param(0.01, id="d0_0.01", marks=pytest.mark.long)


@pytest.mark.parametrize("d0", [_CI, _LONG])
def test_runs_clean_and_keeps_its_water(d0):
    nf, m, n0, *_ = _against_record(d0)
    P = m.particles
    f = P.kind == FLUID
    assert int(np.count_nonzero(f)) == n0
    assert np.all(np.isfinite(P.x)) and np.all(np.isfinite(P.vx))
    # no fluid particle reaches the first row of wall particles (their centres d0/2 behind the faces)
    half = 0.5 * nf.particle_spacing_m
    assert P.x[f].min() > -half and P.x[f].max() < nf.domain.x_max_m + half and P.z[f].min() > -half


@pytest.mark.parametrize("d0", [_CI, _LONG])
def test_sloshing_has_the_records_phase(d0):
    *_, r0, lag, _ = _against_record(d0)
    assert r0 >= CORRELATION_MIN
    assert abs(lag) <= LAG_MAX_S


@pytest.mark.parametrize("d0", [
    pytest.param(0.02, id="d0_0.02", marks=pytest.mark.xfail(
        strict=True, reason=f"missed: std ratio {MEASURED_STD_RATIO[0.02]} against the record (target 1 +- 0.15)")),
    pytest.param(0.01, id="d0_0.01", marks=[pytest.mark.long, pytest.mark.xfail(
        strict=True, reason=f"missed: std ratio {MEASURED_STD_RATIO[0.01]} against the record (target 1 +- 0.15)")])])
def test_sloshing_has_the_records_height(d0):
    *_, ratio = _against_record(d0)
    assert abs(ratio - 1.0) <= HEIGHT_TOLERANCE


@pytest.mark.long
def test_small_sway_follows_linear_theory():
    nf, m, n0 = _cached(0.01, 0.008)
    tm = nf.tank_motion
    ds = m.probes_dataset()
    x_gauge = next(p.x_m for p in nf.probes if p.name == GAUGE) - nf.domain.x_min_m
    t = ds.time.values
    theory = linear_elevation(t, x_gauge, nf.domain.x_max_m - nf.domain.x_min_m, 0.6, tm.amplitude_m, tm.period_s)
    r0, lag, ratio = compare(t, theory, t, ds[GAUGE].values)
    print(f"\nsloshing d0 = 0.01 m, sway 8 mm, against linear theory: r(0) {r0:.3f}, best lag {lag:+.3f} s, "
          f"std ratio {ratio:.3f}")
    assert r0 >= CORRELATION_MIN and abs(lag) <= LAG_MAX_S
    assert abs(ratio - 1.0) <= LINEAR_TOLERANCE


def test_linear_theory_is_the_forced_oscillator():
    """The modal sum against a direct integration of its first mode's equation (the forcing's sign and size)."""
    from scipy.integrate import solve_ivp

    L, h, a, T, g = 1.73, 0.6, 0.032, 1.3, 9.81
    k = np.pi / L
    kt = k * np.tanh(k * h)
    s = 2 * np.pi / T
    c1 = -4 * L / np.pi**2
    sol = solve_ivp(lambda t, y: [y[1], -g * kt * y[0] + kt * c1 * a * s * s * np.cos(s * t)], (0, 3), [0.0, 0.0],
                    t_eval=np.linspace(0, 3, 61), rtol=1e-10, atol=1e-13)
    one_mode = linear_elevation(sol.t, 0.0, L, h, a, T, g, n_modes=1)
    assert np.allclose(one_mode, sol.y[0], atol=1e-8)
    # the water leaves the left wall first: the tank accelerates to -x at t = 0 (X'' = -a sigma^2)
    assert linear_elevation([0.2], 0.05, L, h, a, T)[0] < 0.0
