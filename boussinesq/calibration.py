"""Calibrated regular source (``far_field.wavemaker.cancel_free_harmonic: true``): the source is tuned on flat-bed
runs of the scene's own equations and grid before the run, so that it makes the wave it is asked for.

Why.  The Wei-Kirby-Sun source (``wavemaker.py``) makes a sinusoid.  A finite-height wave carries a *bound*
second harmonic (wavenumber 2 k); where the source switches the wave on it also sends a *free* one (wavenumber
k(2 omega)), and the two beat, so the wave height varies along the flume (flat bed h = 0.5 m, T = 2 s: 0.97-1.16
of the target at Ursell 13, 0.96-1.34 at 20; ``benchmarks/bous_source_nonlinearity.py``).  The free harmonic is
1.33-1.36 times the bound one there, so its amplitude is not the textbook switch-on value; and the first
harmonic comes out 1-11 % low as the height grows.  Both are measured here instead of predicted.

How.  The source is driven by the harmonics n = 1, 2 (and 3 when the grid resolves its free wave),
a_n sin(n omega t + phi_n), one Gaussian tuned to omega as for every source, written as complex requests
R_n = a_n e^{i phi_n}.  A run on a flat bed at the source's depth (no friction, breaking or wet-dry; the scene's
equations, reconstruction, dx, CFL and gravity) is measured over the last six whole periods at gauges spanning two
beat lengths 2 pi / |2 k_1 - k_2| (at least three wavelengths) beyond the source: the mean crest-to-trough height,
a least-squares fit of the first harmonic A e^{-i k_1 x} over x, and of each higher harmonic into its bound
B_n e^{-i n k_1 x} and free C_n e^{-i k(n omega) x} parts (k: the model's wavenumbers).  Targets: the height H (the
first harmonic scaled by H / height, at the plain source's phase) and C_n = 0.  Each request is moved by the
complex secant of its own response, R <- R - (M - target) / G (G = dM/dR from the last two runs; the first step
takes G of the first harmonic's phase for all), until every free harmonic is below ``FREE_TOL`` of H/2 and the
height within ``FIRST_TOL`` of H, at most ``MAX_RUNS`` runs.  A calibration that does not get there uses its best
run, with a warning, when that is within ``USABLE_FREE`` and ``USABLE_FIRST``; else the run is refused (a wave too
nonlinear for it: on a flat bed at h = 0.5 m, T = 2 s it converges at Ursell 13; at 20 the best of six runs
leaves 0.012 of H/2 in free harmonics and is used with a warning; at 26 it is refused).

Measured (flat bed, heights over 37 gauges from 0.5 to 5 wavelengths beyond the source, plain -> calibrated):
h = 0.5 m, T = 2 s, H = 0.1 m (Ursell 13): 0.973-1.160 -> 0.992-1.012 of H, 5 runs; H = 0.15 m (20): 0.973-1.341
-> 0.984-1.017, 6 runs (not converged: the best run, free harmonics 0.012 of H/2, used with a warning); h = 0.2 m, T = 1.5 s, H = 0.028 m (14): 0.959-1.118 ->
0.994-1.006, 5 runs (``tests/validation/test_bous_source_calibration.py`` has the first).

Limits.  The calibration is of the source on a flat bed: the bed under the source (its Gaussian) should be flat.
It needs the free and bound harmonics to separate: a beat length above ``MAX_BEAT_WAVELENGTHS`` wavelengths (the
shallow, cnoidal regime, where the two travel nearly together) is refused by the scene check, as are
non-dispersive equations (nswe: the two are the same wave).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from . import dispersion, wavemaker
from .errors import Diverged

#: stop when every free harmonic is below this share of the target amplitude H/2 ...
FREE_TOL = 0.01
#: ... and the mean crest-to-trough height within this share of H
FIRST_TOL = 0.005
#: flat-bed runs at most (the first one with the plain source)
MAX_RUNS = 6
#: a calibration that did not converge is used (with a warning) when its best run is within these; else refused
USABLE_FREE = 0.03
USABLE_FIRST = 0.02
#: a secant step asking any component for more than this many times H/2 is not taken (the best run so far stands)
MAX_REQUEST = 3.0
#: a beat length 2 pi / |2 k_1 - k_2| above this many wavelengths is refused (the scene check, beat_wavelengths)
MAX_BEAT_WAVELENGTHS = 8.0
#: analysis window in periods (whole periods: the harmonics fall on FFT bins)
WINDOW_PERIODS = 6
#: periods allowed for the start-up transient after the slowest free wave (2 omega) reached the last gauge
SETTLE_PERIODS = 4


@dataclass(frozen=True)
class Calibration:
    """The calibrated source's components (for ``BoussinesqModel.set_source``) and what the calibration did."""

    omega: np.ndarray  # [omega, 2 omega(, 3 omega)] [rad/s]
    amplitude: np.ndarray  # a_n [m]
    phase: np.ndarray  # phi_n [rad]
    runs: int
    converged: bool
    free_before: float  # the largest free harmonic |C_n| / (H/2) with the plain source
    free_after: float  # the same in the run whose source is used (the best; the last when converged)
    first_before: float  # the mean crest-to-trough height over H with the plain source
    first_after: float  # the same in the run whose source is used

    def note(self) -> str:
        return (f"calibrated in {self.runs} flat-bed runs ({'converged' if self.converged else 'NOT converged'}): "
                f"free harmonics {self.free_before:.3g} -> {self.free_after:.3g} of H/2, mean height "
                f"{self.first_before:.4g} -> {self.first_after:.4g} of H; components a = "
                f"{', '.join(f'{a:.4g}' for a in self.amplitude)} m, phi = "
                f"{', '.join(f'{p:.4g}' for p in self.phase)} rad at omega = "
                f"{', '.join(f'{o:.4g}' for o in self.omega)} rad/s")


