"""Standing wave in a closed tank: how much a wave loses per period in the MPS near field.

Tank 1 m long, still water h = 0.3 m, first sloshing mode (k = pi / 1 m, kh = 0.94, linear period 1.319 s)
started from rest with the surface eta = a cos(kx), a = 3 cm, at the scheme's defaults, d0 = 0.02 m
(h/d0 = 15, the resolution of the coarse nest cases).  The mode's amplitude is measured without gauges (a gauge
on a 2 cm lattice resolves a 3 cm wave poorly): the fluid velocity projected on the mode's horizontal velocity
shape, A(t) = sum u_i phi_i / sum phi_i^2 with phi = sin(kx) cosh(kz), whose peaks (two per period) decay by the
amplitude ratio per period.  Physical damping (nu = 1e-6 m^2/s, boundary layers included) is below 0.1 % per
period, so everything measured is numerical.

Since 2026-12-12 the default gradient is the corrected one (mps/README.md "How the defaults were chosen"): 0.937 per period and
a period 2.0 % short in this test (2 periods, 2 638 steps) in its first form; 0.884 and 2.4 % short since
2026-12-16 (repulsion outside the corrective matrix, eigenvalue floor: the form that runs the harbour and
dam-break cases through; the 3-period study run of benchmarks/mps_standing_wave_study.py gives 0.953 with it --
this 2-period ratio scatters by +-0.05 between neighbouring settings).  Since 2026-12-18 particle shifting
(mps/kernels/shifting.py) is on and the repulsion weight is s = 1: 0.952 per period and a period 1.8 % short in
this test (2 638 steps); the study's 6-period runs give 0.960-0.985 (dt_max 0.95-1.05 ms) against 0.789-0.883
without shifting, and the particle jitter stays at 11-18 % of the kinetic energy instead of growing to 65-88 %.
Both targets are met, narrowly at 2 periods, so the target tests are plain tests now.  The rest of this
paragraph is the antisymmetric era.

Our target (not from an issue): at most 5 % amplitude loss per period at h/d0 = 15.  Before shifting NOT MET --
measured with
``python -m pytest -s tests/validation/test_mps_standing_wave.py`` (2 periods): see MEASURED.  Both gradient
models damp: in 3-period runs (tools of this test, d0 = 0.02 m) the antisymmetric default kept 0.64 of the
amplitude per period, the standard gradient (seed eq 13) 0.72-0.77, the standard source with the antisymmetric
gradient 0.57; viscosity off, a smaller or larger dt, a tighter PPE tolerance changed it by <= 0.03.  This is the
near field's main accuracy limit for waves: the nest loses wave height over the flume
(tests/validation/test_coupling_nest_mps.py) and the overtopping rates of the coarse cases come out low.
The period comes out 7.3 % shorter than linear theory (1.223 s against 1.319 s; peaks of |A| half a period
apart), not investigated yet.  The target tests were xfail(strict=True) until they passed (2026-12-18);
a guard holds the measured damping level.

Wall force (2026-12-22): wall_force probes on both walls (mps/probes.WallForce, passive: the run is the same bit for
bit, checked against the test without them).  The first-harmonic amplitude of F_left - F_right is 0.975 of linear
theory 2 rho g eta_a tanh(kh) / k, eta_a = 23.5 mm the surface amplitude of the wave that is there (from the mode's
velocity amplitude); 0.968 / 0.987 at dt_max 1.05 / 0.95 ms (ratio per period 0.973 / 0.964).  Against the nominal
a = 3 cm it would read 0.765: the still cosine start on the 2 cm staircase makes a wave of ~0.8 a.  So the default
corrected gradient gets the wall load of a non-breaking wave right to ~3 %; its 10-20 % under-read is an impact
effect (tests/validation/test_mps_dam_break_wall.py).  This realisation's damping ratio is 0.962 per period (the PPE
tolerance 1e-5 of 2026-12-22 and earlier round-off changes: other realisations than the 0.983 of 12-19).
"""