def wavenumbers(omega: float, h: float, equations: str, g: float) -> tuple[float, float]:
    """The model's k(omega) and k(2 omega) at depth h."""
    return (dispersion.k_model(omega, h, equations, g), dispersion.k_model(2.0 * omega, h, equations, g))


def beat_wavelengths(omega: float, h: float, equations: str, g: float) -> float:
    """The beat length of the free and bound second harmonics, 2 pi / |2 k_1 - k_2|, in wavelengths 2 pi / k_1."""
    k1, k2 = wavenumbers(omega, h, equations, g)
    dk = abs(2.0 * k1 - k2)
    return math.inf if dk == 0.0 else k1 / dk


def harmonics(omega: float, h: float, dx: float, equations: str, g: float) -> int:
    """How many harmonics the calibrated source drives: 2 or 3, the third when its free wave is resolved by the
    grid (SOURCE_CELLS_PER_WAVELENGTH cells per wavelength; the free wave to cancel is the model's own, so the
    equations' validity range does not matter here)."""
    from .options import SOURCE_CELLS_PER_WAVELENGTH

    k3 = dispersion.k_model(3.0 * omega, h, equations, g)
    return 3 if 2.0 * math.pi / k3 / dx >= SOURCE_CELLS_PER_WAVELENGTH else 2


def _group_velocity(omega: float, h: float, equations: str, g: float) -> float:
    d = 1e-4 * omega
    return 2.0 * d / (dispersion.k_model(omega + d, h, equations, g) - dispersion.k_model(omega - d, h, equations, g))


def flat_bed_scene(far, h: float, n_harmonics: int):
    """The calibration's flat-bed far field (a ``FarField``) for the regular wavemaker of ``far`` at depth ``h``,
    with the source at x = 0, and its gauges' x."""
    w, eqs, g = far.wavemaker, far.equations, far.gravity_m_s2
    om = 2.0 * math.pi / w.period_s
    k1 = dispersion.k_model(om, h, eqs, g)
    L1, Ln = 2.0 * math.pi / k1, 2.0 * math.pi / dispersion.k_model(n_harmonics * om, h, eqs, g)
    beta = wavemaker.source_beta(om, h, w.width_factor, eqs, g)
    reach = math.sqrt(math.log(1e6) / beta)  # the source's Gaussian down to 1e-6
    span = max(2.0 * beat_wavelengths(om, h, eqs, g) * L1, 3.0 * L1)
    x0 = reach + 0.5 * L1
    n = int(math.ceil(span / (0.25 * Ln))) + 1
    xg = x0 + np.linspace(0.0, span, n)
    sponge = 2.5 * L1
    x_min = -(math.sqrt(36.0 / beta) + 0.5 * L1 + sponge)
    x_max = float(xg[-1]) + 0.5 * L1 + sponge
    t_arrive = float(xg[-1]) / min(_group_velocity(j * om, h, eqs, g) for j in range(1, n_harmonics + 1))
    T = w.period_s
    duration = T * math.ceil(t_arrive / T + SETTLE_PERIODS + WINDOW_PERIODS)
    from .options import FarField

    with warnings.catch_warnings():  # the scene's own checks warned already (kh validity)
        warnings.simplefilter("ignore")
        scene = FarField(duration_s=duration, x_min_m=x_min, x_max_m=x_max, dx_m=far.dx_m, cfl=far.cfl,
                         equations=eqs, gravity_m_s2=g, bathymetry=[[x_min, h], [x_max, h]],
                         reconstruction=far.reconstruction,
                         wavemaker={"type": "regular", "x_m": 0.0, "period_s": T, "height_m": w.height_m,
                                    "width_factor": w.width_factor},
                         sponges={"left": {"width_m": sponge}, "right": {"width_m": sponge}},
                         gauges=[{"name": f"c{i}", "x_m": float(x)} for i, x in enumerate(xg)],
                         gauge_interval_s=T / 40.0)
    return scene, xg


def measure(model, xg: np.ndarray, omega: float, h: float, equations: str, g: float, n_harmonics: int):
    """(Z, height): the complex amplitudes at x = 0 of the first harmonic (Z[0]) and of the free part of harmonics
    2 … n_harmonics (each split from its bound part n k_1 by least squares over x), eta = Re[Z e^{i(n omega t -
    k x)}], and the mean crest-to-trough height over the gauges and periods, of the last WINDOW_PERIODS periods of
    a finished calibration run."""
    ds = model.outputs()["probes.nc"]
    t = ds.time.values
    T = 2.0 * math.pi / omega
    t1 = T * math.floor(float(t[-1]) / T + 1e-9)
    sel = (t >= t1 - WINDOW_PERIODS * T - 1e-9) & (t < t1 - 1e-9)  # whole periods from a multiple of T
    eta = ds.eta.values[:, sel]
    n = eta.shape[1]
    per = n // WINDOW_PERIODS
    height = float(np.mean(np.ptp(eta[:, :per * WINDOW_PERIODS].reshape(eta.shape[0], WINDOW_PERIODS, per), axis=2)))
    F = np.fft.rfft(eta, axis=1) * 2.0 / n  # |Z| cos(n omega t + arg Z - k x) -> Z e^{-i k x}
    k1 = dispersion.k_model(omega, h, equations, g)
    Z = [complex(np.linalg.lstsq(np.exp(-1j * k1 * xg)[:, None], F[:, WINDOW_PERIODS], rcond=None)[0][0])]
    for j in range(2, n_harmonics + 1):
        kj = dispersion.k_model(j * omega, h, equations, g)
        (_, free), *_ = np.linalg.lstsq(np.column_stack([np.exp(-1j * j * k1 * xg), np.exp(-1j * kj * xg)]),
                                        F[:, j * WINDOW_PERIODS], rcond=None)
        Z.append(complex(free))
    return np.array(Z), height


def calibrate_regular(far) -> Calibration:
    """Calibrate the regular wavemaker of the far field ``far`` (module docstring)."""
    from .model import BoussinesqModel

    w, eqs, g = far.wavemaker, far.equations, far.gravity_m_s2
    h = float(far.depth_at(w.x_m))
    om = 2.0 * math.pi / w.period_s
    H, a = w.height_m, 0.5 * w.height_m
    nh = harmonics(om, h, far.dx_m, eqs, g)
    omegas = om * np.arange(1, nh + 1)
    scene, xg = flat_bed_scene(far, h, nh)
    R = np.zeros(nh, complex)
    R[0] = a * np.exp(1j * w.phase_rad)  # the plain source
    runs = []  # per run: (request R, response M, mean height / H, largest free harmonic / (H/2))
    G = None
    converged = False
    for run in range(1, MAX_RUNS + 1):
        m = BoussinesqModel.from_options(scene)
        m.set_source(omegas, np.abs(R), np.angle(R), om)
        try:
            m.run()
        except Diverged as exc:
            if not runs:
                raise ValueError(f"wavemaker.cancel_free_harmonic: the calibration's flat-bed run with the plain "
                                 f"source diverged ({exc})") from None
            break  # a request the secant overshot to: the best run so far stands (or is refused below)
        M, height = measure(m, xg, om, h, eqs, g, nh)
        runs.append((R.copy(), M, height / H, float(np.max(np.abs(M[1:]))) / a))
        if runs[-1][3] < FREE_TOL and abs(runs[-1][2] - 1.0) < FIRST_TOL:
            converged = True
            break
        if run == MAX_RUNS:
            break
        # the first harmonic's target: the wave's crest-to-trough height H at the plain source's phase
        target = np.zeros(nh, complex)
        target[0] = M[0] * H / height
        if G is None:  # the source's own phase convention, taken from the first harmonic
            g1 = M[0] / R[0]
            G = np.full(nh, g1 / abs(g1))
            G[0] = g1
        else:
            dR = runs[-1][0] - runs[-2][0]
            dM = runs[-1][1] - runs[-2][1]
            moved = np.abs(dR) > 1e-12 * a
            G = np.where(moved, dM / np.where(moved, dR, 1.0), G)
        R_new = R - (M - target) / G
        if not np.all(np.isfinite(R_new)) or np.max(np.abs(R_new)) > MAX_REQUEST * a:
            break  # a flat secant (G ~ 0): no sensible next request; the best run so far stands
        R = R_new
    # the best run (the last one when converged), scored as it is accepted below
    best = min(runs, key=lambda r: max(r[3] / USABLE_FREE, abs(r[2] - 1.0) / USABLE_FIRST))
    cal = Calibration(omegas, np.abs(best[0]), np.angle(best[0]), run, converged, runs[0][3], best[3], runs[0][2],
                      best[2])
    if not converged:
        usable = cal.free_after < USABLE_FREE and abs(cal.first_after - 1.0) < USABLE_FIRST
        if not usable:
            raise ValueError(f"wavemaker.cancel_free_harmonic: the calibration did not converge ({cal.note()}): the "
                             f"wave is too nonlinear for it (Ursell {ursell(w.height_m, om, h, eqs, g):.3g}); remove "
                             f"the key, or lower height_m")
        warnings.warn(f"far_field.wavemaker.cancel_free_harmonic: {cal.note()}; the best run's source is used",
                      stacklevel=2)
    return cal


def ursell(H: float, omega: float, h: float, equations: str, g: float) -> float:
    """H L^2 / h^3 with the model's wavelength at depth h."""
    return H * (2.0 * math.pi / dispersion.k_model(omega, h, equations, g)) ** 2 / h ** 3