from __future__ import annotations

import numpy as np
import pytest

from mps.kernels.kinds import FLUID
from mps.model import MPSModel
from mps.options import NearField

L_TANK, H, A, D0, G = 1.0, 0.3, 0.03, 0.02, 9.81
K = np.pi / L_TANK
OMEGA = np.sqrt(G * K * np.tanh(K * H))
T_LIN = 2 * np.pi / OMEGA
PERIODS = 2
TARGET = 0.95
MEASURED = 0.962  # amplitude ratio per period, this test (2 periods), 2026-12-22 (PPE tolerance 1e-5; 0.973 / 0.964 at
# dt_max 1.05 / 0.95 ms); 0.983 without the clamp of negative pressures (the
# default since 2026-12-19); 0.982 with it at r_k (theta = 0, 2026-12-18 evening); 0.952 at r* with shifting + corrected gradient s = 1 (2026-12-18);
# 0.884 without shifting (s = 2, 2026-12-16), 0.937 first corrected form, 0.636 antisymmetric
GUARD = 0.90  # the measured level less the spread of dt perturbations (+-0.05, benchmarks/mps_standing_wave_study.py)


def scene() -> NearField:
    xs = np.linspace(0.0, L_TANK, 101)
    poly = [[0.0, 0.0], [L_TANK, 0.0]] + [[float(x), float(H + A * np.cos(K * x))] for x in xs[::-1]]
    return NearField.model_validate({
        "duration_s": PERIODS * T_LIN, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": L_TANK, "z_min_m": 0.0, "z_max_m": 0.8},
        "fluid_regions": [{"polygon_m": poly}],
        "walls": [{"box_m": [-0.1, 0.0, -0.1, 0.8]}, {"box_m": [L_TANK, L_TANK + 0.1, -0.1, 0.8]},
                  {"box_m": [-0.1, L_TANK + 0.1, -0.1, 0.0]}],
        "probes": [{"kind": "count", "name": "n_fluid"},
                   {"kind": "wall_force", "name": "F_left", "x_m": 0.0, "z_min_m": 0.0, "z_max_m": 0.8,
                    "water_side": "+x"},
                   {"kind": "wall_force", "name": "F_right", "x_m": L_TANK, "z_min_m": 0.0, "z_max_m": 0.8,
                    "water_side": "-x"}],
    })


def mode_amplitude(P, k: float = K) -> float:
    """The first mode's velocity amplitude A = sum u_i phi_i / sum phi_i^2 over the fluid particles of P,
    phi = sin(kx) cosh(kz) (also benchmarks/mps_tank_modes.py, for tanks of other lengths)."""
    f = P.kind == FLUID
    phi = np.sin(k * P.x[f]) * np.cosh(k * P.z[f])
    return float(np.sum(P.vx[f] * phi) / np.sum(phi * phi))


@pytest.fixture(scope="module")
def mode():
    m = MPSModel(scene())
    t, amp, dF = [], [], []
    f_left, f_right = m.probes[1], m.probes[2]
    while m.t < m.t_end:
        m.step()
        t.append(m.t)
        amp.append(mode_amplitude(m.particles))
        dF.append(f_left.sample(m) - f_right.sample(m))
    t, amp, dF = np.array(t), np.array(amp), np.array(dF)
    # |A| peaks once per half period; windows centred on the linear peak times (T/4 + n T/2)
    peaks, t_peaks = [], []
    for n in range(2 * PERIODS):
        w = np.flatnonzero((t >= n * T_LIN / 2) & (t < (n + 1) * T_LIN / 2))
        j = w[np.abs(amp[w]).argmax()]
        peaks.append(abs(amp[j]))
        t_peaks.append(t[j])
    peaks = np.array(peaks)
    ratio = float(np.exp(2 * np.polyfit(np.arange(len(peaks)), np.log(peaks), 1)[0]))
    t_sim = float(2 * np.mean(np.diff(t_peaks)))  # peaks of |A| are half a period apart
    print(f"\nstanding wave h/d0 = {H / D0:.0f}, a = {A} m, {PERIODS} periods, {m.step_count} steps: peaks/first "
          f"{np.round(peaks / peaks[0], 3).tolist()}, amplitude ratio per period {ratio:.3f} (target >= {TARGET}), "
          f"period {t_sim:.4f} s vs linear {T_LIN:.4f} s")
    # the walls: F_left - F_right (the antisymmetric, first-order part of the wall forces) against linear theory,
    # 2 rho g eta_a tanh(kh) / k, eta_a the surface amplitude at the walls of the wave that is there: the mode's
    # velocity amplitude times sinh(kh) / w (linear kinematics at the mode's own w; the still cosine start on the
    # lattice's staircase makes a wave of ~0.8 a).  Both signals fitted by least squares to
    # exp(-sigma t) (c cos w t + d sin w t) + e with w = 2 pi / t_sim and sigma from the ratio per period, after
    # the first quarter period (the start rings the pressure)
    w_s, sigma = 2 * np.pi / t_sim, -np.log(ratio) / t_sim
    sel = t >= T_LIN / 4
    env = np.exp(-sigma * t[sel])
    basis = np.column_stack([env * np.cos(w_s * t[sel]), env * np.sin(w_s * t[sel]), np.ones(sel.sum())])

    def fit_amplitude(y):
        coef = np.linalg.lstsq(basis, y[sel], rcond=None)[0]
        return float(np.hypot(coef[0], coef[1])), float(np.std(y[sel] - basis @ coef))

    f_amp, f_res = fit_amplitude(dF)
    u_amp, _ = fit_amplitude(amp)
    eta_a = u_amp * np.sinh(K * H) / w_s
    f_theory = 2 * 1000.0 * G * eta_a * np.tanh(K * H) / K
    wall = f_amp / f_theory
    print(f"wall force F_left - F_right: first-harmonic amplitude {f_amp:.1f} N/m (fit residual rms {f_res:.1f}) / "
          f"linear theory {f_theory:.1f} N/m at the mode's surface amplitude {eta_a * 1e3:.1f} mm = {wall:.3f} "
          f"({f_amp / (2 * 1000.0 * G * A * np.tanh(K * H) / K):.3f} against the nominal a = {A} m)")
    return ratio, t_sim, m, wall


def test_first_mode_oscillates(mode):
    """Sanity (not accuracy): the signal is the first mode (period within 15 % of linear), nothing lost."""
    _, t_sim, m, _ = mode
    assert abs(t_sim / T_LIN - 1) < 0.15
    assert np.count_nonzero(m.particles.kind == FLUID) == m.n_fluid0


def test_period_target(mode):
    """Met since particle shifting: 1.8 % short (1.295 s vs 1.319 s); 2.4 % without, 2.0 % first corrected form,
    7.3 % antisymmetric gradient."""
    _, t_sim, _, _ = mode
    assert abs(t_sim / T_LIN - 1) < 0.02  # ka = 0.09: the nonlinear correction of the period is ~0.5 %


def test_damping_guard(mode):
    ratio, _, _, _ = mode
    assert ratio > GUARD  # regression guard at the measured level, not a target


def test_damping_target(mode):
    """Met since particle shifting: 0.952 per period (0.884 without, 0.937 first corrected form, 0.64
    antisymmetric gradient)."""
    ratio, _, _, _ = mode
    assert ratio >= TARGET


def test_wall_force_against_linear_theory(mode):
    """The dynamic wall force of the standing wave (wall_force probes on both walls): the first-harmonic amplitude
    of F_left - F_right within 10 % of linear theory 2 rho g eta_a tanh(kh) / k for the wave's own amplitude
    eta_a (10 %: the wave-height tolerance of the nest, the force being linear in the height)."""
    *_, wall = mode
    assert abs(wall - 1.0) <= 0.10
